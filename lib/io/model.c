/* Models from trike/1 YAML files and their evaluation at a speed (trike/model.h).
 *
 * Generic kinds (docs/file-format.md):
 *   state_space:  E x' = A(u) x + B(u) w, y = C(u) x + D(u) w
 *   second_order: M(u) q'' + C(u) q' + K(u) q = F(u) w, x = [q; q'] (theory.md eq. 2.1-2.3)
 * Every matrix may be a map from powers of the speed u to matrices. Evaluation at a speed is
 * allocation-free: all storage is made by trike_eval_alloc.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "io/yaml.h"
#include "lti/sos_ws.h"
#include "trike/io.h"
#include "trike/modal.h"
#include "trike/model.h"

#include "io/model_impl.h"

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
    for (int i = 0; i < MAXMAT; i++)
        trike_spmat_free(&model->mat[i]);
    trike_names_free(&model->states);
    trike_names_free(&model->inputs);
    trike_names_free(&model->outputs);
    trike_names_free(&model->coords);
    trike_names_free(&model->labels);
    free(model);
}

/* reads matrix slot k from key (required or not); rows/cols < 0 from the data */
static int read_mat(trike_yaml *y, trike_model *md, int k, const char *key, int rows, int cols,
                    int required)
{
    struct fy_node *kn, *v = trike_yaml_get(y->root, key, &kn);
    md->matname[k] = key;
    if (!v) {
        if (required)
            return trike_yaml_fail(y, y->root, TRIKE_EMODEL, "missing key '%s' (required for kind %s)",
                                   key, trike_kind_name(md->kind));
        return TRIKE_OK;
    }
    trike_yaml_where(y, kn, &md->line[k], &md->col[k]);
    md->present[k] = 1;
    return trike_yaml_spmat(y, v, key, rows, cols, &md->mat[k]);
}

static int size_of(trike_yaml *y, const char *key, int *rows, int *cols)
{
    struct fy_node *v = trike_yaml_get(y->root, key, NULL);
    return v ? trike_yaml_spmat_size(y, v, key, rows, cols) : TRIKE_OK;
}

/* a default constant matrix in slot k: identity or zero */
static int default_mat(trike_model *md, int k, const char *key, int rows, int cols, int identity)
{
    trike_mat *t;
    md->matname[k] = key;
    md->identity[k] = identity;
    md->mat[k].rows = rows;
    md->mat[k].cols = cols;
    int rc = trike_spmat_term(&md->mat[k], 0, &t);
    if (rc == TRIKE_OK && identity)
        trike_mat_set_identity(t);
    return rc;
}

static int read_names(trike_yaml *y, const char *key, int count, const char *prefix,
                      trike_names *out)
{
    struct fy_node *v = trike_yaml_get(y->root, key, NULL);
    if (v)
        return trike_yaml_names(y, v, key, count, out);
    int rc = trike_names_alloc(out, count, prefix);
    return rc == TRIKE_OK ? rc : trike_yaml_fail(y, NULL, rc, "out of memory");
}

static int read_state_space(trike_yaml *y, trike_model *md)
{
    static const char *const keys[] = {"format", "kind", "name", "description", "speed", "A", "B",
                                       "C", "D", "E", "states", "inputs", "outputs", NULL};
    int rc = trike_yaml_check_keys(y, y->root, keys, "a state_space model");
    int n = -1, n2 = -1, m = -1, p = -1, tmp;
    if (rc == TRIKE_OK) rc = size_of(y, "A", &n, &n2);
    if (rc == TRIKE_OK && n < 0)
        rc = trike_yaml_fail(y, y->root, TRIKE_EMODEL, "missing key 'A' (required for kind state_space)");
    if (rc == TRIKE_OK && n != n2)
        rc = trike_yaml_fail(y, trike_yaml_get(y->root, "A", NULL), TRIKE_EMODEL,
                             "A must be square, it is %dx%d", n, n2);
    if (rc == TRIKE_OK) rc = size_of(y, "B", &tmp, &m);
    if (rc == TRIKE_OK && m < 0)
        rc = trike_yaml_fail(y, y->root, TRIKE_EMODEL, "missing key 'B' (required for kind state_space)");
    if (rc == TRIKE_OK) rc = size_of(y, "C", &p, &tmp);
    if (rc == TRIKE_OK && p < 0) {
        struct fy_node *dn = trike_yaml_get(y->root, "D", NULL);
        if (dn)
            rc = trike_yaml_fail(y, dn, TRIKE_EMODEL, "D is given without C");
        p = n;
    }
    if (rc == TRIKE_OK) rc = read_mat(y, md, SS_A, "A", n, n, 1);
    if (rc == TRIKE_OK) rc = read_mat(y, md, SS_B, "B", n, m, 1);
    if (rc == TRIKE_OK) rc = read_mat(y, md, SS_C, "C", p, n, 0);
    if (rc == TRIKE_OK) rc = read_mat(y, md, SS_D, "D", p, m, 0);
    if (rc == TRIKE_OK) rc = read_mat(y, md, SS_E, "E", n, n, 0);
    if (rc == TRIKE_OK && !md->present[SS_C]) rc = default_mat(md, SS_C, "C", p, n, 1);
    if (rc == TRIKE_OK && !md->present[SS_D]) rc = default_mat(md, SS_D, "D", p, m, 0);
    md->nmat = md->present[SS_E] ? 5 : 4;
    md->n = n;
    md->m = m;
    md->p = p;
    if (rc == TRIKE_OK) rc = read_names(y, "states", n, "x", &md->states);
    if (rc == TRIKE_OK) rc = read_names(y, "inputs", m, "w", &md->inputs);
    if (rc == TRIKE_OK) {
        if (!md->present[SS_C] && !trike_yaml_get(y->root, "outputs", NULL))
            rc = trike_names_copy(&md->states, &md->outputs);
        else
            rc = read_names(y, "outputs", p, "y", &md->outputs);
    }
    if (rc == TRIKE_OK) rc = trike_names_copy(&md->states, &md->coords);
    md->nq = n;
    return rc;
}

static int read_second_order(trike_yaml *y, trike_model *md)
{
    static const char *const keys[] = {"format", "kind", "name", "description", "speed", "M", "C",
                                       "K", "F", "coordinates", "inputs", NULL};
    int rc = trike_yaml_check_keys(y, y->root, keys, "a second_order model");
    int nq = -1, c = -1, tmp, nw = -1;
    if (rc == TRIKE_OK) rc = size_of(y, "M", &nq, &c);
    if (rc == TRIKE_OK && nq < 0)
        rc = trike_yaml_fail(y, y->root, TRIKE_EMODEL, "missing key 'M' (required for kind second_order)");
    if (rc == TRIKE_OK && nq != c)
        rc = trike_yaml_fail(y, trike_yaml_get(y->root, "M", NULL), TRIKE_EMODEL,
                             "M must be square, it is %dx%d", nq, c);
    if (rc == TRIKE_OK) rc = size_of(y, "F", &tmp, &nw);
    if (rc == TRIKE_OK && nw < 0)
        nw = nq;
    if (rc == TRIKE_OK) rc = read_mat(y, md, SO_M, "M", nq, nq, 1);
    if (rc == TRIKE_OK) rc = read_mat(y, md, SO_C, "C", nq, nq, 0);
    if (rc == TRIKE_OK) rc = read_mat(y, md, SO_K, "K", nq, nq, 0);
    if (rc == TRIKE_OK) rc = read_mat(y, md, SO_F, "F", nq, nw, 0);
    if (rc == TRIKE_OK && !md->present[SO_C]) rc = default_mat(md, SO_C, "C", nq, nq, 0);
    if (rc == TRIKE_OK && !md->present[SO_K]) rc = default_mat(md, SO_K, "K", nq, nq, 0);
    if (rc == TRIKE_OK && !md->present[SO_F]) rc = default_mat(md, SO_F, "F", nq, nw, 1);
    md->nmat = 4;
    md->nq = nq;
    md->nw = nw;
    md->n = 2 * nq;
    md->m = nw;
    md->p = 2 * nq;
    if (rc == TRIKE_OK) rc = read_names(y, "coordinates", nq, "q", &md->coords);
    if (rc == TRIKE_OK) rc = read_names(y, "inputs", nw, "w", &md->inputs);
    if (rc == TRIKE_OK) {
        /* states and outputs: the coordinates, then their rates d_<coordinate> */
        rc = trike_names_alloc(&md->states, 2 * nq, "x");
        for (int i = 0; rc == TRIKE_OK && i < nq; i++) {
            char buf[80];
            snprintf(buf, sizeof buf, "d_%s", md->coords.name[i]);
            rc = trike_names_set(&md->states, i, md->coords.name[i]);
            if (rc == TRIKE_OK) rc = trike_names_set(&md->states, nq + i, buf);
        }
        if (rc == TRIKE_OK) rc = trike_names_copy(&md->states, &md->outputs);
        if (rc != TRIKE_OK)
            rc = trike_yaml_fail(y, NULL, rc, "out of memory");
    }
    return rc;
}

static int read_common(trike_yaml *y, trike_model *md)
{
    struct fy_node *f = trike_yaml_get(y->root, "format", NULL);
    char buf[64];
    if (!f)
        return trike_yaml_fail(y, y->root, TRIKE_EMODEL, "missing key 'format' (a model file starts with format: trike/1)");
    int rc = trike_yaml_string(y, f, "format", buf, sizeof buf);
    if (rc != TRIKE_OK)
        return rc;
    if (strcmp(buf, "trike/1") != 0)
        return trike_yaml_fail(y, f, TRIKE_EMODEL, "format is '%s'; this trike reads format: trike/1", buf);
    struct fy_node *k = trike_yaml_get(y->root, "kind", NULL);
    if (!k)
        return trike_yaml_fail(y, y->root, TRIKE_EMODEL, "missing key 'kind' (state_space or second_order)");
    rc = trike_yaml_string(y, k, "kind", buf, sizeof buf);
    if (rc != TRIKE_OK)
        return rc;
    if (strcmp(buf, "state_space") == 0)
        md->kind = TRIKE_KIND_STATE_SPACE;
    else if (strcmp(buf, "second_order") == 0)
        md->kind = TRIKE_KIND_SECOND_ORDER;
    else if (strcmp(buf, "quarter_car") == 0)
        md->kind = TRIKE_KIND_QUARTER_CAR;
    else if (strcmp(buf, "three_wheeler") == 0)
        md->kind = TRIKE_KIND_THREE_WHEELER;
    else
        return trike_yaml_fail(y, k, TRIKE_EMODEL, "unknown kind '%s' (this trike reads: state_space, second_order, quarter_car, three_wheeler)", buf);
    struct fy_node *nm = trike_yaml_get(y->root, "name", NULL);
    if (nm && (rc = trike_yaml_string(y, nm, "name", md->name, sizeof md->name)) != TRIKE_OK)
        return rc;
    struct fy_node *d = trike_yaml_get(y->root, "description", NULL);
    if (d && fy_node_get_type(d) != FYNT_SCALAR)
        return trike_yaml_fail(y, d, TRIKE_EMODEL, "description must be text");
    struct fy_node *sp = trike_yaml_get(y->root, "speed", NULL);
    if (sp) {
        if ((rc = trike_yaml_number(y, sp, "speed", &md->speed)) != TRIKE_OK)
            return rc;
        if (md->speed < 0.0)
            return trike_yaml_fail(y, sp, TRIKE_EMODEL, "speed must be >= 0 m/s, got %g", md->speed);
        md->has_speed = 1;
    }
    return TRIKE_OK;
}

/* what every model gets after its kind's reader or builder: default mode labels */
static int finish(trike_model *md)
{
    if (md->labels.count == 0)
        return trike_names_copy(&md->coords, &md->labels);
    return TRIKE_OK;
}

int trike_model_build(trike_model **out, trike_diag *diag, const trike_three_wheeler *tw,
                      const trike_quarter_car *qc, const trike_three_wheeler *ref)
{
    *out = NULL;
    if (diag) {
        memset(diag, 0, sizeof *diag);
        snprintf(diag->file, sizeof diag->file, "%s", "<parameters>");
    }
    trike_model *md = calloc(1, sizeof *md);
    if (!md)
        return TRIKE_ENOMEM;
    snprintf(md->source, sizeof md->source, "%s", "<parameters>");
    int rc = tw ? trike_vehicle_build_three_wheeler(tw, md, diag) : trike_vehicle_build_quarter_car(qc, md, diag);
    if (rc == TRIKE_OK)
        rc = finish(md);
    if (rc == TRIKE_OK && trike_model_needs_speed(md) && md->has_speed && md->speed == 0.0) {
        rc = TRIKE_EMODEL;
        if (diag)
            snprintf(diag->message, sizeof diag->message, "%s",
                     "speed must be > 0: the model has negative powers of speed");
    }
    if (rc != TRIKE_OK) {
        trike_model_free(md);
        return rc;
    }
    for (int i = 0; i < md->nwarn; i++)
        snprintf(md->warn[i].file, sizeof md->warn[i].file, "%s", "<parameters>");
    if (tw && ref) {
        md->has_ref = 1;
        md->tw_ref = *ref;
    }
    *out = md;
    return TRIKE_OK;
}

int trike_model_warning(const trike_model *model, int i, const trike_diag **warning)
{
    if (i < 0 || i >= model->nwarn)
        return 0;
    *warning = &model->warn[i];
    return 1;
}

/* the parameters of the file without its overrides, whose labels an overridden model
   inherits (lib/vehicle/labels.c); none when the file alone is no valid vehicle */
static void reference_of(const char *file, const char *text, size_t len, trike_model *md)
{
    trike_yaml y;
    if (trike_yaml_open(&y, file, text, len, NULL) != TRIKE_OK)
        return;
    trike_three_wheeler p;
    if (trike_vehicle_read_three_wheeler_params(&y, &p) == TRIKE_OK) {
        md->tw_ref = p;
        md->has_ref = 1;
    }
    trike_yaml_close(&y);
}

/* FNV-1a, 64 bits, over the file's bytes and then each override as KEY=VALUE and a NUL: what
   makes two models the same for trike merge (a shard's provenance) */
static unsigned long long fnv(unsigned long long h, const void *p, size_t n)
{
    const unsigned char *b = p;
    for (size_t i = 0; i < n; i++) {
        h ^= b[i];
        h *= 1099511628211ULL;
    }
    return h;
}

static unsigned long long content_hash(const char *text, size_t len, const trike_override *ov, size_t nov)
{
    unsigned long long h = fnv(14695981039346656037ULL, text, text ? len : 0);
    for (size_t k = 0; k < nov; k++) {
        h = fnv(h, ov[k].key ? ov[k].key : "", strlen(ov[k].key ? ov[k].key : ""));
        h = fnv(h, "=", 1);
        h = fnv(h, ov[k].value ? ov[k].value : "", strlen(ov[k].value ? ov[k].value : "") + 1);
    }
    return h;
}

static int read_model(const char *file, const char *text, size_t len, const trike_override *ov,
                      size_t nov, trike_model **out, trike_diag *diag)
{
    *out = NULL;
    if (diag)
        memset(diag, 0, sizeof *diag);
    trike_yaml y;
    int rc = trike_yaml_open_model(&y, file, text, len, diag);
    if (rc != TRIKE_OK)
        return rc;
    trike_model *md = calloc(1, sizeof *md);
    if (!md) {
        trike_yaml_close(&y);
        return TRIKE_ENOMEM;
    }
    snprintf(md->source, sizeof md->source, "%s", file);
    md->hash = content_hash(text ? text : y.buf, y.len, ov, nov);
    rc = trike_yaml_apply_overrides(&y, ov, nov);
    if (rc == TRIKE_OK) rc = read_common(&y, md);
    if (rc == TRIKE_OK)
        rc = md->kind == TRIKE_KIND_STATE_SPACE    ? read_state_space(&y, md)
             : md->kind == TRIKE_KIND_SECOND_ORDER ? read_second_order(&y, md)
             : md->kind == TRIKE_KIND_QUARTER_CAR  ? trike_vehicle_read_quarter_car(&y, md)
                                                   : trike_vehicle_read_three_wheeler(&y, md);
    if (rc == TRIKE_OK)
        rc = finish(md);
    if (rc == TRIKE_OK && trike_model_needs_speed(md) && md->has_speed && md->speed == 0.0)
        rc = trike_yaml_fail(&y, trike_yaml_get(y.root, "speed", NULL), TRIKE_EMODEL,
                             "speed must be > 0: the model has negative powers of speed");
    trike_yaml_close(&y);
    if (rc == TRIKE_OK && nov > 0 && md->kind == TRIKE_KIND_THREE_WHEELER)
        reference_of(file, text, len, md);
    if (rc != TRIKE_OK) {
        trike_model_free(md);
        return rc;
    }
    *out = md;
    return TRIKE_OK;
}

int trike_model_read_file(const char *path, const trike_override *ov, size_t nov,
                          trike_model **out, trike_diag *diag)
{
    return read_model(path, NULL, 0, ov, nov, out, diag);
}

int trike_model_read_string(const char *text, size_t len, const char *name,
                            const trike_override *ov, size_t nov, trike_model **out,
                            trike_diag *diag)
{
    return read_model(name ? name : "<string>", text, len, ov, nov, out, diag);
}

int trike_model_read_default(const trike_override *ov, size_t nov, trike_model **out,
                             trike_diag *diag)
{
    const char *t = trike_model_default_text();
    return read_model("<default>", t, strlen(t), ov, nov, out, diag);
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

/* ---- evaluation ------------------------------------------------------------------------- */

struct trike_eval {
    const trike_model *model;
    trike_ss ss;
    trike_sos sos;         /* second_order */
    trike_sos_ws *sws;     /* second_order */
    trike_lsolver esolve;   /* state_space with E */
    trike_mat a, b, e;     /* state_space with E: A(u), B(u), E(u) before the solve */
    int has_sos;
    /* When M (or E) does not depend on speed, its inverse is applied once, to every power
     * term, at set-up: X(u) = sum_p u^p (M^-1 X_p), so a speed costs a few axpys instead of
     * an LU solve. pre_status/pre_rcond keep the outcome of that one solve. */
    int pre, pre_status;
    double pre_rcond;
    trike_spmat pre_mat[3]; /* second_order: M^-1 K, M^-1 C, M^-1 F; state_space: E^-1 A, E^-1 B */
};

void trike_eval_free(trike_eval *ev)
{
    if (!ev)
        return;
    trike_ss_free(&ev->ss);
    trike_sos_free(&ev->sos);
    trike_sos_ws_free(ev->sws);
    trike_lsolve_free(&ev->esolve);
    trike_mat_free(&ev->a);
    trike_mat_free(&ev->b);
    trike_mat_free(&ev->e);
    for (int k = 0; k < 3; k++)
        trike_spmat_free(&ev->pre_mat[k]);
    free(ev);
}

static int spmat_constant(const trike_spmat *x)
{
    for (int p = TRIKE_SPMAT_PMIN; p <= TRIKE_SPMAT_PMAX; p++)
        if (p != 0 && x->term[p - TRIKE_SPMAT_PMIN].data)
            return 0;
    return 1;
}

/* pre_mat[k] := L^-1 src[k] term by term, with L the constant lead matrix (M or E) */
static int premultiply(trike_eval *ev, const trike_spmat *lead, const trike_spmat *const *src,
                       int nsrc, trike_lsolver *solver)
{
    const trike_mat *L = &lead->term[0 - TRIKE_SPMAT_PMIN];
    const int n = lead->rows;
    trike_mat zero[3] = {{0}};
    int rc = TRIKE_OK;
    for (int k = 0; k < nsrc && rc == TRIKE_OK; k++) {
        ev->pre_mat[k].rows = src[k]->rows;
        ev->pre_mat[k].cols = src[k]->cols;
        rc = trike_mat_alloc(&zero[k], src[k]->rows, src[k]->cols);
    }
    ev->pre = 1;
    ev->pre_status = TRIKE_OK;
    for (int p = TRIKE_SPMAT_PMIN; p <= TRIKE_SPMAT_PMAX && rc == TRIKE_OK; p++) {
        const trike_mat *rhs[3];
        int any = 0;
        for (int k = 0; k < nsrc; k++) {
            const trike_mat *t = &src[k]->term[p - TRIKE_SPMAT_PMIN];
            any |= t->data != NULL;
            rhs[k] = t->data ? t : &zero[k];
        }
        if (!any)
            continue;
        int st = trike_lsolve(solver, L, rhs, nsrc, TRIKE_SOS_RCOND_MIN, &ev->pre_rcond);
        if (st != TRIKE_OK) {
            ev->pre_status = st; /* reported by trike_eval_at, which has a diag to fill */
            break;
        }
        int col = 0;
        for (int k = 0; k < nsrc && rc == TRIKE_OK; k++) {
            const trike_mat *t = &src[k]->term[p - TRIKE_SPMAT_PMIN];
            if (t->data) {
                trike_mat *dst;
                rc = trike_spmat_term(&ev->pre_mat[k], p, &dst);
                for (int j = 0; rc == TRIKE_OK && j < t->cols; j++)
                    for (int i = 0; i < n; i++)
                        TRIKE_MAT_AT(*dst, i, j) = solver->x[i + (size_t)(col + j) * n];
            }
            col += src[k]->cols;
        }
    }
    for (int k = 0; k < nsrc; k++)
        trike_mat_free(&zero[k]);
    return rc;
}

static int copy_names_into(trike_names *dst, const trike_names *src)
{
    int rc = TRIKE_OK;
    for (int i = 0; rc == TRIKE_OK && i < src->count && i < dst->count; i++)
        rc = trike_names_set(dst, i, src->name[i]);
    return rc;
}

int trike_eval_alloc(const trike_model *md, trike_eval **out)
{
    *out = NULL;
    trike_eval *ev = calloc(1, sizeof *ev);
    if (!ev)
        return TRIKE_ENOMEM;
    ev->model = md;
    int rc;
    if (md->kind == TRIKE_KIND_SECOND_ORDER) {
        rc = trike_sos_alloc(&ev->sos, md->nq, md->nw);
        ev->has_sos = 1;
        if (rc == TRIKE_OK) rc = copy_names_into(&ev->sos.coordinates, &md->coords);
        if (rc == TRIKE_OK) rc = copy_names_into(&ev->sos.inputs, &md->inputs);
        if (rc == TRIKE_OK) rc = trike_sos_ws_alloc(&ev->sws, md->nq, md->nw);
        if (rc == TRIKE_OK) rc = trike_sos_ss_alloc(&ev->sos, &ev->ss);
        if (rc == TRIKE_OK && spmat_constant(&md->mat[SO_M])) {
            const trike_spmat *src[3] = {&md->mat[SO_K], &md->mat[SO_C], &md->mat[SO_F]};
            trike_lsolver *solver = trike_sos_ws_solver(ev->sws);
            rc = premultiply(ev, &md->mat[SO_M], src, 3, solver);
            /* the constant blocks of A = [0 I; . .] */
            for (int i = 0; rc == TRIKE_OK && i < md->nq; i++)
                TRIKE_MAT_AT(ev->ss.A, i, md->nq + i) = 1.0;
        }
    } else {
        rc = trike_ss_alloc(&ev->ss, md->n, md->m, md->p, 0);
        if (rc == TRIKE_OK) rc = copy_names_into(&ev->ss.states, &md->states);
        if (rc == TRIKE_OK) rc = copy_names_into(&ev->ss.inputs, &md->inputs);
        if (rc == TRIKE_OK) rc = copy_names_into(&ev->ss.outputs, &md->outputs);
        if (rc == TRIKE_OK && md->present[SS_E]) {
            rc = trike_lsolve_alloc(&ev->esolve, md->n, md->n + md->m);
            if (rc == TRIKE_OK) rc = trike_mat_alloc(&ev->a, md->n, md->n);
            if (rc == TRIKE_OK) rc = trike_mat_alloc(&ev->b, md->n, md->m);
            if (rc == TRIKE_OK) rc = trike_mat_alloc(&ev->e, md->n, md->n);
            if (rc == TRIKE_OK && spmat_constant(&md->mat[SS_E])) {
                const trike_spmat *src[2] = {&md->mat[SS_A], &md->mat[SS_B]};
                rc = premultiply(ev, &md->mat[SS_E], src, 2, &ev->esolve);
            }
        }
    }
    if (rc != TRIKE_OK) {
        trike_eval_free(ev);
        return rc;
    }
    *out = ev;
    return TRIKE_OK;
}

static int singular(const trike_eval *ev, int k, double u, double rcond, trike_diag *diag)
{
    const trike_model *md = ev->model;
    if (diag) {
        char at[64] = "";
        if (!spmat_constant(&md->mat[k]))
            snprintf(at, sizeof at, " at u = %g m/s", u);
        snprintf(diag->file, sizeof diag->file, "%s", md->source);
        diag->line = md->line[k];
        diag->column = md->col[k];
        const char *what = md->kind == TRIKE_KIND_SECOND_ORDER ? "mass" : "descriptor";
        if (rcond > 0.0)
            snprintf(diag->message, sizeof diag->message,
                     "%s matrix %s is near-singular%s (reciprocal condition number %.3g < %g)",
                     what, md->matname[k], at, rcond, TRIKE_SOS_RCOND_MIN);
        else
            snprintf(diag->message, sizeof diag->message,
                     "%s matrix %s is singular%s (reciprocal condition number 0)", what,
                     md->matname[k], at);
    }
    return TRIKE_ESINGULAR;
}

static int domain(const trike_eval *ev, double u, trike_diag *diag)
{
    if (diag) {
        snprintf(diag->file, sizeof diag->file, "%s", ev->model->source);
        diag->line = diag->column = 0;
        if (!isfinite(u))
            snprintf(diag->message, sizeof diag->message, "the speed must be a finite number");
        else
            snprintf(diag->message, sizeof diag->message,
                     "the model has negative powers of speed: it is undefined at u = %g m/s (give u > 0)", u);
    }
    return TRIKE_EDOMAIN;
}

/* A = [0 I; -(M^-1 K)(u) -(M^-1 C)(u)] of a second-order model whose M is constant (the first
 * block row was set at allocation) */
static int pre_second_order_a(trike_eval *ev, double u)
{
    const int nq = ev->model->nq;
    trike_mat ak = trike_mat_view(&ev->ss.A, nq, 0, nq, nq);
    trike_mat ac = trike_mat_view(&ev->ss.A, nq, nq, nq, nq);
    int rc = trike_spmat_eval(&ev->pre_mat[0], u, &ak);
    if (rc == TRIKE_OK) rc = trike_spmat_eval(&ev->pre_mat[1], u, &ac);
    if (rc != TRIKE_OK)
        return rc;
    for (int j = 0; j < 2 * nq; j++)
        for (int i = nq; i < 2 * nq; i++)
            TRIKE_MAT_AT(ev->ss.A, i, j) = -TRIKE_MAT_AT(ev->ss.A, i, j);
    return TRIKE_OK;
}

static int eval_at(trike_eval *ev, double u, const trike_ss **sys, trike_diag *diag)
{
    const trike_model *md = ev->model;
    *sys = NULL;
    if (!isfinite(u) || (u == 0.0 && trike_model_needs_speed(md)))
        return domain(ev, u, diag);
    int rc = TRIKE_OK;
    if (ev->pre && ev->pre_status != TRIKE_OK) {
        if (ev->pre_status == TRIKE_ESINGULAR)
            return singular(ev, md->kind == TRIKE_KIND_SECOND_ORDER ? SO_M : SS_E, u,
                            ev->pre_rcond, diag);
        return ev->pre_status;
    }
    if (md->kind == TRIKE_KIND_SECOND_ORDER) {
        trike_mat *dst[4] = {&ev->sos.M, &ev->sos.C, &ev->sos.K, &ev->sos.F};
        for (int k = 0; k < 4 && rc == TRIKE_OK; k++)
            rc = trike_spmat_eval(&md->mat[k], u, dst[k]);
        if (rc != TRIKE_OK)
            return rc;
        if (ev->pre) {
            /* B = [0; (M^-1 F)(u)] */
            trike_mat bf = trike_mat_view(&ev->ss.B, md->nq, 0, md->nq, md->nw);
            rc = pre_second_order_a(ev, u);
            if (rc == TRIKE_OK) rc = trike_spmat_eval(&ev->pre_mat[2], u, &bf);
            if (rc != TRIKE_OK)
                return rc;
            *sys = &ev->ss;
            return TRIKE_OK;
        }
        double rcond = 0.0;
        rc = trike_sos_to_ss(&ev->sos, &ev->ss, ev->sws, &rcond);
        if (rc == TRIKE_ESINGULAR)
            return singular(ev, SO_M, u, rcond, diag);
        if (rc != TRIKE_OK)
            return rc;
    } else {
        if (ev->pre) {
            rc = trike_spmat_eval(&ev->pre_mat[0], u, &ev->ss.A);
            if (rc == TRIKE_OK) rc = trike_spmat_eval(&ev->pre_mat[1], u, &ev->ss.B);
        } else if (md->present[SS_E]) {
            rc = trike_spmat_eval(&md->mat[SS_A], u, &ev->a);
            if (rc == TRIKE_OK) rc = trike_spmat_eval(&md->mat[SS_B], u, &ev->b);
            if (rc == TRIKE_OK) rc = trike_spmat_eval(&md->mat[SS_E], u, &ev->e);
            if (rc != TRIKE_OK)
                return rc;
            const trike_mat *rhs[2] = {&ev->a, &ev->b};
            double rcond = 0.0;
            rc = trike_lsolve(&ev->esolve, &ev->e, rhs, 2, TRIKE_SOS_RCOND_MIN, &rcond);
            if (rc == TRIKE_ESINGULAR)
                return singular(ev, SS_E, u, rcond, diag);
            if (rc != TRIKE_OK)
                return rc;
            const int n = md->n;
            for (int j = 0; j < n; j++)
                for (int i = 0; i < n; i++)
                    TRIKE_MAT_AT(ev->ss.A, i, j) = ev->esolve.x[i + (size_t)j * n];
            for (int j = 0; j < md->m; j++)
                for (int i = 0; i < n; i++)
                    TRIKE_MAT_AT(ev->ss.B, i, j) = ev->esolve.x[i + (size_t)(n + j) * n];
        } else {
            rc = trike_spmat_eval(&md->mat[SS_A], u, &ev->ss.A);
            if (rc == TRIKE_OK) rc = trike_spmat_eval(&md->mat[SS_B], u, &ev->ss.B);
        }
        if (rc == TRIKE_OK) rc = trike_spmat_eval(&md->mat[SS_C], u, &ev->ss.C);
        if (rc == TRIKE_OK) rc = trike_spmat_eval(&md->mat[SS_D], u, &ev->ss.D);
        if (rc != TRIKE_OK)
            return rc;
    }
    *sys = &ev->ss;
    return TRIKE_OK;
}

/* a speed-term that overflows (u^-1 of a subnormal speed, u^2 of 1e200) gives a non-finite
   entry: named, so that the message says what happened rather than "outside its domain" */
static int not_finite(const trike_eval *ev, double u, int rc, trike_diag *diag)
{
    if (rc == TRIKE_EDOMAIN && diag && !diag->message[0]) {
        snprintf(diag->file, sizeof diag->file, "%s", ev->model->source);
        diag->line = diag->column = 0;
        snprintf(diag->message, sizeof diag->message,
                 "the model's matrices are not finite at u = %g m/s (a term in a power of the speed overflows)", u);
    }
    return rc;
}

int trike_eval_at(trike_eval *ev, double u, const trike_ss **sys, trike_diag *diag)
{
    return not_finite(ev, u, eval_at(ev, u, sys, diag), diag);
}

int trike_eval_state_matrix(trike_eval *ev, double u, const trike_mat **A, trike_diag *diag)
{
    const trike_model *md = ev->model;
    *A = NULL;
    const int fast = ev->pre ? ev->pre_status == TRIKE_OK
                             : md->kind != TRIKE_KIND_SECOND_ORDER && !md->present[SS_E];
    if (!fast || !isfinite(u) || (u == 0.0 && trike_model_needs_speed(md))) {
        const trike_ss *sys;
        int rc = trike_eval_at(ev, u, &sys, diag);
        if (rc == TRIKE_OK)
            *A = &sys->A;
        return rc;
    }
    int rc;
    if (md->kind == TRIKE_KIND_SECOND_ORDER) {
        rc = pre_second_order_a(ev, u);
        if (rc != TRIKE_OK)
            return not_finite(ev, u, rc, diag);
    } else {
        rc = trike_spmat_eval(ev->pre ? &ev->pre_mat[0] : &md->mat[SS_A], u, &ev->ss.A);
        if (rc != TRIKE_OK)
            return not_finite(ev, u, rc, diag);
    }
    *A = &ev->ss.A;
    return TRIKE_OK;
}

const trike_sos *trike_eval_sos(const trike_eval *ev)
{
    return ev->has_sos ? &ev->sos : NULL;
}

/* a coordinate's amplitude in a mode, made comparable as an angle (theory.md 8.4) */
static double label_amp(const trike_model *md, const trike_mode *mode, int i)
{
    const double mag = cabs(mode->eigenvalue), a = cabs(mode->shape[i]) * md->label_weight[i];
    switch (md->label_by_angle[i]) {
    case 1:
        return a / fmax(mag, 1e-6);
    case 2:
        return a / fmax(md->label_uref, mag * md->label_len);
    default:
        return a;
    }
}

void trike_model_mode_shape(const trike_model *md, const trike_mode *mode, double complex *out)
{
    const int n = md->nq;
    double big = 0.0;
    int k = 0;
    for (int i = 0; i < n; i++) {
        const double a = mode->shape ? (md->has_label_weights ? (i < 64 ? label_amp(md, mode, i) : 0.0)
                                                              : cabs(mode->shape[i]))
                                     : 0.0;
        out[i] = mode->shape && a > 0.0 ? mode->shape[i] * (a / cabs(mode->shape[i])) : 0.0;
        if (a > big) {
            big = a;
            k = i;
        }
    }
    /* the largest 1, the others relative to it in magnitude and phase */
    const double complex piv = big > 0.0 ? out[k] : 1.0;
    for (int i = 0; i < n; i++)
        out[i] = i == k && big > 0.0 ? 1.0 : out[i] / piv;
}

void trike_model_mode_label(const trike_model *md, const trike_mode *mode, char *buf, size_t size)
{
    if (!md->has_label_weights || !mode->shape) {
        trike_mode_label(mode, &md->labels, buf, size);
        return;
    }
    double best = -1.0;
    int k = 0;
    for (int i = 0; i < md->nq && i < 64; i++) {
        if (md->label_weight[i] == 0.0)
            continue;
        double a = label_amp(md, mode, i);
        if (a > best) {
            best = a;
            k = i;
        }
    }
    const char *l = md->labels.name[k];
    /* two wheels hopping together (a symmetric pair): name both, as written, in the order of
       the file, and the phase, so that the label does not flip between them with rounding */
    if (!strncmp(l, "wheel hop ", 10)) {
        for (int j = 0; j < md->nq && j < 64; j++) {
            if (j == k || md->label_weight[j] == 0.0 || strncmp(md->labels.name[j], "wheel hop ", 10) ||
                !strcmp(md->labels.name[j], l) || label_amp(md, mode, j) < 0.9 * best)
                continue;
            const int a = j < k ? j : k, b = j < k ? k : j;
            double complex ph = mode->shape[k] * conj(mode->shape[j]);
            snprintf(buf, size, "wheel hop %s+%s (%s)", md->labels.name[a] + 10, md->labels.name[b] + 10,
                     creal(ph) >= 0.0 ? "in phase" : "anti-phase");
            return;
        }
    }
    const int unstable = creal(mode->eigenvalue) > 0.0;
    /* a flexible column: the fork against the handlebar is the column's torsion, the two
       turning together the wobble (theory.md 8.4) */
    const int ist = md->label_steer, ihb = md->label_handlebar;
    if (!strcmp(l, "wobble") && ist >= 0 && ihb >= 0 &&
        creal(mode->shape[ist] * conj(mode->shape[ihb])) < 0.0) {
        snprintf(buf, size, "%s", "column torsion");
        return;
    }
    if (!strcmp(l, "wobble") && mode->wd_hz < 3.0)
        l = mode->oscillatory ? "weave" : "steer";
    else if (!strcmp(l, "roll") && !mode->oscillatory)
        l = unstable ? "capsize" : "roll (real)";
    snprintf(buf, size, "%s", l);
}

int trike_model_mode_dominant(const trike_model *md, const trike_mode *mode, int *idx, double *amp,
                              int max)
{
    if (!mode->shape)
        return 0;
    if (!md->has_label_weights) {
        int k = 0;
        for (; k < mode->ndominant && k < max; k++) {
            idx[k] = mode->dominant[k];
            amp[k] = cabs(mode->shape[idx[k]]);
        }
        return k;
    }
    double big = 0.0;
    const int n = md->nq < 64 ? md->nq : 64;
    double a[64];
    for (int i = 0; i < n; i++) {
        a[i] = label_amp(md, mode, i);
        big = fmax(big, a[i]);
    }
    int k = 0;
    while (k < max && big > 0.0) {
        int best = -1;
        for (int i = 0; i < n; i++) {
            int taken = 0;
            for (int q = 0; q < k; q++)
                taken |= idx[q] == i;
            if (!taken && a[i] >= TRIKE_MODE_DOMINANT_RATIO * big && (best < 0 || a[i] > a[best]))
                best = i;
        }
        if (best < 0)
            break;
        idx[k] = best;
        amp[k++] = a[best] / big;
    }
    return k;
}
