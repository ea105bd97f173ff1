/* PLplot loaded on first use (io/plplot_load.h). */
#include <dlfcn.h>
#include <pthread.h>
#include <stdio.h>
#include "io/plplot_load.h"

/* the soname of Debian 12's libplplot17 (the library plplot.h at build time belongs to) */
#define PLPLOT_SONAME "libplplot.so.17"

static pthread_once_t once = PTHREAD_ONCE_INIT;
static trike_plplot table;
static int loaded;
static char why[256];

/* Every text a plot draws goes through these: a name from a model file reaches PLplot as it
 * is written, never as PLplot's markup or as control bytes (issue 29 item 15's plot half):
 * PLplot's escape '#' ("#u" is a superscript, "#fs" a font change) is doubled, a control
 * character (C0, DEL) drawn as '?'. The plot code's own texts hold neither. */
static void (*real_plptex)(PLFLT, PLFLT, PLFLT, PLFLT, PLFLT, PLCHAR_VECTOR);
static void (*real_plmtex)(PLCHAR_VECTOR, PLFLT, PLFLT, PLFLT, PLCHAR_VECTOR);
static void (*real_pllab)(PLCHAR_VECTOR, PLCHAR_VECTOR, PLCHAR_VECTOR);

static const char *plain(const char *s, char *out, size_t cap) /* plot_lock is held: one at a time */
{
    size_t k = 0;
    for (; s && *s && k + 3 < cap; s++) {
        const unsigned char c = (unsigned char)*s;
        if (c == '#')
            out[k++] = '#';
        out[k++] = c < 0x20 || c == 0x7f ? '?' : (char)c;
    }
    out[k] = '\0';
    return out;
}

static void safe_plptex(PLFLT x, PLFLT y, PLFLT dx, PLFLT dy, PLFLT just, PLCHAR_VECTOR text)
{
    static char b[2048];
    real_plptex(x, y, dx, dy, just, plain(text, b, sizeof b));
}

static void safe_plmtex(PLCHAR_VECTOR side, PLFLT disp, PLFLT pos, PLFLT just, PLCHAR_VECTOR text)
{
    static char b[2048];
    real_plmtex(side, disp, pos, just, plain(text, b, sizeof b));
}

static void safe_pllab(PLCHAR_VECTOR x, PLCHAR_VECTOR y, PLCHAR_VECTOR t)
{
    static char bx[1024], by[1024], bt[2048];
    real_pllab(plain(x, bx, sizeof bx), plain(y, by, sizeof by), plain(t, bt, sizeof bt));
}

static void load(void)
{
    void *h = dlopen(PLPLOT_SONAME, RTLD_NOW | RTLD_LOCAL);
    if (!h) {
        snprintf(why, sizeof why, "plotting needs PLplot (Debian package libplplot17): %s", dlerror());
        return;
    }
    int ok = 1;
    /* dlsym returns void *; the conversion to a function pointer is POSIX's (dlsym(3)) */
#define TRIKE_PL_LOAD(name, sym)                                                                  \
    if (ok && !(*(void **)&table.sym = dlsym(h, #sym))) {                                          \
        snprintf(why, sizeof why, "PLplot (%s) lacks %s", PLPLOT_SONAME, #sym);                    \
        ok = 0;                                                                                    \
    }
#define TRIKE_PL_LOAD_PREFIXED(name) TRIKE_PL_LOAD(name, c_##name)
#define TRIKE_PL_LOAD_PLAIN(name) TRIKE_PL_LOAD(name, name)
    TRIKE_PL_PREFIXED(TRIKE_PL_LOAD_PREFIXED)
    TRIKE_PL_PLAIN(TRIKE_PL_LOAD_PLAIN)
    if (ok) {
        real_plptex = table.c_plptex;
        real_plmtex = table.c_plmtex;
        real_pllab = table.c_pllab;
        table.c_plptex = safe_plptex;
        table.c_plmtex = safe_plmtex;
        table.c_pllab = safe_pllab;
    }
    loaded = ok; /* the handle stays open for the life of the process */
}

const trike_plplot *trike_plplot_get(char *msg, size_t size)
{
    pthread_once(&once, load);
    if (!loaded && msg && size)
        snprintf(msg, size, "%s", why);
    return loaded ? &table : NULL;
}
