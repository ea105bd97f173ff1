/* Private to lib/model/sweep*.c: the speed sweep's pieces (trike/sweep.h; theory.md section
 * 10), one idea per file:
 *   sweep.c        the driver: a thread's workspace, the grid in windows of segments computed
 *                  in parallel, and the accessors of a result;
 *   sweep_cont.c   continuation of the eigendecomposition along the grid (theory.md 10.1);
 *   sweep_track.c  tracking the points into branches by assignment, with refinement;
 *   sweep_crit.c   the critical speeds between tracked points, and the branches' labels;
 *   sweep_shard.c  shards of a grid and their merge;
 *   sweep_store.c  the spool of tracked points in a temporary file.
 * The small-matrix product the continuation uses is lib/linalg/gemm_small.h. */
#ifndef TRIKE_MODEL_SWEEP_IMPL_H
#define TRIKE_MODEL_SWEEP_IMPL_H

/* The eigenvalues' rounding level, in eps max |lambda| over the two points compared: a real
   part, or an imaginary part, that changes within it is noise, not a critical speed (the
   studies' rule for unstable, lib/study, is the same 64 eps max |lambda|) */
#define TRIKE_SWEEP_NOISE 64.0

#include <complex.h>
#include <math.h>
#include <stdatomic.h>
#include <lapacke.h>
#include "model/sweep_store.h"
#include "trike/modal.h"
#include "trike/sweep.h"


/* the 2-norm of a complex vector, scaled by its largest component so that nothing overflows
   (hypot over every entry was a sixth of a --vary map's time) */
static inline double trike_sweep_vnorm(const double complex *v, int n)
{
    double big = 0.0;
    for (int i = 0; i < n; i++)
        big = fmax(big, fmax(fabs(creal(v[i])), fabs(cimag(v[i]))));
    if (!(big > 0.0) || !isfinite(big))
        return big;
    double s = 0.0;
    for (int i = 0; i < n; i++) {
        const double a = creal(v[i]) / big, b = cimag(v[i]) / big;
        s += a * a + b * b;
    }
    return big * sqrt(s);
}

/* |z| by sqrt(x^2 + y^2) where that can neither overflow nor underflow, else hypot (within an
   ulp of it: for the matching's costs, where glibc's hypot was a tenth of a map's time) */
static inline double trike_sweep_abs(double complex z)
{
    const double x = fabs(creal(z)), y = fabs(cimag(z)), m = fmax(x, y);
    return m < 1e150 && m > 1e-150 ? sqrt(x * x + y * y) : hypot(x, y);
}

/* one thread's workspace */
typedef struct ctx {
    const trike_model *model;
    int n;
    trike_eval *ev;
    trike_modal_ws *ws;
    trike_modes modes;
} ctx;

void trike_sweep_ctx_free(ctx *c);
int trike_sweep_ctx_init(ctx *c, const trike_model *md);
/* the n eigenvalues at u (each member of a pair separately) with unit right eigenvectors */
int trike_sweep_point(ctx *c, double u, double complex *eig, double complex *vec, trike_diag *diag);

/* ---- continuation (sweep_cont.c) ---- */

enum { SEG = 256 };

typedef struct cont {
    int n, nh;               /* nh: speeds in the history (0: the next point starts a chain) */
    int ld;                  /* leading dimension of the real n x n matrices: n rounded up to
                                a multiple of 4, the padding rows kept zero (for the kernel) */
    int *kind;               /* per column of X: 0 real, 1 first (p) and 2 second (q) of a pair */
    double *hx[3], *hy[3];   /* history: X and Y at the last three speeds, newest first */
    double hu[3];
    double *x, *y, *g, *w, *m, *er, *a; /* n x n scratch */
    double complex *mc, *ec;
    double *dr, *di, *q;     /* n: the diagonal of mc, |E_ij|^2 of one column */
    double *wr, *wi, *work;
    lapack_int lwork, *ipiv;
} cont;

void trike_sweep_cont_free(cont *c);
int trike_sweep_cont_init(cont *c, int n);
/* a chain's start at u: a full decomposition (eigenvalues eig, unit eigenvectors vec) */
int trike_sweep_cont_start(cont *c, ctx *cx, double u, double complex *eig, double complex *vec,
                           trike_diag *diag);
/* one speed by continuation; *ok 0 when the chain cannot continue (state unchanged) */
int trike_sweep_cont_step(cont *c, ctx *cx, double u, double complex *eig, int *ok, trike_diag *diag);
/* the unit complex eigenvectors of the real basis x */
void trike_sweep_cont_vectors(const cont *c, const double *x, double complex *vec);

/* ---- the grid in parallel (sweep.c) ---- */

typedef struct job {
    ctx c;
    cont k;
    const double *u;
    int c0, last, nseg, id;
    atomic_int *next;      /* the next segment to take: dynamic, for balance; a segment's
                              result does not depend on which thread computes it */
    int *owner;            /* per segment: the job that computed it (whose pool holds its vectors) */
    double complex *eig;   /* per point, chain order */
    char *start;           /* 1 where a chain starts */
    long *vs, *ve;         /* per point: offset of the start/end eigenvectors in this job's pool */
    double complex *pool;
    long npool, cap;
    int rc;
    trike_diag diag;
} job;

/* ---- tracking (sweep_track.c) ---- */

typedef struct track {
    ctx *c;
    int n, max_refine;
    long npts, cap;              /* points tracked; room in u, eig (memory mode) */
    double *u;                   /* memory mode: every tracked point, branch-ordered */
    double complex *eig;
    trike_sweep_store *store;    /* or (spooled) the store */
    double last_u;               /* the last tracked point, branch-ordered */
    double complex *last, *next; /* n each: the last point and the one being pushed */
    double complex *lastvec;     /* the last point's eigenvectors, branch-ordered */
    double *cost, *wd;
    int *perm, *wi;
    double complex *tmp_eig, *tmp_vec; /* scratch for midpoints: (max_refine + 1) levels */
    double complex *buf;         /* n: the critical speeds' root finding */
    int *hs;                     /* n: each branch's sign of Re at its last point beyond the
                                    rounding level (0: none yet), at speed hu with eigenvalue hl */
    double *hu;
    double complex *hl;
    double rtol;
    int ncrit, critcap;
    trike_critical *crit;        /* found as the points are tracked, labelled at the end */
    trike_diag *diag;
} track;

int trike_sweep_track_init(track *t, ctx *c, int n, int max_refine, double rtol, long cap, int spool,
                           trike_diag *diag);
void trike_sweep_track_free(track *t);
/* appends the point (u, eig) whose order perm puts into the branches' order */
int trike_sweep_push(track *t, double u, const double complex *eig, const double complex *vec, const int *perm);
/* matches the point (u, eig, vec) to the branches, refining the step where it is unclear */
int trike_sweep_match(track *t, double u, const double complex *eig, const double complex *vec, int depth);

/* ---- critical speeds and labels (sweep_crit.c) ---- */

/* the critical speeds between two consecutive tracked points (branch-ordered eigenvalues e0
   at u0, e1 at u1) */
int trike_sweep_criticals(track *t, double u0, const double complex *e0, double u1, const double complex *e1);
/* labels: each branch named as its mode at the tracked point nearest the nominal speed */
int trike_sweep_label_branches(ctx *c, const trike_model *model, trike_sweep *out, trike_diag *diag);

#endif
