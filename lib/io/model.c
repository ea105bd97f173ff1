/* Models from trike/1 YAML files (trike/model.h, docs/file-format.md): the generic kinds
 * state_space and second_order read here, the vehicle kinds by lib/io/vehicle_yaml.c, each
 * into a model made through the model's constructor (model/build.h).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "io/vehicle_yaml.h"
#include "io/yaml.h"
#include "model/build.h"
#include "trike/io.h"
#include "vehicle/kind.h"

/* reads matrix slot k from key (required or not); rows/cols < 0 from the data */
static int read_mat(trike_yaml *y, trike_model *md, int k, const char *key, int rows, int cols,
                    int required)
{
    struct fy_node *kn, *v = trike_yaml_get(y->root, key, &kn);
    trike_spmat *slot = trike_model_slot(md, k, key);
    if (!v) {
        if (required)
            return trike_yaml_fail(y, y->root, TRIKE_EMODEL, "missing key '%s' (required for kind %s)",
                                   key, trike_kind_name(trike_model_kind(md)));
        return TRIKE_OK;
    }
    int line, col;
    trike_yaml_where(y, kn, &line, &col);
    trike_model_slot_given(md, k, line, col);
    return trike_yaml_spmat(y, v, key, rows, cols, slot);
}

static int size_of(trike_yaml *y, const char *key, int *rows, int *cols)
{
    struct fy_node *v = trike_yaml_get(y->root, key, NULL);
    return v ? trike_yaml_spmat_size(y, v, key, rows, cols) : TRIKE_OK;
}

/* a default constant matrix in slot k: identity or zero */
static int default_mat(trike_model *md, int k, const char *key, int rows, int cols, int identity)
{
    trike_spmat *slot = trike_model_slot(md, k, key);
    slot->rows = rows;
    slot->cols = cols;
    return trike_model_slot_default(md, k, identity);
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
    if (rc == TRIKE_OK && !trike_model_slot_is_given(md, SS_C)) rc = default_mat(md, SS_C, "C", p, n, 1);
    if (rc == TRIKE_OK && !trike_model_slot_is_given(md, SS_D)) rc = default_mat(md, SS_D, "D", p, m, 0);
    trike_model_set_nmat(md, trike_model_slot_is_given(md, SS_E) ? 5 : 4);
    trike_model_set_dims(md, n, m, p, n, 0);
    trike_names *states = trike_model_names_of(md, TRIKE_MODEL_STATES);
    trike_names *outputs = trike_model_names_of(md, TRIKE_MODEL_OUTPUTS);
    if (rc == TRIKE_OK) rc = read_names(y, "states", n, "x", states);
    if (rc == TRIKE_OK) rc = read_names(y, "inputs", m, "w", trike_model_names_of(md, TRIKE_MODEL_INPUTS));
    if (rc == TRIKE_OK) {
        if (!trike_model_slot_is_given(md, SS_C) && !trike_yaml_get(y->root, "outputs", NULL))
            rc = trike_names_copy(states, outputs);
        else
            rc = read_names(y, "outputs", p, "y", outputs);
    }
    if (rc == TRIKE_OK) rc = trike_names_copy(states, trike_model_names_of(md, TRIKE_MODEL_COORDS));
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
    if (rc == TRIKE_OK && !trike_model_slot_is_given(md, SO_C)) rc = default_mat(md, SO_C, "C", nq, nq, 0);
    if (rc == TRIKE_OK && !trike_model_slot_is_given(md, SO_K)) rc = default_mat(md, SO_K, "K", nq, nq, 0);
    if (rc == TRIKE_OK && !trike_model_slot_is_given(md, SO_F)) rc = default_mat(md, SO_F, "F", nq, nw, 1);
    trike_model_set_nmat(md, 4);
    trike_model_set_dims(md, 2 * nq, nw, 2 * nq, nq, nw);
    trike_names *coords = trike_model_names_of(md, TRIKE_MODEL_COORDS);
    trike_names *states = trike_model_names_of(md, TRIKE_MODEL_STATES);
    if (rc == TRIKE_OK) rc = read_names(y, "coordinates", nq, "q", coords);
    if (rc == TRIKE_OK) rc = read_names(y, "inputs", nw, "w", trike_model_names_of(md, TRIKE_MODEL_INPUTS));
    if (rc == TRIKE_OK) {
        /* states and outputs: the coordinates, then their rates d_<coordinate> */
        rc = trike_names_alloc(states, 2 * nq, "x");
        for (int i = 0; rc == TRIKE_OK && i < nq; i++) {
            char buf[80];
            snprintf(buf, sizeof buf, "d_%s", coords->name[i]);
            rc = trike_names_set(states, i, coords->name[i]);
            if (rc == TRIKE_OK) rc = trike_names_set(states, nq + i, buf);
        }
        if (rc == TRIKE_OK) rc = trike_names_copy(states, trike_model_names_of(md, TRIKE_MODEL_OUTPUTS));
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
        trike_model_set_kind(md, TRIKE_KIND_STATE_SPACE);
    else if (strcmp(buf, "second_order") == 0)
        trike_model_set_kind(md, TRIKE_KIND_SECOND_ORDER);
    else if (strcmp(buf, "quarter_car") == 0)
        trike_model_set_kind(md, TRIKE_KIND_QUARTER_CAR);
    else if (strcmp(buf, "three_wheeler") == 0)
        trike_model_set_kind(md, TRIKE_KIND_THREE_WHEELER);
    else
        return trike_yaml_fail(y, k, TRIKE_EMODEL, "unknown kind '%s' (this trike reads: state_space, second_order, quarter_car, three_wheeler)", buf);
    struct fy_node *nm = trike_yaml_get(y->root, "name", NULL);
    char name[128];
    if (nm && (rc = trike_yaml_string(y, nm, "name", name, sizeof name)) != TRIKE_OK)
        return rc;
    if (nm)
        trike_model_set_name(md, name);
    struct fy_node *d = trike_yaml_get(y->root, "description", NULL);
    if (d && fy_node_get_type(d) != FYNT_SCALAR)
        return trike_yaml_fail(y, d, TRIKE_EMODEL, "description must be text");
    struct fy_node *sp = trike_yaml_get(y->root, "speed", NULL);
    if (sp) {
        double u;
        if ((rc = trike_yaml_number(y, sp, "speed", &u)) != TRIKE_OK)
            return rc;
        if (!(u >= 0.0 && u <= 1e6)) /* as a baseline's and the CLI's speeds: check --init writes it back */
            return trike_yaml_fail(y, sp, TRIKE_EMODEL, "speed must be from 0 to 1e6 m/s, got %g", u);
        trike_model_set_speed(md, u);
    }
    return TRIKE_OK;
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
        trike_vehicle_set_reference(md, &p);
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
    trike_model *md = trike_model_new(TRIKE_KIND_STATE_SPACE, file);
    if (!md) {
        trike_yaml_close(&y);
        return TRIKE_ENOMEM;
    }
    trike_model_set_hash(md, content_hash(text ? text : y.buf, y.len, ov, nov));
    rc = trike_yaml_apply_overrides(&y, ov, nov);
    if (rc == TRIKE_OK) rc = read_common(&y, md);
    const trike_kind kind = trike_model_kind(md);
    if (rc == TRIKE_OK)
        rc = kind == TRIKE_KIND_STATE_SPACE    ? read_state_space(&y, md)
             : kind == TRIKE_KIND_SECOND_ORDER ? read_second_order(&y, md)
             : kind == TRIKE_KIND_QUARTER_CAR  ? trike_vehicle_read_quarter_car(&y, md)
                                               : trike_vehicle_read_three_wheeler(&y, md);
    if (rc == TRIKE_OK)
        rc = trike_model_finish(md);
    double u;
    if (rc == TRIKE_OK && trike_model_needs_speed(md) && trike_model_speed(md, &u) && u == 0.0)
        rc = trike_yaml_fail(&y, trike_yaml_get(y.root, "speed", NULL), TRIKE_EMODEL,
                             "speed must be > 0: the model has negative powers of speed");
    trike_yaml_close(&y);
    if (rc == TRIKE_OK && nov > 0 && trike_model_kind(md) == TRIKE_KIND_THREE_WHEELER)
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
