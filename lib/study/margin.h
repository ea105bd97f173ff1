/* Private to lib/study/: a requirement's margin over a speed window (theory.md 13.4),
 *     G(p) = max over u in [umin, umax] and the modes counted of g(lambda(u; p)),
 *     g(lambda) = Re lambda + Z |lambda|      (zeta >= Z <=> g <= 0; Z = 0: stability),
 * its maximiser refined from a speed grid to a stationary point of g in u (or a window end),
 * and its gradient in the parameters by the envelope theorem, dG/dp = dg/dp at the maximiser. */
#ifndef TRIKE_STUDY_MARGIN_H
#define TRIKE_STUDY_MARGIN_H

#include "study/point.h"
#include "trike/design.h"

typedef struct study_margin {
    double G;            /* the margin: < 0 the requirement holds */
    double u;            /* its speed */
    double complex lam;  /* the eigenvalue there (Im >= 0) */
    char mode[48];       /* its label */
    double grad[STUDY_MAX_KEYS]; /* dG/dp_k (want_grad) */
    double scale;        /* the largest eigenvalue's modulus at the maximiser */
} study_margin;

/* g of an eigenvalue, and dg from d lambda */
double study_g(const trike_require *req, double complex lam);
double study_dg(const trike_require *req, double complex lam, double complex dlam);
/* G at p over the speeds us[0..ns) (the window's grid, its ends included). want_grad: also
 * the gradient; want_label: also the mode's label (trike_model_label_modes, allocates). */
int study_margin_eval(study_point *sp, const double *p, const trike_require *req, const double *us, int ns,
                      int want_grad, int want_label, study_margin *out, trike_diag *diag);

#endif
