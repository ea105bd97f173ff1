/* The writers of the design studies (trike/design.h): boundaries and tolerances, as a text
 * or Markdown report, CSV rows, or JSON (docs/cli.md#boundary, #tune). Numbers in CSV and JSON
 * are shortest round-trip decimals (trike_dtoa). */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "io/json.h"
#include "io/table.h"
#include "trike/design.h"
#include "trike/dtoa.h"
#include "trike/io.h"

static void num(char *buf, double v, int exact)
{
    if (!isfinite(v))
        snprintf(buf, 32, "%s", "-");
    else if (exact)
        trike_dtoa(v, buf);
    else
        snprintf(buf, 32, "%.10g", v);
}

static const char *fold_text(trike_boundary_fold_kind k)
{
    return k == TRIKE_FOLD ? "fold: two critical speeds of the mode meet (a band of instability opens or closes)"
                           : "meeting: an oscillatory and a real critical speed meet (frequency 0, a double zero "
                             "eigenvalue)";
}

static void axis_name(char *buf, size_t n, const char *key, const char *unit)
{
    if (unit[0])
        snprintf(buf, n, "%s [%s]", key, unit);
    else
        snprintf(buf, n, "%s", key);
}

static int boundary_json(const trike_boundary *b, FILE *fp)
{
    trike_jw w;
    trike_jw_init(&w, fp);
    trike_jw_open(&w, '{');
    trike_jw_key(&w, "model");
    trike_jw_str(&w, b->model_name);
    trike_jw_key(&w, "params");
    trike_jw_open(&w, '[');
    for (int k = 0; k < b->nparams; k++) {
        trike_jw_open(&w, '{');
        trike_jw_key(&w, "key");
        trike_jw_str(&w, b->param[k].key);
        trike_jw_key(&w, "unit");
        trike_jw_str(&w, b->unit[k]);
        trike_jw_key(&w, "range");
        trike_jw_open(&w, '[');
        trike_jw_num(&w, b->param[k].lo);
        trike_jw_num(&w, b->param[k].hi);
        trike_jw_close(&w, ']');
        trike_jw_close(&w, '}');
    }
    trike_jw_close(&w, ']');
    trike_jw_key(&w, "speeds");
    trike_jw_open(&w, '[');
    trike_jw_num(&w, b->umin);
    trike_jw_num(&w, b->umax);
    trike_jw_close(&w, ']');
    trike_jw_key(&w, "curves");
    trike_jw_open(&w, '[');
    for (int c = 0; c < b->ncurves; c++) {
        const trike_boundary_curve *cv = &b->curve[c];
        trike_jw_open(&w, '{');
        trike_jw_key(&w, "mode");
        trike_jw_str(&w, cv->mode);
        if (b->nparams == 1) {
            trike_jw_key(&w, "oscillatory");
            trike_jw_num(&w, cv->oscillatory);
        }
        trike_jw_key(&w, "ends");
        trike_jw_open(&w, '[');
        trike_jw_str(&w, trike_boundary_end_name(cv->end[0]));
        trike_jw_str(&w, trike_boundary_end_name(cv->end[1]));
        trike_jw_close(&w, ']');
        trike_jw_key(&w, "points");
        trike_jw_open(&w, '[');
        for (int i = 0; i < cv->npts; i++) {
            trike_jw_open(&w, '[');
            trike_jw_num(&w, cv->pt[i][0]);
            trike_jw_num(&w, cv->pt[i][1]);
            trike_jw_close(&w, ']');
        }
        trike_jw_close(&w, ']');
        trike_jw_close(&w, '}');
    }
    trike_jw_close(&w, ']');
    trike_jw_key(&w, "folds");
    trike_jw_open(&w, '[');
    for (int f = 0; f < b->nfolds; f++) {
        trike_jw_open(&w, '[');
        trike_jw_num(&w, b->fold[f].p);
        trike_jw_num(&w, b->fold[f].u);
        trike_jw_close(&w, ']');
    }
    trike_jw_close(&w, ']');
    trike_jw_key(&w, "fold_info");
    trike_jw_open(&w, '[');
    for (int f = 0; f < b->nfolds; f++) {
        trike_jw_open(&w, '{');
        trike_jw_key(&w, "kind");
        trike_jw_str(&w, b->fold[f].kind == TRIKE_FOLD ? "fold" : "meeting");
        trike_jw_key(&w, "curve");
        trike_jw_num(&w, b->fold[f].curve);
        trike_jw_key(&w, "mode");
        trike_jw_str(&w, b->fold[f].curve >= 0 ? b->curve[b->fold[f].curve].mode : "");
        trike_jw_close(&w, '}');
    }
    trike_jw_close(&w, ']');
    trike_jw_key(&w, "crossings");
    trike_jw_open(&w, '[');
    for (int x = 0; x < b->ncross; x++) {
        trike_jw_open(&w, '{');
        trike_jw_key(&w, "point");
        trike_jw_open(&w, '[');
        trike_jw_num(&w, b->cross[x].p);
        trike_jw_num(&w, b->cross[x].u);
        trike_jw_close(&w, ']');
        trike_jw_key(&w, "curves");
        trike_jw_open(&w, '[');
        trike_jw_num(&w, b->cross[x].curve[0]);
        trike_jw_num(&w, b->cross[x].curve[1]);
        trike_jw_close(&w, ']');
        trike_jw_close(&w, '}');
    }
    trike_jw_close(&w, ']');
    trike_jw_key(&w, "eigendecompositions");
    trike_jw_num(&w, (double)b->neig);
    trike_jw_close(&w, '}');
    trike_jw_end(&w);
    return ferror(fp) ? TRIKE_EIO : TRIKE_OK;
}

/* the text report's head: curves, folds, crossings */
static void boundary_head(const trike_boundary *b, trike_format fmt, FILE *fp)
{
    char a0[200], a1[200];
    axis_name(a0, sizeof a0, b->param[0].key, b->unit[0]);
    if (b->nparams == 2)
        axis_name(a1, sizeof a1, b->param[1].key, b->unit[1]);
    else
        snprintf(a1, sizeof a1, "%s", "speed [m/s]");
    const char *h = fmt == TRIKE_FORMAT_MD ? "## " : "";
    if (b->nparams == 1)
        fprintf(fp, "%sstability boundary of %s over %.10g..%.10g, speeds %.10g..%.10g m/s\n", h, a0, b->param[0].lo,
                b->param[0].hi, b->umin, b->umax);
    else
        fprintf(fp, "%sboundary of the region stable over speeds %.10g..%.10g m/s: %s over %.10g..%.10g, %s over "
                "%.10g..%.10g\n", h, b->umin, b->umax, a0, b->param[0].lo, b->param[0].hi, a1, b->param[1].lo,
                b->param[1].hi);
    fprintf(fp, "%d curve%s, %d fold%s or meeting%s, %d crossing%s; %ld eigendecompositions\n\n", b->ncurves,
            b->ncurves == 1 ? "" : "s", b->nfolds, b->nfolds == 1 ? "" : "s", b->nfolds == 1 ? "" : "s", b->ncross,
            b->ncross == 1 ? "" : "s", b->neig);
    for (int f = 0; f < b->nfolds; f++)
        fprintf(fp, "%s%s = %.10g, speed %.10g m/s (%.6g km/h), %s: %s\n", fmt == TRIKE_FORMAT_MD ? "- " : "",
                b->param[0].key, b->fold[f].p, b->fold[f].u, 3.6 * b->fold[f].u,
                b->fold[f].curve >= 0 ? b->curve[b->fold[f].curve].mode : "", fold_text(b->fold[f].kind));
    for (int x = 0; x < b->ncross; x++)
        fprintf(fp, "%s%s = %.10g, speed %.10g m/s: the critical speeds of %s (curve %d) and %s (curve %d) cross\n",
                fmt == TRIKE_FORMAT_MD ? "- " : "", b->param[0].key, b->cross[x].p, b->cross[x].u,
                b->curve[b->cross[x].curve[0]].mode, b->cross[x].curve[0] + 1, b->curve[b->cross[x].curve[1]].mode,
                b->cross[x].curve[1] + 1);
    if (b->nfolds || b->ncross)
        fputc('\n', fp);
}

int trike_io_write_boundary(const trike_boundary *b, trike_format fmt, FILE *fp)
{
    if (fmt == TRIKE_FORMAT_JSON)
        return boundary_json(b, fp);
    const int csv = fmt == TRIKE_FORMAT_CSV;
    if (!csv)
        boundary_head(b, fmt, fp);
    char a0[200], a1[200];
    axis_name(a0, sizeof a0, b->param[0].key, b->unit[0]);
    if (b->nparams == 2)
        axis_name(a1, sizeof a1, b->param[1].key, b->unit[1]);
    else
        snprintf(a1, sizeof a1, "%s", "speed [m/s]");
    const char *hdr[5] = {"curve", "mode", csv ? b->param[0].key : a0,
                          csv ? (b->nparams == 2 ? b->param[1].key : "speed_m_s") : a1, "end"};
    trike_table *t;
    if (trike_table_alloc(&t, 5, hdr) != TRIKE_OK)
        return TRIKE_ENOMEM;
    trike_table_set_numeric(t, 0);
    trike_table_set_numeric(t, 2);
    trike_table_set_numeric(t, 3);
    int rc = TRIKE_OK;
    for (int c = 0; rc == TRIKE_OK && c < b->ncurves; c++) {
        const trike_boundary_curve *cv = &b->curve[c];
        for (int i = 0; rc == TRIKE_OK && i < cv->npts; i++) {
            char cn[16], x[32], y[32];
            snprintf(cn, sizeof cn, "%d", c + 1);
            num(x, cv->pt[i][0], csv);
            num(y, cv->pt[i][1], csv);
            const char *end = i == 0 ? trike_boundary_end_name(cv->end[0])
                              : i == cv->npts - 1 ? trike_boundary_end_name(cv->end[1]) : "";
            const char *row[5] = {cn, cv->mode, x, y, end};
            rc = trike_table_add_row(t, row);
        }
    }
    if (rc == TRIKE_OK)
        rc = trike_table_write(t, fmt, fp);
    trike_table_free(t);
    return rc == TRIKE_OK && ferror(fp) ? TRIKE_EIO : rc;
}

static const char *limit_text(trike_tune_limit l)
{
    return l == TRIKE_TUNE_SPEC ? "the requirement" : l == TRIKE_TUNE_DOMAIN ? "the model's domain" : "holds to the end";
}

static void require_text(const trike_require *r, char *buf, size_t n)
{
    if (r->kind == TRIKE_REQUIRE_STABLE)
        snprintf(buf, n, "%s", "stable");
    else if (r->kind == TRIKE_REQUIRE_ZETA)
        snprintf(buf, n, "zeta>=%.10g", r->zeta);
    else
        snprintf(buf, n, "zeta(%s)>=%.10g", r->mode, r->zeta);
}

static void side_json(trike_jw *w, const trike_tune_side *s)
{
    trike_jw_open(w, '{');
    trike_jw_key(w, "value");
    trike_jw_num(w, s->value);
    trike_jw_key(w, "limit");
    trike_jw_str(w, s->limit == TRIKE_TUNE_SPEC ? "requirement" : s->limit == TRIKE_TUNE_DOMAIN ? "domain" : "none");
    trike_jw_key(w, "speed");
    trike_jw_num(w, s->speed);
    trike_jw_key(w, "mode");
    if (s->limit == TRIKE_TUNE_SPEC) trike_jw_str(w, s->mode); else trike_jw_num(w, NAN);
    trike_jw_key(w, "margin_slope");
    trike_jw_num(w, s->margin_slope);
    trike_jw_close(w, '}');
}

static int tune_json(const trike_tune *t, FILE *fp)
{
    char req[96];
    require_text(&t->req, req, sizeof req);
    trike_jw w;
    trike_jw_init(&w, fp);
    trike_jw_open(&w, '{');
    trike_jw_key(&w, "model");
    trike_jw_str(&w, t->model_name);
    trike_jw_key(&w, "require");
    trike_jw_str(&w, req);
    trike_jw_key(&w, "speeds");
    trike_jw_open(&w, '[');
    trike_jw_num(&w, t->umin);
    trike_jw_num(&w, t->umax);
    trike_jw_close(&w, ']');
    trike_jw_key(&w, "nominal");
    trike_jw_open(&w, '{');
    trike_jw_key(&w, "margin");
    trike_jw_num(&w, t->nominal_margin);
    trike_jw_key(&w, "meets");
    trike_jw_num(&w, t->nominal_margin < 0);
    trike_jw_key(&w, "speed");
    trike_jw_num(&w, t->nominal_speed);
    trike_jw_key(&w, "mode");
    trike_jw_str(&w, t->nominal_mode);
    trike_jw_close(&w, '}');
    trike_jw_key(&w, "intervals");
    trike_jw_open(&w, '{');
    for (int k = 0; t->nominal_margin < 0 && k < t->nparams; k++) {
        trike_jw_key(&w, t->interval[k].key);
        trike_jw_open(&w, '[');
        for (int s = 0; s < 2; s++)
            trike_jw_num(&w, t->interval[k].side[s].value);
        trike_jw_close(&w, ']');
    }
    trike_jw_close(&w, '}');
    trike_jw_key(&w, "details");
    trike_jw_open(&w, '{');
    for (int k = 0; t->nominal_margin < 0 && k < t->nparams; k++) {
        trike_jw_key(&w, t->interval[k].key);
        trike_jw_open(&w, '{');
        trike_jw_key(&w, "nominal");
        trike_jw_num(&w, t->interval[k].nominal);
        trike_jw_key(&w, "unit");
        trike_jw_str(&w, t->unit[k]);
        trike_jw_key(&w, "below");
        side_json(&w, &t->interval[k].side[0]);
        trike_jw_key(&w, "above");
        side_json(&w, &t->interval[k].side[1]);
        trike_jw_close(&w, '}');
    }
    trike_jw_close(&w, '}');
    if (t->has_extreme) {
        const trike_tune_side *e = &t->extreme;
        trike_jw_key(&w, "extreme");
        trike_jw_open(&w, '{');
        trike_jw_key(&w, "key");
        trike_jw_str(&w, t->interval[t->extreme_param].key);
        trike_jw_key(&w, "value");
        trike_jw_num(&w, e->value);
        trike_jw_key(&w, "limit");
        trike_jw_str(&w, e->limit == TRIKE_TUNE_SPEC ? "requirement" : e->limit == TRIKE_TUNE_DOMAIN ? "domain" : "none");
        trike_jw_key(&w, "speed");
        trike_jw_num(&w, e->speed);
        trike_jw_key(&w, "mode");
        if (e->limit == TRIKE_TUNE_SPEC) trike_jw_str(&w, e->mode); else trike_jw_num(&w, NAN);
        trike_jw_key(&w, "sensitivities");
        trike_jw_open(&w, '{');
        for (int k = 0; k < t->nparams; k++) {
            trike_jw_key(&w, t->interval[k].key);
            trike_jw_num(&w, t->extreme_sens[k]);
        }
        trike_jw_close(&w, '}');
        trike_jw_close(&w, '}');
    }
    trike_jw_key(&w, "eigendecompositions");
    trike_jw_num(&w, (double)t->neig);
    trike_jw_close(&w, '}');
    trike_jw_end(&w);
    return ferror(fp) ? TRIKE_EIO : TRIKE_OK;
}

int trike_io_write_tune(const trike_tune *t, trike_format fmt, FILE *fp)
{
    if (fmt == TRIKE_FORMAT_JSON)
        return tune_json(t, fp);
    const int csv = fmt == TRIKE_FORMAT_CSV;
    char req[96];
    require_text(&t->req, req, sizeof req);
    if (!csv) {
        if (isfinite(t->nominal_margin))
            fprintf(fp, "%srequirement %s over speeds %.10g..%.10g m/s: nominal model %s (margin %.6g 1/s, largest "
                    "at %.10g m/s, %s)\n\n",
                    fmt == TRIKE_FORMAT_MD ? "## " : "", req, t->umin, t->umax,
                    t->nominal_margin < 0 ? "meets it" : "FAILS it", t->nominal_margin, t->nominal_speed,
                    t->nominal_mode);
        else /* every eigenvalue at rounding level: nothing the requirement counts */
            fprintf(fp, "%srequirement %s over speeds %.10g..%.10g m/s: no mode counted at the nominal values (every "
                    "eigenvalue is at rounding level: an integrator's)\n\n",
                    fmt == TRIKE_FORMAT_MD ? "## " : "", req, t->umin, t->umax);
        if (t->nominal_margin >= 0)
            return ferror(fp) ? TRIKE_EIO : TRIKE_OK;
    }
    static const char *const hdr[] = {"parameter", "nominal", "lowest", "limited by", "at [m/s]", "mode", "highest",
                                      "limited by", "at [m/s]", "mode"};
    static const char *const hdrc[] = {"parameter", "nominal", "low", "low_limit", "low_speed_m_s", "low_mode",
                                       "high", "high_limit", "high_speed_m_s", "high_mode"};
    trike_table *tb;
    if (trike_table_alloc(&tb, 10, csv ? hdrc : hdr) != TRIKE_OK)
        return TRIKE_ENOMEM;
    static const int numeric[] = {1, 2, 4, 6, 8};
    for (int q = 0; q < 5; q++)
        trike_table_set_numeric(tb, numeric[q]);
    int rc = TRIKE_OK;
    for (int k = 0; rc == TRIKE_OK && t->nominal_margin < 0 && k < t->nparams; k++) {
        const trike_tune_interval *iv = &t->interval[k];
        char nm[200], v[5][32];
        axis_name(nm, sizeof nm, iv->key, csv ? "" : t->unit[k]);
        num(v[0], iv->nominal, csv);
        num(v[1], iv->side[0].value, csv);
        num(v[2], iv->side[0].speed, csv);
        num(v[3], iv->side[1].value, csv);
        num(v[4], iv->side[1].speed, csv);
        const char *row[10] = {nm, v[0], v[1], limit_text(iv->side[0].limit), v[2],
                               iv->side[0].limit == TRIKE_TUNE_SPEC ? iv->side[0].mode : "-", v[3],
                               limit_text(iv->side[1].limit), v[4],
                               iv->side[1].limit == TRIKE_TUNE_SPEC ? iv->side[1].mode : "-"};
        rc = trike_table_add_row(tb, row);
    }
    if (rc == TRIKE_OK)
        rc = trike_table_write(tb, fmt, fp);
    trike_table_free(tb);
    if (rc == TRIKE_OK && t->has_extreme && !csv) {
        const trike_tune_side *e = &t->extreme;
        const char *key = t->interval[t->extreme_param].key;
        if (e->limit == TRIKE_TUNE_NONE)
            fprintf(fp, "\n%s: no extreme, the requirement holds to the end of the range\n", key);
        else {
            fprintf(fp, "\nextreme %s = %.15g %s (limited by %s", key, e->value, t->unit[t->extreme_param],
                    limit_text(e->limit));
            if (e->limit == TRIKE_TUNE_SPEC)
                fprintf(fp, ": %s at %.10g m/s", e->mode, e->speed);
            fputs(")\n", fp);
            for (int k = 0; k < t->nparams; k++)
                if (k != t->extreme_param && isfinite(t->extreme_sens[k]))
                    fprintf(fp, "  d(%s)/d(%s) = %.6g\n", key, t->interval[k].key, t->extreme_sens[k]);
        }
    }
    return rc == TRIKE_OK && ferror(fp) ? TRIKE_EIO : rc;
}
