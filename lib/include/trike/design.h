/* trike/design.h - from analysis to design: stability boundaries traced by continuation, and
 * the parameter ranges that meet a requirement (docs/cli.md#boundary, #tune; theory.md 13)
 *
 * A parameter is any number trike_model_with_param reaches (trike/model.h). The boundary of one
 * parameter p is the set of (p, u) where an eigenvalue of A(u; p) has real part 0: the critical
 * speeds u_c(p), as curves. They are followed by pseudo-arclength continuation, each point
 * corrected by Newton's method on Re lambda(p, u) = 0 with the eigenvalue's derivatives from its
 * eigenvectors, so every reported point is exact to the corrector's tolerance (1e-12 relative in
 * u by default), not to a grid. Folds (a curve turning back in p: two critical speeds of one mode
 * meet and a band of instability opens or closes) and ends where an oscillatory mode's critical
 * speed meets a real one (its frequency goes to zero) are located to the same tolerance. With two
 * parameters, the boundary is that of the region where the model is stable over the whole speed
 * window: the zero set of F(p1, p2) = max over u in [umin, umax] of the spectral abscissa, traced
 * in the (p1, p2) plane.
 *
 * trike_tune finds, for each parameter with the others nominal, the interval around its nominal
 * value in which a requirement holds over the speed window: the roots of G(p) = max over u of
 * g(lambda(u; p)), g = Re lambda + Z |lambda| (zeta >= Z; Z = 0: stable), nearest the nominal
 * value on each side, where a boundary curve of g = 0 enters the window (at a fold inside it or
 * through its ends).
 */
#ifndef TRIKE_DESIGN_H
#define TRIKE_DESIGN_H

#include <complex.h>
#include "trike/model.h"

#include "trike/export.h"

#ifdef __cplusplus
extern "C" {
#endif
TRIKE_API_BEGIN

#define TRIKE_DESIGN_MAX_PARAMS 8

/* A parameter and the range it is studied over (lo < hi; tune: has_range 0 for "as far as the
 * model allows", lo/hi ignored). */
typedef struct trike_design_param {
    char key[128];
    double lo, hi;
    int has_range;
} trike_design_param;

typedef struct trike_boundary_opts {
    double umin, umax; /* the speed window, m/s (0 <= umin < umax) */
    int nspeeds;       /* speeds of the seeding sweeps (default 0: 100) */
    int nseeds;        /* parameter values seeded by a sweep, ends included (default 0: 11) */
    double rtol;       /* the corrector's tolerance, relative (default 0: 1e-12) */
    double max_step;   /* the largest continuation step, as a fraction of the (p, u) box's
                          diagonal in its own units (default 0: 0.02) */
    int threads;       /* the two-parameter seeding sweeps' threads (default 0: 1) */
} trike_boundary_opts;

typedef enum trike_boundary_end {
    TRIKE_BEND_EDGE = 0,   /* leaves the (p, u) window through its side */
    TRIKE_BEND_CLOSED = 1, /* a closed curve */
    TRIKE_BEND_REAL = 2,   /* an oscillatory mode's critical speed meets a real mode's: the
                              frequency goes to 0 there, a double zero eigenvalue (a
                              Bogdanov-Takens point); the real mode's curve passes through it */
    TRIKE_BEND_STALLED = 3 /* the continuation could not go on (the step fell below 1e-9 of
                              the window: a double eigenvalue, a singular model) */
} trike_boundary_end;
/* "edge", "closed", "meeting", "stalled" */
const char *trike_boundary_end_name(trike_boundary_end e);

typedef struct trike_boundary_curve {
    char mode[48];           /* the label of the mode whose critical speed it is */
    int oscillatory;         /* 1: a complex pair's real part; 0: a real eigenvalue */
    int npts;
    double (*pt)[2];         /* (p, u), or (p1, p2) for two parameters; owned */
    trike_boundary_end end[2]; /* how its first and last points end it */
} trike_boundary_curve;

typedef enum trike_boundary_fold_kind {
    TRIKE_FOLD = 0,        /* the curve turns back in p: two critical speeds of one mode meet */
    TRIKE_FOLD_MEETING = 1 /* an oscillatory mode's critical speed meets a real mode's (the
                              curve's end of kind TRIKE_BEND_REAL) */
} trike_boundary_fold_kind;

typedef struct trike_boundary_fold {
    double p, u;
    int curve;
    trike_boundary_fold_kind kind;
} trike_boundary_fold;

typedef struct trike_boundary_crossing {
    double p, u;
    int curve[2]; /* two curves of different modes cross: their critical speeds pass */
} trike_boundary_crossing;

typedef struct trike_boundary {
    int nparams;                 /* 1 or 2 */
    trike_design_param param[2];
    double umin, umax;
    int ncurves;
    trike_boundary_curve *curve; /* owned */
    int nfolds;
    trike_boundary_fold *fold;   /* one parameter only; owned */
    int ncross;
    trike_boundary_crossing *cross; /* one parameter only; owned */
    long neig;                   /* eigendecompositions the boundary cost (sweeps included) */
    long nsweeps;                /* two parameters: sweeps of the speed window */
    char model_name[128];
    char unit[2][32];            /* each key's unit (trike_param_unit; "" unknown) */
} trike_boundary;

/* Traces the boundary of one or two parameters (nparams 1 or 2, each with its range) over the
 * speed window of opts. TRIKE_EINVAL (bad options, a range with lo >= hi), a parameter or model
 * error (diag says why), TRIKE_ENOMEM. Allocates out (trike_boundary_free). */
int trike_boundary_run(const trike_model *model, const trike_design_param *params, int nparams,
                       const trike_boundary_opts *opts, trike_boundary *out, trike_diag *diag);
void trike_boundary_free(trike_boundary *b);

/* For a plot's shading: whether the model is unstable (1) or not (0) at each of nx x ny points
 * of the boundary's window (p from lo to hi, u from umin to umax; two parameters: p1, p2 and
 * unstable anywhere in the speed window on a 40-speed grid), row-major by u (or p2):
 * out[j * nx + i]. One eigendecomposition per point (40 per point for two parameters). */
int trike_boundary_shade(const trike_model *model, const trike_boundary *b, int nx, int ny, unsigned char *out,
                         trike_diag *diag);

/* ---- tune ------------------------------------------------------------------------------ */

typedef enum trike_require_kind {
    TRIKE_REQUIRE_STABLE = 0,    /* every mode: Re lambda <= 0 */
    TRIKE_REQUIRE_ZETA = 1,      /* every oscillatory mode: zeta >= Z (real modes: stable) */
    TRIKE_REQUIRE_ZETA_MODE = 2  /* the modes labelled `mode`: zeta >= Z */
} trike_require_kind;

typedef struct trike_require {
    trike_require_kind kind;
    double zeta;     /* Z, in [0, 1) */
    char mode[48];   /* TRIKE_REQUIRE_ZETA_MODE */
} trike_require;

/* Reads "stable", "zeta>=Z" or "zeta(LABEL)>=Z". TRIKE_EINVAL with msg saying why. */
int trike_require_parse(const char *text, trike_require *out, char *msg, size_t msgsize);

typedef enum trike_tune_limit {
    TRIKE_TUNE_NONE = 0,    /* unbounded within the range (or the model's domain) */
    TRIKE_TUNE_SPEC = 1,    /* the requirement stops holding here */
    TRIKE_TUNE_DOMAIN = 2   /* the model refuses values beyond (a mass <= 0) */
} trike_tune_limit;

typedef struct trike_tune_side {
    double value;           /* the end (NAN when limit is TRIKE_TUNE_NONE) */
    trike_tune_limit limit;
    double speed;           /* TRIKE_TUNE_SPEC: where the requirement fails first, m/s */
    char mode[48];          /* and the mode that fails it */
    double margin_slope;    /* dG/dp there (G the requirement's margin, theory.md 13.4) */
    double complex eigenvalue; /* TRIKE_TUNE_SPEC: the eigenvalue that fails it there */
} trike_tune_side;

typedef struct trike_tune_interval {
    char key[128];
    double nominal;
    trike_tune_side side[2]; /* below and above the nominal value */
} trike_tune_interval;

typedef struct trike_tune_opts {
    double umin, umax;  /* the speed window */
    int nspeeds;        /* the speed grid each margin evaluation starts from (0: 100) */
    double rtol;        /* the interval ends, relative (0: 1e-12) */
    int minimize, maximize; /* -1, or the index of the parameter to minimize / maximize */
} trike_tune_opts;

typedef struct trike_tune {
    trike_require req;
    double umin, umax;
    int nparams;
    trike_tune_interval interval[TRIKE_DESIGN_MAX_PARAMS];
    double nominal_margin;   /* G at the nominal parameters (< 0: the requirement holds) */
    double nominal_speed;    /* where it is largest */
    char nominal_mode[48];
    int has_extreme;         /* with opts->minimize or ->maximize */
    int extreme_param;
    trike_tune_side extreme; /* the interval's end that is the extreme */
    /* d(extreme)/d(p_k) for each parameter k (the extreme's own: 1): how far the extreme moves
       per unit change of the others, -(dG/dp_k) / (dG/dp_extreme) at the extreme */
    double extreme_sens[TRIKE_DESIGN_MAX_PARAMS];
    long neig;
    char model_name[128];
    char unit[TRIKE_DESIGN_MAX_PARAMS][32];
} trike_tune;

/* The design tolerances of the parameters (1..TRIKE_DESIGN_MAX_PARAMS) for the requirement over
 * the speed window: each parameter's interval with the others nominal, and the extreme asked
 * for. TRIKE_EINVAL (bad options; the nominal model fails the requirement: diag says where),
 * parameter and model errors, TRIKE_ENOMEM. */
int trike_tune_run(const trike_model *model, const trike_require *req, const trike_design_param *params,
                   int nparams, const trike_tune_opts *opts, trike_tune *out, trike_diag *diag);
/* The requirement's margin G = max over the window of g (theory.md 13.4) of a model: < 0 holds,
 * > 0 fails; the speed and mode of the maximum. A setup-type call. */
int trike_require_margin(const trike_model *model, const trike_require *req, double umin, double umax,
                         int nspeeds, double *margin, double *speed, char *mode, trike_diag *diag);

TRIKE_API_END
#ifdef __cplusplus
}
#endif
#endif
