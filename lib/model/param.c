/* A model's parameters on the built model (trike/model.h: trike_model_param_get,
 * trike_model_with_param; docs/architecture.md, "Parameter studies").
 *
 * A parameter is a number a --set key reaches, addressed by the same key. A vehicle kind sets
 * it in its typed parameters and builds again (its trike_model_param_ops, lib/vehicle/params.c);
 * a generic model's parameters are its matrix entries, "M.1.2" (row 1, column 2 of a constant
 * matrix) or "K.2.1.2" (the u^2 term's entry), and "speed", the nominal speed: the new model is
 * a copy with that number changed. Either way the result is the model the file with
 * `--set KEY=VALUE` gives, with the same bits in every matrix, without reading text again.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "model/model_impl.h"

static int fail(trike_diag *diag, const trike_model *md, int rc, const char *fmt, const char *key)
{
    if (diag) {
        memset(diag, 0, sizeof *diag);
        snprintf(diag->file, sizeof diag->file, "%s", md->source);
        snprintf(diag->message, sizeof diag->message, fmt, key);
    }
    return rc;
}

/* FNV-1a continued over "KEY=" and the value's bits: the new model's content hash differs from
   its base's and from every other value's (a study's provenance) */
static unsigned long long mix(unsigned long long h, const char *key, double v)
{
    const unsigned char *b = (const unsigned char *)key;
    for (size_t i = 0; b[i]; i++)
        h = (h ^ b[i]) * 1099511628211ULL;
    h = (h ^ '=') * 1099511628211ULL;
    unsigned char bits[sizeof v];
    memcpy(bits, &v, sizeof v);
    for (size_t i = 0; i < sizeof v; i++)
        h = (h ^ bits[i]) * 1099511628211ULL;
    return h;
}

/* a whole integer of the key's dotted parts, written as one: no sign but a leading '-', no
   leading zero ("01", "+1" would be other keys for the same entry) */
static int part_int(const char *s, long lo, long hi, long *out)
{
    char *end;
    const char *d = s[0] == '-' ? s + 1 : s;
    if (!(d[0] >= '1' && d[0] <= '9') && strcmp(d, "0"))
        return 0;
    errno = 0;
    const long v = strtol(s, &end, 10);
    if (end == s || *end || errno || v < lo || v > hi || !strcmp(s, "-0"))
        return 0;
    *out = v;
    return 1;
}

int trike_key_split(const char *key, char *buf, size_t size, char **part, int max)
{
    if (strlen(key) >= size)
        return -1;
    memcpy(buf, key, strlen(key) + 1);
    int np = 0;
    for (char *s = buf;;) {
        char *dot = strchr(s, '.');
        if (dot)
            *dot = '\0';
        if (!*s || np == max) /* an empty part ("a..b", "a.") or too many */
            return -1;
        part[np++] = s;
        if (!dot)
            return np;
        s = dot + 1;
    }
}

/* the entry a generic model's key names: matrix slot, power, row, column (0-based) */
static int entry_of(const trike_model *md, const char *key, int *slot, int *power, int *r, int *c, trike_diag *diag)
{
    char buf[128], *part[5];
    const int np = trike_key_split(key, buf, sizeof buf, part, 5);
    int k = -1;
    for (int i = 0; np >= 1 && i < md->nmat; i++)
        if (md->matname[i] && !strcmp(part[0], md->matname[i]))
            k = i;
    if (np < 0)
        return fail(diag, md, TRIKE_EMODEL, "parameter '%.100s': the model has no such key", key);
    if (k < 0 || np < 3 || np > 4)
        return fail(diag, md, TRIKE_EMODEL,
                    "parameter '%.100s': a generic model's parameters are its matrix entries (M.1.2; a speed "
                    "term's K.2.1.2) and speed",
                    key);
    const trike_spmat *x = &md->mat[k];
    long p = 0, i, j;
    if (np == 4 && !part_int(part[1], TRIKE_SPMAT_PMIN, TRIKE_SPMAT_PMAX, &p))
        return fail(diag, md, TRIKE_EMODEL, "parameter '%.100s': the power of u must be an integer in -2..2", key);
    if (!part_int(part[np - 2], 1, x->rows, &i) || !part_int(part[np - 1], 1, x->cols, &j))
        return fail(diag, md, TRIKE_EMODEL, "parameter '%.100s': no such entry (row and column count from 1)", key);
    if (!md->present[k])
        return fail(diag, md, TRIKE_EMODEL, "parameter '%.100s': the matrix is not given in the file (its default is "
                    "fixed)", key);
    if (!x->term[p - TRIKE_SPMAT_PMIN].data)
        return fail(diag, md, TRIKE_EMODEL, "parameter '%.100s': the matrix has no such power of u", key);
    if (np == 3) /* M.i.j: a constant matrix's entry, as the file's --set reaches it */
        for (int q = TRIKE_SPMAT_PMIN; q <= TRIKE_SPMAT_PMAX; q++)
            if (q != 0 && x->term[q - TRIKE_SPMAT_PMIN].data)
                return fail(diag, md, TRIKE_EMODEL,
                            "parameter '%.100s': the matrix depends on speed; name the power (K.2.1.2 is the u^2 "
                            "term's row 1, column 2)",
                            key);
    *slot = k;
    *power = (int)p;
    *r = (int)i - 1;
    *c = (int)j - 1;
    return TRIKE_OK;
}

int trike_model_param_get(const trike_model *model, const char *key, double *value, trike_diag *diag)
{
    *value = NAN;
    if (diag)
        memset(diag, 0, sizeof *diag);
    if (!key || !key[0])
        return fail(diag, model, TRIKE_EINVAL, "%s", "a parameter needs a key");
    if (model->param_ops)
        return model->param_ops->get(model, key, value, diag);
    if (!strcmp(key, "speed")) {
        if (!model->has_speed)
            return fail(diag, model, TRIKE_EMODEL, "parameter '%s': the model gives no speed", key);
        *value = model->speed;
        return TRIKE_OK;
    }
    int k, p, i, j;
    int rc = entry_of(model, key, &k, &p, &i, &j, diag);
    if (rc == TRIKE_OK)
        *value = TRIKE_MAT_AT(model->mat[k].term[p - TRIKE_SPMAT_PMIN], i, j);
    return rc;
}

/* a deep copy of a generic model (names, matrices; generic kinds have no kind data) */
static int copy_generic(const trike_model *src, trike_model **out)
{
    trike_model *md = trike_model_new(src->kind, src->source);
    if (!md)
        return TRIKE_ENOMEM;
    /* the scalars and fixed arrays; the owned pointers are filled below */
    *md = *src;
    memset(md->mat, 0, sizeof md->mat);
    md->states = md->inputs = md->outputs = md->coords = md->labels = (trike_names){0};
    md->kind_data = NULL;
    int rc = TRIKE_OK;
    for (int k = 0; rc == TRIKE_OK && k < TRIKE_MODEL_MAXMAT; k++) {
        md->mat[k].rows = src->mat[k].rows;
        md->mat[k].cols = src->mat[k].cols;
        for (int p = TRIKE_SPMAT_PMIN; rc == TRIKE_OK && p <= TRIKE_SPMAT_PMAX; p++) {
            const trike_mat *t = &src->mat[k].term[p - TRIKE_SPMAT_PMIN];
            trike_mat *d;
            if (t->data && (rc = trike_spmat_term(&md->mat[k], p, &d)) == TRIKE_OK)
                rc = trike_mat_copy(t, d);
        }
    }
    const trike_names *from[5] = {&src->states, &src->inputs, &src->outputs, &src->coords, &src->labels};
    trike_names *to[5] = {&md->states, &md->inputs, &md->outputs, &md->coords, &md->labels};
    for (int q = 0; rc == TRIKE_OK && q < 5; q++)
        if (from[q]->count)
            rc = trike_names_copy(from[q], to[q]);
    if (rc != TRIKE_OK) {
        trike_model_free(md);
        return rc;
    }
    *out = md;
    return TRIKE_OK;
}

static int with_generic(const trike_model *model, const char *key, double value, trike_model **out,
                        trike_diag *diag)
{
    int k = 0, p = 0, i = 0, j = 0, rc = TRIKE_OK;
    const int speed = !strcmp(key, "speed");
    if (speed && !(value >= 0.0 && value <= 1e6))
        return fail(diag, model, TRIKE_EMODEL, "parameter '%s': speed must be from 0 to 1e6 m/s", key);
    if (speed && value == 0.0 && trike_model_needs_speed(model))
        return fail(diag, model, TRIKE_EMODEL, "parameter '%s': speed must be > 0: the model has negative powers "
                    "of speed", key);
    if (!speed && (rc = entry_of(model, key, &k, &p, &i, &j, diag)) != TRIKE_OK)
        return rc;
    trike_model *md;
    if ((rc = copy_generic(model, &md)) != TRIKE_OK)
        return rc;
    if (speed)
        trike_model_set_speed(md, value);
    else
        TRIKE_MAT_AT(md->mat[k].term[p - TRIKE_SPMAT_PMIN], i, j) = value;
    *out = md;
    return TRIKE_OK;
}

int trike_model_with_param(const trike_model *model, const char *key, double value, trike_model **out,
                           trike_diag *diag)
{
    *out = NULL;
    if (diag)
        memset(diag, 0, sizeof *diag);
    if (!key || !key[0])
        return fail(diag, model, TRIKE_EINVAL, "%s", "a parameter needs a key");
    if (!isfinite(value))
        return fail(diag, model, TRIKE_EDOMAIN, "parameter '%.100s': the value must be finite", key);
    int rc = model->param_ops ? model->param_ops->with(model, key, value, out, diag)
                              : with_generic(model, key, value, out, diag);
    if (rc != TRIKE_OK) {
        if (diag)
            snprintf(diag->file, sizeof diag->file, "%s", model->source);
        return rc;
    }
    trike_model *md = *out;
    snprintf(md->source, sizeof md->source, "%s", model->source);
    md->hash = mix(model->hash, key, value);
    for (int w = 0; w < md->nwarn; w++) { /* a rebuilt model's warnings have no place in a file */
        snprintf(md->warn[w].file, sizeof md->warn[w].file, "%s", model->source);
        md->warn[w].line = md->warn[w].column = 0;
    }
    return TRIKE_OK;
}
