/* Private to the library: the model's constructor. A model kind's maker (a file reader in
 * lib/io/, a builder from typed parameters in lib/vehicle/) makes a model with
 * trike_model_new, fills its dimensions, matrices and names through these calls, and ends
 * with trike_model_finish; nothing outside lib/model/ sees the record (model/model_impl.h).
 * Readers of a model use trike/model.h. */
#ifndef TRIKE_MODEL_BUILD_H
#define TRIKE_MODEL_BUILD_H

#include <complex.h>
#include <stddef.h>
#include "trike/modal.h"
#include "trike/model.h"

enum { TRIKE_MODEL_MAXMAT = 5, TRIKE_MODEL_MAX_PARAMS = 32 };
/* the matrix slots of the two forms */
enum { SS_A, SS_B, SS_C, SS_D, SS_E };
enum { SO_M, SO_C, SO_K, SO_F };

typedef enum trike_model_names_id {
    TRIKE_MODEL_STATES,
    TRIKE_MODEL_INPUTS,
    TRIKE_MODEL_OUTPUTS,
    TRIKE_MODEL_COORDS,
    TRIKE_MODEL_LABELS /* the mode label per coordinate */
} trike_model_names_id;

/* How a kind names its modes (trike_model_mode_label, _shape, _dominant, trike_model_label_modes
 * call these when set); a kind without them gets the generic naming by dominant coordinate. */
typedef struct trike_model_ops {
    void (*mode_label)(const trike_model *md, const trike_mode *mode, char *buf, size_t size);
    /* coordinate i's amplitude in the mode, made comparable with the others (the generic
       naming: |shape[i]|); the mode has a shape */
    double (*amplitude)(const trike_model *md, const trike_mode *mode, int i);
    int (*mode_dominant)(const trike_model *md, const trike_mode *mode, int *idx, double *amp, int max);
    int (*label_modes)(const trike_model *md, double u, const trike_modes *modes, trike_label *labels);
    /* the part of a tracked label that says what the eigenvalue is now ("roll (real)" versus
       "capsize"), rewritten for the mode it landed on; NULL: labels stay as tracked */
    void (*requalify)(const trike_model *md, const trike_mode *mode, trike_label label);
} trike_model_ops;

/* A new empty model of kind read from source (a file name, "<parameters>"); NULL when out of
 * memory. Free with trike_model_free. */
trike_model *trike_model_new(trike_kind kind, const char *source);
void trike_model_set_kind(trike_model *md, trike_kind kind);
void trike_model_set_name(trike_model *md, const char *name);
void trike_model_set_speed(trike_model *md, double u); /* the nominal speed, m/s */
void trike_model_set_hash(trike_model *md, unsigned long long hash);
/* states n, inputs m, outputs p, coordinates nq; nw the inputs of a second-order form */
void trike_model_set_dims(trike_model *md, int n, int m, int p, int nq, int nw);
/* how many matrix slots the kind has (4, or 5 with E) */
void trike_model_set_nmat(trike_model *md, int nmat);

/* Matrix slot k (SS_* or SO_*), named name (a static string): the caller fills it (its rows,
 * cols and power terms). */
trike_spmat *trike_model_slot(trike_model *md, int k, const char *name);
/* the slot was given (in a file at line:col; 0:0 when built) */
void trike_model_slot_given(trike_model *md, int k, int line, int col);
int trike_model_slot_is_given(const trike_model *md, int k);
/* the slot was not given: a constant identity (identity 1) or zero of the slot's rows x cols
   (set them first). TRIKE_ENOMEM. */
int trike_model_slot_default(trike_model *md, int k, int identity);

/* The model's names of one kind, to allocate and fill (trike_names_alloc, _set, _copy). */
trike_names *trike_model_names_of(trike_model *md, trike_model_names_id which);

/* The physical parameters shown by trike info (names: static strings), at most
 * TRIKE_MODEL_MAX_PARAMS. */
void trike_model_set_params(trike_model *md, int n, const char *const *names, const double *values);

/* The kind's own data (copied; freed with the model) and mode naming (ops: static, or NULL
 * for the generic naming). TRIKE_ENOMEM. */
int trike_model_set_kind_data(trike_model *md, const trike_model_ops *ops, const void *data, size_t size);
/* The kind's data (NULL when it has none): the builder's, which may update it (a reference). */
void *trike_model_kind_data(const trike_model *md);

/* How a kind sets its parameters on a built model (trike_model_param_get, trike_model_with_param;
 * model/param.c): a vehicle through its typed parameters and builder (lib/vehicle/params.c).
 * NULL (the generic kinds): the model's matrix entries. */
typedef struct trike_model_param_ops {
    int (*get)(const trike_model *md, const char *key, double *value, trike_diag *diag);
    /* a new model: md with key set to value, rebuilt (source, hash and warnings' file are the
       caller's, model/param.c) */
    int (*with)(const trike_model *md, const char *key, double value, trike_model **out, trike_diag *diag);
} trike_model_param_ops;
void trike_model_set_param_ops(trike_model *md, const trike_model_param_ops *ops);
/* A parameter key's dotted parts into part[0..max) (buf holds them): their count, or -1 for an
 * empty part ("a..b", "a.", ".a"), more than max parts or a key longer than size. */
int trike_key_split(const char *key, char *buf, size_t size, char **part, int max);
void trike_model_set_source(trike_model *md, const char *source);

/* The parameter a builder's error is about ("wheels.front.x"; "" the whole model). */
void trike_model_set_err_key(trike_model *md, const char *key);
const char *trike_model_err_key(const trike_model *md);
/* A new plausibility warning about key, cleared, for the caller to fill; NULL when the model
 * has TRIKE_MODEL_MAX_WARNINGS. */
trike_diag *trike_model_add_warning(trike_model *md, const char *key);
/* The key of warning i (see trike_model_warning), and the warning to update (its place). */
const char *trike_model_warning_key(const trike_model *md, int i);
trike_diag *trike_model_warning_mut(trike_model *md, int i);

/* What every model gets after its kind's reader or builder: mode labels default to the
 * coordinate names. TRIKE_ENOMEM. */
int trike_model_finish(trike_model *md);

#endif
