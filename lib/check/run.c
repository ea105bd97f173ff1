/* trike check: a baseline recomputed and compared, row by row (trike/check.h; docs/ci.md). */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "check/match.h"
#include "io/baseline.h"
#include "trike/check.h"
#include "trike/margin.h"
#include "trike/sweep.h"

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
    const size_t len = strnlen(name, sizeof w->name - 1); /* a long label is cut */
    memcpy(w->name, name, len);
    w->name[len] = '\0';
    w->expected = e;
    w->actual = a;
    w->tolerance = t;
    w->status = st;
    r->nfail += st != TRIKE_CHECK_PASS;
    return TRIKE_OK;
}

static double tolval(const trike_bl_tol *t, double expected)
{
    return isfinite(expected) ? fmax(t->abs, t->rel * fabs(expected)) : t->abs;
}

/* within the tolerance; "none" (no crossing: inf) holds only against none */
static int compare(trike_check_result *r, const char *name, double e, double a, const trike_bl_tol *t)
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

typedef struct at_speed {
    trike_model_modes *mm;
    const trike_modes *modes;  /* the last speed's, with their labels (owned by mm) */
    const trike_label *labels;
    trike_bl_shape *shapes;
    const trike_bl_mode **bm;
    int *pair, *used;
    double complex *shape; /* ncoords */
} at_speed;

/* the baseline's modes at speed u, from the first row at that speed on: matched (check/match.h),
   compared, and (for --update) given the actual values */
static int modes_at(const trike_model *model, trike_baseline *b, int first, at_speed *w, trike_check_result *out,
                    trike_diag *diag)
{
    const double u = b->m[first].speed;
    trike_modes_report rep;
    int rc = trike_model_modes_at(w->mm, u, &rep, diag);
    if (rc != TRIKE_OK)
        return rc;
    w->modes = rep.modes;
    w->labels = rep.mode_labels;
    const trike_names *coords = trike_model_coords(model);
    for (int k = 0; k < w->modes->count; k++) {
        trike_model_mode_shape(model, &w->modes->mode[k], w->shape);
        trike_baseline_shape(w->shape, coords, &w->shapes[k]);
        w->used[k] = 0;
    }
    int nb = 0;
    int *row = w->pair + b->nm; /* the baseline rows at u (the second half of pair) */
    for (int q = first; q < b->nm; q++)
        if (b->m[q].speed == u) {
            row[nb] = q;
            w->bm[nb++] = &b->m[q];
        }
    rc = trike_check_match(w->bm, nb, w->modes, w->labels, w->shapes, w->pair);
    for (int i = 0; rc == TRIKE_OK && i < nb; i++) {
        trike_bl_mode *m = &b->m[row[i]];
        const int k = w->pair[i];
        char name[160], who[80];
        if (k < 0) {
            snprintf(name, sizeof name, "%s at %g m/s: mode missing", m->label, u);
            rc = add_row(out, name, m->f, NAN, NAN, TRIKE_CHECK_MISSING);
            m->drop = b->prune;
            continue;
        }
        w->used[k] = 1;
        /* a mode whose label changed is compared as the same mode, and says so */
        if (strcmp(m->label, w->labels[k]))
            snprintf(who, sizeof who, "%.36s (now %.36s)", m->label, w->labels[k]);
        else
            snprintf(who, sizeof who, "%s", m->label);
        const trike_mode *c = &w->modes->mode[k];
        snprintf(name, sizeof name, "%s at %g m/s: frequency [Hz]", who, u);
        rc = compare(out, name, m->f, c->wn_hz, &m->tf);
        snprintf(name, sizeof name, "%s at %g m/s: damping ratio", who, u);
        if (rc == TRIKE_OK) rc = compare(out, name, m->z, c->zeta, &m->tz);
        m->f = c->wn_hz; /* the update's values (the rows are written) */
        m->z = c->zeta;
        snprintf(m->label, sizeof m->label, "%s", w->labels[k]);
        m->shape = w->shapes[k];
    }
    for (int k = 0; rc == TRIKE_OK && b->report_new && k < w->modes->count; k++)
        if (!w->used[k]) {
            char name[128];
            snprintf(name, sizeof name, "%.63s at %g m/s: new mode (%.4g Hz)", w->labels[k], u, w->modes->mode[k].wn_hz);
            rc = add_row(out, name, NAN, w->modes->mode[k].wn_hz, NAN, TRIKE_CHECK_NEW);
        }
    return rc;
}

static int check_modes(const trike_model *model, trike_baseline *b, trike_check_result *out, trike_diag *diag)
{
    const int n = trike_model_nstates(model);
    at_speed w = {0};
    w.shapes = calloc((size_t)n + 1, sizeof *w.shapes);
    w.used = calloc((size_t)n + 1, sizeof *w.used);
    w.bm = calloc((size_t)b->nm + 1, sizeof *w.bm);
    w.pair = calloc(2 * (size_t)b->nm + 1, sizeof *w.pair);
    w.shape = calloc((size_t)trike_model_ncoords(model) + 1, sizeof *w.shape);
    int rc = w.shapes && w.used && w.bm && w.pair && w.shape ? TRIKE_OK : TRIKE_ENOMEM;
    if (rc == TRIKE_OK) rc = trike_model_modes_alloc(model, &w.mm);
    /* each distinct speed once, in the baseline's order */
    for (int i = 0; rc == TRIKE_OK && i < b->nm; i++) {
        int first = 1;
        for (int q = 0; q < i; q++)
            first &= b->m[q].speed != b->m[i].speed;
        if (first)
            rc = modes_at(model, b, i, &w, out, diag);
    }
    trike_model_modes_free(w.mm);
    free(w.shapes);
    free(w.used);
    free(w.bm);
    free(w.pair);
    free(w.shape);
    return rc;
}

static int check_crits(const trike_model *model, trike_baseline *b, trike_check_result *out, trike_diag *diag)
{
    if (b->nc == 0)
        return TRIKE_OK;
    double *u = malloc((size_t)b->points * sizeof *u);
    trike_sweep sw = {0};
    int rc = u ? TRIKE_OK : TRIKE_ENOMEM;
    for (int k = 0; u && k < b->points; k++)
        u[k] = b->from + (b->to - b->from) * k / (b->points - 1);
    if (rc == TRIKE_OK) rc = trike_sweep_run(model, u, b->points, NULL, &sw, diag);
    int *used = rc == TRIKE_OK ? calloc((size_t)sw.ncrit + 1, sizeof *used) : NULL;
    if (rc == TRIKE_OK && !used)
        rc = TRIKE_ENOMEM;
    for (int i = 0; rc == TRIKE_OK && i < b->nc; i++) {
        trike_bl_crit *c = &b->c[i];
        int best = -1;
        for (int k = 0; k < sw.ncrit; k++)
            if (!used[k] && !strcmp(sw.crit[k].label, c->label) && !strcmp(trike_critical_kind_name(sw.crit[k].kind), c->kind) &&
                (best < 0 || fabs(sw.crit[k].speed - c->speed) < fabs(sw.crit[best].speed - c->speed)))
                best = k;
        char name[160];
        /* the table's words for the file's kind (trike sweep says the same) */
        const char *what = c->kind;
        for (int q = 0; q < 4; q++)
            if (!strcmp(c->kind, trike_critical_kind_name((trike_critical_kind)q)))
                what = trike_critical_kind_text((trike_critical_kind)q);
        if (best < 0) {
            snprintf(name, sizeof name, "%s: %s: critical speed missing", c->label, what);
            rc = add_row(out, name, c->speed, NAN, NAN, TRIKE_CHECK_MISSING);
            c->drop = b->prune;
            continue;
        }
        used[best] = 1;
        snprintf(name, sizeof name, "%s: %s: critical speed [m/s]", c->label, what);
        rc = compare(out, name, c->speed, sw.crit[best].speed, &c->ts);
        c->speed = sw.crit[best].speed;
    }
    free(used);
    trike_sweep_free(&sw);
    free(u);
    return rc;
}

static int check_margins(const trike_model *model, trike_baseline *b, const char *path, trike_check_result *out,
                         trike_diag *diag)
{
    trike_eval *ev = NULL;
    int rc = b->ng ? trike_eval_alloc(model, &ev) : TRIKE_OK;
    for (int i = 0; rc == TRIKE_OK && i < b->ng; i++) {
        trike_bl_margin *g = &b->g[i];
        const trike_ss *sys;
        rc = trike_eval_at(ev, g->speed, &sys, diag);
        int in = rc == TRIKE_OK ? trike_names_find(&sys->inputs, g->input) : -1;
        int outc = rc == TRIKE_OK ? trike_names_find(&sys->outputs, g->output) : -1;
        if (rc == TRIKE_OK && (in < 0 || outc < 0)) {
            if (diag) {
                int line = 0, col = 0;
                trike_yaml_where(&b->y, g->node, &line, &col);
                snprintf(diag->file, sizeof diag->file, "%s", path);
                diag->line = line;
                diag->column = col;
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
            const double a = mg.has_gm ? mg.gm_db : INFINITY;
            snprintf(name, sizeof name, "%.40s -> %.40s at %g m/s: gain margin [dB]", g->input, g->output, g->speed);
            rc = compare(out, name, g->gm, a, &g->tg);
            g->gm = a;
        }
        if (rc == TRIKE_OK && g->has_pm) {
            const double a = mg.has_pm ? mg.pm_deg : INFINITY;
            snprintf(name, sizeof name, "%.40s -> %.40s at %g m/s: phase margin [deg]", g->input, g->output, g->speed);
            rc = compare(out, name, g->pm, a, &g->tp);
            g->pm = a;
        }
        trike_margins_free(&mg);
        trike_margins_ws_free(mws);
    }
    trike_eval_free(ev);
    return rc;
}

int trike_check_run(const char *path, const trike_override *ov, size_t nov, trike_check_result *out, FILE *update,
                    trike_diag *diag)
{
    return trike_check_run_flags(path, ov, nov, out, update, 0, diag);
}

int trike_check_run_flags(const char *path, const trike_override *ov, size_t nov, trike_check_result *out,
                          FILE *update, unsigned flags, trike_diag *diag)
{
    memset(out, 0, sizeof *out);
    trike_baseline b;
    int rc = trike_baseline_read(path, &b, diag);
    if (rc != TRIKE_OK)
        return rc;
    b.prune = update && (flags & TRIKE_CHECK_PRUNE);
    /* the baseline's overrides, then the caller's, which the update records */
    const size_t nset_read = b.nset;
    for (size_t i = 0; rc == TRIKE_OK && i < nov; i++)
        rc = trike_baseline_add_set(&b, ov[i].key, ov[i].value);
    trike_model *model = NULL;
    if (rc == TRIKE_OK)
        rc = !strcmp(b.model, "default") ? trike_model_read_default(b.set, b.nset, &model, diag)
                                         : trike_model_read_file(b.model, b.set, b.nset, &model, diag);
    if (rc == TRIKE_OK) rc = check_modes(model, &b, out, diag);
    if (rc == TRIKE_OK) rc = check_crits(model, &b, out, diag);
    if (rc == TRIKE_OK) rc = check_margins(model, &b, path, out, diag);
    /* --update: the file with the actual values in it */
    if (rc == TRIKE_OK && update && (rc = trike_baseline_update(&b, nset_read, update)) == TRIKE_ENOTSUP && diag) {
        snprintf(diag->file, sizeof diag->file, "%s", path);
        diag->line = diag->column = 0;
        snprintf(diag->message, sizeof diag->message,
                 "--update cannot make this edit where the values stand, and writing the file new would lose its "
                 "comments: the file is left as it was (remove the comments, or make it again with --init)");
    }
    trike_model_free(model);
    trike_baseline_free(&b);
    if (rc != TRIKE_OK)
        trike_check_free(out);
    return rc;
}
