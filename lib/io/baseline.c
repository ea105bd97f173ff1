/* Baseline files of trike check: read, written new, and updated in place (io/baseline.h). */
#include <libgen.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "io/baseline.h"
#include "io/json.h"
#include "trike/sweep.h"

const char *const trike_bl_qname[TRIKE_BL_NQ] = {"frequency", "damping", "speed", "gm_db", "pm_deg"};
const trike_bl_tol trike_bl_qdefault[TRIKE_BL_NQ] = {{0.0, 0.01, 0}, {0.01, 0.0, 0}, {0.0, 0.01, 0}, {0.5, 0.0, 0},
                                                     {2.0, 0.0, 0}};

/* ---- reading ------------------------------------------------------------------------------- */

static int read_tol(trike_yaml *y, struct fy_node *n, const char *what, trike_bl_tol *t)
{
    if (!n)
        return TRIKE_OK;
    static const char *const keys[] = {"abs", "rel", NULL};
    int rc = trike_yaml_check_keys(y, n, keys, what);
    struct fy_node *a = trike_yaml_get(n, "abs", NULL), *r = trike_yaml_get(n, "rel", NULL);
    t->abs = t->rel = 0.0;
    if (rc == TRIKE_OK && a) rc = trike_yaml_number(y, a, "abs", &t->abs);
    if (rc == TRIKE_OK && r) rc = trike_yaml_number(y, r, "rel", &t->rel);
    if (rc == TRIKE_OK && (t->abs < 0 || t->rel < 0 || (!a && !r)))
        rc = trike_yaml_fail(y, n, TRIKE_EMODEL, "%s: give abs and/or rel, both >= 0", what);
    t->given = 1;
    return rc;
}

static int req_num(trike_yaml *y, struct fy_node *map, const char *key, const char *what, double *v)
{
    struct fy_node *n = trike_yaml_get(map, key, NULL);
    if (!n)
        return trike_yaml_fail(y, map, TRIKE_EMODEL, "%s: missing key '%s'", what, key);
    return trike_yaml_number(y, n, key, v);
}

/* a speed: a number from 0 to 1e6 m/s, as the CLI's speeds (a negative one, or 1e308, whose
   square overflows the model's u^2 terms, is refused at its place) */
static int req_speed(trike_yaml *y, struct fy_node *map, const char *key, const char *what, double *v)
{
    int rc = req_num(y, map, key, what, v);
    if (rc == TRIKE_OK && !(*v >= 0.0 && *v <= 1e6))
        rc = trike_yaml_fail(y, trike_yaml_get(map, key, NULL), TRIKE_EMODEL, "%s: %s must be a speed from 0 to 1e6 m/s, got %g",
                             what, key, *v);
    return rc;
}

/* a margin's expected value: a number, or none (no crossing) */
static int req_margin(trike_yaml *y, struct fy_node *map, const char *key, const char *what, double *v)
{
    struct fy_node *n = trike_yaml_get(map, key, NULL);
    char buf[8];
    if (n && fy_node_is_scalar(n) && trike_yaml_string(y, n, key, buf, sizeof buf) == TRIKE_OK && !strcmp(buf, "none")) {
        *v = INFINITY;
        return TRIKE_OK;
    }
    return req_num(y, map, key, what, v);
}

static int req_str(trike_yaml *y, struct fy_node *map, const char *key, const char *what, char *buf, size_t size)
{
    struct fy_node *n = trike_yaml_get(map, key, NULL);
    if (!n)
        return trike_yaml_fail(y, map, TRIKE_EMODEL, "%s: missing key '%s'", what, key);
    return trike_yaml_string(y, n, key, buf, size);
}

int trike_baseline_add_set(trike_baseline *b, const char *key, const char *value)
{
    if (b->nset == b->capset) {
        size_t cap = b->capset ? 2 * b->capset : 8;
        trike_override *n = realloc(b->set, cap * sizeof *n);
        if (!n)
            return TRIKE_ENOMEM;
        b->set = n;
        b->capset = cap;
    }
    char *k = strdup(key), *v = strdup(value);
    if (!k || !v) {
        free(k);
        free(v);
        return TRIKE_ENOMEM;
    }
    b->set[b->nset++] = (trike_override){k, v};
    return TRIKE_OK;
}

/* shape: {coordinate: [magnitude, phase in degrees], ...} */
static int read_shape(trike_yaml *y, struct fy_node *n, trike_bl_shape *s)
{
    s->n = 0;
    if (!n)
        return TRIKE_OK;
    if (fy_node_get_type(n) != FYNT_MAPPING)
        return trike_yaml_fail(y, n, TRIKE_EMODEL, "shape maps coordinates to [magnitude, phase_deg]");
    if (fy_node_mapping_item_count(n) > TRIKE_BL_SHAPE_MAX)
        return trike_yaml_fail(y, n, TRIKE_EMODEL, "shape: at most %d coordinates", TRIKE_BL_SHAPE_MAX);
    void *it = NULL;
    struct fy_node_pair *p;
    int rc = TRIKE_OK;
    while (rc == TRIKE_OK && (p = fy_node_mapping_iterate(n, &it))) {
        struct fy_node *v = fy_node_pair_value(p);
        rc = trike_yaml_string(y, fy_node_pair_key(p), "shape coordinate", s->coord[s->n], sizeof s->coord[0]);
        if (rc == TRIKE_OK && (!v || fy_node_get_type(v) != FYNT_SEQUENCE || fy_node_sequence_item_count(v) != 2))
            rc = trike_yaml_fail(y, v ? v : fy_node_pair_key(p), TRIKE_EMODEL,
                                 "shape: %s must be [magnitude, phase_deg]", s->coord[s->n]);
        if (rc == TRIKE_OK) rc = trike_yaml_number(y, fy_node_sequence_get_by_index(v, 0), "magnitude", &s->mag[s->n]);
        if (rc == TRIKE_OK) rc = trike_yaml_number(y, fy_node_sequence_get_by_index(v, 1), "phase", &s->phase[s->n]);
        if (rc == TRIKE_OK && s->mag[s->n] < 0)
            rc = trike_yaml_fail(y, fy_node_sequence_get_by_index(v, 0), TRIKE_EMODEL, "shape: a magnitude is >= 0");
        for (int q = 0; rc == TRIKE_OK && q < s->n; q++)
            if (!strcmp(s->coord[q], s->coord[s->n]))
                rc = trike_yaml_fail(y, fy_node_pair_key(p), TRIKE_EMODEL, "shape: %s twice", s->coord[q]);
        s->n++;
    }
    return rc;
}

static int read_set(trike_yaml *y, trike_baseline *b)
{
    struct fy_node *set = trike_yaml_get(y->root, "set", NULL);
    if (!set)
        return TRIKE_OK;
    if (fy_node_get_type(set) != FYNT_MAPPING)
        return trike_yaml_fail(y, set, TRIKE_EMODEL, "set must map keys to values");
    void *it = NULL;
    struct fy_node_pair *p;
    int rc = TRIKE_OK;
    char k[128], v[1024];
    while (rc == TRIKE_OK && (p = fy_node_mapping_iterate(set, &it))) {
        rc = trike_yaml_string(y, fy_node_pair_key(p), "set key", k, sizeof k);
        if (rc == TRIKE_OK) rc = trike_yaml_string(y, fy_node_pair_value(p), "set value", v, sizeof v);
        if (rc == TRIKE_OK && trike_baseline_add_set(b, k, v) != TRIKE_OK)
            rc = trike_yaml_fail(y, NULL, TRIKE_ENOMEM, "out of memory");
    }
    return rc;
}

static int read_header(trike_yaml *y, trike_baseline *b, const char *path)
{
    static const char *const keys[] = {"format", "model", "set", "sweep", "report_new_modes", "tolerances",
                                       "modes", "critical_speeds", "margins", NULL};
    int rc = trike_yaml_check_keys(y, y->root, keys, "a baseline");
    char buf[64];
    struct fy_node *f = trike_yaml_get(y->root, "format", NULL);
    if (rc == TRIKE_OK && !f)
        rc = trike_yaml_fail(y, y->root, TRIKE_EMODEL, "missing key 'format' (a baseline starts with format: trike-check/1)");
    if (rc == TRIKE_OK) rc = trike_yaml_string(y, f, "format", buf, sizeof buf);
    if (rc == TRIKE_OK && strcmp(buf, "trike-check/1"))
        rc = trike_yaml_fail(y, f, TRIKE_EMODEL, "format is '%s'; a baseline is format: trike-check/1", buf);
    if (rc == TRIKE_OK) rc = req_str(y, y->root, "model", "baseline", b->model_ref, sizeof b->model_ref);
    if (rc == TRIKE_OK) {
        if (!strcmp(b->model_ref, "default") || b->model_ref[0] == '/') {
            snprintf(b->model, sizeof b->model, "%s", b->model_ref);
        } else {
            char tmp[1024];
            snprintf(tmp, sizeof tmp, "%s", path);
            snprintf(b->model, sizeof b->model, "%s/%s", dirname(tmp), b->model_ref);
        }
    }
    if (rc == TRIKE_OK) rc = read_set(y, b);
    struct fy_node *sw = rc == TRIKE_OK ? trike_yaml_get(y->root, "sweep", NULL) : NULL;
    if (sw) {
        static const char *const sk[] = {"from", "to", "points", NULL};
        double pts = 0.0;
        rc = trike_yaml_check_keys(y, sw, sk, "sweep");
        if (rc == TRIKE_OK) rc = req_speed(y, sw, "from", "sweep", &b->from);
        if (rc == TRIKE_OK) rc = req_speed(y, sw, "to", "sweep", &b->to);
        if (rc == TRIKE_OK) rc = req_num(y, sw, "points", "sweep", &pts);
        if (rc == TRIKE_OK && !(b->to > b->from && pts >= 2 && pts <= 1e6 && pts == floor(pts)))
            rc = trike_yaml_fail(y, sw, TRIKE_EMODEL, "sweep: need from < to and an integer points >= 2");
        b->points = (int)pts;
        b->has_sweep = 1;
    }
    b->report_new = 1;
    struct fy_node *rn = rc == TRIKE_OK ? trike_yaml_get(y->root, "report_new_modes", NULL) : NULL;
    if (rn) {
        rc = trike_yaml_string(y, rn, "report_new_modes", buf, sizeof buf);
        if (rc == TRIKE_OK && strcmp(buf, "true") && strcmp(buf, "false"))
            rc = trike_yaml_fail(y, rn, TRIKE_EMODEL, "report_new_modes must be true or false");
        b->report_new = !strcmp(buf, "true");
    }
    for (int q = 0; q < TRIKE_BL_NQ; q++)
        b->def[q] = trike_bl_qdefault[q];
    struct fy_node *tl = rc == TRIKE_OK ? trike_yaml_get(y->root, "tolerances", NULL) : NULL;
    if (tl) {
        static const char *const tk[] = {"frequency", "damping", "speed", "gm_db", "pm_deg", NULL};
        rc = trike_yaml_check_keys(y, tl, tk, "tolerances");
        for (int q = 0; rc == TRIKE_OK && q < TRIKE_BL_NQ; q++)
            rc = read_tol(y, trike_yaml_get(tl, trike_bl_qname[q], NULL), trike_bl_qname[q], &b->def[q]);
    }
    return rc;
}

/* a row's own tolerances, tolerance: {keys[0]: {abs, rel}, keys[1]: ...}, over the defaults */
static int read_row_tols(trike_yaml *y, struct fy_node *row, const char *const *keys, trike_bl_tol *t0, trike_bl_tol *t1)
{
    struct fy_node *t = trike_yaml_get(row, "tolerance", NULL);
    if (!t)
        return TRIKE_OK;
    int rc = trike_yaml_check_keys(y, t, keys, "tolerance");
    if (rc == TRIKE_OK) rc = read_tol(y, trike_yaml_get(t, keys[0], NULL), keys[0], t0);
    if (rc == TRIKE_OK) rc = read_tol(y, trike_yaml_get(t, keys[1], NULL), keys[1], t1);
    return rc;
}

static int read_rows(trike_yaml *y, trike_baseline *b)
{
    struct fy_node *ms = trike_yaml_get(y->root, "modes", NULL), *cs = trike_yaml_get(y->root, "critical_speeds", NULL),
                   *gs = trike_yaml_get(y->root, "margins", NULL);
    if ((ms && fy_node_get_type(ms) != FYNT_SEQUENCE) || (cs && fy_node_get_type(cs) != FYNT_SEQUENCE) ||
        (gs && fy_node_get_type(gs) != FYNT_SEQUENCE))
        return trike_yaml_fail(y, ms ? ms : cs ? cs : gs, TRIKE_EMODEL, "modes, critical_speeds and margins are lists");
    if (cs && !b->has_sweep)
        return trike_yaml_fail(y, cs, TRIKE_EMODEL, "critical_speeds need a sweep: {from, to, points}");
    int nm = ms ? fy_node_sequence_item_count(ms) : 0, nc = cs ? fy_node_sequence_item_count(cs) : 0,
        ng = gs ? fy_node_sequence_item_count(gs) : 0;
    b->m = calloc((size_t)nm + 1, sizeof *b->m);
    b->c = calloc((size_t)nc + 1, sizeof *b->c);
    b->g = calloc((size_t)ng + 1, sizeof *b->g);
    if (!b->m || !b->c || !b->g)
        return trike_yaml_fail(y, NULL, TRIKE_ENOMEM, "out of memory");
    static const char *const mk[] = {"speed", "label", "frequency_hz", "damping", "tolerance", "shape", NULL};
    static const char *const ck[] = {"label", "kind", "speed", "tolerance", NULL};
    static const char *const gk[] = {"input", "output", "speed", "gm_db", "pm_deg", "tolerance", NULL};
    static const char *const mtk[] = {"frequency", "damping", NULL};
    static const char *const gtk[] = {"gm_db", "pm_deg", NULL};
    int rc = TRIKE_OK;
    void *it = NULL;
    for (int i = 0; rc == TRIKE_OK && i < nm; i++) {
        struct fy_node *e = fy_node_sequence_iterate(ms, &it);
        trike_bl_mode *m = &b->m[b->nm++];
        char w[32];
        snprintf(w, sizeof w, "modes[%d]", i + 1);
        m->node = e;
        rc = trike_yaml_check_keys(y, e, mk, w);
        if (rc == TRIKE_OK) rc = req_speed(y, e, "speed", w, &m->speed);
        if (rc == TRIKE_OK) rc = req_str(y, e, "label", w, m->label, sizeof m->label);
        if (rc == TRIKE_OK) rc = req_num(y, e, "frequency_hz", w, &m->f);
        if (rc == TRIKE_OK && !(m->f >= 0 && m->f <= 1e300))
            rc = trike_yaml_fail(y, trike_yaml_get(e, "frequency_hz", NULL), TRIKE_EMODEL,
                                 "%s: frequency_hz must be from 0 to 1e300, got %g", w, m->f);
        if (rc == TRIKE_OK) rc = req_num(y, e, "damping", w, &m->z);
        if (rc == TRIKE_OK) rc = read_shape(y, trike_yaml_get(e, "shape", NULL), &m->shape);
        m->tf = b->def[TRIKE_BL_FREQ];
        m->tz = b->def[TRIKE_BL_DAMP];
        m->tf.given = m->tz.given = 0;
        if (rc == TRIKE_OK) rc = read_row_tols(y, e, mtk, &m->tf, &m->tz);
    }
    it = NULL;
    for (int i = 0; rc == TRIKE_OK && i < nc; i++) {
        struct fy_node *e = fy_node_sequence_iterate(cs, &it);
        trike_bl_crit *c = &b->c[b->nc++];
        char w[40];
        snprintf(w, sizeof w, "critical_speeds[%d]", i + 1);
        c->node = e;
        rc = trike_yaml_check_keys(y, e, ck, w);
        if (rc == TRIKE_OK) rc = req_str(y, e, "label", w, c->label, sizeof c->label);
        if (rc == TRIKE_OK) rc = req_str(y, e, "kind", w, c->kind, sizeof c->kind);
        if (rc == TRIKE_OK) rc = req_speed(y, e, "speed", w, &c->speed);
        c->ts = b->def[TRIKE_BL_SPEED];
        c->ts.given = 0;
        if (rc == TRIKE_OK) rc = read_tol(y, trike_yaml_get(e, "tolerance", NULL), "tolerance", &c->ts);
        int known = 0;
        for (int q = 0; q < 4; q++)
            known |= !strcmp(c->kind, trike_critical_kind_name((trike_critical_kind)q));
        if (rc == TRIKE_OK && !known)
            rc = trike_yaml_fail(y, trike_yaml_get(e, "kind", NULL), TRIKE_EMODEL,
                                 "%s: kind '%s' (destabilising, stabilising, real to complex, complex to real)", w, c->kind);
    }
    it = NULL;
    for (int i = 0; rc == TRIKE_OK && i < ng; i++) {
        struct fy_node *e = fy_node_sequence_iterate(gs, &it);
        trike_bl_margin *g = &b->g[b->ng++];
        char w[32];
        snprintf(w, sizeof w, "margins[%d]", i + 1);
        g->node = e;
        rc = trike_yaml_check_keys(y, e, gk, w);
        if (rc == TRIKE_OK) rc = req_str(y, e, "input", w, g->input, sizeof g->input);
        if (rc == TRIKE_OK) rc = req_str(y, e, "output", w, g->output, sizeof g->output);
        if (rc == TRIKE_OK) rc = req_speed(y, e, "speed", w, &g->speed);
        g->has_gm = rc == TRIKE_OK && trike_yaml_get(e, "gm_db", NULL) != NULL;
        g->has_pm = rc == TRIKE_OK && trike_yaml_get(e, "pm_deg", NULL) != NULL;
        if (rc == TRIKE_OK && g->has_gm) rc = req_margin(y, e, "gm_db", w, &g->gm);
        if (rc == TRIKE_OK && g->has_pm) rc = req_margin(y, e, "pm_deg", w, &g->pm);
        g->tg = b->def[TRIKE_BL_GM];
        g->tp = b->def[TRIKE_BL_PM];
        g->tg.given = g->tp.given = 0;
        if (rc == TRIKE_OK) rc = read_row_tols(y, e, gtk, &g->tg, &g->tp);
    }
    return rc;
}

void trike_baseline_free(trike_baseline *b)
{
    if (!b)
        return;
    for (size_t i = 0; i < b->nset; i++) {
        free((char *)b->set[i].key);
        free((char *)b->set[i].value);
    }
    free(b->set);
    free(b->m);
    free(b->c);
    free(b->g);
    if (b->open)
        trike_yaml_close(&b->y);
    memset(b, 0, sizeof *b);
}

/* the file's text (text == NULL: read from path) into b */
static int read_from(const char *path, const char *text, size_t len, trike_baseline *b, trike_diag *diag)
{
    memset(b, 0, sizeof *b);
    int rc = trike_yaml_open(&b->y, path, text, len, diag);
    if (rc != TRIKE_OK)
        return rc;
    b->open = 1;
    rc = read_header(&b->y, b, path);
    if (rc == TRIKE_OK)
        rc = read_rows(&b->y, b);
    if (rc != TRIKE_OK)
        trike_baseline_free(b);
    return rc;
}

int trike_baseline_read(const char *path, trike_baseline *b, trike_diag *diag)
{
    return read_from(path, NULL, 0, b, diag);
}

/* ---- shapes -------------------------------------------------------------------------------- */

void trike_baseline_shape(const double complex *shape, const trike_names *coords, trike_bl_shape *out)
{
    memset(out, 0, sizeof *out);
    int taken[TRIKE_BL_SHAPE_MAX];
    while (out->n < TRIKE_BL_SHAPE_MAX) {
        int best = -1;
        double big = TRIKE_BL_SHAPE_FLOOR;
        for (int i = 0; i < coords->count; i++) {
            int used = 0;
            for (int q = 0; q < out->n; q++)
                used |= taken[q] == i;
            if (!used && cabs(shape[i]) >= big) {
                best = i;
                big = cabs(shape[i]);
            }
        }
        if (best < 0)
            break;
        char t[32];
        snprintf(t, sizeof t, "%.3g", big);
        double ph = round(carg(shape[best]) * (1800.0 / M_PI)) / 10.0;
        taken[out->n] = best;
        snprintf(out->coord[out->n], sizeof out->coord[0], "%s", coords->name[best]);
        out->mag[out->n] = strtod(t, NULL);
        out->phase[out->n] = ph == 0.0 ? 0.0 : ph; /* no -0 */
        out->n++;
    }
}

/* ---- text ---------------------------------------------------------------------------------- */

typedef struct sbuf {
    char *s;
    size_t len, cap;
    int failed;
} sbuf;

static void put(sbuf *b, const char *s, size_t n)
{
    if (b->failed)
        return;
    if (b->len + n + 1 > b->cap) {
        size_t cap = b->cap ? b->cap : 4096;
        while (cap < b->len + n + 1)
            cap *= 2;
        char *t = realloc(b->s, cap);
        if (!t) {
            b->failed = 1;
            return;
        }
        b->s = t;
        b->cap = cap;
    }
    memcpy(b->s + b->len, s, n);
    b->len += n;
    b->s[b->len] = '\0';
}

static void puts_(sbuf *b, const char *s) { put(b, s, strlen(s)); }

static void put_num(sbuf *b, double v)
{
    char t[40];
    put(b, t, trike_json_format_num(v, t));
}

static void put_quoted(sbuf *b, const char *s)
{
    size_t cap = 6 * strlen(s) + 3;
    char *t = malloc(cap);
    if (!t) {
        b->failed = 1;
        return;
    }
    put(b, t, trike_json_quote(s, t, cap));
    free(t);
}

/* a key: plain where YAML reads it back as that text, else quoted */
static void put_key(sbuf *b, const char *k)
{
    int plain = *k && !strchr("-?:,[]{}#&*!|>'\"%@`", *k);
    for (const char *p = k; *p && plain; p++)
        plain = (*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') || (*p >= '0' && *p <= '9') || strchr("_.-", *p);
    static const char *const special[] = {"true", "false", "null", "yes", "no", "on", "off", "y", "n", "~", NULL};
    for (int i = 0; plain && special[i]; i++)
        plain = strcasecmp(k, special[i]) != 0;
    if (plain)
        puts_(b, k);
    else
        put_quoted(b, k);
    puts_(b, ": ");
}

static void put_indent(sbuf *b, int n)
{
    for (int i = 0; i < n; i++)
        put(b, " ", 1);
}

static void put_margin(sbuf *b, double v)
{
    if (isfinite(v))
        put_num(b, v);
    else
        puts_(b, "\"none\"");
}

/* {coord: [magnitude, phase], ...} */
static void put_shape(sbuf *b, const trike_bl_shape *s)
{
    puts_(b, "{");
    for (int i = 0; i < s->n; i++) {
        if (i) puts_(b, ", ");
        put_key(b, s->coord[i]);
        puts_(b, "[");
        put_num(b, s->mag[i]);
        puts_(b, ", ");
        put_num(b, s->phase[i]);
        puts_(b, "]");
    }
    puts_(b, "}");
}

/* {key: "value", ...}: the overrides set[from..), the last of a repeated key, at its place */
static void put_set_flow(sbuf *b, const trike_override *set, size_t from, size_t n)
{
    puts_(b, "{");
    int first = 1;
    for (size_t i = from; i < n; i++) {
        int again = 0;
        for (size_t k = i + 1; k < n; k++)
            again |= !strcmp(set[i].key, set[k].key);
        if (again)
            continue;
        if (!first) puts_(b, ", ");
        first = 0;
        put_key(b, set[i].key);
        put_quoted(b, set[i].value);
    }
    puts_(b, "}");
}

/* a tolerance as a block mapping at indent: a zero tolerance (exact) is abs: 0, never {} */
static void put_tol(sbuf *b, int indent, const char *key, const trike_bl_tol *t)
{
    put_indent(b, indent);
    put_key(b, key);
    b->len--; /* the space after the colon: the mapping starts on the next line */
    puts_(b, "\n");
    if (t->abs > 0 || !(t->rel > 0)) {
        put_indent(b, indent + 2);
        puts_(b, "abs: ");
        put_num(b, t->abs);
        puts_(b, "\n");
    }
    if (t->rel > 0) {
        put_indent(b, indent + 2);
        puts_(b, "rel: ");
        put_num(b, t->rel);
        puts_(b, "\n");
    }
}

static void line_str(sbuf *b, int indent, const char *key, const char *v)
{
    put_indent(b, indent);
    put_key(b, key);
    put_quoted(b, v);
    puts_(b, "\n");
}

static void line_num(sbuf *b, int indent, const char *key, double v)
{
    put_indent(b, indent);
    put_key(b, key);
    put_num(b, v);
    puts_(b, "\n");
}

/* the whole file, in the layout trike check --init has always written */
static void text_new(const trike_baseline *b, sbuf *s)
{
    line_str(s, 0, "format", "trike-check/1");
    line_str(s, 0, "model", b->model_ref);
    if (b->nset) {
        puts_(s, "set:\n");
        for (size_t i = 0; i < b->nset; i++) {
            int again = 0;
            for (size_t k = i + 1; k < b->nset; k++)
                again |= !strcmp(b->set[i].key, b->set[k].key);
            if (!again)
                line_str(s, 2, b->set[i].key, b->set[i].value);
        }
    }
    if (b->has_sweep) {
        puts_(s, "sweep:\n");
        line_num(s, 2, "from", b->from);
        line_num(s, 2, "to", b->to);
        line_num(s, 2, "points", b->points);
    }
    if (!b->report_new)
        puts_(s, "report_new_modes: false\n");
    puts_(s, "tolerances:\n");
    for (int q = 0; q < TRIKE_BL_NQ; q++)
        put_tol(s, 2, trike_bl_qname[q], &b->def[q]);
    int kept = 0;
    for (int i = 0; i < b->nm; i++)
        kept += !b->m[i].drop;
    puts_(s, kept ? "modes:\n" : "modes: []\n");
    for (int i = 0; i < b->nm; i++) {
        const trike_bl_mode *m = &b->m[i];
        if (m->drop)
            continue;
        puts_(s, "- ");
        line_num(s, 0, "speed", m->speed);
        line_str(s, 2, "label", m->label);
        line_num(s, 2, "frequency_hz", m->f);
        line_num(s, 2, "damping", m->z);
        if (m->tf.given || m->tz.given) {
            puts_(s, "  tolerance:\n");
            if (m->tf.given) put_tol(s, 4, "frequency", &m->tf);
            if (m->tz.given) put_tol(s, 4, "damping", &m->tz);
        }
        if (m->shape.n) {
            puts_(s, "  shape: ");
            put_shape(s, &m->shape);
            puts_(s, "\n");
        }
    }
    kept = 0;
    for (int i = 0; i < b->nc; i++)
        kept += !b->c[i].drop;
    if (kept)
        puts_(s, "critical_speeds:\n");
    for (int i = 0; i < b->nc; i++) {
        const trike_bl_crit *c = &b->c[i];
        if (c->drop)
            continue;
        puts_(s, "- ");
        line_str(s, 0, "label", c->label);
        line_str(s, 2, "kind", c->kind);
        line_num(s, 2, "speed", c->speed);
        if (c->ts.given) put_tol(s, 2, "tolerance", &c->ts);
    }
    kept = 0;
    for (int i = 0; i < b->ng; i++)
        kept += !b->g[i].drop;
    if (kept)
        puts_(s, "margins:\n");
    for (int i = 0; i < b->ng; i++) {
        const trike_bl_margin *g = &b->g[i];
        if (g->drop)
            continue;
        puts_(s, "- ");
        line_str(s, 0, "input", g->input);
        line_str(s, 2, "output", g->output);
        line_num(s, 2, "speed", g->speed);
        if (g->has_gm) {
            puts_(s, "  gm_db: ");
            put_margin(s, g->gm);
            puts_(s, "\n");
        }
        if (g->has_pm) {
            puts_(s, "  pm_deg: ");
            put_margin(s, g->pm);
            puts_(s, "\n");
        }
        if (g->tg.given || g->tp.given) {
            puts_(s, "  tolerance:\n");
            if (g->tg.given) put_tol(s, 4, "gm_db", &g->tg);
            if (g->tp.given) put_tol(s, 4, "pm_deg", &g->tp);
        }
    }
}

static int emit(sbuf *s, FILE *fp)
{
    int rc = s->failed ? TRIKE_ENOMEM : fwrite(s->s, 1, s->len, fp) == s->len ? TRIKE_OK : TRIKE_EIO;
    free(s->s);
    return rc;
}

int trike_baseline_write(const trike_baseline *b, FILE *fp)
{
    sbuf s = {0};
    text_new(b, &s);
    return emit(&s, fp);
}

/* ---- updating in place --------------------------------------------------------------------- */

typedef struct edit {
    size_t at, end; /* the bytes [at, end) of the file become text */
    char *text;
} edit;

typedef struct editor {
    const char *buf;
    size_t len;
    edit *e;
    int n, cap;
    int failed; /* a layout the editor does not know, or no memory: write the file new */
    int nomem;  /* the failure was memory, not the layout */
} editor;

static void add_edit(editor *ed, size_t at, size_t end, sbuf *text)
{
    ed->nomem |= text->failed;
    if (text->failed || at == (size_t)-1 || end == (size_t)-1 || end < at || end > ed->len)
        ed->failed = 1;
    if (!ed->failed && ed->n == ed->cap) {
        int cap = ed->cap ? 2 * ed->cap : 16;
        edit *t = realloc(ed->e, (size_t)cap * sizeof *t);
        if (t) {
            ed->e = t;
            ed->cap = cap;
        } else {
            ed->failed = ed->nomem = 1;
        }
    }
    if (ed->failed) {
        free(text->s);
        return;
    }
    ed->e[ed->n++] = (edit){at, end, text->s ? text->s : strdup("")};
    if (!ed->e[ed->n - 1].text)
        ed->failed = ed->nomem = 1;
}

/* the bytes of a scalar, its quotes included; (size_t)-1 for other styles */
static void scalar_span(const editor *ed, struct fy_node *n, size_t *at, size_t *end)
{
    *at = *end = (size_t)-1;
    struct fy_token *t = n && fy_node_is_scalar(n) ? fy_node_get_scalar_token(n) : NULL;
    const struct fy_mark *s = t ? fy_token_start_mark(t) : NULL, *e = t ? fy_token_end_mark(t) : NULL;
    if (!s || !e || e->input_pos <= s->input_pos || e->input_pos > ed->len)
        return;
    size_t a = s->input_pos, b = e->input_pos;
    enum fy_node_style st = fy_node_get_style(n);
    if (st == FYNS_SINGLE_QUOTED || st == FYNS_DOUBLE_QUOTED) {
        const char q = st == FYNS_SINGLE_QUOTED ? '\'' : '"';
        if (a == 0 || b >= ed->len || ed->buf[a - 1] != q || ed->buf[b] != q)
            return;
        a--;
        b++;
    } else if (st != FYNS_PLAIN) {
        return;
    }
    *at = a;
    *end = b;
}

/* where a value ends: a scalar's last byte, a flow collection's closing bracket, a block
   collection's last value's end */
static size_t node_end(const editor *ed, struct fy_node *n)
{
    size_t at, end;
    if (!n)
        return (size_t)-1;
    if (fy_node_is_scalar(n)) {
        scalar_span(ed, n, &at, &end);
        return end;
    }
    struct fy_node *last = NULL;
    if (fy_node_is_sequence(n)) {
        int k = fy_node_sequence_item_count(n);
        last = k > 0 ? fy_node_sequence_get_by_index(n, k - 1) : NULL;
    } else {
        int k = fy_node_mapping_item_count(n);
        struct fy_node_pair *p = k > 0 ? fy_node_mapping_get_by_index(n, k - 1) : NULL;
        last = p ? fy_node_pair_value(p) : NULL;
    }
    size_t e = node_end(ed, last);
    if (e == (size_t)-1 || fy_node_get_style(n) != FYNS_FLOW)
        return e;
    /* past blanks, line ends, commas and comments to the one closing bracket */
    while (e < ed->len) {
        const char c = ed->buf[e];
        if (c == '}' || c == ']')
            return e + 1;
        if (c == '#') {
            while (e < ed->len && ed->buf[e] != '\n')
                e++;
        } else if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == ',') {
            e++;
        } else {
            return (size_t)-1;
        }
    }
    return (size_t)-1;
}

/* replaces a scalar value */
static void replace_scalar(editor *ed, struct fy_node *n, sbuf *text)
{
    size_t at, end;
    scalar_span(ed, n, &at, &end);
    add_edit(ed, at, end, text);
}

/* adds key: text to a mapping, after its last value: in a flow mapping as ", key: text", in
   a block mapping as a line of its own at the keys' indentation after the last value's line */
static void add_pair(editor *ed, struct fy_node *map, const char *key, sbuf *text)
{
    sbuf s = {0};
    size_t at = (size_t)-1;
    int crlf = 0;
    int k = map && fy_node_is_mapping(map) ? fy_node_mapping_item_count(map) : 0;
    struct fy_node_pair *p = k > 0 ? fy_node_mapping_get_by_index(map, k - 1) : NULL;
    struct fy_node_pair *p0 = k > 0 ? fy_node_mapping_get_by_index(map, 0) : NULL;
    const size_t e = p ? node_end(ed, fy_node_pair_value(p)) : (size_t)-1;
    if (e != (size_t)-1 && fy_node_get_style(map) == FYNS_FLOW) {
        puts_(&s, ", ");
        at = e;
    } else if (e != (size_t)-1) {
        size_t ka, ke;
        scalar_span(ed, fy_node_pair_key(p0), &ka, &ke);
        size_t col = ka;
        while (col != (size_t)-1 && col > 0 && ed->buf[col - 1] != '\n')
            col--;
        at = e;
        while (at < ed->len && ed->buf[at] != '\n')
            at++;
        crlf = at > 0 && at < ed->len && ed->buf[at - 1] == '\r';
        if (at < ed->len)
            at++;
        else
            puts_(&s, "\n");
        if (ka == (size_t)-1)
            at = (size_t)-1;
        else
            put_indent(&s, (int)(ka - col));
    }
    put_key(&s, key);
    puts_(&s, text->s ? text->s : "");
    if (at != (size_t)-1 && fy_node_get_style(map) != FYNS_FLOW)
        puts_(&s, crlf ? "\r\n" : "\n"); /* a CR LF file's own line ends */
    s.failed |= text->failed;
    free(text->s);
    add_edit(ed, at, at, &s);
}

/* key: text in a mapping: the old value, from after its key to its end, becomes ": text"
   where the key is there, else the pair is added */
static void set_pair(editor *ed, struct fy_node *map, const char *key, sbuf *text)
{
    struct fy_node *k, *v = trike_yaml_get(map, key, &k);
    if (!v) {
        add_pair(ed, map, key, text);
        return;
    }
    size_t ka, ke;
    scalar_span(ed, k, &ka, &ke);
    sbuf t = {0};
    puts_(&t, ": ");
    put(&t, text->s ? text->s : "", text->len);
    t.failed |= text->failed;
    free(text->s);
    add_edit(ed, ke, node_end(ed, v), &t);
}

static int same_num(double a, double b) { return a == b || (isnan(a) && isnan(b)); }

static sbuf num_text(double v)
{
    sbuf s = {0};
    put_num(&s, v);
    return s;
}

static int same_shape(const trike_bl_shape *a, const trike_bl_shape *b)
{
    int ok = a->n == b->n;
    for (int k = 0; ok && k < a->n; k++)
        ok = !strcmp(a->coord[k], b->coord[k]) && a->mag[k] == b->mag[k] && a->phase[k] == b->phase[k];
    return ok;
}

/* the edits that make the file say b */
/* Deletes a row of a block sequence ("- speed: 5" and its lines, or "- {speed: 5, ...}"),
 * with its line end and a comment on its last line; any other layout (a flow sequence) makes
 * the editor fail, and the file is written new. */
static void drop_row(editor *ed, struct fy_node *row)
{
    struct fy_node_pair *p = row && fy_node_is_mapping(row) ? fy_node_mapping_get_by_index(row, 0) : NULL;
    struct fy_token *t = p ? fy_node_get_scalar_token(fy_node_pair_key(p)) : NULL;
    const struct fy_mark *sm = t ? fy_token_start_mark(t) : NULL;
    size_t end = node_end(ed, row);
    if (!sm || end == (size_t)-1 || sm->input_pos > ed->len) {
        ed->failed = 1;
        return;
    }
    size_t ls = sm->input_pos;
    while (ls > 0 && ed->buf[ls - 1] != '\n')
        ls--;
    int dash = 0; /* the line before the first key: blanks, one '-', a '{' at most */
    for (size_t i = ls; i < sm->input_pos; i++) {
        const char c = ed->buf[i];
        if (c == '-' && !dash)
            dash = 1;
        else if (c != ' ' && c != '\t' && !(c == '{' && dash))
            dash = -1;
    }
    if (dash != 1) {
        ed->failed = 1;
        return;
    }
    while (end < ed->len && ed->buf[end] != '\n')
        end++;
    sbuf none = {0};
    add_edit(ed, ls, end < ed->len ? end + 1 : end, &none);
}

static void plan(editor *ed, const trike_baseline *b, const trike_baseline *was, size_t nset_read)
{
    struct fy_node *root = b->y.root;
    /* overrides past the file's own: the whole set written again, each key at its last
       place, so that keys reaching one value (wheels.1.x, wheels.front.x) apply in the order
       the run applied them (editing a key where it stood could reorder them) */
    if (b->nset > nset_read) {
        sbuf s = {0};
        put_set_flow(&s, b->set, 0, b->nset);
        set_pair(ed, root, "set", &s);
    }
    /* a section whose every row goes becomes [] (an empty block sequence would read as null) */
    int keep_m = 0, keep_c = 0, keep_g = 0;
    for (int i = 0; i < b->nm; i++)
        keep_m += !b->m[i].drop;
    for (int i = 0; i < b->nc; i++)
        keep_c += !b->c[i].drop;
    for (int i = 0; i < b->ng; i++)
        keep_g += !b->g[i].drop;
    static const char *const section[3] = {"modes", "critical_speeds", "margins"};
    const int n_of[3] = {b->nm, b->nc, b->ng}, kept_of[3] = {keep_m, keep_c, keep_g};
    for (int q = 0; q < 3; q++)
        if (n_of[q] > 0 && kept_of[q] == 0) {
            sbuf s = {0};
            puts_(&s, "[]");
            set_pair(ed, root, section[q], &s);
        }
    for (int i = 0; i < b->nm; i++) {
        const trike_bl_mode *m = &b->m[i], *o = &was->m[i];
        if (m->drop) {
            if (keep_m)
                drop_row(ed, m->node);
            continue;
        }
        if (strcmp(m->label, o->label)) {
            sbuf s = {0};
            put_quoted(&s, m->label);
            replace_scalar(ed, trike_yaml_get(m->node, "label", NULL), &s);
        }
        if (!same_num(m->f, o->f)) {
            sbuf s = num_text(m->f);
            replace_scalar(ed, trike_yaml_get(m->node, "frequency_hz", NULL), &s);
        }
        if (!same_num(m->z, o->z)) {
            sbuf s = num_text(m->z);
            replace_scalar(ed, trike_yaml_get(m->node, "damping", NULL), &s);
        }
        if (m->shape.n && !same_shape(&m->shape, &o->shape)) {
            sbuf s = {0};
            put_shape(&s, &m->shape);
            set_pair(ed, m->node, "shape", &s);
        }
    }
    for (int i = 0; i < b->nc; i++)
        if (b->c[i].drop) {
            if (keep_c)
                drop_row(ed, b->c[i].node);
        } else if (!same_num(b->c[i].speed, was->c[i].speed)) {
            sbuf s = num_text(b->c[i].speed);
            replace_scalar(ed, trike_yaml_get(b->c[i].node, "speed", NULL), &s);
        }
    for (int i = 0; i < b->ng; i++) {
        const trike_bl_margin *g = &b->g[i], *o = &was->g[i];
        if (g->drop) {
            if (keep_g)
                drop_row(ed, g->node);
            continue;
        }
        if (g->has_gm && !same_num(g->gm, o->gm)) {
            sbuf s = {0};
            put_margin(&s, g->gm);
            replace_scalar(ed, trike_yaml_get(g->node, "gm_db", NULL), &s);
        }
        if (g->has_pm && !same_num(g->pm, o->pm)) {
            sbuf s = {0};
            put_margin(&s, g->pm);
            replace_scalar(ed, trike_yaml_get(g->node, "pm_deg", NULL), &s);
        }
    }
}

static int same_tol(const trike_bl_tol *a, const trike_bl_tol *b)
{
    return a->abs == b->abs && a->rel == b->rel && a->given == b->given;
}

/* the overrides as they apply: each key at its last place, in order (the last write to
   every value is kept, and so is the order of those writes) */
static int last_of(const trike_baseline *b, size_t i)
{
    for (size_t k = i + 1; k < b->nset; k++)
        if (!strcmp(b->set[i].key, b->set[k].key))
            return 0;
    return 1;
}

static int same_set(const trike_baseline *a, const trike_baseline *b)
{
    size_t i = 0, k = 0;
    for (;;) {
        while (i < a->nset && !last_of(a, i))
            i++;
        while (k < b->nset && !last_of(b, k))
            k++;
        if (i == a->nset || k == b->nset)
            return i == a->nset && k == b->nset;
        if (strcmp(a->set[i].key, b->set[k].key) || strcmp(a->set[i].value, b->set[k].value))
            return 0;
        i++;
        k++;
    }
}

/* b2 (the edited text read back) says what b says */
static int same(const trike_baseline *b, const trike_baseline *b2)
{
    int nm = 0, nc = 0, ng = 0; /* b's rows the update keeps */
    for (int i = 0; i < b->nm; i++)
        nm += !b->m[i].drop;
    for (int i = 0; i < b->nc; i++)
        nc += !b->c[i].drop;
    for (int i = 0; i < b->ng; i++)
        ng += !b->g[i].drop;
    int ok = !strcmp(b->model_ref, b2->model_ref) && same_set(b, b2) && b->has_sweep == b2->has_sweep &&
             b->report_new == b2->report_new && nm == b2->nm && nc == b2->nc && ng == b2->ng;
    if (ok && b->has_sweep)
        ok = b->from == b2->from && b->to == b2->to && b->points == b2->points;
    for (int q = 0; ok && q < TRIKE_BL_NQ; q++)
        ok = same_tol(&b->def[q], &b2->def[q]);
    for (int i = 0, j = 0; ok && i < b->nm; i++) {
        const trike_bl_mode *m = &b->m[i];
        if (m->drop)
            continue;
        const trike_bl_mode *n = &b2->m[j++];
        ok = m->speed == n->speed && same_num(m->f, n->f) && same_num(m->z, n->z) && !strcmp(m->label, n->label) &&
             same_tol(&m->tf, &n->tf) && same_tol(&m->tz, &n->tz) && same_shape(&m->shape, &n->shape);
    }
    for (int i = 0, j = 0; ok && i < b->nc; i++) {
        if (b->c[i].drop)
            continue;
        const trike_bl_crit *c = &b->c[i], *d = &b2->c[j++];
        ok = !strcmp(c->label, d->label) && !strcmp(c->kind, d->kind) && same_num(c->speed, d->speed) &&
             same_tol(&c->ts, &d->ts);
    }
    for (int i = 0, j = 0; ok && i < b->ng; i++) {
        const trike_bl_margin *g = &b->g[i];
        if (g->drop)
            continue;
        const trike_bl_margin *h = &b2->g[j++];
        ok = !strcmp(g->input, h->input) && !strcmp(g->output, h->output) && g->speed == h->speed &&
             g->has_gm == h->has_gm && g->has_pm == h->has_pm && (!g->has_gm || same_num(g->gm, h->gm)) &&
             (!g->has_pm || same_num(g->pm, h->pm)) && same_tol(&g->tg, &h->tg) && same_tol(&g->tp, &h->tp);
    }
    return ok;
}

/* the file with the edits made (sorted by position, stably; none may overlap) */
static void apply(editor *ed, sbuf *out)
{
    for (int i = 1; i < ed->n; i++)
        for (int k = i; k > 0 && ed->e[k - 1].at > ed->e[k].at; k--) {
            edit t = ed->e[k];
            ed->e[k] = ed->e[k - 1];
            ed->e[k - 1] = t;
        }
    size_t pos = 0;
    for (int i = 0; i < ed->n && !ed->failed; i++) {
        if (ed->e[i].at < pos) {
            ed->failed = 1;
            break;
        }
        put(out, ed->buf + pos, ed->e[i].at - pos);
        puts_(out, ed->e[i].text);
        pos = ed->e[i].end;
    }
    put(out, ed->buf + pos, ed->len - pos);
}

/* whether YAML text holds a comment: a '#' at a line's start or after a blank, outside
   quotes (single quotes escape by doubling, double quotes by backslash); a quote opens only
   where a scalar starts (at a line's start, after ": ", "- ", '[', '{' or ','), so the
   apostrophe of "rider's trike" hides no comment after it */
static int has_comment(const char *t, size_t len)
{
    char q = 0, last = 0; /* last: the line's last non-blank character outside quotes */
    for (size_t i = 0; i < len; i++) {
        const char c = t[i];
        if (c == '\n') {
            q = last = 0; /* a quoted scalar over lines is rare in a baseline: a comment after it still counts */
            continue;
        }
        if (q == '"' && c == '\\') {
            i++;
            continue;
        }
        if (q && c == q) {
            if (q == '\'' && i + 1 < len && t[i + 1] == '\'')
                i++;
            else
                q = 0;
            continue;
        }
        if (!q && (c == '"' || c == '\'') &&
            (last == 0 || last == '[' || last == '{' || last == ',' || ((last == ':' || last == '-') && i > 0 &&
                                                                         (t[i - 1] == ' ' || t[i - 1] == '\t'))))
            q = c;
        else if (!q && c == '#' && (i == 0 || t[i - 1] == ' ' || t[i - 1] == '\t' || t[i - 1] == '\n'))
            return 1;
        if (!q && c != ' ' && c != '\t')
            last = c;
    }
    return 0;
}

int trike_baseline_update(const trike_baseline *b, size_t nset_read, FILE *fp)
{
    trike_baseline was, back;
    editor ed = {b->y.buf, b->y.len, NULL, 0, 0, !b->open || !b->y.buf, 0};
    sbuf out = {0};
    /* the file as it was, to see what changed */
    int rrc = TRIKE_OK;
    if (!ed.failed && (rrc = read_from(b->y.file, b->y.buf, b->y.len, &was, NULL)) != TRIKE_OK) {
        ed.failed = 1;
        ed.nomem |= rrc == TRIKE_ENOMEM;
    }
    if (!ed.failed) {
        if (was.nm != b->nm || was.nc != b->nc || was.ng != b->ng)
            ed.failed = 1;
        else
            plan(&ed, b, &was, nset_read);
        trike_baseline_free(&was);
    }
    if (!ed.failed)
        apply(&ed, &out);
    ed.failed |= out.failed;
    if (!ed.failed && (rrc = read_from(b->y.file, out.s, out.len, &back, NULL)) == TRIKE_OK) {
        ed.failed = !same(b, &back);
        trike_baseline_free(&back);
    } else {
        ed.nomem |= !ed.failed && rrc == TRIKE_ENOMEM;
        ed.failed = 1;
    }
    for (int i = 0; i < ed.n; i++)
        free(ed.e[i].text);
    free(ed.e);
    if (!ed.failed)
        return emit(&out, fp);
    free(out.s);
    /* a layout the editor cannot change in place: the file written new would lose its
       comments, so it is refused (issue 29 item 10: they went without a word) */
    if (!ed.nomem && !out.failed && b->y.buf && has_comment(b->y.buf, b->y.len))
        return TRIKE_ENOTSUP;
    return trike_baseline_write(b, fp);
}
