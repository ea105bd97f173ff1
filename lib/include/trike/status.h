/* trike/status.h - status codes shared by every trike function.
 *
 * Every function that can fail returns an int: TRIKE_OK (0) or one of the codes below.
 * Facts about a system (unstable, uncontrollable, ...) are results, never status codes.
 * The codes are defined once, in TRIKE_STATUS_LIST; a published code is never renumbered.
 */
#ifndef TRIKE_STATUS_H
#define TRIKE_STATUS_H

#include "trike/export.h"

#ifdef __cplusplus
extern "C" {
#endif
TRIKE_API_BEGIN

/* ENTRY(name, value, message) */
#define TRIKE_STATUS_LIST(ENTRY)                                                         \
    ENTRY(TRIKE_OK, 0, "success")                                                        \
    ENTRY(TRIKE_ENOMEM, 1, "out of memory")                                              \
    ENTRY(TRIKE_EINVAL, 2, "invalid argument")                                           \
    ENTRY(TRIKE_EDIM, 3, "matrix dimensions do not match")                               \
    ENTRY(TRIKE_ESINGULAR, 4, "matrix is singular or too ill-conditioned")               \
    ENTRY(TRIKE_ENOCONV, 5, "numerical algorithm did not converge")                      \
    ENTRY(TRIKE_EPARSE, 6, "model file is not valid YAML")                               \
    ENTRY(TRIKE_EMODEL, 7, "invalid model description")                                  \
    ENTRY(TRIKE_EDOMAIN, 8, "argument outside its domain")                               \
    ENTRY(TRIKE_EIO, 9, "cannot read or write a file")                                   \
    ENTRY(TRIKE_ELAPACK, 10, "LAPACK rejected an argument (a trike bug)")                \
    ENTRY(TRIKE_ENOTSUP, 11, "operation not supported for this model")

enum trike_status {
#define TRIKE_STATUS_ENUM_(name, value, msg) name = value,
    TRIKE_STATUS_LIST(TRIKE_STATUS_ENUM_)
#undef TRIKE_STATUS_ENUM_
};

/* A static English description of a status code; never NULL ("unknown status" for codes
 * that are not in TRIKE_STATUS_LIST). */
const char *trike_strerror(int status);

/* The identifier of a status code as a string ("TRIKE_ESINGULAR"); never NULL. */
const char *trike_status_name(int status);

/* Where and why a model or input file was rejected. Filled by the reader functions that take
 * a trike_diag pointer (which may be NULL). line and column are 1-based; 0 means unknown. */
typedef struct trike_diag {
    char file[256];    /* file name as given, or "--set" for a command-line override */
    int line;          /* 1-based, 0 when unknown */
    int column;        /* 1-based, 0 when unknown */
    char message[512]; /* one line, no trailing newline */
} trike_diag;

/* Formats "file:line:column: message" (parts that are unknown are left out) into buf. */
void trike_diag_format(const trike_diag *diag, char *buf, unsigned long size);

TRIKE_API_END
#ifdef __cplusplus
}
#endif
#endif
