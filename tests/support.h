/* Test support: reference data from tests/data (JSON read with libfyaml), tolerances. */
#ifndef TRIKE_TESTS_SUPPORT_H
#define TRIKE_TESTS_SUPPORT_H

#include <complex.h>
#include <float.h>
#include <stddef.h>
#include <libfyaml.h>
#include "trike/trike.h"

#ifndef TRIKE_TEST_DATA
#error "TRIKE_TEST_DATA must name tests/data"
#endif

/* Parses TRIKE_TEST_DATA/name as a YAML/JSON document; fails the test if it cannot. */
struct fy_document *ts_load(const char *name);
/* Node at a libfyaml path ("/cases/0/A") below n; NULL when absent. */
struct fy_node *ts_at(struct fy_node *n, const char *path);
double ts_num(struct fy_node *n);                 /* a number node (fails the test otherwise) */
int ts_is_null(struct fy_node *n);
int ts_count(struct fy_node *n);                  /* items of a sequence */
/* A JSON matrix (list of rows) into a new trike_mat. */
void ts_matrix(struct fy_node *n, trike_mat *m);
/* [re, im] */
double complex ts_complex(struct fy_node *n);
/* the entry of lam[0..n-1] nearest to z */
double complex ts_nearest(const double complex *lam, int n, double complex z);

/* Matches computed values with reference values regardless of order (greedy on the closest
 * pair, then checks each pair): returns the largest error |a - b| / max(|b|, floor). */
double ts_match_max_relerr(const double complex *got, const double complex *ref, int n,
                           double floor);

/* A pseudo-random orthogonal n x n matrix (n <= 64; column-major), products of Householder
 * reflections of a fixed linear congruential sequence started at seed. */
void ts_orthogonal(int n, unsigned seed, double *Q);

/* The single-input single-output system (Q D Q^T, Q bd, cd Q^T) of order n for Q =
 * ts_orthogonal(n, seed): a block-structured system hidden by an orthogonal similarity. */
void ts_mixed_ss(int n, unsigned seed, const double *D, const double *bd, const double *cd, trike_ss *sys);

/* Runs the trike CLI (TRIKE_CLI_PATH) with args; captures stdout and stderr into buffers.
 * Returns the exit status (or -1). */
/* The default vehicle and its system at speed u (fails the test otherwise); free *ev, then *m. */
const trike_ss *ts_default_at(double u, trike_model **m, trike_eval **ev);

int ts_run_cli(const char *const *args, char *out, size_t outsz, char *err, size_t errsz);
/* The file the CLI runs above read as standard input (NULL, the default: /dev/null). */
void ts_cli_stdin(const char *path);
/* The address space the CLI runs above may use (RLIMIT_AS, bytes; 0, the default: no limit),
 * to make it run out of memory. Not under AddressSanitizer, whose shadow memory needs more. */
void ts_cli_limit_as(long bytes);
/* The same with the child's stdout on fd_out; its peak resident memory (KiB) in *maxrss_kb
 * when not NULL. Exit status, -1 for a signal, -2 when no temporary file can be made. */
int ts_run_cli_fd(const char *const *args, int fd_out, char *err, size_t errsz, long *maxrss_kb);

#endif
