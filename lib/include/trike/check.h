/* trike/check.h - regression checks of a design's modes against a baseline file
 * (docs/ci.md, docs/file-format.md "Baseline files").
 *
 * A baseline names a model (a file relative to the baseline, or "default") with overrides,
 * and lists expected modes (label, frequency in Hz, damping ratio at a speed), critical speeds
 * (label, kind, speed) and stability margins of named channels, each with tolerances. Checking
 * recomputes everything and compares: modes are paired by shape (MAC) and eigenvalue where the
 * baseline records shapes, by label otherwise (docs/ci.md "Matching modes"); a mode that
 * disappears or a new one is a failure of its own row.
 */
#ifndef TRIKE_CHECK_H
#define TRIKE_CHECK_H

#include <stdio.h>
#include "trike/io.h"
#include "trike/model.h"

#include "trike/export.h"

#ifdef __cplusplus
extern "C" {
#endif
TRIKE_API_BEGIN

typedef enum trike_check_status {
    TRIKE_CHECK_PASS = 0,
    TRIKE_CHECK_FAIL = 1,    /* outside its tolerance */
    TRIKE_CHECK_MISSING = 2, /* expected, not found */
    TRIKE_CHECK_NEW = 3      /* found, not expected */
} trike_check_status;

typedef struct trike_check_row {
    char name[128];      /* "wobble at 8.33 m/s: frequency [Hz]" */
    double expected, actual, tolerance; /* NAN where not applicable (missing/new) */
    trike_check_status status;
} trike_check_row;

typedef struct trike_check_result {
    int nrows, cap, nfail;
    trike_check_row *rows;
} trike_check_result;

/* Runs the baseline file with extra overrides ov (applied after the baseline's own set:).
 * Returns TRIKE_OK (the rows say what passed), TRIKE_EIO, TRIKE_EPARSE, TRIKE_EMODEL (diag
 * names file:line:column of the baseline or model), other model/numerical errors. With
 * update != NULL, also writes the baseline to that stream with every expected value replaced
 * by the actual one where it stands in the file (comments, layout and tolerances kept), the
 * labels of renamed modes, each mode's shape, and ov recorded under set. */
int trike_check_run(const char *baseline, const trike_override *ov, size_t nov,
                    trike_check_result *out, FILE *update, trike_diag *diag);
/* The same with flags: TRIKE_CHECK_PRUNE leaves the rows that are MISSING (a mode or a
 * critical speed the model no longer has) out of the updated baseline, the other rows and
 * the comments where they stand (check --update --prune). */
#define TRIKE_CHECK_PRUNE 1u
int trike_check_run_flags(const char *baseline, const trike_override *ov, size_t nov, trike_check_result *out,
                          FILE *update, unsigned flags, trike_diag *diag);
void trike_check_free(trike_check_result *res);

/* Writes a baseline for model (referred to in the file as model_ref) with every mode at the
 * given speeds and, with two or more speeds, the critical speeds between the first and the
 * last, with default tolerances. */
int trike_check_init(const trike_model *model, const char *model_ref, const double *speeds, int ns,
                     FILE *fp);
/* The same for a model read with the overrides ov[0..nov) (--set), which the baseline records
 * under "set" (the last of a repeated key), so that a later check reads the same model; an
 * evaluation that fails (a mass matrix singular at one of the speeds) fills diag (may be NULL)
 * with the model file's line and column. */
int trike_check_init_set(const trike_model *model, const char *model_ref, const trike_override *ov, size_t nov,
                         const double *speeds, int ns, FILE *fp, trike_diag *diag);

/* Table of expected, actual, difference and tolerance, failing rows marked. */
int trike_check_write(const trike_check_result *res, trike_format fmt, FILE *fp);
/* JUnit XML: one testcase per row, failures with a message. */
int trike_check_write_junit(const trike_check_result *res, const char *suite, FILE *fp);

TRIKE_API_END
#ifdef __cplusplus
}
#endif
#endif
