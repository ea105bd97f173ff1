/* Private to lib/study/: pseudo-arclength continuation of a curve H(X, Y) = 0 in the unit
 * square of a scaled (p, u) plane (lib/study/trace.c; theory.md 13.2). One parameter: H is
 * the real part of a tracked eigenvalue; two (lib/study/boundary2.c): H is the margin F. */
#ifndef TRIKE_STUDY_TRACE_H
#define TRIKE_STUDY_TRACE_H

#include "study/point.h"
#include "trike/design.h"

/* a corrected point: scaled coordinates, H and its gradient there, the eigenvalue followed
   and its derivatives in X and Y */
typedef struct trace_pt {
    double X, Y;
    double H, gX, gY;
    double complex lam, dlX, dlY;
    int osc;        /* the eigenvalue is of an oscillatory mode */
    double gap;     /* the distance to the nearest other eigenvalue */
    double scale;   /* the largest eigenvalue's modulus there (a root has |H| far below it) */
} trace_pt;

typedef struct tracer tracer;
/* H and its gradient at (X, Y), following the eigenvalue nearest lam (p->lam on entry) */
typedef int (*trace_eval_fn)(tracer *tr, double X, double Y, trace_pt *p);

struct tracer {
    study_point sp;
    trace_eval_fn eval;
    double lo[2], span[2];   /* X = (x - lo[0]) / span[0], Y likewise */
    double hi[2];            /* the ranges' ends, exactly (lo + span may round otherwise) */
    double rtol, max_step;
    int nseeds;              /* the grid X_j = j / (nseeds - 1) where exact points are added */
    int oscillatory;         /* of the curve being traced (one parameter) */
    int folds;               /* locate folds (one parameter: where the curve turns in p) */
    int grid_y;              /* exact points on the lines Y_j too (two parameters) */
    trike_diag *diag;
    /* two parameters: the margin's speed grid */
    const trike_require *req;
    const double *us;
    int ns;
    /* the curve being built: scaled points and their eigenvalues */
    int npts, cap;
    double (*pt)[2];
    double complex *lam;
    /* folds found (scaled), and their kinds */
    int nfolds, fcap;
    trike_boundary_fold *fold;
    long nsweeps;
};

/* Newton's method from (X, Y) on H = 0 with X fixed (fix 0) or Y fixed (fix 1); p->lam the
   eigenvalue to follow. TRIKE_ENOCONV when it does not converge. */
int trace_solve_on_line(tracer *tr, int fix, double X, double Y, trace_pt *p);
/* Traces the curve through seed (a corrected point) both ways to its ends, into tr's curve
   (tr->npts points, in order), with its end kinds. */
int trace_curve(tracer *tr, const trace_pt *seed, trike_boundary_end end[2]);
/* The corrector's tolerance on a scaled coordinate (k 0: X, 1: Y) near x: rtol relative to
   the coordinate's value in its own units (or 1e-3 of its span, near 0). */
double trace_tol(const tracer *tr, int k, double x);
/* The curve just traced into out in physical units (the window's sides exactly), named mode,
   with its ends. TRIKE_ENOMEM. */
int trace_keep(tracer *tr, const char *mode, int oscillatory, const trike_boundary_end *end, trike_boundary *out);
/* Appends a fold (scaled coordinates) to tr's list. TRIKE_ENOMEM. */
int trace_add_fold(tracer *tr, double X, double Y, int curve, trike_boundary_fold_kind kind);
/* Appends a point to tr's curve. */
int trace_push(tracer *tr, const trace_pt *p);

/* The two-parameter boundary (lib/study/boundary2.c), for trike_boundary_run. */
int study_boundary2(const trike_model *model, const trike_design_param *params, const trike_boundary_opts *o,
                    trike_boundary *out, trike_diag *diag);

#endif
