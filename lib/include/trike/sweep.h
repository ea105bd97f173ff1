/* trike/sweep.h - eigenvalues over speed, tracked into branches, and critical speeds
 *
 * The eigenvalues are followed along the grid by continuation (theory.md 10.1): each segment
 * of 256 speeds starts with a full eigendecomposition and continues from speed to speed by one
 * Newton step of simultaneous diagonalisation on a predicted eigenvector basis (four n^3
 * products, certified by how close to diagonal the transformed matrix is), which keeps each
 * branch's identity; segments run in parallel. Where continuation is not safe (eigenvalues
 * too close) a new chain starts, and chains are matched, serially, by an optimal assignment
 * (Hungarian algorithm) on a cost
 * that adds the eigenvalues' distance and, as a tie-break, 1 - MAC of their eigenvectors
 * (modal assurance criterion); where the assignment is ambiguous or a branch moves more than
 * half way to its nearest neighbour the interval is halved and matched again (adaptive
 * refinement). Critical speeds: where a branch's real part changes sign (Illinois root
 * finding on Re lambda(u) to 1e-12 relative in u) and where a real pair turns complex or back
 * (bisection on the pair's kind to 1e-12 relative). theory.md section 10.
 * The result does not depend on the number of threads.
 */
#ifndef TRIKE_SWEEP_H
#define TRIKE_SWEEP_H

#include <complex.h>
#include "trike/model.h"

#include "trike/export.h"

#ifdef __cplusplus
extern "C" {
#endif
TRIKE_API_BEGIN

typedef enum trike_critical_kind {
    TRIKE_CRIT_DESTABILISING = 0, /* Re lambda goes from < 0 to > 0 as the speed rises */
    TRIKE_CRIT_STABILISING = 1,   /* from > 0 to < 0 */
    TRIKE_CRIT_REAL_TO_COMPLEX = 2,
    TRIKE_CRIT_COMPLEX_TO_REAL = 3
} trike_critical_kind;

/* The kind's key in files (JSON, CSV, baselines): "destabilising", "stabilising", "real to
 * complex", "complex to real". */
const char *trike_critical_kind_name(trike_critical_kind kind);
/* What happens there, as every human-readable table says it: "becomes unstable", "becomes
 * stable", "real pair turns oscillatory", "oscillation turns into a real pair". */
const char *trike_critical_kind_text(trike_critical_kind kind);

typedef struct trike_critical {
    int branch;
    char label[48];
    trike_critical_kind kind;
    double speed;              /* m/s */
    double complex eigenvalue; /* at that speed */
} trike_critical;

typedef struct trike_sweep_opts {
    int threads;     /* >= 1 */
    int max_refine;  /* halvings of one interval, default 10 */
    double rtol;     /* critical speeds, relative; default 1e-12 */
    int spool;       /* nonzero: the tracked points go to an unlinked temporary file in $TMPDIR
                        (or /tmp), a block of about 1 MB at a time, so that the sweep's memory
                        does not grow with the number of speeds; speeds and eig are then NULL
                        and the points are read with trike_sweep_points / trike_sweep_branch.
                        0 (default): they are kept in speeds and eig. */
    /* trike_vary_run: called as grid points finish, with the count done and the total, one
       call at a time (from the worker threads, under a lock); NULL: none */
    void (*progress)(void *ctx, long done, long total);
    void *progress_ctx;
} trike_sweep_opts;

struct trike_sweep_store;

/* Where a sweep came from (docs/cli.md#merge): written to its JSON when present, so that
 * trike merge can refuse shards of another model, grid or version, and missing or repeated
 * shards. A merge's result has the single run's provenance. */
typedef struct trike_sweep_provenance {
    int present;                   /* 0: none recorded */
    char version[32];              /* trike's, e.g. "0.1.0" */
    char model[128];               /* the model's name */
    unsigned long long model_hash; /* trike_model_hash: the file's bytes and the --set overrides */
    char set[1024];                /* the overrides, "KEY=VALUE; KEY=VALUE" (for messages; cut at 1023) */
    int grid_count;                /* the whole speed grid */
    double grid_first, grid_last;
    unsigned long long grid_hash;  /* trike_sweep_grid_hash */
    int shard, nshard;             /* shard K (1-based) of N; 0 and 0 for a whole sweep */
    int has_digest;                /* read: the file records its content's digest */
    unsigned long long digest;     /* trike_sweep_digest of what the file holds */
} trike_sweep_provenance;

/* FNV-1a (64 bits) of the speeds' bit patterns: equal grids, equal hashes. */
unsigned long long trike_sweep_grid_hash(const double *speeds, int ns);

typedef struct trike_sweep {
    int n;                 /* branches (= eigenvalues per speed) */
    int npts;              /* speeds after refinement */
    double *speeds;        /* npts, increasing (NULL when spooled) */
    double complex *eig;   /* npts x n: eig[k * n + b] is branch b at speeds[k] (NULL when spooled) */
    char (*label)[48];     /* n labels */
    int ncrit;
    trike_critical *crit;
    trike_sweep_provenance prov;     /* filled by the caller (the CLI) or read from JSON */
    struct trike_sweep_store *store; /* the points of a spooled sweep (private) */
} trike_sweep;

/* FNV-1a (64 bits) of a sweep's content: its speeds, every branch's eigenvalues and label, its
 * critical speeds (bit patterns), in that order. The JSON writer records it in the provenance
 * and the readers check it, so a file edited or cut after it was written (speeds removed or
 * changed, a critical speed injected) is refused. TRIKE_EIO (a spooled sweep's file). */
int trike_sweep_digest(const trike_sweep *sw, unsigned long long *digest);
/* Points k0 .. k0 + count - 1 of a sweep, in memory or spooled: their speeds into u (may be
 * NULL) and eigenvalues into eig[(k - k0) * n + b] (may be NULL). Allocates nothing; safe to
 * call from several threads at once. TRIKE_EINVAL (out of range), TRIKE_EIO (the temporary
 * file could not be read). */
int trike_sweep_points(const trike_sweep *sw, int k0, int count, double *u, double complex *eig);
/* Branch b's eigenvalues at points k0 .. k0 + count - 1 into eig[k - k0]. */
int trike_sweep_branch(const trike_sweep *sw, int b, int k0, int count, double complex *eig);

/* Sweeps model over ns increasing speeds (> 0 where the model needs it). opts may be NULL.
 * Allocates the result (trike_sweep_free). The speeds are computed a window at a time (about
 * 4 MB of eigenvalues: 2 to 16 segments of 256 speeds per thread), so that, spooled
 * (opts->spool), memory is independent of ns.
 * TRIKE_EINVAL (speeds not increasing), TRIKE_EDOMAIN, TRIKE_ESINGULAR (diag says where),
 * TRIKE_ENOCONV, TRIKE_ENOMEM, TRIKE_EIO (spooled: the temporary file). */
int trike_sweep_run(const trike_model *model, const double *speeds, int ns,
                    const trike_sweep_opts *opts, trike_sweep *out, trike_diag *diag);
void trike_sweep_free(trike_sweep *sw);

/* The sweep of the grid indices first..last of speeds[0..ns-1] (a shard): exactly the part of
 * the whole grid's sweep on those speeds, because the continuation's segments are fixed by the
 * grid index (it may compute up to 255 speeds before first). TRIKE_EINVAL also for a bad range. */
int trike_sweep_run_range(const trike_model *model, const double *speeds, int ns, int first,
                          int last, const trike_sweep_opts *opts, trike_sweep *out,
                          trike_diag *diag);

/* Orders the critical speeds by speed, then branch (trike_sweep_run does). */
void trike_sweep_sort_criticals(trike_sweep *sw);

/* Sharding (docs/cli.md#sweep): shard k (0-based) of nshard covers the grid indices
 * [k * (ns - 1) / nshard, (k + 1) * (ns - 1) / nshard], neighbours sharing one speed. */
void trike_sweep_shard_range(int ns, int k, int nshard, int *first, int *last);

/* Joins the sweeps of shards 0..nshard-1 (in order, each run on its range of the same grid
 * and model) into exactly the single-run result: each shard's branches are permuted to
 * continue the previous shard's at their shared speed, the shared point is kept once, and
 * the branches are labelled again on model. The result is spooled when a shard is.
 * TRIKE_EINVAL (shards that do not join), TRIKE_ENOMEM, TRIKE_EIO. */
int trike_sweep_merge(const trike_model *model, const trike_sweep *shards, int nshard,
                      trike_sweep *out, trike_diag *diag);

TRIKE_API_END
#ifdef __cplusplus
}
#endif
#endif
