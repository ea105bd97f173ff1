/* trike/vary.h - critical speeds against one or two model parameters: a stability map; and
 * Monte Carlo studies over parameter distributions (docs/cli.md#sweep, --vary, --sample; the
 * study layer, lib/study/vary.c)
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

#define TRIKE_VARY_MAX_AXES 8  /* the parameters of a study */
#define TRIKE_VARY_MAX_GRID 2  /* the axes of a map */
#define TRIKE_VARY_MAX_POINTS 1000000

/* How an axis's values are given: a grid of n values from a to b, or a distribution sampled by
 * a Monte Carlo study: normal (mean a, standard deviation b >= 0) or uniform on [a, b]. */
typedef enum trike_vary_dist { TRIKE_VARY_GRID = 0, TRIKE_VARY_NORMAL = 1, TRIKE_VARY_UNIFORM = 2 } trike_vary_dist;

typedef struct trike_vary_axis {
    char key[128]; /* a parameter (trike_model_with_param) */
    double a, b;   /* grid: first and last value; normal: mean, sd; uniform: lo, hi */
    int n;         /* grid: values, >= 1 */
    trike_vary_dist dist;
} trike_vary_axis;

typedef struct trike_vary_point {
    long index;            /* the point's place in the whole study (a shard holds a part) */
    double value[TRIKE_VARY_MAX_AXES];
    int unstable_any;      /* an eigenvalue has Re > 0 at a speed swept */
    int unstable_wobble;   /* a branch labelled wobble does */
    double least_zeta;     /* the least damping ratio of the oscillatory eigenvalues swept (NAN: none) */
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

/* Where a study came from, for trike merge: written to its JSON (docs/cli.md#merge). */
typedef struct trike_vary_provenance {
    int present;
    char version[32];
    char model[128];
    unsigned long long model_hash; /* trike_model_hash of the model studied */
    char set[1024];                /* its --set overrides, for messages */
    int grid_count;                /* the speeds given (0: each point's default range) */
    unsigned long long grid_hash;  /* trike_sweep_grid_hash of them */
    int shard, nshard;             /* K of N; 0, 0 for a whole study */
} trike_vary_provenance;

typedef struct trike_vary {
    int naxes;
    trike_vary_axis axis[TRIKE_VARY_MAX_AXES];
    long nsamples;         /* 0: a map over the axes' grid; > 0: a Monte Carlo study of this many */
    unsigned long long seed; /* its seed */
    long total;            /* points of the whole study: the grid's product of n, or nsamples */
    long first;            /* the index of pt[0]: 0, or a shard's first point */
    int npts;              /* points here (the whole study, or a shard's part); the first axis
                              varies slowest in a grid */
    trike_vary_point *pt;  /* npts; owned */
    trike_vary_provenance prov; /* filled by the caller (the CLI) or read from JSON */
    double umin, umax;     /* the speeds swept (m/s; the widest over the points) */
    char model_name[128];  /* the model's name (its first point's), for titles */
    char unit[TRIKE_VARY_MAX_AXES][32]; /* each axis key's unit ("" unknown: trike_param_unit) */
    int nwarn;             /* the models' plausibility warnings over the points */
    trike_diag warning;    /* the first of them, its point named in the message */
} trike_vary;

/* The value i of a grid axis. */
double trike_vary_value(const trike_vary_axis *ax, int i);
/* The values of Monte Carlo sample i (0-based) of the study's axes into value[naxes]: from a
 * counter-based generator (splitmix64 of the seed and i; normal by Box-Muller), so a sample's
 * values do not depend on the shard or the thread that draws it. */
void trike_vary_sample_values(const trike_vary_axis *axes, int naxes, unsigned long long seed, long i, double *value);

/* A study's probabilities of instability over its points: any mode, and the wobble, with 95 %
 * Wilson score intervals (E. B. Wilson, J. Am. Stat. Assoc. 22 (1927) 209). */
typedef struct trike_vary_summary {
    long n, unstable_any, unstable_wobble;
    double p_any, ci_any[2];
    double p_wobble, ci_wobble[2];
} trike_vary_summary;
void trike_vary_summarize(const trike_vary *v, trike_vary_summary *out);
/* Sweeps model (with parameters set through trike_model_with_param) at every point of the
 * axes' grid over the speeds (ns > 0), or, with ns = 0, over 40 speeds from half to twice each
 * point's nominal speed (1..20 m/s without one). The points run on opts->threads workers with
 * the same result for any number. TRIKE_EINVAL (no axis or more than two, an axis with n < 1 or
 * a key given twice, more than TRIKE_VARY_MAX_POINTS points), a parameter, model or sweep error
 * at a point (diag names the point's value in its message), TRIKE_ENOMEM. Allocates out
 * (trike_vary_free it). */
int trike_vary_run(const trike_model *model, const trike_vary_axis *axes, int naxes, const double *speeds, int ns,
                   const trike_sweep_opts *opts, trike_vary *out, trike_diag *diag);
/* The points [first, first + count) of a study: a map (nsamples 0; grid axes, at most
 * TRIKE_VARY_MAX_GRID) or nsamples Monte Carlo samples (axes with distributions, at most
 * TRIKE_VARY_MAX_AXES) drawn with seed. count -1: to the end. Each point is the same as in the
 * whole study, so shards of it join into the single run (trike merge). Returns as
 * trike_vary_run, TRIKE_EINVAL also for a bad range or distribution. */
int trike_vary_run_part(const trike_model *model, const trike_vary_axis *axes, int naxes, long nsamples,
                        unsigned long long seed, const double *speeds, int ns, const trike_sweep_opts *opts,
                        long first, long count, trike_vary *out, trike_diag *diag);
/* Shard k (0-based) of nshard of a study of total points: [k total / nshard, (k+1) total / nshard). */
void trike_vary_shard_range(long total, int k, int nshard, long *first, long *count);
/* Joins shards (each a trike_vary_run_part of one study, in any order) into the whole study, as
 * the single run gives it. TRIKE_EINVAL (diag says why: another study, a missing or repeated
 * part), TRIKE_ENOMEM. */
int trike_vary_merge(trike_vary *shards, int nshard, trike_vary *out, trike_diag *diag);
void trike_vary_free(trike_vary *v);
TRIKE_API_END
#ifdef __cplusplus
}
#endif
#endif
