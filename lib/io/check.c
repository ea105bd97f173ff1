/* Baseline checks of modes, critical speeds and margins (trike/check.h; docs/ci.md). */
#include <libgen.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "io/format.h"
#include "io/json.h"
#include "io/yaml.h"
#include "trike/check.h"
#include "trike/margin.h"
#include "trike/modal.h"
#include "trike/sweep.h"

typedef struct tol {
    double abs, rel;
    int given;
} tol;

enum { Q_FREQ, Q_DAMP, Q_SPEED, Q_GM, Q_PM, NQ };
static const char *const qname[NQ] = {"frequency", "damping", "speed", "gm_db", "pm_deg"};
static const tol qdefault[NQ] = {{0.0, 0.01, 0}, {0.01, 0.0, 0}, {0.0, 0.01, 0}, {0.5, 0.0, 0}, {2.0, 0.0, 0}};

typedef struct bmode {
    double speed, f, z;
    char label[TRIKE_LABEL_SIZE]; /* a mode's label as trike_model_label_modes gives it */
    tol tf, tz;
} bmode;
typedef struct bcrit {
    char label[48], kind[32];
    double speed;
    tol ts;
} bcrit;
typedef struct bmarg {
    char input[48], output[48];
    double speed, gm, pm;
    int has_gm, has_pm;
    tol tg, tp;
} bmarg;

typedef struct baseline {
    char model[1024], model_ref[512];
    int nset;
    char setk[32][128], setv[32][128];
    int has_sweep;
    double from, to;
    int points;
    int report_new;
    tol def[NQ];
    int nm, nc, ng;
    bmode *m;
    bcrit *c;
    bmarg *g;
} baseline;

static void bl_free(baseline *b)
{
    free(b->m);
    free(b->c);
    free(b->g);
}

static int read_tol(trike_yaml *y, struct fy_node *n, const char *what, tol *t)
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

static int read_baseline(const char *path, baseline *b, trike_diag *diag)
{
    memset(b, 0, sizeof *b);
    trike_yaml y;
    int rc = trike_yaml_open(&y, path, NULL, 0, diag);
    if (rc != TRIKE_OK)
        return rc;
    static const char *const keys[] = {"format", "model", "set", "sweep", "report_new_modes", "tolerances",
                                       "modes", "critical_speeds", "margins", NULL};
    rc = trike_yaml_check_keys(&y, y.root, keys, "a baseline");
    char buf[64];
    struct fy_node *f = trike_yaml_get(y.root, "format", NULL);
    if (rc == TRIKE_OK && !f)
        rc = trike_yaml_fail(&y, y.root, TRIKE_EMODEL, "missing key 'format' (a baseline starts with format: trike-check/1)");
    if (rc == TRIKE_OK) rc = trike_yaml_string(&y, f, "format", buf, sizeof buf);
    if (rc == TRIKE_OK && strcmp(buf, "trike-check/1"))
        rc = trike_yaml_fail(&y, f, TRIKE_EMODEL, "format is '%s'; a baseline is format: trike-check/1", buf);
    if (rc == TRIKE_OK) rc = req_str(&y, y.root, "model", "baseline", b->model_ref, sizeof b->model_ref);
    if (rc == TRIKE_OK) {
        if (!strcmp(b->model_ref, "default") || b->model_ref[0] == '/') {
            snprintf(b->model, sizeof b->model, "%s", b->model_ref);
        } else {
            char tmp[1024];
            snprintf(tmp, sizeof tmp, "%s", path);
            snprintf(b->model, sizeof b->model, "%s/%s", dirname(tmp), b->model_ref);
        }
    }
    struct fy_node *set = rc == TRIKE_OK ? trike_yaml_get(y.root, "set", NULL) : NULL;
    if (set) {
        if (fy_node_get_type(set) != FYNT_MAPPING)
            rc = trike_yaml_fail(&y, set, TRIKE_EMODEL, "set must map keys to values");
        void *it = NULL;
        struct fy_node_pair *p;
        while (rc == TRIKE_OK && (p = fy_node_mapping_iterate(set, &it))) {
            if (b->nset == 32) {
                rc = trike_yaml_fail(&y, set, TRIKE_EMODEL, "set: at most 32 overrides");
                break;
            }
            rc = trike_yaml_string(&y, fy_node_pair_key(p), "set key", b->setk[b->nset], sizeof b->setk[0]);
            if (rc == TRIKE_OK)
                rc = trike_yaml_string(&y, fy_node_pair_value(p), "set value", b->setv[b->nset], sizeof b->setv[0]);
            b->nset++;
        }
    }
    struct fy_node *sw = rc == TRIKE_OK ? trike_yaml_get(y.root, "sweep", NULL) : NULL;
    if (sw) {
        static const char *const sk[] = {"from", "to", "points", NULL};
        double pts = 0.0;
        rc = trike_yaml_check_keys(&y, sw, sk, "sweep");
        if (rc == TRIKE_OK) rc = req_num(&y, sw, "from", "sweep", &b->from);
        if (rc == TRIKE_OK) rc = req_num(&y, sw, "to", "sweep", &b->to);
        if (rc == TRIKE_OK) rc = req_num(&y, sw, "points", "sweep", &pts);
        if (rc == TRIKE_OK && !(b->to > b->from && pts >= 2 && pts <= 1e6 && pts == floor(pts)))
            rc = trike_yaml_fail(&y, sw, TRIKE_EMODEL, "sweep: need from < to and an integer points >= 2");
        b->points = (int)pts;
        b->has_sweep = 1;
    }
    b->report_new = 1;
    struct fy_node *rn = rc == TRIKE_OK ? trike_yaml_get(y.root, "report_new_modes", NULL) : NULL;
    if (rn) {
        rc = trike_yaml_string(&y, rn, "report_new_modes", buf, sizeof buf);
        if (rc == TRIKE_OK && strcmp(buf, "true") && strcmp(buf, "false"))
            rc = trike_yaml_fail(&y, rn, TRIKE_EMODEL, "report_new_modes must be true or false");
        b->report_new = !strcmp(buf, "true");
    }
    for (int q = 0; q < NQ; q++)
        b->def[q] = qdefault[q];
    struct fy_node *tl = rc == TRIKE_OK ? trike_yaml_get(y.root, "tolerances", NULL) : NULL;
    if (tl) {
        static const char *const tk[] = {"frequency", "damping", "speed", "gm_db", "pm_deg", NULL};
        rc = trike_yaml_check_keys(&y, tl, tk, "tolerances");
        for (int q = 0; rc == TRIKE_OK && q < NQ; q++)
            rc = read_tol(&y, trike_yaml_get(tl, qname[q], NULL), qname[q], &b->def[q]);
    }
    struct fy_node *ms = rc == TRIKE_OK ? trike_yaml_get(y.root, "modes", NULL) : NULL;
    struct fy_node *cs = rc == TRIKE_OK ? trike_yaml_get(y.root, "critical_speeds", NULL) : NULL;
    struct fy_node *gs = rc == TRIKE_OK ? trike_yaml_get(y.root, "margins", NULL) : NULL;
    if (rc == TRIKE_OK && ((ms && fy_node_get_type(ms) != FYNT_SEQUENCE) || (cs && fy_node_get_type(cs) != FYNT_SEQUENCE) ||
                           (gs && fy_node_get_type(gs) != FYNT_SEQUENCE)))
        rc = trike_yaml_fail(&y, ms ? ms : cs ? cs : gs, TRIKE_EMODEL, "modes, critical_speeds and margins are lists");
    if (rc == TRIKE_OK && cs && !b->has_sweep)
        rc = trike_yaml_fail(&y, cs, TRIKE_EMODEL, "critical_speeds need a sweep: {from, to, points}");
    int nm = ms ? fy_node_sequence_item_count(ms) : 0, nc = cs ? fy_node_sequence_item_count(cs) : 0,
        ng = gs ? fy_node_sequence_item_count(gs) : 0;
    b->m = calloc((size_t)nm + 1, sizeof *b->m);
    b->c = calloc((size_t)nc + 1, sizeof *b->c);
    b->g = calloc((size_t)ng + 1, sizeof *b->g);
    if (rc == TRIKE_OK && (!b->m || !b->c || !b->g))
        rc = trike_yaml_fail(&y, NULL, TRIKE_ENOMEM, "out of memory");
    static const char *const mk[] = {"speed", "label", "frequency_hz", "damping", "tolerance", NULL};
    static const char *const ck[] = {"label", "kind", "speed", "tolerance", NULL};
    static const char *const gk[] = {"input", "output", "speed", "gm_db", "pm_deg", "tolerance", NULL};
    static const char *const mtk[] = {"frequency", "damping", NULL};
    static const char *const gtk[] = {"gm_db", "pm_deg", NULL};
    for (int i = 0; rc == TRIKE_OK && i < nm; i++) {
        struct fy_node *e = fy_node_sequence_get_by_index(ms, i);
        bmode *m = &b->m[b->nm++];
        char w[32];
        snprintf(w, sizeof w, "modes[%d]", i + 1);
        rc = trike_yaml_check_keys(&y, e, mk, w);
        if (rc == TRIKE_OK) rc = req_num(&y, e, "speed", w, &m->speed);
        if (rc == TRIKE_OK) rc = req_str(&y, e, "label", w, m->label, sizeof m->label);
        if (rc == TRIKE_OK) rc = req_num(&y, e, "frequency_hz", w, &m->f);
        if (rc == TRIKE_OK) rc = req_num(&y, e, "damping", w, &m->z);
        m->tf = b->def[Q_FREQ];
        m->tz = b->def[Q_DAMP];
        m->tf.given = m->tz.given = 0;
        struct fy_node *t = rc == TRIKE_OK ? trike_yaml_get(e, "tolerance", NULL) : NULL;
        if (t) {
            rc = trike_yaml_check_keys(&y, t, mtk, "tolerance");
            if (rc == TRIKE_OK) rc = read_tol(&y, trike_yaml_get(t, "frequency", NULL), "frequency", &m->tf);
            if (rc == TRIKE_OK) rc = read_tol(&y, trike_yaml_get(t, "damping", NULL), "damping", &m->tz);
        }
    }
    for (int i = 0; rc == TRIKE_OK && i < nc; i++) {
        struct fy_node *e = fy_node_sequence_get_by_index(cs, i);
        bcrit *c = &b->c[b->nc++];
        char w[40];
        snprintf(w, sizeof w, "critical_speeds[%d]", i + 1);
        rc = trike_yaml_check_keys(&y, e, ck, w);
        if (rc == TRIKE_OK) rc = req_str(&y, e, "label", w, c->label, sizeof c->label);
        if (rc == TRIKE_OK) rc = req_str(&y, e, "kind", w, c->kind, sizeof c->kind);
        if (rc == TRIKE_OK) rc = req_num(&y, e, "speed", w, &c->speed);
        c->ts = b->def[Q_SPEED];
        c->ts.given = 0;
        if (rc == TRIKE_OK) rc = read_tol(&y, trike_yaml_get(e, "tolerance", NULL), "tolerance", &c->ts);
        int known = 0;
        for (int q = 0; q < 4; q++)
            known |= !strcmp(c->kind, trike_critical_kind_name((trike_critical_kind)q));
        if (rc == TRIKE_OK && !known)
            rc = trike_yaml_fail(&y, trike_yaml_get(e, "kind", NULL), TRIKE_EMODEL,
                                 "%s: kind '%s' (destabilising, stabilising, real to complex, complex to real)", w, c->kind);
    }
    for (int i = 0; rc == TRIKE_OK && i < ng; i++) {
        struct fy_node *e = fy_node_sequence_get_by_index(gs, i);
        bmarg *g = &b->g[b->ng++];
        char w[32];
        snprintf(w, sizeof w, "margins[%d]", i + 1);
        rc = trike_yaml_check_keys(&y, e, gk, w);
        if (rc == TRIKE_OK) rc = req_str(&y, e, "input", w, g->input, sizeof g->input);
        if (rc == TRIKE_OK) rc = req_str(&y, e, "output", w, g->output, sizeof g->output);
        if (rc == TRIKE_OK) rc = req_num(&y, e, "speed", w, &g->speed);
        g->has_gm = trike_yaml_get(e, "gm_db", NULL) != NULL;
        g->has_pm = trike_yaml_get(e, "pm_deg", NULL) != NULL;
        if (rc == TRIKE_OK && g->has_gm) rc = req_margin(&y, e, "gm_db", w, &g->gm);
        if (rc == TRIKE_OK && g->has_pm) rc = req_margin(&y, e, "pm_deg", w, &g->pm);
        g->tg = b->def[Q_GM];
        g->tp = b->def[Q_PM];
        g->tg.given = g->tp.given = 0;
        struct fy_node *t = rc == TRIKE_OK ? trike_yaml_get(e, "tolerance", NULL) : NULL;
        if (t) {
            rc = trike_yaml_check_keys(&y, t, gtk, "tolerance");
            if (rc == TRIKE_OK) rc = read_tol(&y, trike_yaml_get(t, "gm_db", NULL), "gm_db", &g->tg);
            if (rc == TRIKE_OK) rc = read_tol(&y, trike_yaml_get(t, "pm_deg", NULL), "pm_deg", &g->tp);
        }
    }
    trike_yaml_close(&y);
    if (rc != TRIKE_OK)
        bl_free(b);
    return rc;
}

static int add_row(trike_check_result *r, const char *name, double e, double a, double t, trike_check_status st)
{
    if (r->nrows == r->cap) {
        int cap = r->cap ? 2 * r->cap : 32;
        trike_check_row *n = realloc(r->rows, (size_t)cap * sizeof *n);
        if (!n)
            return TRIKE_ENOMEM;
        r->rows = n;
        r->cap = cap;
    }
    trike_check_row *w = &r->rows[r->nrows++];
    snprintf(w->name, sizeof w->name, "%s", name);
    w->expected = e;
    w->actual = a;
    w->tolerance = t;
    w->status = st;
    r->nfail += st != TRIKE_CHECK_PASS;
    return TRIKE_OK;
}

static double tolval(const tol *t, double expected)
{
    return isfinite(expected) ? fmax(t->abs, t->rel * fabs(expected)) : t->abs;
}

/* within the tolerance; "none" (no crossing: inf) holds only against none */
static int compare(trike_check_result *r, const char *name, double e, double a, const tol *t)
{
    double tv = tolval(t, e);
    const int pass = isinf(e) || isinf(a) ? isinf(e) && isinf(a) && (e > 0) == (a > 0) : fabs(a - e) <= tv;
    return add_row(r, name, e, a, tv, pass ? TRIKE_CHECK_PASS : TRIKE_CHECK_FAIL);
}

void trike_check_free(trike_check_result *res)
{
    if (!res)
        return;
    free(res->rows);
    memset(res, 0, sizeof *res);
}

static void put_tol(trike_json *j, struct fy_node *map, const char *key, const tol *t)
{
    struct fy_node *m = trike_json_map(j);
    /* a zero tolerance (exact) is written as abs: 0, never as an unreadable {} */
    if (t->abs > 0 || !(t->rel > 0)) trike_json_put(j, m, "abs", trike_json_num(j, t->abs));
    if (t->rel > 0) trike_json_put(j, m, "rel", trike_json_num(j, t->rel));
    trike_json_put(j, map, key, m);
}

/* "set": the overrides first[0..nf) and then later[0..nl), the last of a repeated key winning */
static void put_set(trike_json *j, struct fy_node *o, const trike_override *first, size_t nf,
                    const trike_override *later, size_t nl)
{
    struct fy_node *s = trike_json_map(j);
    for (size_t i = 0; i < nf + nl; i++) {
        const trike_override *v = i < nf ? &first[i] : &later[i - nf];
        int again = 0;
        for (size_t k = i + 1; k < nf + nl; k++)
            again |= !strcmp(v->key, (k < nf ? &first[k] : &later[k - nf])->key);
        if (!again)
            trike_json_put(j, s, v->key, trike_json_str(j, v->value));
    }
    trike_json_put(j, o, "set", s);
}

/* a margin: a number, or none where the loop has no crossing (written so by --update) */
static struct fy_node *margin_node(trike_json *j, double v)
{
    return isfinite(v) ? trike_json_num(j, v) : trike_json_str(j, "none");
}

int trike_check_run(const char *path, const trike_override *ov, size_t nov, trike_check_result *out,
                    FILE *update, trike_diag *diag)
{
    memset(out, 0, sizeof *out);
    baseline b;
    int rc = read_baseline(path, &b, diag);
    if (rc != TRIKE_OK)
        return rc;
    /* the baseline's overrides, then the caller's (no cap: as many as given) */
    trike_override *all = malloc(((size_t)b.nset + nov + 1) * sizeof *all);
    if (!all) {
        bl_free(&b);
        return TRIKE_ENOMEM;
    }
    size_t nall = 0;
    for (int i = 0; i < b.nset; i++)
        all[nall++] = (trike_override){b.setk[i], b.setv[i]};
    for (size_t i = 0; i < nov; i++)
        all[nall++] = ov[i];
    trike_model *model = NULL;
    rc = !strcmp(b.model, "default") ? trike_model_read_default(all, nall, &model, diag)
                                     : trike_model_read_file(b.model, all, nall, &model, diag);
    free(all);
    if (rc != TRIKE_OK) {
        bl_free(&b);
        return rc;
    }
    const int n = trike_model_nstates(model);
    trike_eval *ev = NULL;
    trike_modal_ws *ws = NULL;
    trike_modes modes = {0};
    int *used = calloc((size_t)n, sizeof *used);
    trike_label *labels = calloc((size_t)n + 1, sizeof *labels); /* a mode per eigenvalue at most */
    double *actual_f = calloc((size_t)b.nm + 1, sizeof(double)), *actual_z = calloc((size_t)b.nm + 1, sizeof(double));
    double *actual_s = calloc((size_t)b.nc + 1, sizeof(double)), *actual_g = calloc((size_t)b.ng + 1, sizeof(double)),
           *actual_p = calloc((size_t)b.ng + 1, sizeof(double));
    if (!used || !labels || !actual_f || !actual_z || !actual_s || !actual_g || !actual_p)
        rc = TRIKE_ENOMEM;
    if (rc == TRIKE_OK) rc = trike_eval_alloc(model, &ev);
    if (rc == TRIKE_OK) rc = trike_modal_ws_alloc(&ws, n);
    if (rc == TRIKE_OK) rc = trike_modes_alloc(&modes, n, trike_model_ncoords(model));
    /* modes, speed by speed (each distinct speed once, in the baseline's order) */
    for (int i = 0; rc == TRIKE_OK && i < b.nm; i++) {
        int first = 1;
        for (int q = 0; q < i; q++)
            first &= b.m[q].speed != b.m[i].speed;
        if (!first)
            continue;
        double u = b.m[i].speed;
        const trike_ss *sys;
        rc = trike_eval_at(ev, u, &sys, diag);
        if (rc == TRIKE_OK) rc = trike_modal(&sys->A, TRIKE_MODAL_FULL, &modes, ws);
        if (rc != TRIKE_OK)
            break;
        rc = trike_model_label_modes(model, u, &modes, labels);
        for (int k = 0; k < modes.count; k++)
            used[k] = 0;
        for (int q = i; rc == TRIKE_OK && q < b.nm; q++) {
            const bmode *m = &b.m[q];
            if (m->speed != u)
                continue;
            int best = -1;
            for (int k = 0; k < modes.count; k++)
                if (!used[k] && !strcmp(labels[k], m->label) &&
                    (best < 0 || fabs(modes.mode[k].wn_hz - m->f) < fabs(modes.mode[best].wn_hz - m->f)))
                    best = k;
            char name[128];
            if (best < 0) {
                snprintf(name, sizeof name, "%s at %g m/s: mode missing", m->label, u);
                rc = add_row(out, name, m->f, NAN, NAN, TRIKE_CHECK_MISSING);
                actual_f[q] = m->f;
                actual_z[q] = m->z;
                continue;
            }
            used[best] = 1;
            actual_f[q] = modes.mode[best].wn_hz;
            actual_z[q] = modes.mode[best].zeta;
            snprintf(name, sizeof name, "%s at %g m/s: frequency [Hz]", m->label, u);
            rc = compare(out, name, m->f, actual_f[q], &m->tf);
            snprintf(name, sizeof name, "%s at %g m/s: damping ratio", m->label, u);
            if (rc == TRIKE_OK) rc = compare(out, name, m->z, actual_z[q], &m->tz);
        }
        for (int k = 0; rc == TRIKE_OK && b.report_new && k < modes.count; k++)
            if (!used[k]) {
                char name[128];
                snprintf(name, sizeof name, "%.63s at %g m/s: new mode (%.4g Hz)", labels[k], u, modes.mode[k].wn_hz);
                rc = add_row(out, name, NAN, modes.mode[k].wn_hz, NAN, TRIKE_CHECK_NEW);
            }
    }
    /* critical speeds */
    if (rc == TRIKE_OK && b.nc > 0) {
        double *u = malloc((size_t)b.points * sizeof *u);
        trike_sweep sw = {0};
        rc = u ? TRIKE_OK : TRIKE_ENOMEM;
        for (int k = 0; u && k < b.points; k++)
            u[k] = b.from + (b.to - b.from) * k / (b.points - 1);
        if (rc == TRIKE_OK) rc = trike_sweep_run(model, u, b.points, NULL, &sw, diag);
        int *cused = rc == TRIKE_OK ? calloc((size_t)sw.ncrit + 1, sizeof *cused) : NULL;
        if (rc == TRIKE_OK && !cused)
            rc = TRIKE_ENOMEM;
        for (int i = 0; rc == TRIKE_OK && i < b.nc; i++) {
            const bcrit *c = &b.c[i];
            int best = -1;
            for (int k = 0; k < sw.ncrit; k++)
                if (!cused[k] && !strcmp(sw.crit[k].label, c->label) &&
                    !strcmp(trike_critical_kind_name(sw.crit[k].kind), c->kind) &&
                    (best < 0 || fabs(sw.crit[k].speed - c->speed) < fabs(sw.crit[best].speed - c->speed)))
                    best = k;
            char name[128];
            if (best < 0) {
                snprintf(name, sizeof name, "%s becomes %s: critical speed missing", c->label, c->kind);
                rc = add_row(out, name, c->speed, NAN, NAN, TRIKE_CHECK_MISSING);
                actual_s[i] = c->speed;
                continue;
            }
            cused[best] = 1;
            actual_s[i] = sw.crit[best].speed;
            snprintf(name, sizeof name, "%s %s: critical speed [m/s]", c->label, c->kind);
            rc = compare(out, name, c->speed, actual_s[i], &c->ts);
        }
        free(cused);
        trike_sweep_free(&sw);
        free(u);
    }
    /* margins */
    for (int i = 0; rc == TRIKE_OK && i < b.ng; i++) {
        bmarg *g = &b.g[i];
        const trike_ss *sys;
        rc = trike_eval_at(ev, g->speed, &sys, diag);
        int in = rc == TRIKE_OK ? trike_names_find(&sys->inputs, g->input) : -1;
        int outc = rc == TRIKE_OK ? trike_names_find(&sys->outputs, g->output) : -1;
        if (rc == TRIKE_OK && (in < 0 || outc < 0)) {
            if (diag) {
                snprintf(diag->file, sizeof diag->file, "%s", path);
                diag->line = diag->column = 0;
                snprintf(diag->message, sizeof diag->message, "margins[%d]: the model has no channel %s -> %s", i + 1,
                         g->input, g->output);
            }
            rc = TRIKE_EMODEL;
            break;
        }
        trike_margins_ws *mws = NULL;
        trike_margins mg = {0};
        if (rc == TRIKE_OK) rc = trike_margins_ws_alloc(&mws, sys->n, sys->m, sys->p);
        if (rc == TRIKE_OK) rc = trike_margins_alloc(&mg, sys->n);
        if (rc == TRIKE_OK) rc = trike_margins_compute(sys, in, outc, &mg, mws);
        char name[128];
        if (rc == TRIKE_OK && g->has_gm) {
            actual_g[i] = mg.has_gm ? mg.gm_db : INFINITY;
            snprintf(name, sizeof name, "%.40s -> %.40s at %g m/s: gain margin [dB]", g->input, g->output, g->speed);
            rc = compare(out, name, g->gm, actual_g[i], &g->tg);
        }
        if (rc == TRIKE_OK && g->has_pm) {
            actual_p[i] = mg.has_pm ? mg.pm_deg : INFINITY;
            snprintf(name, sizeof name, "%.40s -> %.40s at %g m/s: phase margin [deg]", g->input, g->output, g->speed);
            rc = compare(out, name, g->pm, actual_p[i], &g->tp);
        }
        trike_margins_free(&mg);
        trike_margins_ws_free(mws);
    }
    /* --update: the same baseline with the actual values */
    if (rc == TRIKE_OK && update) {
        trike_json j;
        rc = trike_json_begin(&j);
        j.plain_keys = 1;
        if (rc == TRIKE_OK) {
            struct fy_node *o = trike_json_map(&j);
            trike_json_put(&j, o, "format", trike_json_str(&j, "trike-check/1"));
            trike_json_put(&j, o, "model", trike_json_str(&j, b.model_ref));
            if (b.nset || nov) { /* the baseline's overrides, then --set's (which win), recorded */
                trike_override bo[32];
                for (int i = 0; i < b.nset; i++)
                    bo[i] = (trike_override){b.setk[i], b.setv[i]};
                put_set(&j, o, bo, (size_t)b.nset, ov, nov);
            }
            if (b.has_sweep) {
                struct fy_node *s = trike_json_map(&j);
                trike_json_put(&j, s, "from", trike_json_num(&j, b.from));
                trike_json_put(&j, s, "to", trike_json_num(&j, b.to));
                trike_json_put(&j, s, "points", trike_json_int(&j, b.points));
                trike_json_put(&j, o, "sweep", s);
            }
            if (!b.report_new)
                trike_json_put(&j, o, "report_new_modes", trike_json_bool(&j, 0));
            struct fy_node *t = trike_json_map(&j);
            for (int q = 0; q < NQ; q++)
                put_tol(&j, t, qname[q], &b.def[q]);
            trike_json_put(&j, o, "tolerances", t);
            struct fy_node *ml = trike_json_seq(&j);
            for (int i = 0; i < b.nm; i++) {
                struct fy_node *m = trike_json_map(&j);
                trike_json_put(&j, m, "speed", trike_json_num(&j, b.m[i].speed));
                trike_json_put(&j, m, "label", trike_json_str(&j, b.m[i].label));
                trike_json_put(&j, m, "frequency_hz", trike_json_num(&j, actual_f[i]));
                trike_json_put(&j, m, "damping", trike_json_num(&j, actual_z[i]));
                if (b.m[i].tf.given || b.m[i].tz.given) {
                    struct fy_node *tt = trike_json_map(&j);
                    if (b.m[i].tf.given) put_tol(&j, tt, "frequency", &b.m[i].tf);
                    if (b.m[i].tz.given) put_tol(&j, tt, "damping", &b.m[i].tz);
                    trike_json_put(&j, m, "tolerance", tt);
                }
                trike_json_push(&j, ml, m);
            }
            trike_json_put(&j, o, "modes", ml);
            if (b.nc) {
                struct fy_node *cl = trike_json_seq(&j);
                for (int i = 0; i < b.nc; i++) {
                    struct fy_node *c = trike_json_map(&j);
                    trike_json_put(&j, c, "label", trike_json_str(&j, b.c[i].label));
                    trike_json_put(&j, c, "kind", trike_json_str(&j, b.c[i].kind));
                    trike_json_put(&j, c, "speed", trike_json_num(&j, actual_s[i]));
                    if (b.c[i].ts.given) put_tol(&j, c, "tolerance", &b.c[i].ts);
                    trike_json_push(&j, cl, c);
                }
                trike_json_put(&j, o, "critical_speeds", cl);
            }
            if (b.ng) {
                struct fy_node *gl = trike_json_seq(&j);
                for (int i = 0; i < b.ng; i++) {
                    struct fy_node *g = trike_json_map(&j);
                    trike_json_put(&j, g, "input", trike_json_str(&j, b.g[i].input));
                    trike_json_put(&j, g, "output", trike_json_str(&j, b.g[i].output));
                    trike_json_put(&j, g, "speed", trike_json_num(&j, b.g[i].speed));
                    if (b.g[i].has_gm) trike_json_put(&j, g, "gm_db", margin_node(&j, actual_g[i]));
                    if (b.g[i].has_pm) trike_json_put(&j, g, "pm_deg", margin_node(&j, actual_p[i]));
                    trike_json_push(&j, gl, g);
                }
                trike_json_put(&j, o, "margins", gl);
            }
            rc = trike_json_finish_yaml(&j, o, update);
        }
    }
    free(used);
    free(labels);
    free(actual_f);
    free(actual_z);
    free(actual_s);
    free(actual_g);
    free(actual_p);
    trike_modes_free(&modes);
    trike_modal_ws_free(ws);
    trike_eval_free(ev);
    trike_model_free(model);
    bl_free(&b);
    if (rc != TRIKE_OK)
        trike_check_free(out);
    return rc;
}

int trike_check_init(const trike_model *model, const char *model_ref, const double *speeds, int ns, FILE *fp)
{
    return trike_check_init_set(model, model_ref, NULL, 0, speeds, ns, fp);
}

int trike_check_init_set(const trike_model *model, const char *model_ref, const trike_override *ov, size_t nov,
                         const double *speeds, int ns, FILE *fp)
{
    const int n = trike_model_nstates(model);
    trike_eval *ev = NULL;
    trike_modal_ws *ws = NULL;
    trike_modes modes = {0};
    trike_json j;
    int rc = trike_json_begin(&j);
    j.plain_keys = 1;
    if (rc == TRIKE_OK) rc = trike_eval_alloc(model, &ev);
    if (rc == TRIKE_OK) rc = trike_modal_ws_alloc(&ws, n);
    if (rc == TRIKE_OK) rc = trike_modes_alloc(&modes, n, trike_model_ncoords(model));
    trike_label *labels = rc == TRIKE_OK ? calloc((size_t)n + 1, sizeof *labels) : NULL;
    if (rc == TRIKE_OK && !labels)
        rc = TRIKE_ENOMEM;
    if (rc != TRIKE_OK) {
        trike_json_abort(&j);
        goto done;
    }
    struct fy_node *o = trike_json_map(&j), *ml = trike_json_seq(&j);
    trike_json_put(&j, o, "format", trike_json_str(&j, "trike-check/1"));
    trike_json_put(&j, o, "model", trike_json_str(&j, model_ref));
    if (nov) /* the model was read with these overrides: the baseline is of that model */
        put_set(&j, o, NULL, 0, ov, nov);
    if (ns >= 2) {
        struct fy_node *s = trike_json_map(&j);
        trike_json_put(&j, s, "from", trike_json_num(&j, speeds[0]));
        trike_json_put(&j, s, "to", trike_json_num(&j, speeds[ns - 1]));
        trike_json_put(&j, s, "points", trike_json_int(&j, 40));
        trike_json_put(&j, o, "sweep", s);
    }
    struct fy_node *t = trike_json_map(&j);
    for (int q = 0; q < NQ; q++)
        put_tol(&j, t, qname[q], &qdefault[q]);
    trike_json_put(&j, o, "tolerances", t);
    for (int i = 0; rc == TRIKE_OK && i < ns; i++) {
        const trike_ss *sys;
        rc = trike_eval_at(ev, speeds[i], &sys, NULL);
        if (rc == TRIKE_OK) rc = trike_modal(&sys->A, TRIKE_MODAL_FULL, &modes, ws);
        if (rc == TRIKE_OK) rc = trike_model_label_modes(model, speeds[i], &modes, labels);
        for (int k = 0; rc == TRIKE_OK && k < modes.count; k++) {
            const char *label = labels[k];
            struct fy_node *m = trike_json_map(&j);
            trike_json_put(&j, m, "speed", trike_json_num(&j, speeds[i]));
            trike_json_put(&j, m, "label", trike_json_str(&j, label));
            trike_json_put(&j, m, "frequency_hz", trike_json_num(&j, modes.mode[k].wn_hz));
            trike_json_put(&j, m, "damping", trike_json_num(&j, modes.mode[k].zeta));
            trike_json_push(&j, ml, m);
        }
    }
    trike_json_put(&j, o, "modes", ml);
    if (rc == TRIKE_OK && ns >= 2) {
        double *u = malloc(40 * sizeof *u);
        trike_sweep sw = {0};
        rc = u ? TRIKE_OK : TRIKE_ENOMEM;
        for (int k = 0; u && k < 40; k++)
            u[k] = speeds[0] + (speeds[ns - 1] - speeds[0]) * k / 39.0;
        if (rc == TRIKE_OK) rc = trike_sweep_run(model, u, 40, NULL, &sw, NULL);
        struct fy_node *cl = trike_json_seq(&j);
        for (int k = 0; rc == TRIKE_OK && k < sw.ncrit; k++) {
            struct fy_node *c = trike_json_map(&j);
            trike_json_put(&j, c, "label", trike_json_str(&j, sw.crit[k].label));
            trike_json_put(&j, c, "kind", trike_json_str(&j, trike_critical_kind_name(sw.crit[k].kind)));
            trike_json_put(&j, c, "speed", trike_json_num(&j, sw.crit[k].speed));
            trike_json_push(&j, cl, c);
        }
        trike_json_put(&j, o, "critical_speeds", cl);
        trike_sweep_free(&sw);
        free(u);
    }
    if (rc == TRIKE_OK)
        rc = trike_json_finish_yaml(&j, o, fp);
    else
        trike_json_discard(&j, o); /* o and all under it leaked (found by test_alloc) */
done:
    free(labels);
    trike_modes_free(&modes);
    trike_modal_ws_free(ws);
    trike_eval_free(ev);
    return rc;
}

static const char *status_text(trike_check_status s)
{
    return s == TRIKE_CHECK_PASS ? "ok" : s == TRIKE_CHECK_FAIL ? "FAIL" : s == TRIKE_CHECK_MISSING ? "MISSING" : "NEW";
}

int trike_check_write(const trike_check_result *res, trike_format fmt, FILE *fp)
{
    if (fmt == TRIKE_FORMAT_JSON) {
        trike_json j;
        if (trike_json_begin(&j) != TRIKE_OK)
            return TRIKE_ENOMEM;
        struct fy_node *o = trike_json_map(&j), *rows = trike_json_seq(&j);
        for (int i = 0; i < res->nrows; i++) {
            const trike_check_row *r = &res->rows[i];
            struct fy_node *m = trike_json_map(&j);
            trike_json_put(&j, m, "name", trike_json_str(&j, r->name));
            trike_json_put(&j, m, "expected", trike_json_num(&j, r->expected));
            trike_json_put(&j, m, "actual", trike_json_num(&j, r->actual));
            trike_json_put(&j, m, "tolerance", trike_json_num(&j, r->tolerance));
            trike_json_put(&j, m, "status", trike_json_str(&j, status_text(r->status)));
            trike_json_push(&j, rows, m);
        }
        trike_json_put(&j, o, "passed", trike_json_bool(&j, res->nfail == 0));
        trike_json_put(&j, o, "failures", trike_json_int(&j, res->nfail));
        trike_json_put(&j, o, "checks", rows);
        return trike_json_finish(&j, o, fp);
    }
    static const char *const hdr[] = {"", "quantity", "expected", "actual", "difference", "tolerance"};
    trike_table *t;
    int rc = trike_table_alloc(&t, 6, hdr);
    for (int k = 2; k < 6 && rc == TRIKE_OK; k++)
        trike_table_set_numeric(t, k);
    const int dg = fmt == TRIKE_FORMAT_CSV ? TRIKE_FMT_EXACT : 6;
    for (int i = 0; rc == TRIKE_OK && i < res->nrows; i++) {
        const trike_check_row *r = &res->rows[i];
        char c[6][160];
        const char *cells[6] = {c[0], c[1], c[2], c[3], c[4], c[5]};
        snprintf(c[0], sizeof c[0], "%s", status_text(r->status));
        snprintf(c[1], sizeof c[1], "%s", r->name);
        trike_fmt_num(c[2], sizeof c[2], r->expected, dg);
        trike_fmt_num(c[3], sizeof c[3], r->actual, dg);
        trike_fmt_num(c[4], sizeof c[4], r->actual - r->expected, dg);
        trike_fmt_num(c[5], sizeof c[5], r->tolerance, dg);
        rc = trike_table_add_row(t, cells);
    }
    if (rc == TRIKE_OK)
        rc = trike_table_write(t, fmt, fp);
    if (rc == TRIKE_OK && fmt != TRIKE_FORMAT_CSV)
        fprintf(fp, "\n%d of %d checks %s\n", res->nfail ? res->nfail : res->nrows, res->nrows,
                res->nfail ? "FAILED" : "passed");
    trike_table_free(t);
    return rc;
}

static void xml_text(FILE *fp, const char *s)
{
    for (; *s; s++) {
        switch (*s) {
        case '<': fputs("&lt;", fp); break;
        case '>': fputs("&gt;", fp); break;
        case '&': fputs("&amp;", fp); break;
        case '"': fputs("&quot;", fp); break;
        case '\'': fputs("&apos;", fp); break;
        default:
            if ((unsigned char)*s >= 0x20 || *s == '\t')
                fputc(*s, fp);
        }
    }
}

int trike_check_write_junit(const trike_check_result *res, const char *suite, FILE *fp)
{
    fprintf(fp, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"trike check\" tests=\"%d\" failures=\"%d\">\n",
            res->nrows, res->nfail);
    fputs("  <testsuite name=\"", fp);
    xml_text(fp, suite);
    fprintf(fp, "\" tests=\"%d\" failures=\"%d\" errors=\"0\" skipped=\"0\">\n", res->nrows, res->nfail);
    for (int i = 0; i < res->nrows; i++) {
        const trike_check_row *r = &res->rows[i];
        fputs("    <testcase classname=\"", fp);
        xml_text(fp, suite);
        fputs("\" name=\"", fp);
        xml_text(fp, r->name);
        fputs("\"", fp);
        if (r->status == TRIKE_CHECK_PASS) {
            fputs("/>\n", fp);
            continue;
        }
        char msg[400];
        if (r->status == TRIKE_CHECK_FAIL)
            snprintf(msg, sizeof msg, "expected %.10g, got %.10g: difference %.3g beyond tolerance %.3g", r->expected,
                     r->actual, r->actual - r->expected, r->tolerance);
        else if (r->status == TRIKE_CHECK_MISSING)
            snprintf(msg, sizeof msg, "expected at %.10g, not found", r->expected);
        else
            snprintf(msg, sizeof msg, "not in the baseline (actual %.10g)", r->actual);
        fputs(">\n      <failure message=\"", fp);
        xml_text(fp, msg);
        fprintf(fp, "\" type=\"%s\"/>\n    </testcase>\n", status_text(r->status));
    }
    fputs("  </testsuite>\n</testsuites>\n", fp);
    return ferror(fp) ? TRIKE_EIO : TRIKE_OK;
}
