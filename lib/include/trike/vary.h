/* trike/vary.h - critical speeds against one or two model parameters: a stability map
 * (docs/cli.md#sweep, --vary; the study layer, lib/study/vary.c)
 *
 * For each value of the parameter (or each point of the grid of two), the model is built with
 * the value (trike_model_with_param: the file with --set KEY=VALUE, not read again) and swept
 * over speed (trike/sweep.h); the critical speeds,
 * where a mode changes stability or a real pair turns oscillatory, are kept per point. Axis
 * values: a + (b - a) i / (n - 1), i = 0 .. n-1 (a for n = 1), each written as its shortest
 * round-trip decimal for the override, so the point is exactly `--set KEY=VALUE`.
 */
#ifndef TRIKE_VARY_H
#define TRIKE_VARY_H

#include <stdio.h>
#include "trike/model.h"
#include "trike/sweep.h"

#include "trike/export.h"

#ifdef __cplusplus
extern "C" {
#endif
TRIKE_API_BEGIN

#define TRIKE_VARY_MAX_AXES 2
#define TRIKE_VARY_MAX_POINTS 1000000

typedef struct trike_vary_axis {
    char key[128]; /* a --set key */
    double a, b;   /* first and last value */
    int n;         /* values, >= 1 */
} trike_vary_axis;

typedef struct trike_vary_point {
    double value[TRIKE_VARY_MAX_AXES];
    int ncrit;
    trike_critical *crit; /* ncrit, by speed; owned */
    int nunstable;
    double (*unstable)[2]; /* nunstable speed intervals [from, to] (m/s) with a mode unstable:
                              where an eigenvalue of the sweep has Re > 0, the ends at the
                              critical speeds that bound them; owned */
    double onset;         /* m/s: the lowest speed swept at which a mode is unstable (the lowest
                             speed itself when one is there); NAN when none is */
    double umin_, umax_;  /* private: the speeds this point swept */
} trike_vary_point;

typedef struct trike_vary {
    int naxes;
    trike_vary_axis axis[TRIKE_VARY_MAX_AXES];
    int npts;              /* the product of the axes' n; the first axis varies slowest */
    trike_vary_point *pt;  /* npts; owned */
    double umin, umax;     /* the speeds swept (m/s; the widest over the points) */
    char model_name[128];  /* the model's name (its first point's), for titles */
    char unit[TRIKE_VARY_MAX_AXES][32]; /* each axis key's unit ("" unknown: trike_param_unit) */
    int nwarn;             /* the models' plausibility warnings over the points */
    trike_diag warning;    /* the first of them, its point named in the message */
} trike_vary;

/* The value i of an axis. */
double trike_vary_value(const trike_vary_axis *ax, int i);
/* Sweeps model (with parameters set through trike_model_with_param) at every point of the
 * axes' grid over the speeds (ns > 0), or, with ns = 0, over 40 speeds from half to twice each
 * point's nominal speed (1..20 m/s without one). The points run on opts->threads workers with
 * the same result for any number. TRIKE_EINVAL (no axis or more than two, an axis with n < 1 or
 * a key given twice, more than TRIKE_VARY_MAX_POINTS points), a parameter, model or sweep error
 * at a point (diag names the point's value in its message), TRIKE_ENOMEM. Allocates out
 * (trike_vary_free it). */
int trike_vary_run(const trike_model *model, const trike_vary_axis *axes, int naxes, const double *speeds, int ns,
                   const trike_sweep_opts *opts, trike_vary *out, trike_diag *diag);
void trike_vary_free(trike_vary *v);
TRIKE_API_END
#ifdef __cplusplus
}
#endif
#endif
