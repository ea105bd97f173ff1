/* Private to lib/study/: the modes of a model at a point (p, u) of its parameter-speed space,
 * and their derivatives, for the continuation of stability boundaries and the tolerance search
 * (lib/study/boundary.c, tune.c). The model at p is built from the base model
 * (trike_model_with_param) when p changes and kept while it does not. */
#ifndef TRIKE_STUDY_POINT_H
#define TRIKE_STUDY_POINT_H

#include <complex.h>
#include "trike/modal.h"
#include "trike/model.h"
#include "trike/study.h"

enum { STUDY_MAX_KEYS = 2 };

typedef struct study_point {
    const trike_model *base;
    int nkeys;
    const char *key[STUDY_MAX_KEYS];
    double p[STUDY_MAX_KEYS]; /* the parameters of m */
    trike_model *m;           /* base with the keys set to p; NULL before the first point */
    const trike_model *cur;   /* the model of the last point: m, or base without keys */
    trike_eval *ev;
    trike_param_deriv *pd[STUDY_MAX_KEYS]; /* at p, made on the first derivative asked for */
    int n;
    trike_modal_ws *ws;
    trike_modes md;          /* the modes at the last point */
    double u;                /* its speed */
    trike_mat Au[4], dAu;    /* A at u +- h, u +- h/2, and dA/du */
    long neig;               /* eigendecompositions so far */
    long nmodel;             /* models built so far */
} study_point;

int study_point_alloc(study_point *sp, const trike_model *base, const char *const *keys, int nkeys);
void study_point_free(study_point *sp);
/* nkeys may be 0: the base model itself (p ignored). */
/* The modes at (p, u) into sp->md (with eigenvectors, for the derivatives). A value the
 * model's builder refuses: its error (diag says why). */
int study_point_modes(study_point *sp, const double *p, double u, trike_diag *diag);
/* The derivatives of mode i of the last point: d lambda/du, and d lambda/dp_k for each key
 * (dldp: nkeys entries; NULL: d lambda/du alone, without building the models of dA/dp). */
int study_point_derivs(study_point *sp, int i, double complex *dldu, double complex *dldp, trike_diag *diag);
/* The mode of the last point nearest lam (lam taken with Im >= 0, as modes are), and the
 * distance from lam to the next nearest in *gap (INFINITY with one mode). */
int study_point_nearest(const study_point *sp, double complex lam, double *gap);

#endif
