/* Writers for modal results and model descriptions (trike/io.h). Tables for people print
 * 6 significant digits; CSV and JSON print the shortest text that reads back exactly. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "io/format.h"
#include "io/json.h"
#include "io/table.h"
#include "trike/io.h"

/* mode k's dominant coordinates as the report has them: computed with the modes
   (rep->dominance), else the modal analysis's own, by amplitude */
static int dominant_of(const trike_modes_report *rep, int k, int *idx, double *amp)
{
    const trike_mode *m = &rep->modes->mode[k];
    if (rep->dominance) {
        const trike_mode_dominance *d = &rep->dominance[k];
        for (int q = 0; q < d->count; q++) {
            idx[q] = d->idx[q];
            amp[q] = d->amp[q];
        }
        return d->count;
    }
    int nd = 0;
    for (; nd < m->ndominant; nd++) {
        idx[nd] = m->dominant[nd];
        amp[nd] = cabs(m->shape[idx[nd]]);
    }
    return nd;
}

static void dominant_list(const trike_modes_report *rep, int k0, char *buf, size_t size, const char *sep)
{
    const trike_names *coords = rep->coords;
    buf[0] = '\0';
    int idx[TRIKE_MODE_MAX_DOMINANT];
    double amp[TRIKE_MODE_MAX_DOMINANT];
    const int nd = dominant_of(rep, k0, idx, amp);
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

/* one mode of a report as JSON (the keys of DESIGN.md) */
static void mode_json(trike_jw *w, const trike_modes_report *rep, int k)
{
    const trike_modes *ms = rep->modes;
    const trike_mode *m = &ms->mode[k];
    char label[96];
    if (rep->mode_labels)
        snprintf(label, sizeof label, "%s", rep->mode_labels[k]);
    else
        trike_mode_label(m, rep->labels ? rep->labels : rep->coords, label, sizeof label);
    trike_jw_open(w, '{');
    trike_jw_key(w, "eigenvalue");
    trike_jw_complex(w, m->eigenvalue);
    trike_jw_key(w, "oscillatory");
    trike_jw_bool(w, m->oscillatory);
    trike_jw_key(w, "wn_hz");
    trike_jw_num(w, m->wn_hz);
    trike_jw_key(w, "wd_hz");
    trike_jw_num(w, m->wd_hz);
    trike_jw_key(w, "zeta");
    trike_jw_num(w, m->zeta);
    trike_jw_key(w, "time_constant");
    trike_jw_num_or_inf(w, m->time_constant);
    trike_jw_key(w, "stability");
    trike_jw_str(w, trike_stability_name(m->stability));
    trike_jw_key(w, "label");
    trike_jw_str(w, label);
    if (rep->nsens > 0) {
        trike_jw_key(w, "sensitivity");
        trike_jw_open(w, '{');
        for (int q = 0; q < rep->nsens; q++) {
            trike_jw_key(w, rep->sens_key[q]);
            trike_jw_complex(w, rep->sens[(size_t)q * ms->count + k]);
        }
        trike_jw_close(w, '}');
    }
    if (m->shape) {
        trike_jw_key(w, "cond");
        trike_jw_num_or_inf(w, m->cond);
        trike_jw_key(w, "shape");
        trike_jw_open(w, '{');
        for (int i = 0; i < ms->ncoord; i++) {
            trike_jw_key(w, rep->coords->name[i]);
            trike_jw_complex(w, m->shape[i]);
        }
        trike_jw_close(w, '}');
        int idx[TRIKE_MODE_MAX_DOMINANT];
        double amp[TRIKE_MODE_MAX_DOMINANT];
        const int nd = dominant_of(rep, k, idx, amp);
        trike_jw_key(w, "dominant");
        trike_jw_open(w, '[');
        for (int q = 0; q < nd; q++)
            trike_jw_str(w, rep->coords->name[idx[q]]);
        trike_jw_close(w, ']');
    }
    trike_jw_close(w, '}');
}

#define MODES_MAX_COLS (12 + 2 * TRIKE_MODES_MAX_SENS)

struct trike_io_modes_writer {
    trike_format fmt;
    FILE *fp;
    int nrep, added, ns, nc, nbase;
    trike_table *t; /* text and Markdown: the rows until the widths are known */
    trike_jw jw;
};

/* the columns, fixed by the first report's sensitivities */
static int modes_header(trike_io_modes_writer *w, const trike_modes_report *rep0)
{
    static const char *const hdr_text[] = {"speed [m/s]", "mode", "eigenvalue [1/s]", "wn [Hz]",
                                           "wd [Hz]", "zeta", "tau [s]", "cond", "stability",
                                           "label", "dominant coordinates"};
    static const char *const hdr_csv[] = {"speed_m_s", "mode", "re", "im", "wn_hz", "wd_hz", "zeta",
                                          "time_constant_s", "cond", "stability", "label",
                                          "dominant"};
    const int csv = w->fmt == TRIKE_FORMAT_CSV;
    w->nbase = csv ? 12 : 11;
    w->ns = rep0->nsens;
    if (w->ns < 0 || w->ns > TRIKE_MODES_MAX_SENS)
        return TRIKE_EINVAL;
    w->nc = w->nbase + (csv ? 2 : 1) * w->ns;
    const char *hdr[MODES_MAX_COLS];
    char shdr[2 * TRIKE_MODES_MAX_SENS][96];
    int numeric[MODES_MAX_COLS];
    for (int j = 0; j < w->nbase; j++)
        hdr[j] = csv ? hdr_csv[j] : hdr_text[j];
    for (int q = 0, j = w->nbase; q < w->ns; q++) {
        for (int part = 0; part < (csv ? 2 : 1); part++, j++) {
            if (csv)
                snprintf(shdr[j - w->nbase], sizeof shdr[0], "d_%s_%s", rep0->sens_key[q], part ? "im" : "re");
            else
                snprintf(shdr[j - w->nbase], sizeof shdr[0], "d(lambda)/d(%s)", rep0->sens_key[q]);
            hdr[j] = shdr[j - w->nbase];
        }
    }
    for (int j = 0; j < w->nc; j++)
        numeric[j] = !(j == w->nbase - 1 || j == w->nbase - 2 || j == w->nbase - 3);
    if (csv) {
        trike_table_write_row(w->fp, w->fmt, w->nc, hdr, numeric, numeric, 1);
        return TRIKE_OK;
    }
    int rc = trike_table_alloc(&w->t, w->nc, hdr);
    for (int j = 0; rc == TRIKE_OK && j < w->nc; j++)
        if (numeric[j])
            trike_table_set_numeric(w->t, j);
    if (rc == TRIKE_OK) { /* within 120 columns: the label wraps, the coordinates go under the row */
        trike_table_set_wrap(w->t, w->nbase - 2);
        trike_table_set_trailer(w->t, w->nbase - 1);
    }
    return rc;
}

/* the cells of mode k of a report: text (6 digits) or CSV (exact) */
static void mode_cells(const trike_io_modes_writer *w, const trike_modes_report *rep, int k, char c[][160])
{
    const int csv = w->fmt == TRIKE_FORMAT_CSV, dg = csv ? TRIKE_FMT_EXACT : 6;
    const trike_modes *ms = rep->modes;
    const trike_mode *m = &ms->mode[k];
    int q = 0;
    trike_fmt_num(c[q++], 160, rep->speed, dg);
    snprintf(c[q++], 160, "%d", k + 1);
    double re = creal(m->eigenvalue), im = cimag(m->eigenvalue);
    if (csv) {
        trike_fmt_num(c[q++], 160, re, dg);
        trike_fmt_num(c[q++], 160, im, dg);
    } else if (m->oscillatory) {
        snprintf(c[q++], 160, "%.6g ± %.6gi", re == 0.0 ? 0.0 : re, im);
    } else {
        trike_fmt_num(c[q++], 160, re, dg);
    }
    trike_fmt_num(c[q++], 160, m->wn_hz, dg);
    trike_fmt_num(c[q++], 160, m->wd_hz, dg);
    trike_fmt_num(c[q++], 160, m->zeta, dg);
    trike_fmt_num(c[q++], 160, m->time_constant, dg);
    if (m->shape)
        trike_fmt_num(c[q++], 160, m->cond, csv ? TRIKE_FMT_EXACT : 3);
    else
        snprintf(c[q++], 160, "-");
    snprintf(c[q++], 160, "%s", trike_stability_name(m->stability));
    if (rep->mode_labels)
        snprintf(c[q], 160, "%s", rep->mode_labels[k]);
    else
        trike_mode_label(m, rep->labels ? rep->labels : rep->coords, c[q], 160);
    q++;
    if (m->shape)
        dominant_list(rep, k, c[q++], 160, csv ? ";" : " ");
    else
        snprintf(c[q++], 160, "-");
    for (int e = 0; e < w->ns && rep->nsens == w->ns; e++) {
        const double complex v = rep->sens[(size_t)e * ms->count + k];
        if (csv) {
            trike_fmt_num(c[q++], 160, creal(v), dg);
            trike_fmt_num(c[q++], 160, cimag(v), dg);
        } else if (m->oscillatory) {
            snprintf(c[q++], 160, "%.6g %c %.6gi", creal(v), cimag(v) < 0 ? '-' : '+', fabs(cimag(v)));
        } else {
            trike_fmt_num(c[q++], 160, creal(v), dg);
        }
    }
    for (; q < w->nc; q++) /* a report without the first one's sensitivities */
        c[q][0] = '\0';
}

int trike_io_write_modes_begin(trike_io_modes_writer **out, int nrep, trike_format fmt, FILE *fp)
{
    *out = NULL;
    if (nrep < 1 || (fmt != TRIKE_FORMAT_TABLE && fmt != TRIKE_FORMAT_CSV && fmt != TRIKE_FORMAT_MD &&
                     fmt != TRIKE_FORMAT_JSON))
        return TRIKE_EINVAL;
    trike_io_modes_writer *w = calloc(1, sizeof *w);
    if (!w)
        return TRIKE_ENOMEM;
    w->fmt = fmt;
    w->fp = fp;
    w->nrep = nrep;
    trike_jw_init(&w->jw, fp);
    if (fmt == TRIKE_FORMAT_JSON && nrep > 1)
        trike_jw_open(&w->jw, '[');
    *out = w;
    return TRIKE_OK;
}

int trike_io_write_modes_add(trike_io_modes_writer *w, const trike_modes_report *rep)
{
    if (w->added == w->nrep)
        return TRIKE_EINVAL;
    int rc = TRIKE_OK;
    if (w->fmt == TRIKE_FORMAT_JSON) {
        trike_jw_open(&w->jw, '{');
        trike_jw_key(&w->jw, "speed");
        trike_jw_num(&w->jw, rep->speed);
        trike_jw_key(&w->jw, "modes");
        trike_jw_open(&w->jw, '[');
        for (int k = 0; k < rep->modes->count; k++)
            mode_json(&w->jw, rep, k);
        trike_jw_close(&w->jw, ']');
        trike_jw_close(&w->jw, '}');
    } else {
        if (w->added == 0)
            rc = modes_header(w, rep);
        char c[MODES_MAX_COLS][160];
        const char *cells[MODES_MAX_COLS];
        for (int i = 0; i < MODES_MAX_COLS; i++)
            cells[i] = c[i];
        for (int k = 0; rc == TRIKE_OK && k < rep->modes->count; k++) {
            mode_cells(w, rep, k, c);
            if (w->t) {
                rc = trike_table_add_row(w->t, cells);
            } else {
                static const int none[MODES_MAX_COLS];
                trike_table_write_row(w->fp, w->fmt, w->nc, cells, none, none, 0);
            }
        }
    }
    w->added++;
    if (rc == TRIKE_OK && ferror(w->fp))
        rc = TRIKE_EIO;
    return rc;
}

int trike_io_write_modes_end(trike_io_modes_writer *w)
{
    int rc = w->added == w->nrep ? TRIKE_OK : TRIKE_EINVAL;
    if (rc == TRIKE_OK && w->fmt == TRIKE_FORMAT_JSON) {
        if (w->nrep > 1)
            trike_jw_close(&w->jw, ']');
        trike_jw_end(&w->jw);
    } else if (rc == TRIKE_OK && w->t) {
        rc = trike_table_write(w->t, w->fmt, w->fp);
    }
    if (rc == TRIKE_OK && ferror(w->fp))
        rc = TRIKE_EIO;
    trike_io_write_modes_free(w);
    return rc;
}

void trike_io_write_modes_free(trike_io_modes_writer *w)
{
    if (!w)
        return;
    trike_table_free(w->t);
    free(w);
}

int trike_io_write_modes(const trike_modes_report *rep, int nrep, trike_format fmt, FILE *fp)
{
    trike_io_modes_writer *w;
    int rc = trike_io_write_modes_begin(&w, nrep, fmt, fp);
    for (int r = 0; rc == TRIKE_OK && r < nrep; r++)
        rc = trike_io_write_modes_add(w, &rep[r]);
    if (rc != TRIKE_OK) {
        trike_io_write_modes_free(w);
        return rc;
    }
    return trike_io_write_modes_end(w);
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

int trike_io_write_info(const trike_model *md, trike_format fmt, FILE *fp)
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
    trike_table_set_wrap(t, 1); /* long lists over lines, within 120 columns */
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
