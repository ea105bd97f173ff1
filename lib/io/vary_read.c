/* Reading a parameter study's JSON (trike_io_write_vary's) back, for trike merge: every number
 * is a shortest round-trip decimal, so the study read equals the one written, bit for bit.
 * Errors name the file's line and column. */
#include <complex.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "io/yaml.h"
#include "trike/io.h"
#include "trike/vary.h"

/* a number, or null (NaN) */
static int num_null(trike_yaml *y, struct fy_node *n, const char *what, double *out)
{
    if (n && fy_node_get_type(n) == FYNT_SCALAR) {
        size_t len;
        const char *s = fy_node_get_scalar(n, &len);
        if (len == 4 && !memcmp(s, "null", 4)) {
            *out = NAN;
            return TRIKE_OK;
        }
    }
    if (!n)
        return trike_yaml_fail(y, y->root, TRIKE_EMODEL, "missing %s", what);
    return trike_yaml_number(y, n, what, out);
}

static int whole(trike_yaml *y, struct fy_node *n, const char *what, double lo, double hi, long *out)
{
    double v = 0;
    int rc = n ? trike_yaml_number(y, n, what, &v) : trike_yaml_fail(y, y->root, TRIKE_EMODEL, "missing %s", what);
    if (rc == TRIKE_OK && !(v >= lo && v <= hi && v == floor(v)))
        rc = trike_yaml_fail(y, n, TRIKE_EMODEL, "%s must be a whole number from %g to %g", what, lo, hi);
    *out = (long)v;
    return rc;
}

static int flag(trike_yaml *y, struct fy_node *n, const char *what, int *out)
{
    char buf[8];
    int rc = n ? trike_yaml_string(y, n, what, buf, sizeof buf) : trike_yaml_fail(y, y->root, TRIKE_EMODEL, "missing %s", what);
    if (rc == TRIKE_OK && strcmp(buf, "true") && strcmp(buf, "false"))
        rc = trike_yaml_fail(y, n, TRIKE_EMODEL, "%s must be true or false", what);
    *out = rc == TRIKE_OK && !strcmp(buf, "true");
    return rc;
}

static struct fy_node *seq(trike_yaml *y, struct fy_node *map, const char *key, int *rc)
{
    struct fy_node *n = *rc == TRIKE_OK ? trike_yaml_get(map, key, NULL) : NULL;
    if (*rc == TRIKE_OK && (!n || fy_node_get_type(n) != FYNT_SEQUENCE))
        *rc = trike_yaml_fail(y, n ? n : map, TRIKE_EMODEL, "%s must be a list", key);
    return *rc == TRIKE_OK ? n : NULL;
}

static int read_axes(trike_yaml *y, trike_vary *v)
{
    int rc = TRIKE_OK;
    struct fy_node *ax = seq(y, y->root, "axes", &rc);
    const int na = ax ? fy_node_sequence_item_count(ax) : 0;
    if (rc == TRIKE_OK && (na < 1 || na > TRIKE_VARY_MAX_AXES))
        rc = trike_yaml_fail(y, ax, TRIKE_EMODEL, "a study has 1 to %d axes", TRIKE_VARY_MAX_AXES);
    for (int k = 0; rc == TRIKE_OK && k < na; k++) {
        struct fy_node *a = fy_node_sequence_get_by_index(ax, k);
        trike_vary_axis *x = &v->axis[k];
        char dist[16];
        rc = trike_yaml_string(y, trike_yaml_get(a, "key", NULL), "key", x->key, sizeof x->key);
        if (rc == TRIKE_OK) rc = trike_yaml_string(y, trike_yaml_get(a, "distribution", NULL), "distribution", dist, sizeof dist);
        if (rc != TRIKE_OK)
            break;
        x->dist = !strcmp(dist, "normal") ? TRIKE_VARY_NORMAL : !strcmp(dist, "uniform") ? TRIKE_VARY_UNIFORM : TRIKE_VARY_GRID;
        const char *ka = x->dist == TRIKE_VARY_NORMAL ? "mean" : x->dist == TRIKE_VARY_UNIFORM ? "lo" : "first";
        const char *kb = x->dist == TRIKE_VARY_NORMAL ? "sd" : x->dist == TRIKE_VARY_UNIFORM ? "hi" : "last";
        rc = trike_yaml_number(y, trike_yaml_get(a, ka, NULL), ka, &x->a);
        if (rc == TRIKE_OK) rc = trike_yaml_number(y, trike_yaml_get(a, kb, NULL), kb, &x->b);
        struct fy_node *vals = x->dist == TRIKE_VARY_GRID ? seq(y, a, "values", &rc) : NULL;
        x->n = vals ? fy_node_sequence_item_count(vals) : 0;
    }
    v->naxes = na;
    return rc;
}

static int read_crit(trike_yaml *y, struct fy_node *cs, trike_vary_point *pt)
{
    pt->ncrit = fy_node_sequence_item_count(cs);
    pt->crit = calloc((size_t)pt->ncrit + 1, sizeof *pt->crit);
    if (!pt->crit)
        return TRIKE_ENOMEM;
    int rc = TRIKE_OK;
    for (int c = 0; rc == TRIKE_OK && c < pt->ncrit; c++) {
        struct fy_node *n = fy_node_sequence_get_by_index(cs, c), *ev = trike_yaml_get(n, "eigenvalue", NULL);
        trike_critical *cr = &pt->crit[c];
        long b;
        char kind[32];
        double re = 0, im = 0;
        rc = whole(y, trike_yaml_get(n, "branch", NULL), "branch", 0, 1e6, &b);
        cr->branch = (int)b;
        if (rc == TRIKE_OK) rc = trike_yaml_string(y, trike_yaml_get(n, "label", NULL), "label", cr->label, sizeof cr->label);
        if (rc == TRIKE_OK) rc = trike_yaml_string(y, trike_yaml_get(n, "kind", NULL), "kind", kind, sizeof kind);
        if (rc == TRIKE_OK) rc = trike_yaml_number(y, trike_yaml_get(n, "speed", NULL), "speed", &cr->speed);
        if (rc == TRIKE_OK && (!ev || fy_node_get_type(ev) != FYNT_SEQUENCE || fy_node_sequence_item_count(ev) != 2))
            rc = trike_yaml_fail(y, ev ? ev : n, TRIKE_EMODEL, "eigenvalue must be [re, im]");
        if (rc == TRIKE_OK) rc = trike_yaml_number(y, fy_node_sequence_get_by_index(ev, 0), "eigenvalue", &re);
        if (rc == TRIKE_OK) rc = trike_yaml_number(y, fy_node_sequence_get_by_index(ev, 1), "eigenvalue", &im);
        cr->eigenvalue = re + I * im;
        int found = 0;
        for (int q = 0; rc == TRIKE_OK && q < 4; q++)
            if (!strcmp(kind, trike_critical_kind_name((trike_critical_kind)q))) {
                cr->kind = (trike_critical_kind)q;
                found = 1;
            }
        if (rc == TRIKE_OK && !found)
            rc = trike_yaml_fail(y, n, TRIKE_EMODEL, "unknown kind '%s'", kind);
    }
    return rc;
}

static int read_point(trike_yaml *y, const trike_vary *v, struct fy_node *n, trike_vary_point *pt)
{
    int rc = whole(y, trike_yaml_get(n, "index", NULL), "index", 0, v->total - 1, &pt->index);
    struct fy_node *vals = seq(y, n, "values", &rc);
    if (rc == TRIKE_OK && fy_node_sequence_item_count(vals) != v->naxes)
        rc = trike_yaml_fail(y, vals, TRIKE_EMODEL, "a point has a value per axis (%d)", v->naxes);
    for (int k = 0; rc == TRIKE_OK && k < v->naxes; k++)
        rc = trike_yaml_number(y, fy_node_sequence_get_by_index(vals, k), "value", &pt->value[k]);
    if (rc == TRIKE_OK) rc = num_null(y, trike_yaml_get(n, "onset", NULL), "onset", &pt->onset);
    pt->least_zeta = NAN;
    if (rc == TRIKE_OK && v->nsamples) {
        rc = flag(y, trike_yaml_get(n, "unstable_any", NULL), "unstable_any", &pt->unstable_any);
        if (rc == TRIKE_OK) rc = flag(y, trike_yaml_get(n, "unstable_wobble", NULL), "unstable_wobble", &pt->unstable_wobble);
        if (rc == TRIKE_OK) rc = num_null(y, trike_yaml_get(n, "least_damping", NULL), "least_damping", &pt->least_zeta);
    }
    struct fy_node *un = seq(y, n, "unstable", &rc);
    pt->nunstable = un ? fy_node_sequence_item_count(un) : 0;
    pt->unstable = rc == TRIKE_OK ? malloc(((size_t)pt->nunstable + 1) * sizeof *pt->unstable) : NULL;
    if (rc == TRIKE_OK && !pt->unstable)
        rc = TRIKE_ENOMEM;
    for (int q = 0; rc == TRIKE_OK && q < pt->nunstable; q++) {
        struct fy_node *iv = fy_node_sequence_get_by_index(un, q);
        if (fy_node_get_type(iv) != FYNT_SEQUENCE || fy_node_sequence_item_count(iv) != 2)
            rc = trike_yaml_fail(y, iv, TRIKE_EMODEL, "an unstable interval is [from, to]");
        for (int e = 0; rc == TRIKE_OK && e < 2; e++)
            rc = trike_yaml_number(y, fy_node_sequence_get_by_index(iv, e), "unstable", &pt->unstable[q][e]);
    }
    struct fy_node *cs = seq(y, n, "critical_speeds", &rc);
    return rc == TRIKE_OK ? read_crit(y, cs, pt) : rc;
}

static int read_prov(trike_yaml *y, struct fy_node *pn, trike_vary_provenance *p)
{
    char hash[32];
    long count = 0, k = 0, nn = 0;
    struct fy_node *g = trike_yaml_get(pn, "grid", NULL), *sh = trike_yaml_get(pn, "shard", NULL);
    int rc = trike_yaml_string(y, trike_yaml_get(pn, "trike", NULL), "trike", p->version, sizeof p->version);
    if (rc == TRIKE_OK) rc = trike_yaml_string(y, trike_yaml_get(pn, "model", NULL), "model", p->model, sizeof p->model);
    if (rc == TRIKE_OK) rc = trike_yaml_string(y, trike_yaml_get(pn, "model_hash", NULL), "model_hash", hash, sizeof hash);
    if (rc == TRIKE_OK && sscanf(hash, "%16llx", &p->model_hash) != 1)
        rc = trike_yaml_fail(y, pn, TRIKE_EMODEL, "model_hash must be hexadecimal");
    if (rc == TRIKE_OK) rc = trike_yaml_string(y, trike_yaml_get(pn, "set", NULL), "set", p->set, sizeof p->set);
    if (rc == TRIKE_OK) rc = whole(y, trike_yaml_get(g, "count", NULL), "grid count", 0, 1e7, &count);
    if (rc == TRIKE_OK) rc = trike_yaml_string(y, trike_yaml_get(g, "hash", NULL), "grid hash", hash, sizeof hash);
    if (rc == TRIKE_OK && sscanf(hash, "%16llx", &p->grid_hash) != 1)
        rc = trike_yaml_fail(y, g, TRIKE_EMODEL, "the grid's hash must be hexadecimal");
    if (rc == TRIKE_OK && sh) {
        if (fy_node_get_type(sh) != FYNT_SEQUENCE || fy_node_sequence_item_count(sh) != 2)
            rc = trike_yaml_fail(y, sh, TRIKE_EMODEL, "shard must be [K, N]");
        if (rc == TRIKE_OK) rc = whole(y, fy_node_sequence_get_by_index(sh, 1), "shard N", 1, 1e6, &nn);
        if (rc == TRIKE_OK) rc = whole(y, fy_node_sequence_get_by_index(sh, 0), "shard K", 1, (double)nn, &k);
    }
    p->present = rc == TRIKE_OK;
    p->grid_count = (int)count;
    p->shard = (int)k;
    p->nshard = (int)nn;
    return rc;
}

int trike_io_read_vary(const char *path, trike_vary *out, trike_diag *diag)
{
    memset(out, 0, sizeof *out);
    trike_yaml y;
    int rc = trike_yaml_open(&y, path, NULL, 0, diag);
    if (rc != TRIKE_OK)
        return rc;
    char study[16] = "";
    struct fy_node *st = trike_yaml_get(y.root, "study", NULL);
    rc = st ? trike_yaml_string(&y, st, "study", study, sizeof study)
            : trike_yaml_fail(&y, y.root, TRIKE_EMODEL, "not a trike study (JSON of sweep --vary or --sample)");
    if (rc == TRIKE_OK && strcmp(study, "map") && strcmp(study, "sample"))
        rc = trike_yaml_fail(&y, st, TRIKE_EMODEL, "study must be map or sample");
    if (rc == TRIKE_OK) rc = read_axes(&y, out);
    const int sample = !strcmp(study, "sample");
    long seed = 0;
    if (rc == TRIKE_OK && sample) rc = whole(&y, trike_yaml_get(y.root, "seed", NULL), "seed", 0, 9007199254740992.0, &seed);
    out->seed = (unsigned long long)seed;
    if (rc == TRIKE_OK) rc = whole(&y, trike_yaml_get(y.root, "count", NULL), "count", 1, TRIKE_VARY_MAX_POINTS, &out->total);
    out->nsamples = sample ? out->total : 0;
    struct fy_node *sp = seq(&y, y.root, "speeds", &rc);
    if (rc == TRIKE_OK && fy_node_sequence_item_count(sp) != 2)
        rc = trike_yaml_fail(&y, sp, TRIKE_EMODEL, "speeds must be [min, max]");
    if (rc == TRIKE_OK) rc = num_null(&y, fy_node_sequence_get_by_index(sp, 0), "speeds", &out->umin);
    if (rc == TRIKE_OK) rc = num_null(&y, fy_node_sequence_get_by_index(sp, 1), "speeds", &out->umax);
    struct fy_node *pts = seq(&y, y.root, sample ? "samples" : "points", &rc);
    const int np = pts ? fy_node_sequence_item_count(pts) : 0;
    if (rc == TRIKE_OK && (np < 1 || np > out->total))
        rc = trike_yaml_fail(&y, pts, TRIKE_EMODEL, "a study has 1 to count (%ld) points", out->total);
    out->pt = rc == TRIKE_OK ? calloc((size_t)np, sizeof *out->pt) : NULL;
    if (rc == TRIKE_OK && !out->pt)
        rc = TRIKE_ENOMEM;
    if (rc == TRIKE_OK)
        out->npts = np;
    for (int i = 0; rc == TRIKE_OK && i < np; i++)
        rc = read_point(&y, out, fy_node_sequence_get_by_index(pts, i), &out->pt[i]);
    out->first = out->npts ? out->pt[0].index : 0;
    struct fy_node *pn = rc == TRIKE_OK ? trike_yaml_get(y.root, "provenance", NULL) : NULL;
    if (pn) rc = read_prov(&y, pn, &out->prov);
    trike_yaml_close(&y);
    if (rc != TRIKE_OK)
        trike_vary_free(out);
    return rc;
}
