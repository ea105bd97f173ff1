/* model/sweep_store.h - a sweep's tracked points kept on disk, so that a sweep's memory does not
 * grow with its length (issue 13; docs/performance.md, "Output").
 *
 * The points are cut into blocks of P points. Each block is stored column by column: its
 * speeds (P doubles), then each branch's eigenvalues (P complex), so that one branch over all
 * the speeds (the JSON's columns) and all branches at some speeds (CSV rows, the labels, the
 * merge's joins) both read in large contiguous pieces. The blocks live in an unlinked
 * temporary file in $TMPDIR (or /tmp); only the block being filled, and the index of the
 * blocks' offsets (8 bytes per column and block), are in memory. Filled a point at a time, a
 * store of at most one block never creates the file; filled a column at a time, it always
 * does.
 *
 * Two ways to fill a store: a point at a time (the sweep's tracking), or a column at a time
 * over all the points (the shard reader and the merge, whose input is column by column). */
#ifndef TRIKE_LTI_SWEEP_STORE_H
#define TRIKE_LTI_SWEEP_STORE_H

#include <complex.h>
#include <sys/types.h>

typedef struct trike_sweep_store {
    int n;                 /* branches: columns 1..n; column 0 holds the speeds */
    int P;                 /* points per block */
    int fd;                /* the temporary file; -1 until a block is written */
    off_t end;             /* its length */
    long npts;             /* points in the store (point mode), or the columns' length */
    long nflushed;         /* points whose block is on disk (point mode) */
    long blkcap;           /* blocks the index has room for */
    off_t *off;            /* off[c * blkcap + j]: column c of block j in the file */
    int ncols;             /* columns indexed (column mode grows it; point mode: n + 1) */
    double *pu;            /* point mode: the block being filled, point-major */
    double complex *pe;
    double complex *col;   /* a block's column: flush scratch, and column mode's pending chunk */
    long cfill;            /* column mode: values in col, and values of the column so far */
    long clen;
    int colmode;           /* filled a column at a time: every point is on disk */
    int err;               /* the first error (TRIKE_EIO, TRIKE_ENOMEM): later calls fail with it */
} trike_sweep_store;

/* A store of n branches (n >= 1), empty. TRIKE_ENOMEM. */
int trike_sweep_store_open(trike_sweep_store **out, int n);
void trike_sweep_store_close(trike_sweep_store *st);

/* Appends a point: speed u and its n eigenvalues in branch order. TRIKE_EIO (the temporary
 * file cannot be created or written: full disk), TRIKE_ENOMEM. */
int trike_sweep_store_push(trike_sweep_store *st, double u, const double complex *eig);

/* Column mode: column c (0: speeds, then 1..n in order; a column past n adds a branch) is
 * written from its first point to its last by _column_add calls, then _column_end. Every
 * column must have the speeds' length (TRIKE_EINVAL). A store is filled in one mode only. */
int trike_sweep_store_column_begin(trike_sweep_store *st, int c);
int trike_sweep_store_column_add(trike_sweep_store *st, const double complex *v, long count);
int trike_sweep_store_column_add_real(trike_sweep_store *st, const double *v, long count);
int trike_sweep_store_column_end(trike_sweep_store *st);

/* Reads points k0 .. k0 + count - 1: their speeds into u (may be NULL) and their eigenvalues
 * into eig[(k - k0) * n + b] (may be NULL). Thread-safe for concurrent readers. TRIKE_EIO. */
int trike_sweep_store_points(const trike_sweep_store *st, long k0, long count, double *u, double complex *eig);
/* Reads branch b's eigenvalues at points k0 .. k0 + count - 1. TRIKE_EIO. */
int trike_sweep_store_branch(const trike_sweep_store *st, int b, long k0, long count, double complex *eig);

#endif
