/* trike/study.h - the parameter studies' building blocks (the study layer, lib/study/):
 * derivatives of a model with respect to a parameter, from models built with
 * trike_model_with_param (trike/model.h), not from reading the file again. The studies
 * themselves: trike/vary.h (maps), trike/design.h (boundaries and tolerances).
 */
#ifndef TRIKE_STUDY_H
#define TRIKE_STUDY_H

#include <complex.h>
#include "trike/model.h"

#include "trike/export.h"

#ifdef __cplusplus
extern "C" {
#endif
TRIKE_API_BEGIN

/* ---- the derivative of A(u) with respect to a parameter (lib/study/param_deriv.c) ---- */
/* For the parameter KEY of model (trike_model_param_get's keys): dA/dp at any speed, by
 * central differences at p +- h and p +- h/2 with one Richardson step (error O(h^4)),
 * h = 1e-3 |p| (1e-3 when p = 0): four models built once with trike_model_with_param; at the
 * edge of the model's domain (p - h or p + h refused, a damping of 0) one-sided from p,
 * p +- h/2, p +- h instead (2 D(h/2) - D(h), error O(h^2)).
 * TRIKE_EMODEL (diag says why: no such key, a value the builder refuses), TRIKE_ENOMEM. */
typedef struct trike_param_deriv trike_param_deriv;
int trike_param_deriv_alloc(const trike_model *model, const char *key, trike_param_deriv **out, trike_diag *diag);
void trike_param_deriv_free(trike_param_deriv *d);
/* The parameter's value p and step h. */
double trike_param_deriv_value(const trike_param_deriv *d);
double trike_param_deriv_step(const trike_param_deriv *d);
/* dA/dp at speed u into storage owned by d (valid until the next call); the models'
 * evaluation errors. Allocates nothing. */
int trike_param_deriv_at(trike_param_deriv *d, double u, const trike_mat **dA, trike_diag *diag);
/* The derivative of a critical speed u* where a branch's real part crosses zero (eigenvalue
 * lam there), by the implicit function theorem on Re lambda(u, p) = 0:
 *     du* / dp = -Re(d lambda / dp) / Re(d lambda / du),
 * both from the eigenvector formula at u* (dA/du by the same Richardson difference, in u).
 * model: the one d was made for. *dudp = NaN where Re(d lambda / du) is zero. Allocates its
 * own workspaces (a setup-type call). */
int trike_param_deriv_critical(trike_param_deriv *d, const trike_model *model, double u_crit,
                               double complex lam, double *dudp, trike_diag *diag);

TRIKE_API_END
#ifdef __cplusplus
}
#endif
#endif
