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
    loaded = ok; /* the handle stays open for the life of the process */
}

const trike_plplot *trike_plplot_get(char *msg, size_t size)
{
    pthread_once(&once, load);
    if (!loaded && msg && size)
        snprintf(msg, size, "%s", why);
    return loaded ? &table : NULL;
}
