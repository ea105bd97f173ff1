/* The writers of a parameter map (trike/vary.h, lib/study/vary.c): JSON, CSV and the text
 * table. */
#include <math.h>
#include <stdio.h>
#include "io/json.h"
#include "io/table.h"
#include "trike/dtoa.h"
#include "trike/io.h"
#include "trike/vary.h"

static const char *dist_name(trike_vary_dist d)
{
    return d == TRIKE_VARY_NORMAL ? "normal" : d == TRIKE_VARY_UNIFORM ? "uniform" : "grid";
}

static void crit_json(trike_jw *w, const trike_vary_point *pt)
{
    trike_jw_key(w, "critical_speeds");
    trike_jw_open(w, '[');
    for (int c = 0; c < pt->ncrit; c++) {
        const trike_critical *cr = &pt->crit[c];
        trike_jw_open(w, '{');
        trike_jw_key(w, "branch");
        trike_jw_num(w, cr->branch);
        trike_jw_key(w, "label");
        trike_jw_str(w, cr->label);
        trike_jw_key(w, "kind");
        trike_jw_str(w, trike_critical_kind_name(cr->kind));
        trike_jw_key(w, "speed");
        trike_jw_num(w, cr->speed);
        trike_jw_key(w, "eigenvalue");
        trike_jw_complex(w, cr->eigenvalue);
        trike_jw_close(w, '}');
    }
    trike_jw_close(w, ']');
}

static void point_json(trike_jw *w, const trike_vary *v, const trike_vary_point *pt)
{
    trike_jw_open(w, '{');
    trike_jw_key(w, "index");
    trike_jw_num(w, (double)pt->index);
    trike_jw_key(w, "values");
    trike_jw_open(w, '[');
    for (int k = 0; k < v->naxes; k++)
        trike_jw_num(w, pt->value[k]);
    trike_jw_close(w, ']');
    trike_jw_key(w, "onset");
    trike_jw_num(w, pt->onset);
    if (v->nsamples) {
        trike_jw_key(w, "unstable_any");
        trike_jw_bool(w, pt->unstable_any);
        trike_jw_key(w, "unstable_wobble");
        trike_jw_bool(w, pt->unstable_wobble);
        trike_jw_key(w, "least_damping");
        trike_jw_num(w, pt->least_zeta);
    }
    trike_jw_key(w, "unstable");
    trike_jw_open(w, '[');
    for (int q = 0; q < pt->nunstable; q++) {
        trike_jw_open(w, '[');
        trike_jw_num(w, pt->unstable[q][0]);
        trike_jw_num(w, pt->unstable[q][1]);
        trike_jw_close(w, ']');
    }
    trike_jw_close(w, ']');
    crit_json(w, pt);
    trike_jw_close(w, '}');
}

static void provenance_json(trike_jw *w, const trike_vary *v)
{
    const trike_vary_provenance *p = &v->prov;
    char hash[20];
    trike_jw_key(w, "provenance");
    trike_jw_open(w, '{');
    trike_jw_key(w, "trike");
    trike_jw_str(w, p->version);
    trike_jw_key(w, "model");
    trike_jw_str(w, p->model);
    trike_jw_key(w, "model_hash");
    snprintf(hash, sizeof hash, "%016llx", p->model_hash);
    trike_jw_str(w, hash);
    trike_jw_key(w, "set");
    trike_jw_str(w, p->set);
    trike_jw_key(w, "grid");
    trike_jw_open(w, '{');
    trike_jw_key(w, "count");
    trike_jw_num(w, p->grid_count);
    trike_jw_key(w, "hash");
    snprintf(hash, sizeof hash, "%016llx", p->grid_hash);
    trike_jw_str(w, hash);
    trike_jw_close(w, '}');
    if (p->nshard) {
        trike_jw_key(w, "shard");
        trike_jw_open(w, '[');
        trike_jw_num(w, p->shard);
        trike_jw_num(w, p->nshard);
        trike_jw_close(w, ']');
    }
    trike_jw_close(w, '}');
}

static int write_json(const trike_vary *v, FILE *fp)
{
    trike_jw w;
    trike_jw_init(&w, fp);
    trike_jw_open(&w, '{');
    trike_jw_key(&w, "study");
    trike_jw_str(&w, v->nsamples ? "sample" : "map");
    trike_jw_key(&w, "axes");
    trike_jw_open(&w, '[');
    for (int k = 0; k < v->naxes; k++) {
        const trike_vary_axis *ax = &v->axis[k];
        trike_jw_open(&w, '{');
        trike_jw_key(&w, "key");
        trike_jw_str(&w, ax->key);
        trike_jw_key(&w, "distribution");
        trike_jw_str(&w, dist_name(ax->dist));
        trike_jw_key(&w, ax->dist == TRIKE_VARY_NORMAL ? "mean" : ax->dist == TRIKE_VARY_UNIFORM ? "lo" : "first");
        trike_jw_num(&w, ax->a);
        trike_jw_key(&w, ax->dist == TRIKE_VARY_NORMAL ? "sd" : ax->dist == TRIKE_VARY_UNIFORM ? "hi" : "last");
        trike_jw_num(&w, ax->b);
        if (ax->dist == TRIKE_VARY_GRID) {
            trike_jw_key(&w, "values");
            trike_jw_open(&w, '[');
            for (int i = 0; i < ax->n; i++)
                trike_jw_num(&w, trike_vary_value(ax, i));
            trike_jw_close(&w, ']');
        }
        trike_jw_close(&w, '}');
    }
    trike_jw_close(&w, ']');
    if (v->nsamples) {
        trike_jw_key(&w, "seed");
        trike_jw_num(&w, (double)v->seed);
    }
    trike_jw_key(&w, "count");
    trike_jw_num(&w, (double)v->total);
    trike_jw_key(&w, "speeds");
    trike_jw_open(&w, '[');
    trike_jw_num(&w, v->umin);
    trike_jw_num(&w, v->umax);
    trike_jw_close(&w, ']');
    trike_jw_key(&w, v->nsamples ? "samples" : "points");
    trike_jw_open(&w, '[');
    for (int i = 0; i < v->npts; i++)
        point_json(&w, v, &v->pt[i]);
    trike_jw_close(&w, ']');
    if (v->nsamples && v->first == 0 && v->npts == v->total) { /* the whole study's answer */
        trike_vary_summary sm;
        trike_vary_summarize(v, &sm);
        trike_jw_key(&w, "probability_unstable");
        trike_jw_num(&w, sm.p_any);
        trike_jw_key(&w, "confidence_interval");
        trike_jw_open(&w, '[');
        trike_jw_num(&w, sm.ci_any[0]);
        trike_jw_num(&w, sm.ci_any[1]);
        trike_jw_close(&w, ']');
        trike_jw_key(&w, "wobble");
        trike_jw_open(&w, '{');
        trike_jw_key(&w, "probability_unstable");
        trike_jw_num(&w, sm.p_wobble);
        trike_jw_key(&w, "confidence_interval");
        trike_jw_open(&w, '[');
        trike_jw_num(&w, sm.ci_wobble[0]);
        trike_jw_num(&w, sm.ci_wobble[1]);
        trike_jw_close(&w, ']');
        trike_jw_close(&w, '}');
    }
    if (v->prov.present)
        provenance_json(&w, v);
    trike_jw_close(&w, '}');
    trike_jw_end(&w);
    return ferror(fp) ? TRIKE_EIO : TRIKE_OK;
}

/* a Monte Carlo study's table: the answer, then a row per sample */
static int write_samples(const trike_vary *v, trike_format fmt, FILE *fp)
{
    const int csv = fmt == TRIKE_FORMAT_CSV;
    if (!csv && v->first == 0 && v->npts == v->total) {
        trike_vary_summary sm;
        trike_vary_summarize(v, &sm);
        fprintf(fp, "%s%ld samples (seed %llu) over %.10g..%.10g m/s: a mode unstable in %ld, P = %.6g (95 %% interval "
                "%.6g..%.6g); the wobble unstable in %ld, P = %.6g (%.6g..%.6g)\n\n",
                fmt == TRIKE_FORMAT_MD ? "## " : "", sm.n, v->seed, v->umin, v->umax, sm.unstable_any, sm.p_any,
                sm.ci_any[0], sm.ci_any[1], sm.unstable_wobble, sm.p_wobble, sm.ci_wobble[0], sm.ci_wobble[1]);
    }
    const int nc = v->naxes + 5;
    const char *hdr[TRIKE_VARY_MAX_AXES + 5];
    hdr[0] = "sample";
    for (int k = 0; k < v->naxes; k++)
        hdr[1 + k] = v->axis[k].key;
    hdr[v->naxes + 1] = csv ? "onset_m_s" : "onset [m/s]";
    hdr[v->naxes + 2] = csv ? "least_damping" : "least zeta";
    hdr[v->naxes + 3] = csv ? "unstable_any" : "a mode unstable";
    hdr[v->naxes + 4] = csv ? "unstable_wobble" : "wobble unstable";
    trike_table *t;
    if (trike_table_alloc(&t, nc, hdr) != TRIKE_OK)
        return TRIKE_ENOMEM;
    for (int j = 0; j < v->naxes + 3; j++)
        trike_table_set_numeric(t, j);
    int rc = TRIKE_OK;
    for (int i = 0; rc == TRIKE_OK && i < v->npts; i++) {
        const trike_vary_point *pt = &v->pt[i];
        char cells[TRIKE_VARY_MAX_AXES + 3][32];
        const char *row[TRIKE_VARY_MAX_AXES + 5];
        snprintf(cells[0], 32, "%ld", pt->index);
        for (int k = 0; k < v->naxes + 2; k++) {
            const double x = k < v->naxes ? pt->value[k] : k == v->naxes ? pt->onset : pt->least_zeta;
            if (!isfinite(x))
                snprintf(cells[1 + k], 32, "%s", "-");
            else if (csv)
                trike_dtoa(x, cells[1 + k]);
            else
                snprintf(cells[1 + k], 32, "%.6g", x);
        }
        for (int k = 0; k < v->naxes + 3; k++)
            row[k] = cells[k];
        row[v->naxes + 3] = pt->unstable_any ? "yes" : "no";
        row[v->naxes + 4] = pt->unstable_wobble ? "yes" : "no";
        rc = trike_table_add_row(t, row);
    }
    if (rc == TRIKE_OK)
        rc = trike_table_write(t, fmt, fp);
    trike_table_free(t);
    return rc;
}

int trike_io_write_vary(const trike_vary *v, trike_format fmt, FILE *fp)
{
    if (fmt == TRIKE_FORMAT_JSON)
        return write_json(v, fp);
    if (v->nsamples)
        return write_samples(v, fmt, fp);
    const int two = v->naxes == 2, csv = fmt == TRIKE_FORMAT_CSV, nc = two ? 7 : 5;
    static const char *const hdr1[] = {"parameter", "value", "critical speed [m/s]", "mode", "what happens"};
    static const char *const hdr1c[] = {"parameter", "value", "speed_m_s", "label", "kind"};
    static const char *const hdr2[] = {"parameter", "value", "parameter 2", "value 2", "critical speed [m/s]",
                                       "mode", "what happens"};
    static const char *const hdr2c[] = {"parameter", "value", "parameter2", "value2", "speed_m_s", "label", "kind"};
    trike_table *t;
    if (trike_table_alloc(&t, nc, two ? (csv ? hdr2c : hdr2) : (csv ? hdr1c : hdr1)) != TRIKE_OK)
        return TRIKE_ENOMEM;
    for (int j = 0; j < nc; j++)
        if (j == 1 || j == nc - 3 || (two && j == 3))
            trike_table_set_numeric(t, j);
    int rc = TRIKE_OK;
    for (int i = 0; rc == TRIKE_OK && i < v->npts; i++) {
        const trike_vary_point *pt = &v->pt[i];
        if (pt->ncrit == 0) { /* a row still: stable or unstable over the speeds */
            char vv[TRIKE_VARY_MAX_AXES][32];
            for (int k = 0; k < v->naxes; k++) {
                if (csv)
                    trike_dtoa(pt->value[k], vv[k]);
                else
                    snprintf(vv[k], sizeof vv[k], "%g", pt->value[k]);
            }
            const char *what = pt->nunstable ? "unstable over the speeds" : "stable over the speeds";
            const char *c1[5] = {v->axis[0].key, vv[0], "-", "-", what};
            const char *c2[7] = {v->axis[0].key, vv[0], two ? v->axis[1].key : "", two ? vv[1] : "", "-", "-", what};
            rc = trike_table_add_row(t, two ? c2 : c1);
        }
        for (int c = 0; rc == TRIKE_OK && c < pt->ncrit; c++) {
            char sp[32], vv[TRIKE_VARY_MAX_AXES][32];
            if (csv) {
                trike_dtoa(pt->crit[c].speed, sp);
                for (int k = 0; k < v->naxes; k++)
                    trike_dtoa(pt->value[k], vv[k]);
            } else {
                snprintf(sp, sizeof sp, "%.10g", pt->crit[c].speed);
                for (int k = 0; k < v->naxes; k++)
                    snprintf(vv[k], sizeof vv[k], "%g", pt->value[k]);
            }
            const char *kind = csv ? trike_critical_kind_name(pt->crit[c].kind) : trike_critical_kind_text(pt->crit[c].kind);
            const char *c1[5] = {v->axis[0].key, vv[0], sp, pt->crit[c].label, kind};
            const char *c2[7] = {v->axis[0].key, vv[0], two ? v->axis[1].key : "", two ? vv[1] : "", sp,
                                 pt->crit[c].label, kind};
            rc = trike_table_add_row(t, two ? c2 : c1);
        }
    }
    if (rc == TRIKE_OK)
        rc = trike_table_write(t, fmt, fp);
    trike_table_free(t);
    return rc;
}
