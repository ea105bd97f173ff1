/* Private: PLplot's functions, loaded with dlopen when the first plot is drawn rather than at
 * start-up. PLplot and the libraries it pulls in (freetype, qhull, shp, ltdl, ...) cost every
 * trike command 4-5 ms to map and relocate, and only --plot uses them (docs/performance.md).
 * The members carry PLplot's own symbol names, so that plot.c calls P->plinit(...) through
 * plplot.h's macros (plinit is c_plinit there). */
#ifndef TRIKE_IO_PLPLOT_LOAD_H
#define TRIKE_IO_PLPLOT_LOAD_H

#include <stddef.h>
#include <plplot.h>

/* functions that plplot.h names c_NAME behind a macro NAME, and those it names plainly */
#define TRIKE_PL_PREFIXED(X)                                                                       \
    X(pladv) X(plbox) X(plcol0) X(plend) X(plfill) X(plfontld) X(plgchr) X(plinit) X(pllab) X(plline) \
    X(plpoin) X(plgvpw) X(pllsty) \
    X(plmtex) X(plptex) X(plschr) X(plscol0) X(plscolbg) X(plsdev) X(plsfnam) X(plslabelfunc) X(plspage)       \
    X(plvpor) X(plwidth) X(plwind)
#define TRIKE_PL_PLAIN(X) X(plsabort) X(plgDevs)

typedef struct trike_plplot {
#define TRIKE_PL_MEMBER(name) __typeof__(c_##name) *c_##name;
#define TRIKE_PL_MEMBER_PLAIN(name) __typeof__(name) *name;
    TRIKE_PL_PREFIXED(TRIKE_PL_MEMBER)
    TRIKE_PL_PLAIN(TRIKE_PL_MEMBER_PLAIN)
#undef TRIKE_PL_MEMBER
#undef TRIKE_PL_MEMBER_PLAIN
} trike_plplot;

/* PLplot's functions, loaded on the first call (thread-safe, once per process); NULL when
 * libplplot cannot be loaded, with the reason in msg. */
const trike_plplot *trike_plplot_get(char *msg, size_t size);

#endif
