/* Writers for modal results and model descriptions (trike/io.h). Tables for people print
 * 6 significant digits; CSV and JSON print 17, which round-trips every double. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "io/format.h"
#include "io/json.h"
#include "trike/io.h"

void trike_mode_label(const trike_mode *mode, const trike_names *labels, char *buf, size_t size)
{
    /* a shape over [q; q'] (second-order models) names the coordinate of a rate entry */
    if (mode->ndominant > 0 && labels && labels->count > 0)
        snprintf(buf, size, "%s", labels->name[mode->dominant[0] % labels->count]);
    else
        snprintf(buf, size, "-");
}


static void dominant_list(const trike_mode *m, const trike_names *coords, const trike_model *md,
                          char *buf, size_t size, const char *sep)
{
    buf[0] = '\0';
    int idx[TRIKE_MODE_MAX_DOMINANT];
    double amp[TRIKE_MODE_MAX_DOMINANT];
    int nd = 0;
    if (md) {
        nd = trike_model_mode_dominant(md, m, idx, amp, TRIKE_MODE_MAX_DOMINANT);
    } else {
        for (; nd < m->ndominant; nd++) {
            idx[nd] = m->dominant[nd];
            amp[nd] = cabs(m->shape[idx[nd]]);
        }
    }
    for (int k = 0; k < nd; k++) {
        int i = idx[k];
        char part[96];
        snprintf(part, sizeof part, "%s%s(%.2f)", k ? sep : "",
                 coords && i < coords->count ? coords->name[i] : "?", amp[k]);
        strncat(buf, part, size - strlen(buf) - 1);
    }
    if (!buf[0])
        snprintf(buf, size, "-");
}

static int modes_json(const trike_modes_report *rep, int nrep, FILE *fp)
{
    trike_json j;
    if (trike_json_begin(&j) != TRIKE_OK)
        return TRIKE_ENOMEM;
    struct fy_node *top = nrep == 1 ? NULL : trike_json_seq(&j);
    struct fy_node *one = NULL;
    for (int r = 0; r < nrep; r++) {
        const trike_modes *ms = rep[r].modes;
        struct fy_node *o = trike_json_map(&j), *arr = trike_json_seq(&j);
        trike_json_put(&j, o, "speed", trike_json_num(&j, rep[r].speed));
        for (int k = 0; k < ms->count; k++) {
            const trike_mode *m = &ms->mode[k];
            struct fy_node *mo = trike_json_map(&j);
            char label[96];
            if (rep[r].mode_labels)
                snprintf(label, sizeof label, "%s", rep[r].mode_labels[k]);
            else if (rep[r].model)
                trike_model_mode_label(rep[r].model, m, label, sizeof label);
            else
                trike_mode_label(m, rep[r].labels ? rep[r].labels : rep[r].coords, label, sizeof label);
            trike_json_put(&j, mo, "eigenvalue", trike_json_complex(&j, m->eigenvalue));
            trike_json_put(&j, mo, "oscillatory", trike_json_bool(&j, m->oscillatory));
            trike_json_put(&j, mo, "wn_hz", trike_json_num(&j, m->wn_hz));
            trike_json_put(&j, mo, "wd_hz", trike_json_num(&j, m->wd_hz));
            trike_json_put(&j, mo, "zeta", trike_json_num(&j, m->zeta));
            trike_json_put(&j, mo, "time_constant", trike_json_num_or_inf(&j, m->time_constant));
            trike_json_put(&j, mo, "stability", trike_json_str(&j, trike_stability_name(m->stability)));
            trike_json_put(&j, mo, "label", trike_json_str(&j, label));
            if (rep[r].nsens > 0) {
                struct fy_node *sn = trike_json_map(&j);
                for (int q = 0; q < rep[r].nsens; q++)
                    trike_json_put(&j, sn, rep[r].sens_key[q],
                                   trike_json_complex(&j, rep[r].sens[(size_t)q * ms->count + k]));
                trike_json_put(&j, mo, "sensitivity", sn);
            }
            if (m->shape) {
                trike_json_put(&j, mo, "cond", trike_json_num_or_inf(&j, m->cond));
                struct fy_node *sh = trike_json_map(&j), *dom = trike_json_seq(&j);
                for (int i = 0; i < ms->ncoord; i++)
                    trike_json_put(&j, sh, rep[r].coords->name[i], trike_json_complex(&j, m->shape[i]));
                int idx[TRIKE_MODE_MAX_DOMINANT];
                double amp[TRIKE_MODE_MAX_DOMINANT];
                int nd = rep[r].model ? trike_model_mode_dominant(rep[r].model, m, idx, amp, TRIKE_MODE_MAX_DOMINANT) : m->ndominant;
                for (int q = 0; q < nd; q++)
                    trike_json_push(&j, dom, trike_json_str(&j, rep[r].coords->name[rep[r].model ? idx[q] : m->dominant[q]]));
                trike_json_put(&j, mo, "shape", sh);
                trike_json_put(&j, mo, "dominant", dom);
            }
            trike_json_push(&j, arr, mo);
        }
        trike_json_put(&j, o, "modes", arr);
        if (top)
            trike_json_push(&j, top, o);
        else
            one = o;
    }
    return trike_json_finish(&j, top ? top : one, fp);
}

int trike_modes_write(const trike_modes_report *rep, int nrep, trike_format fmt, FILE *fp)
{
    if (fmt == TRIKE_FORMAT_JSON)
        return modes_json(rep, nrep, fp);
    const int csv = fmt == TRIKE_FORMAT_CSV, dg = csv ? TRIKE_FMT_EXACT : 6;
    static const char *const hdr_text[] = {"speed [m/s]", "mode", "eigenvalue [1/s]", "wn [Hz]",
                                           "wd [Hz]", "zeta", "tau [s]", "cond", "stability",
                                           "label", "dominant coordinates"};
    static const char *const hdr_csv[] = {"speed_m_s", "mode", "re", "im", "wn_hz", "wd_hz", "zeta",
                                          "time_constant_s", "cond", "stability", "label",
                                          "dominant"};
    const int nbase = csv ? 12 : 11, ns = nrep > 0 ? rep[0].nsens : 0;
    if (ns < 0 || ns > TRIKE_MODES_MAX_SENS)
        return TRIKE_EINVAL;
    const int nc = nbase + (csv ? 2 : 1) * ns;
    const char *hdr[12 + 2 * TRIKE_MODES_MAX_SENS];
    char shdr[2 * TRIKE_MODES_MAX_SENS][96];
    for (int j = 0; j < nbase; j++)
        hdr[j] = csv ? hdr_csv[j] : hdr_text[j];
    for (int q = 0, j = nbase; q < ns; q++) {
        for (int part = 0; part < (csv ? 2 : 1); part++, j++) {
            if (csv)
                snprintf(shdr[j - nbase], sizeof shdr[0], "d_%s_%s", rep[0].sens_key[q], part ? "im" : "re");
            else
                snprintf(shdr[j - nbase], sizeof shdr[0], "d(lambda)/d(%s)", rep[0].sens_key[q]);
            hdr[j] = shdr[j - nbase];
        }
    }
    trike_table *t;
    int rc = trike_table_alloc(&t, nc, hdr);
    if (rc != TRIKE_OK)
        return rc;
    for (int j = 0; j < nc; j++)
        if (!(j == nbase - 1 || j == nbase - 2 || j == nbase - 3))
            trike_table_set_numeric(t, j);
    for (int r = 0; r < nrep && rc == TRIKE_OK; r++) {
        const trike_modes *ms = rep[r].modes;
        for (int k = 0; k < ms->count && rc == TRIKE_OK; k++) {
            const trike_mode *m = &ms->mode[k];
            char c[12 + 2 * TRIKE_MODES_MAX_SENS][160];
            const char *cells[12 + 2 * TRIKE_MODES_MAX_SENS];
            int q = 0;
            trike_fmt_num(c[q++], sizeof c[0], rep[r].speed, dg);
            snprintf(c[q++], sizeof c[0], "%d", k + 1);
            double re = creal(m->eigenvalue), im = cimag(m->eigenvalue);
            if (csv) {
                trike_fmt_num(c[q++], sizeof c[0], re, dg);
                trike_fmt_num(c[q++], sizeof c[0], im, dg);
            } else if (m->oscillatory) {
                snprintf(c[q++], sizeof c[0], "%.6g ± %.6gi", re == 0.0 ? 0.0 : re, im);
            } else {
                trike_fmt_num(c[q++], sizeof c[0], re, dg);
            }
            trike_fmt_num(c[q++], sizeof c[0], m->wn_hz, dg);
            trike_fmt_num(c[q++], sizeof c[0], m->wd_hz, dg);
            trike_fmt_num(c[q++], sizeof c[0], m->zeta, dg);
            trike_fmt_num(c[q++], sizeof c[0], m->time_constant, dg);
            if (m->shape)
                trike_fmt_num(c[q++], sizeof c[0], m->cond, csv ? TRIKE_FMT_EXACT : 3);
            else
                snprintf(c[q++], sizeof c[0], "-");
            snprintf(c[q++], sizeof c[0], "%s", trike_stability_name(m->stability));
            if (rep[r].mode_labels)
                snprintf(c[q], sizeof c[0], "%s", rep[r].mode_labels[k]);
            else if (rep[r].model)
                trike_model_mode_label(rep[r].model, m, c[q], sizeof c[0]);
            else
                trike_mode_label(m, rep[r].labels ? rep[r].labels : rep[r].coords, c[q], sizeof c[0]);
            q++;
            if (m->shape)
                dominant_list(m, rep[r].coords, rep[r].model, c[q++], sizeof c[0], csv ? ";" : " ");
            else
                snprintf(c[q++], sizeof c[0], "-");
            for (int e = 0; e < ns && rep[r].nsens == ns; e++) {
                const double complex v = rep[r].sens[(size_t)e * ms->count + k];
                if (csv) {
                    trike_fmt_num(c[q++], sizeof c[0], creal(v), dg);
                    trike_fmt_num(c[q++], sizeof c[0], cimag(v), dg);
                } else if (m->oscillatory) {
                    snprintf(c[q++], sizeof c[0], "%.6g %c %.6gi", creal(v), cimag(v) < 0 ? '-' : '+', fabs(cimag(v)));
                } else {
                    trike_fmt_num(c[q++], sizeof c[0], creal(v), dg);
                }
            }
            for (int i = 0; i < nc; i++)
                cells[i] = c[i];
            rc = trike_table_add_row(t, cells);
        }
    }
    if (rc == TRIKE_OK)
        rc = trike_table_write(t, fmt, fp);
    trike_table_free(t);
    return rc;
}

/* ---- trike info ------------------------------------------------------------------------- */

static void join_names(const trike_names *n, char *buf, size_t size)
{
    buf[0] = '\0';
    for (int i = 0; i < n->count; i++) {
        if (i)
            strncat(buf, ", ", size - strlen(buf) - 1);
        strncat(buf, n->name[i], size - strlen(buf) - 1);
    }
}

static void powers_text(const trike_model_matrix_info *mi, char *buf, size_t size)
{
    buf[0] = '\0';
    if (mi->defaulted) {
        snprintf(buf, size, "not given: %s", mi->default_identity ? "identity" : "zero");
        return;
    }
    for (int p = TRIKE_SPMAT_PMIN; p <= TRIKE_SPMAT_PMAX; p++)
        if (mi->powers & (1u << (p - TRIKE_SPMAT_PMIN))) {
            char part[24];
            snprintf(part, sizeof part, "%su^%d", buf[0] ? " + " : "", p);
            strncat(buf, part, size - strlen(buf) - 1);
        }
}

int trike_info_write(const trike_model *md, trike_format fmt, FILE *fp)
{
    double u;
    int has_u = trike_model_speed(md, &u);
    if (fmt == TRIKE_FORMAT_JSON) {
        trike_json j;
        if (trike_json_begin(&j) != TRIKE_OK)
            return TRIKE_ENOMEM;
        struct fy_node *o = trike_json_map(&j);
        trike_json_put(&j, o, "name", trike_json_str(&j, trike_model_name(md)));
        trike_json_put(&j, o, "source", trike_json_str(&j, trike_model_source(md)));
        trike_json_put(&j, o, "kind", trike_json_str(&j, trike_kind_name(trike_model_kind(md))));
        trike_json_put(&j, o, "speed", has_u ? trike_json_num(&j, u) : trike_json_null(&j));
        trike_json_put(&j, o, "needs_speed", trike_json_bool(&j, trike_model_needs_speed(md)));
        const char *keys[4] = {"states", "inputs", "outputs", "coordinates"};
        const trike_names *lists[4] = {trike_model_states(md), trike_model_inputs(md),
                                       trike_model_outputs(md), trike_model_coords(md)};
        for (int k = 0; k < 4; k++) {
            struct fy_node *s = trike_json_seq(&j);
            for (int i = 0; i < lists[k]->count; i++)
                trike_json_push(&j, s, trike_json_str(&j, lists[k]->name[i]));
            trike_json_put(&j, o, keys[k], s);
        }
        struct fy_node *mats = trike_json_seq(&j);
        trike_model_matrix_info mi;
        for (int i = 0; trike_model_matrix(md, i, &mi); i++) {
            struct fy_node *m = trike_json_map(&j), *pw = trike_json_seq(&j);
            trike_json_put(&j, m, "name", trike_json_str(&j, mi.name));
            trike_json_put(&j, m, "rows", trike_json_int(&j, mi.rows));
            trike_json_put(&j, m, "cols", trike_json_int(&j, mi.cols));
            for (int p = TRIKE_SPMAT_PMIN; p <= TRIKE_SPMAT_PMAX; p++)
                if (mi.powers & (1u << (p - TRIKE_SPMAT_PMIN)))
                    trike_json_push(&j, pw, trike_json_int(&j, p));
            trike_json_put(&j, m, "speed_powers", pw);
            trike_json_put(&j, m, "default", trike_json_bool(&j, mi.defaulted));
            trike_json_push(&j, mats, m);
        }
        trike_json_put(&j, o, "matrices", mats);
        struct fy_node *pm = trike_json_map(&j);
        const char *pname;
        double pval;
        for (int i = 0; trike_model_param(md, i, &pname, &pval); i++)
            trike_json_put(&j, pm, pname, trike_json_num(&j, pval));
        trike_json_put(&j, o, "parameters", pm);
        trike_json_put(&j, o, "limits", trike_json_null(&j));
        return trike_json_finish(&j, o, fp);
    }
    static const char *const hdr[] = {"property", "value"};
    trike_table *t;
    int rc = trike_table_alloc(&t, 2, hdr);
    if (rc != TRIKE_OK)
        return rc;
    char buf[4096];
    const char *row[2] = {"", buf};
#define ROW(key, ...)                                       \
    do {                                                    \
        row[0] = key;                                       \
        snprintf(buf, sizeof buf, __VA_ARGS__);             \
        if (rc == TRIKE_OK) rc = trike_table_add_row(t, row); \
    } while (0)
    ROW("name", "%s", trike_model_name(md)[0] ? trike_model_name(md) : "-");
    ROW("source", "%s", trike_model_source(md));
    ROW("kind", "%s", trike_kind_name(trike_model_kind(md)));
    if (has_u)
        ROW("nominal speed", "%g m/s (%g km/h)", u, u * 3.6);
    else
        ROW("nominal speed", "none given (analyses default to 0 m/s)");
    ROW("needs speed > 0", "%s", trike_model_needs_speed(md) ? "yes (negative powers of u)" : "no");
    const char *keys[4] = {"states", "inputs", "outputs", "coordinates"};
    const trike_names *lists[4] = {trike_model_states(md), trike_model_inputs(md),
                                   trike_model_outputs(md), trike_model_coords(md)};
    for (int k = 0; k < 4; k++) {
        char names[3500];
        join_names(lists[k], names, sizeof names);
        ROW(keys[k], "%d: %s", lists[k]->count, names);
    }
    trike_model_matrix_info mi;
    for (int i = 0; trike_model_matrix(md, i, &mi); i++) {
        char what[128], key[32];
        powers_text(&mi, what, sizeof what);
        snprintf(key, sizeof key, "matrix %s", mi.name);
        ROW(key, "%dx%d, %s", mi.rows, mi.cols, what);
    }
    const char *pname;
    double pval;
    for (int i = 0; trike_model_param(md, i, &pname, &pval); i++)
        ROW(pname, "%g", pval);
    if (trike_model_kind(md) == TRIKE_KIND_THREE_WHEELER)
        ROW("static limits", "trike limits: skid, tip-over (rigid and with roll), lift-off, understeer");
    else
        ROW("static limits", "none: a %s model has no vehicle geometry", trike_kind_name(trike_model_kind(md)));
#undef ROW
    if (rc == TRIKE_OK)
        rc = trike_table_write(t, fmt, fp);
    trike_table_free(t);
    return rc;
}
