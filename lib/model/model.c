/* The model description (trike/model.h): its constructor (model/build.h), used by the file
 * readers (lib/io/model.c) and the vehicle builders (lib/vehicle/), and its accessors.
 *
 * Generic kinds (docs/file-format.md):
 *   state_space:  E x' = A(u) x + B(u) w, y = C(u) x + D(u) w
 *   second_order: M(u) q'' + C(u) q' + K(u) q = F(u) w, x = [q; q'] (theory.md eq. 2.1-2.3)
 * Every matrix may be a map from powers of the speed u to matrices; lib/model/eval.c turns
 * them into a state space at a speed.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "model/model_impl.h"

const char *trike_kind_name(trike_kind kind)
{
    switch (kind) {
    case TRIKE_KIND_STATE_SPACE:
        return "state_space";
    case TRIKE_KIND_SECOND_ORDER:
        return "second_order";
    case TRIKE_KIND_QUARTER_CAR:
        return "quarter_car";
    case TRIKE_KIND_THREE_WHEELER:
        return "three_wheeler";
    }
    return "unknown";
}

void trike_model_free(trike_model *model)
{
    if (!model)
        return;
    for (int i = 0; i < TRIKE_MODEL_MAXMAT; i++)
        trike_spmat_free(&model->mat[i]);
    trike_names_free(&model->states);
    trike_names_free(&model->inputs);
    trike_names_free(&model->outputs);
    trike_names_free(&model->coords);
    trike_names_free(&model->labels);
    free(model->kind_data);
    free(model);
}

/* ---- the constructor (model/build.h) ------------------------------------------------------ */

trike_model *trike_model_new(trike_kind kind, const char *source)
{
    trike_model *md = calloc(1, sizeof *md);
    if (!md)
        return NULL;
    md->kind = kind;
    snprintf(md->source, sizeof md->source, "%s", source);
    return md;
}

void trike_model_set_kind(trike_model *md, trike_kind kind) { md->kind = kind; }

void trike_model_set_name(trike_model *md, const char *name)
{
    snprintf(md->name, sizeof md->name, "%s", name);
}

void trike_model_set_speed(trike_model *md, double u)
{
    md->speed = u;
    md->has_speed = 1;
}

void trike_model_set_hash(trike_model *md, unsigned long long hash) { md->hash = hash; }

void trike_model_set_dims(trike_model *md, int n, int m, int p, int nq, int nw)
{
    md->n = n;
    md->m = m;
    md->p = p;
    md->nq = nq;
    md->nw = nw;
}

void trike_model_set_nmat(trike_model *md, int nmat) { md->nmat = nmat; }

trike_spmat *trike_model_slot(trike_model *md, int k, const char *name)
{
    md->matname[k] = name;
    return &md->mat[k];
}

void trike_model_slot_given(trike_model *md, int k, int line, int col)
{
    md->present[k] = 1;
    md->line[k] = line;
    md->col[k] = col;
}

int trike_model_slot_is_given(const trike_model *md, int k) { return md->present[k]; }

int trike_model_slot_default(trike_model *md, int k, int identity)
{
    trike_mat *t;
    md->identity[k] = identity;
    int rc = trike_spmat_term(&md->mat[k], 0, &t);
    if (rc == TRIKE_OK && identity)
        trike_mat_set_identity(t);
    return rc;
}

trike_names *trike_model_names_of(trike_model *md, trike_model_names_id which)
{
    switch (which) {
    case TRIKE_MODEL_STATES:
        return &md->states;
    case TRIKE_MODEL_INPUTS:
        return &md->inputs;
    case TRIKE_MODEL_OUTPUTS:
        return &md->outputs;
    case TRIKE_MODEL_COORDS:
        return &md->coords;
    case TRIKE_MODEL_LABELS:
        break;
    }
    return &md->labels;
}

void trike_model_set_params(trike_model *md, int n, const char *const *names, const double *values)
{
    md->nparams = n < TRIKE_MODEL_MAX_PARAMS ? n : TRIKE_MODEL_MAX_PARAMS;
    for (int i = 0; i < md->nparams; i++) {
        md->param_name[i] = names[i];
        md->params[i] = values[i];
    }
}

int trike_model_set_kind_data(trike_model *md, const trike_model_ops *ops, const void *data, size_t size)
{
    void *copy = malloc(size ? size : 1);
    if (!copy)
        return TRIKE_ENOMEM;
    memcpy(copy, data, size);
    free(md->kind_data);
    md->kind_data = copy;
    md->ops = ops;
    return TRIKE_OK;
}

void *trike_model_kind_data(const trike_model *md) { return md->kind_data; }

void trike_model_set_param_ops(trike_model *md, const trike_model_param_ops *ops) { md->param_ops = ops; }

void trike_model_set_source(trike_model *md, const char *source)
{
    snprintf(md->source, sizeof md->source, "%s", source);
}

void trike_model_set_err_key(trike_model *md, const char *key)
{
    snprintf(md->err_key, sizeof md->err_key, "%s", key);
}

const char *trike_model_err_key(const trike_model *md) { return md->err_key; }

trike_diag *trike_model_add_warning(trike_model *md, const char *key)
{
    if (md->nwarn >= TRIKE_MODEL_MAX_WARNINGS)
        return NULL;
    snprintf(md->warn_key[md->nwarn], sizeof md->warn_key[0], "%s", key);
    trike_diag *d = &md->warn[md->nwarn++];
    memset(d, 0, sizeof *d);
    return d;
}

const char *trike_model_warning_key(const trike_model *md, int i) { return md->warn_key[i]; }

trike_diag *trike_model_warning_mut(trike_model *md, int i) { return &md->warn[i]; }

int trike_model_finish(trike_model *md)
{
    if (md->labels.count == 0)
        return trike_names_copy(&md->coords, &md->labels);
    return TRIKE_OK;
}

/* ---- accessors (trike/model.h) ------------------------------------------------------------ */

int trike_model_warning(const trike_model *model, int i, const trike_diag **warning)
{
    if (i < 0 || i >= model->nwarn)
        return 0;
    *warning = &model->warn[i];
    return 1;
}

trike_kind trike_model_kind(const trike_model *model) { return model->kind; }
const char *trike_model_name(const trike_model *model) { return model->name; }
const char *trike_model_source(const trike_model *model) { return model->source; }
unsigned long long trike_model_hash(const trike_model *model) { return model->hash; }
int trike_model_nstates(const trike_model *model) { return model->n; }
int trike_model_ninputs(const trike_model *model) { return model->m; }
int trike_model_noutputs(const trike_model *model) { return model->p; }
int trike_model_ncoords(const trike_model *model) { return model->nq; }
const trike_names *trike_model_states(const trike_model *model) { return &model->states; }
const trike_names *trike_model_inputs(const trike_model *model) { return &model->inputs; }
const trike_names *trike_model_outputs(const trike_model *model) { return &model->outputs; }
const trike_names *trike_model_coords(const trike_model *model) { return &model->coords; }
const trike_names *trike_model_labels(const trike_model *model) { return &model->labels; }

int trike_model_param(const trike_model *model, int i, const char **name, double *value)
{
    if (i < 0 || i >= model->nparams)
        return 0;
    *name = model->param_name[i];
    *value = model->params[i];
    return 1;
}

int trike_model_speed(const trike_model *model, double *u)
{
    *u = model->has_speed ? model->speed : 0.0;
    return model->has_speed;
}

int trike_model_needs_speed(const trike_model *model)
{
    for (int k = 0; k < model->nmat; k++)
        if (trike_spmat_has_negative_powers(&model->mat[k]))
            return 1;
    return 0;
}

int trike_model_speed_dependent(const trike_model *model)
{
    for (int k = 0; k < model->nmat; k++)
        for (int p = TRIKE_SPMAT_PMIN; p <= TRIKE_SPMAT_PMAX; p++)
            if (p != 0 && model->mat[k].term[p - TRIKE_SPMAT_PMIN].data)
                return 1;
    return 0;
}

int trike_model_matrix(const trike_model *model, int i, trike_model_matrix_info *info)
{
    if (i < 0 || i >= model->nmat)
        return 0;
    info->name = model->matname[i];
    info->rows = model->mat[i].rows;
    info->cols = model->mat[i].cols;
    info->powers = 0;
    for (int p = TRIKE_SPMAT_PMIN; p <= TRIKE_SPMAT_PMAX; p++)
        if (model->mat[i].term[p - TRIKE_SPMAT_PMIN].data)
            info->powers |= 1u << (p - TRIKE_SPMAT_PMIN);
    info->defaulted = !model->present[i];
    info->default_identity = model->identity[i];
    return 1;
}
