/* Private: reading trike/1 YAML documents with libfyaml, with every error turned into a
 * trike_diag naming file:line:column. Shared by all model kinds (and later baselines). */
#ifndef TRIKE_IO_YAML_H
#define TRIKE_IO_YAML_H

#include <stddef.h>
#include <libfyaml.h>
#include "trike/model.h"
#include "trike/sos.h"
#include "trike/status.h"

#define TRIKE_YAML_MAX_OVERRIDES 64

typedef struct trike_yaml {
    struct fy_document *doc;
    struct fy_node *root;
    const char *file;
    trike_diag *diag; /* may be NULL */
    size_t nov;
    struct fy_node *ov_node[TRIKE_YAML_MAX_OVERRIDES];
    const trike_override *ov;
    char *buf; /* the file's bytes (the document refers to them) */
    size_t len; /* the text's length in bytes */
    const char *text; /* the text (buf, or the caller's) */
    /* large matrices read from the text (io/yaml_lift.h): the document is of mod */
    size_t nlift;
    struct trike_yaml_lift *lift;
    char *mod;
} trike_yaml;

/* The largest model, baseline or shard file read: larger ones are refused before reading. */
#define TRIKE_YAML_MAX_BYTES ((size_t)1 << 30)

/* The whole of a file ("-" or "/dev/stdin": standard input; pipes work), NUL-terminated, at
 * most TRIKE_YAML_MAX_BYTES; on failure the message in msg. TRIKE_EIO, TRIKE_ENOMEM. */
int trike_yaml_read_all(const char *file, char **out, size_t *len, char *msg, size_t msize);

/* Parses a file (text == NULL; "-" or "/dev/stdin" is standard input, pipes work) or a string.
 * The bytes are read into memory first (libfyaml's file reader needs a seekable file), and
 * checked before the parser sees them: no NUL byte (a binary file), valid UTF-8, no YAML
 * directive (a line starting with '%'), at most TRIKE_YAML_MAX_BYTES. TRIKE_EIO,
 * TRIKE_EPARSE, TRIKE_ENOMEM. */
int trike_yaml_open(trike_yaml *y, const char *file, const char *text, size_t len,
                    trike_diag *diag);
/* The same for a model file: its large numeric matrices are read from the text rather than
 * as libfyaml nodes (io/yaml_lift.h; 8 bytes a number instead of about 340), which the
 * matrix readers below and the overrides handle as the nodes they replace. */
int trike_yaml_open_model(trike_yaml *y, const char *file, const char *text, size_t len,
                          trike_diag *diag);
void trike_yaml_close(trike_yaml *y);

/* The node at a dotted KEY path of the document (as --set names it), or NULL. */
struct fy_node *trike_yaml_lookup(trike_yaml *y, const char *key);

/* Applies KEY=VALUE overrides to the document (docs/file-format.md, "Overrides"). */
int trike_yaml_apply_overrides(trike_yaml *y, const trike_override *ov, size_t nov);

/* Fills y->diag with the location of node `at` (may be NULL) and the formatted message;
 * returns status. */
int trike_yaml_fail(trike_yaml *y, struct fy_node *at, int status, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

/* The 1-based line and column of a node (0, 0 when unknown). */
void trike_yaml_where(const trike_yaml *y, struct fy_node *n, int *line, int *column);

/* Fails with TRIKE_EMODEL at the first key of the mapping that is not in allowed (NULL
 * terminated); `what` names the mapping in the message. Also fails when map is no mapping. */
int trike_yaml_check_keys(trike_yaml *y, struct fy_node *map, const char *const *allowed,
                          const char *what);

/* The value of key in map, or NULL; *key_node (may be NULL) gets the key's node. */
struct fy_node *trike_yaml_get(struct fy_node *map, const char *key, struct fy_node **key_node);

/* A finite number. TRIKE_EMODEL with a message naming `what` otherwise. */
int trike_yaml_number(trike_yaml *y, struct fy_node *n, const char *what, double *out);
/* A scalar string copied into buf (truncated to size). */
int trike_yaml_string(trike_yaml *y, struct fy_node *n, const char *what, char *buf,
                      size_t size);
/* A matrix as a list of rows. rows/cols < 0: taken from the data (then > 0 each). */
int trike_yaml_matrix(trike_yaml *y, struct fy_node *n, const char *what, int rows, int cols,
                      trike_mat *out);
/* A matrix or a map from integer powers of u (-2..2) to matrices; rows/cols < 0 taken from
 * the data. */
int trike_yaml_spmat(trike_yaml *y, struct fy_node *n, const char *what, int rows, int cols,
                     trike_spmat *out);
/* The size of a matrix or speed map without reading it (for dimension discovery). */
int trike_yaml_spmat_size(trike_yaml *y, struct fy_node *n, const char *what, int *rows,
                          int *cols);
/* A list of count distinct names. */
int trike_yaml_names(trike_yaml *y, struct fy_node *n, const char *what, int count,
                     trike_names *out);

#endif
