/* The writers of a parameter map (trike/vary.h, lib/study/vary.c): JSON, CSV and the text
 * table. */
#include <math.h>
#include <stdio.h>
#include "io/json.h"
#include "io/table.h"
#include "trike/dtoa.h"
#include "trike/io.h"
#include "trike/vary.h"

static int write_json(const trike_vary *v, FILE *fp)
{
    trike_jw w;
    trike_jw_init(&w, fp);
    trike_jw_open(&w, '{');
    trike_jw_key(&w, "axes");
    trike_jw_open(&w, '[');
    for (int k = 0; k < v->naxes; k++) {
        trike_jw_open(&w, '{');
        trike_jw_key(&w, "key");
        trike_jw_str(&w, v->axis[k].key);
        trike_jw_key(&w, "values");
        trike_jw_open(&w, '[');
        for (int i = 0; i < v->axis[k].n; i++)
            trike_jw_num(&w, trike_vary_value(&v->axis[k], i));
        trike_jw_close(&w, ']');
        trike_jw_close(&w, '}');
    }
    trike_jw_close(&w, ']');
    trike_jw_key(&w, "speeds");
    trike_jw_open(&w, '[');
    trike_jw_num(&w, v->umin);
    trike_jw_num(&w, v->umax);
    trike_jw_close(&w, ']');
    trike_jw_key(&w, "points");
    trike_jw_open(&w, '[');
    for (int i = 0; i < v->npts; i++) {
        const trike_vary_point *pt = &v->pt[i];
        trike_jw_open(&w, '{');
        trike_jw_key(&w, "values");
        trike_jw_open(&w, '[');
        for (int k = 0; k < v->naxes; k++)
            trike_jw_num(&w, pt->value[k]);
        trike_jw_close(&w, ']');
        trike_jw_key(&w, "onset");
        trike_jw_num(&w, pt->onset);
        trike_jw_key(&w, "unstable");
        trike_jw_open(&w, '[');
        for (int q = 0; q < pt->nunstable; q++) {
            trike_jw_open(&w, '[');
            trike_jw_num(&w, pt->unstable[q][0]);
            trike_jw_num(&w, pt->unstable[q][1]);
            trike_jw_close(&w, ']');
        }
        trike_jw_close(&w, ']');
        trike_jw_key(&w, "critical_speeds");
        trike_jw_open(&w, '[');
        for (int c = 0; c < pt->ncrit; c++) {
            const trike_critical *cr = &pt->crit[c];
            trike_jw_open(&w, '{');
            trike_jw_key(&w, "branch");
            trike_jw_num(&w, cr->branch);
            trike_jw_key(&w, "label");
            trike_jw_str(&w, cr->label);
            trike_jw_key(&w, "kind");
            trike_jw_str(&w, trike_critical_kind_name(cr->kind));
            trike_jw_key(&w, "speed");
            trike_jw_num(&w, cr->speed);
            trike_jw_key(&w, "eigenvalue");
            trike_jw_complex(&w, cr->eigenvalue);
            trike_jw_close(&w, '}');
        }
        trike_jw_close(&w, ']');
        trike_jw_close(&w, '}');
    }
    trike_jw_close(&w, ']');
    trike_jw_close(&w, '}');
    trike_jw_end(&w);
    return ferror(fp) ? TRIKE_EIO : TRIKE_OK;
}

int trike_io_write_vary(const trike_vary *v, trike_format fmt, FILE *fp)
{
    if (fmt == TRIKE_FORMAT_JSON)
        return write_json(v, fp);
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
