/* Private: baseline files of trike check read, written new, and updated in place
 * (docs/file-format.md "Baseline files"). The comparison is lib/check's; this is the file. */
#ifndef TRIKE_IO_BASELINE_H
#define TRIKE_IO_BASELINE_H

#include <stdio.h>
#include "io/yaml.h"
#include "trike/modal.h"
#include "trike/model.h"
#include "trike/vehicle.h"

typedef struct trike_bl_tol {
    double abs, rel;
    int given; /* written in the row (not the file's default) */
} trike_bl_tol;

/* A mode shape as a baseline records it, for matching modes by shape (MAC): the largest
 * TRIKE_BL_SHAPE_MAX entries of the shape (dominant coordinate 1) at or above
 * TRIKE_BL_SHAPE_FLOOR, by coordinate name, each as magnitude (3 significant digits) and
 * phase in degrees (one decimal). */
#define TRIKE_BL_SHAPE_MAX 6
#define TRIKE_BL_SHAPE_FLOOR 0.05
typedef struct trike_bl_shape {
    int n;
    char coord[TRIKE_BL_SHAPE_MAX][TRIKE_LABEL_SIZE];
    double mag[TRIKE_BL_SHAPE_MAX], phase[TRIKE_BL_SHAPE_MAX]; /* phase in degrees */
} trike_bl_shape;

typedef struct trike_bl_mode {
    double speed, f, z; /* f in Hz (wn), z the damping ratio */
    trike_label label;
    trike_bl_shape shape; /* n = 0: none recorded */
    trike_bl_tol tf, tz;
    struct fy_node *node; /* the row, while the file is open */
    int drop;             /* the update leaves the row out (check --update --prune: MISSING) */
} trike_bl_mode;

typedef struct trike_bl_crit {
    char label[48], kind[32];
    double speed;
    trike_bl_tol ts;
    struct fy_node *node;
    int drop;
} trike_bl_crit;

typedef struct trike_bl_margin {
    char input[48], output[48];
    double speed, gm, pm; /* inf: no crossing ("none") */
    int has_gm, has_pm;
    trike_bl_tol tg, tp;
    struct fy_node *node;
    int drop;
} trike_bl_margin;

enum { TRIKE_BL_FREQ, TRIKE_BL_DAMP, TRIKE_BL_SPEED, TRIKE_BL_GM, TRIKE_BL_PM, TRIKE_BL_NQ };
extern const char *const trike_bl_qname[TRIKE_BL_NQ];
extern const trike_bl_tol trike_bl_qdefault[TRIKE_BL_NQ];

typedef struct trike_baseline {
    char model[1024];    /* the model's path as the reader opens it, or "default" */
    char model_ref[512]; /* as the file writes it (relative to the file) */
    size_t nset, capset;
    trike_override *set; /* keys and values owned (strdup) */
    int has_sweep;
    double from, to;
    int points;
    int report_new;
    trike_bl_tol def[TRIKE_BL_NQ];
    int nm, nc, ng;
    trike_bl_mode *m;
    trike_bl_crit *c;
    trike_bl_margin *g;
    int open; /* y holds the parsed file (for trike_baseline_update) */
    int prune; /* trike_check_run_flags: MISSING rows are marked drop */
    trike_yaml y;
} trike_baseline;

/* Reads a baseline file (path "-": standard input); the document stays open for
 * trike_baseline_update. TRIKE_EIO, TRIKE_EPARSE, TRIKE_EMODEL (diag: file:line:column),
 * TRIKE_ENOMEM; b is empty on failure. */
int trike_baseline_read(const char *path, trike_baseline *b, trike_diag *diag);
void trike_baseline_free(trike_baseline *b);

/* Appends an override (copied); the last of a repeated key wins when written. */
int trike_baseline_add_set(trike_baseline *b, const char *key, const char *value);

/* A shape as recorded (shape: coords->count entries, the largest 1, as
 * trike_model_mode_shape gives them; coords: the model's coordinate names). */
void trike_baseline_shape(const double _Complex *shape, const trike_names *coords, trike_bl_shape *out);

/* Writes b as a new file. TRIKE_EIO. */
int trike_baseline_write(const trike_baseline *b, FILE *fp);

/* Writes the file b was read from with b's values now in it: each value that changed is
 * replaced where it stands and each new key (a shape, a set override) added beside its
 * siblings, so comments, layout, quoting and every other byte stay. The edited text is read
 * back and compared with b; where it would not read back as b (a layout the editor does not
 * know), b is written new instead (trike_baseline_write). TRIKE_EIO, TRIKE_ENOMEM. */
int trike_baseline_update(const trike_baseline *b, size_t nset_read, FILE *fp);

#endif
