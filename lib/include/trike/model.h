/* trike/model.h - models read from trike/1 YAML files (docs/file-format.md)
 *
 * A model is a description (generic state_space or second_order, or later a vehicle kind)
 * that is turned into a state-space system at a forward speed u by an evaluator. Reading and
 * evaluator creation allocate; trike_eval_at allocates nothing, so a speed sweep allocates
 * only once. A model is immutable after reading: many evaluators (one per thread) may share it.
 */
#ifndef TRIKE_MODEL_H
#define TRIKE_MODEL_H

#include <complex.h>
#include <stddef.h>
#include "trike/modal.h"
#include "trike/status.h"
#include "trike/ss.h"
#include "trike/sos.h"

#include "trike/export.h"

#ifdef __cplusplus
extern "C" {
#endif
TRIKE_API_BEGIN

typedef enum trike_kind {
    TRIKE_KIND_STATE_SPACE = 0,
    TRIKE_KIND_SECOND_ORDER = 1,
    TRIKE_KIND_QUARTER_CAR = 2,
    TRIKE_KIND_THREE_WHEELER = 3
} trike_kind;

/* "state_space", "second_order", "quarter_car", "three_wheeler". */
const char *trike_kind_name(trike_kind kind);

typedef struct trike_model trike_model;

/* A command-line override KEY=VALUE (docs/file-format.md, "Overrides"): KEY is a dotted path
 * (mapping keys; 1-based sequence indices or the name: of a list element), VALUE a YAML
 * value (scalar or flow collection). */
typedef struct trike_override {
    const char *key;
    const char *value;
} trike_override;

/* Reads a model from a file / from memory (name is used in diagnostics). Overrides are
 * applied in order before validation. Returns TRIKE_OK, TRIKE_EIO, TRIKE_EPARSE (YAML
 * syntax), TRIKE_EMODEL (content), TRIKE_ENOMEM; on error diag (may be NULL) says where and
 * why and *out is NULL. */
int trike_model_read_file(const char *path, const trike_override *ov, size_t nov,
                          trike_model **out, trike_diag *diag);
int trike_model_read_string(const char *text, size_t len, const char *name,
                            const trike_override *ov, size_t nov, trike_model **out,
                            trike_diag *diag);
/* The model compiled into the library (docs/file-format.md, "The default model"). */
int trike_model_read_default(const trike_override *ov, size_t nov, trike_model **out,
                             trike_diag *diag);
/* The YAML text of the default model (static, NUL-terminated). */
const char *trike_model_default_text(void);
void trike_model_free(trike_model *model);

trike_kind trike_model_kind(const trike_model *model);
const char *trike_model_name(const trike_model *model);   /* "" when the file has none */
const char *trike_model_source(const trike_model *model); /* file name */
/* A 64-bit content hash (FNV-1a) of the file's bytes and the overrides applied: models read
 * from the same bytes with the same --set have the same hash (a shard's provenance). */
unsigned long long trike_model_hash(const trike_model *model);
/* Nominal speed, m/s; returns 0 and sets *u = 0 when the file gives none, 1 otherwise. */
int trike_model_speed(const trike_model *model, double *u);
/* 1 when some matrix has a negative power of u (the model is undefined at u = 0). */
int trike_model_needs_speed(const trike_model *model);
/* 1 when some matrix depends on u at all. */
int trike_model_speed_dependent(const trike_model *model);
/* Dimensions of the state-space form: states, inputs, outputs; coordinates (= states for
 * state_space, the q of a second_order model). */
int trike_model_nstates(const trike_model *model);
int trike_model_ninputs(const trike_model *model);
int trike_model_noutputs(const trike_model *model);
int trike_model_ncoords(const trike_model *model);
const trike_names *trike_model_states(const trike_model *model);
const trike_names *trike_model_inputs(const trike_model *model);
const trike_names *trike_model_outputs(const trike_model *model);
const trike_names *trike_model_coords(const trike_model *model);
/* The name given to a mode dominated by each coordinate ("bounce", "wheel hop"; for generic
 * models the coordinate names). */
const trike_names *trike_model_labels(const trike_model *model);

struct trike_mode;
/* The physical name of a mode (vehicle kinds: from its shape with amplitudes made comparable,
 * docs/theory.md 8.4: wobble, weave, capsize, roll, yaw/sideslip, bounce, pitch, wheel hop
 * <wheel>, ...; generic kinds: its dominant coordinate). */
void trike_model_mode_label(const trike_model *model, const struct trike_mode *mode, char *buf,
                            size_t size);

/* A mode's shape over the ncoords coordinates with the amplitudes measured as in
 * trike_model_mode_label (vehicle kinds: comparable angles, rates 0; generic kinds: as
 * trike_modal gives them), relative to the largest, which is 1. out: ncoords entries. */
void trike_model_mode_shape(const trike_model *model, const struct trike_mode *mode, double _Complex *out);

/* The coordinates that dominate a mode, largest first, at most max, with their relative
 * amplitudes (1 for the largest): for vehicle kinds measured as in trike_model_mode_label
 * (comparable angles), for generic kinds mode->dominant. Returns how many. */
int trike_model_mode_dominant(const trike_model *model, const struct trike_mode *mode, int *idx,
                              double *amp, int max);

/* Label of a mode: the label of its dominant coordinate (labels: one per coordinate, e.g.
 * "bounce", "wheel hop"; for generic models the coordinate names). buf, size bytes. */
void trike_mode_label(const trike_mode *mode, const trike_names *labels, char *buf,
                      size_t size);

/* ---- mode labels (theory.md 8.4) ----------------------------------------------------------- */

#define TRIKE_LABEL_SIZE 64
typedef char trike_label[TRIKE_LABEL_SIZE];

/* The physical name of each of the modes (trike_modal of the model's A at speed u, with
 * shapes): named from its shape at the model's reference parameters and numbered where two
 * would share a name ("roll (real)", "roll (real) 2"); a model whose parameters differ from
 * its reference (a file read with --set overrides, trike_model_from_three_wheeler_ref)
 * carries each label along the tracked eigenvalue from the reference to its own parameters,
 * so a mode keeps its name while a parameter varies. Generic models: the dominant
 * coordinate's name. labels: modes->count entries. Allocates its own workspace (a setup-type
 * call, not for inner loops); TRIKE_OK or TRIKE_ENOMEM. */
int trike_model_label_modes(const trike_model *model, double u, const trike_modes *modes,
                            trike_label *labels);

/* The coordinates that dominate each of the modes, as trike_model_mode_dominant gives them
 * (at most TRIKE_MODE_MAX_DOMINANT each), for a report's writer (trike_modes_report). out:
 * modes->count entries. */
typedef struct trike_mode_dominance {
    int count;
    int idx[TRIKE_MODE_MAX_DOMINANT];    /* coordinate indices, largest first */
    double amp[TRIKE_MODE_MAX_DOMINANT]; /* relative amplitudes, 1 for the largest */
} trike_mode_dominance;
void trike_model_modes_dominance(const trike_model *model, const trike_modes *modes, trike_mode_dominance *out);

/* The modes of one system at one speed, for the writers. */
typedef struct trike_modes_report {
    double speed;               /* m/s */
    const trike_modes *modes;
    const trike_names *coords;  /* names of the ncoord shape entries */
    const trike_names *labels;  /* mode label per coordinate (NULL: the coordinate names) */
    /* what the analyses computed about each mode (modes->count entries each); the writers only
       write. mode_labels NULL: the label of the dominant coordinate in labels; dominance NULL:
       the dominant coordinates trike_modal found, by amplitude */
    const trike_label *mode_labels;           /* trike_model_label_modes */
    const trike_mode_dominance *dominance;    /* trike_model_modes_dominance */
    int nsens;                  /* eigenvalue sensitivities to nsens parameters (<= 8) */
    const char *const *sens_key;            /* their --set keys */
    const double complex *sens; /* sens[k * modes->count + i]: d lambda_i / d key_k */
} trike_modes_report;

#define TRIKE_MODES_MAX_SENS 8

/* ---- the modes of a model at one speed or many (lib/model/modes_at.c) ------------------ */

/* What every "modes at this speed" needs, made once: the evaluator, the modal workspace and
 * storage, and room for the labels and dominant coordinates. Then for each speed
 * trike_model_modes_at evaluates the model, finds its modes (TRIKE_MODAL_FULL), labels them
 * (trike_model_label_modes) and finds their dominant coordinates (trike_model_modes_dominance),
 * filling a report for the writers. TRIKE_ENOMEM. */
typedef struct trike_model_modes trike_model_modes;
int trike_model_modes_alloc(const trike_model *model, trike_model_modes **out);
void trike_model_modes_free(trike_model_modes *mm);
/* The modes at speed u into storage owned by mm (valid until the next call), described in
 * *rep (speed, modes, coords, labels, mode_labels, dominance; no sensitivities). On error
 * diag says what: the evaluator's message with the model's file:line:column (trike_eval_at's
 * returns), or, for the modal analysis or the labelling (trike_modal's returns, TRIKE_ENOMEM),
 * "at u = U m/s: why" with an empty diag->file. Allocates nothing but what
 * trike_model_label_modes does: the tracking workspace of a model whose parameters differ
 * from its reference (a file read with --set). */
int trike_model_modes_at(trike_model_modes *mm, double u, trike_modes_report *rep, trike_diag *diag);
/* The modal workspace of the last trike_model_modes_at, for trike_eig_sensitivity. */
const trike_modal_ws *trike_model_modes_ws(const trike_model_modes *mm);

/* Plausibility warnings found while building the model (a steering trail of 75 m: given in
 * mm?), each with its file:line:column where it came from a file. Returns 0 past the last. */
#define TRIKE_MODEL_MAX_WARNINGS 8
int trike_model_warning(const trike_model *model, int i, const trike_diag **warning);

/* The i-th physical parameter of a vehicle model ("sprung_mass [kg]", value in SI units);
 * returns 0 past the last (generic models have none). */
int trike_model_param(const trike_model *model, int i, const char **name, double *value);

/* Description of one matrix of the model for `trike info`: name ("A", "M", ...), size and
 * which powers of u are present (bit p - TRIKE_SPMAT_PMIN). Returns 0 past the last. */
typedef struct trike_model_matrix_info {
    const char *name;
    int rows, cols;
    unsigned powers;
    int defaulted;        /* 1 when the file omitted it and the default applies */
    int default_identity; /* with defaulted: 1 identity, 0 zero */
} trike_model_matrix_info;
int trike_model_matrix(const trike_model *model, int i, trike_model_matrix_info *info);

/* An evaluator: builds the state-space system of model at a speed into storage it owns. */
typedef struct trike_eval trike_eval;
int trike_eval_alloc(const trike_model *model, trike_eval **out);
void trike_eval_free(trike_eval *ev);

/* Builds the system at speed u (m/s) into *sys (owned by ev, valid until the next call).
 * Returns TRIKE_OK, TRIKE_EDOMAIN (u not finite, or u == 0 where the model has negative
 * powers of u), TRIKE_ESINGULAR (M or E singular at u; diag says which and its reciprocal
 * condition number, naming the matrix's place in the file). Allocates nothing. */
int trike_eval_at(trike_eval *ev, double u, const trike_ss **sys, trike_diag *diag);

/* The state matrix A at speed u alone (what an eigenvalue sweep needs), into storage owned by
 * ev like trike_eval_at's, which it equals; B, C, D are not rebuilt when A can be formed
 * without them (a constant mass or descriptor matrix). Same returns as trike_eval_at.
 * Allocates nothing. */
int trike_eval_state_matrix(trike_eval *ev, double u, const trike_mat **A, trike_diag *diag);

/* The second-order form at the last speed evaluated (NULL for state_space models). */
const trike_sos *trike_eval_sos(const trike_eval *ev);

/* ---- parameters of a built model (lib/model/param.c; docs/architecture.md) ----------- */
/* A parameter is a number a --set key reaches, named by the same key (docs/file-format.md,
 * "Overrides"): a vehicle's field ("steering.trail", "wheels.front.cornering_stiffness",
 * "wheels.2.suspension.damping"), a generic model's matrix entry ("M.1.2"; a speed term's
 * "K.2.1.2": power 2, row 1, column 2) or "speed", the nominal speed. */
/* The parameter's value. TRIKE_EMODEL (diag says why: no such key, a section the model does
 * not have, a matrix the file did not give), TRIKE_EINVAL (empty key). */
int trike_model_param_get(const trike_model *model, const char *key, double *value, trike_diag *diag);
/* A new model: model with the parameter set to value (finite), built again from the kind's
 * typed parameters (vehicles) or copied with the entry changed (generic models): the same
 * matrices, bit for bit, as the file read with `--set KEY=VALUE` gives, without reading text.
 * It keeps model's source and name, inherits its mode labels' reference, and has a content
 * hash of model's and the key and value (trike_model_hash). Returns TRIKE_OK, TRIKE_EMODEL
 * (no such key, or the builder refuses the value: diag's message says why, its file the
 * model's source), TRIKE_EDOMAIN (value not finite), TRIKE_ENOMEM. Thread-safe: many threads may
 * derive models from one. */
int trike_model_with_param(const trike_model *model, const char *key, double value, trike_model **out,
                           trike_diag *diag);

TRIKE_API_END
#ifdef __cplusplus
}
#endif
#endif
