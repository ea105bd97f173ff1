/* Writers for transfer functions, Bode data and stability margins (trike/io.h). Tables for
 * people print 6 significant digits, CSV and JSON 17. Infinite values print as "inf" in
 * tables and as the documented JSON null / "inf" strings, never as NaN. */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "io/format.h"
#include "trike/sim.h"
#include "io/json.h"
#include "io/table.h"
#include "trike/dtoa.h"
#include "trike/io.h"
#include "linalg/consts.h"


static void root_text(char *buf, size_t size, double complex r)
{
    double re = creal(r), im = cimag(r), mag = cabs(r);
    if (im == 0.0)
        snprintf(buf, size, "%.6g", re == 0.0 ? 0.0 : re);
    else
        snprintf(buf, size, "%.6g %c %.6gi  (wn %.6g Hz, zeta %.4g)", re == 0.0 ? 0.0 : re,
                 im < 0 ? '-' : '+', fabs(im), mag / TRIKE_TWO_PI, mag > 0 ? -re / mag : 0.0);
}

static struct fy_node *complex_list(trike_json *j, const double complex *z, int n)
{
    struct fy_node *s = trike_json_seq(j);
    for (int i = 0; i < n; i++)
        trike_json_push(j, s, trike_json_complex(j, z[i]));
    return s;
}

static struct fy_node *real_list(trike_json *j, const double *x, int n)
{
    struct fy_node *s = trike_json_seq(j);
    for (int i = 0; i < n; i++)
        trike_json_push(j, s, trike_json_num(j, x[i]));
    return s;
}

static void channel_json(trike_json *j, struct fy_node *o, const trike_channel_info *ch)
{
    trike_json_put(j, o, "speed", trike_json_num(j, ch->speed));
    trike_json_put(j, o, "input", trike_json_str(j, ch->input_name));
    trike_json_put(j, o, "output", trike_json_str(j, ch->output_name));
}

/* ---- tf --------------------------------------------------------------------------------- */

int trike_tf_write(const trike_tf *tf, const trike_channel_info *ch, trike_format fmt, FILE *fp)
{
    if (fmt == TRIKE_FORMAT_JSON) {
        trike_json j;
        if (trike_json_begin(&j) != TRIKE_OK)
            return TRIKE_ENOMEM;
        struct fy_node *o = trike_json_map(&j);
        channel_json(&j, o, ch);
        trike_json_put(&j, o, "poles", complex_list(&j, tf->poles, tf->npoles));
        trike_json_put(&j, o, "zeros", complex_list(&j, tf->zeros, tf->nzeros));
        trike_json_put(&j, o, "gain", trike_json_num(&j, tf->gain));
        trike_json_put(&j, o, "num", real_list(&j, tf->num, tf->nzeros + 1));
        trike_json_put(&j, o, "den", real_list(&j, tf->den, tf->npoles + 1));
        trike_json_put(&j, o, "dcgain", trike_json_num_or_inf(&j, tf->dcgain));
        trike_json_put(&j, o, "relative_degree", trike_json_int(&j, tf->reldeg));
        trike_json_put(&j, o, "minimum_phase", trike_json_bool(&j, tf->minimum_phase));
        trike_json_put(&j, o, "zeros_at_origin", trike_json_int(&j, tf->zeros_at_origin));
        trike_json_put(&j, o, "zeros_on_imaginary_axis", trike_json_int(&j, tf->zeros_on_axis));
        trike_json_put(&j, o, "zeros_right_half_plane", trike_json_int(&j, tf->zeros_rhp));
        trike_json_put(&j, o, "integrators", trike_json_int(&j, tf->integrators));
        trike_json_put(&j, o, "identically_zero", trike_json_bool(&j, tf->identically_zero));
        trike_json_put(&j, o, "coefficients_reliable", trike_json_bool(&j, !tf->coeff_warning));
        trike_json_put(&j, o, "minimal", trike_json_bool(&j, tf->minimal));
        trike_json_put(&j, o, "fit", trike_json_num(&j, tf->fit));
        trike_json_put(&j, o, "removed_modes", complex_list(&j, tf->removed, tf->nremoved));
        return trike_json_finish(&j, o, fp);
    }
    const int dg = fmt == TRIKE_FORMAT_CSV ? TRIKE_FMT_EXACT : 6;
    static const char *const hdr[] = {"quantity", "value"};
    trike_table *t;
    int rc = trike_table_alloc(&t, 2, hdr);
    if (rc != TRIKE_OK)
        return rc;
    char val[8192], key[64];
    const char *row[2] = {key, val};
#define ROW(k, ...)                                              \
    do {                                                         \
        snprintf(key, sizeof key, "%s", k);                      \
        snprintf(val, sizeof val, __VA_ARGS__);                  \
        if (rc == TRIKE_OK) rc = trike_table_add_row(t, row);    \
    } while (0)
    ROW("channel", "%s -> %s", ch->input_name, ch->output_name);
    ROW("speed", "%g m/s", ch->speed);
    if (tf->identically_zero) {
        ROW("H(s)", "identically zero: the output does not depend on this input");
    } else {
        char g[64], dc[64];
        trike_fmt_num(g, sizeof g, tf->gain, dg);
        trike_fmt_num(dc, sizeof dc, tf->dcgain, dg);
        ROW("gain k", "%s  (H = k prod(s - z) / prod(s - p))", g);
        ROW("DC gain", "%s%s", dc,
            tf->integrators > 0 ? "  (integrators in the loop)" : tf->integrators < 0 ? "  (zeros at s = 0)" : "");
        ROW("relative degree", "%d", tf->reldeg);
        ROW("minimum phase", "%s", tf->minimum_phase ? "yes"
                                   : tf->zeros_rhp ? "no (a zero in the right half-plane)"
                                   : tf->zeros_at_origin == tf->zeros_on_axis ? "no (a zero at the origin)"
                                                                              : "no (a zero on the imaginary axis)");
        if (tf->zeros_at_origin)
            ROW("zeros at origin", "%d (within the rounding level of s = 0)", tf->zeros_at_origin);
        if (tf->integrators)
            ROW("integrators", "%d", tf->integrators);
    }
    for (int i = 0; i < tf->npoles; i++) {
        char k2[32];
        snprintf(k2, sizeof k2, "pole %d", i + 1);
        root_text(val, sizeof val, tf->poles[i]);
        snprintf(key, sizeof key, "%s", k2);
        if (rc == TRIKE_OK) rc = trike_table_add_row(t, row);
    }
    for (int i = 0; i < tf->nzeros; i++) {
        char k2[32];
        snprintf(k2, sizeof k2, "zero %d", i + 1);
        root_text(val, sizeof val, tf->zeros[i]);
        snprintf(key, sizeof key, "%s", k2);
        if (rc == TRIKE_OK) rc = trike_table_add_row(t, row);
    }
    /* the modes this channel cannot see, kept apart (--full shows them as poles) */
    for (int i = 0; i < tf->nremoved; i++) {
        snprintf(key, sizeof key, "hidden mode %d", i + 1);
        root_text(val, sizeof val, tf->removed[i]);
        strncat(val, i == 0 ? "  (uncontrollable or unobservable: not a pole of H)" : "", sizeof val - strlen(val) - 1);
        if (rc == TRIKE_OK) rc = trike_table_add_row(t, row);
    }
    if (!tf->identically_zero) {
        const char *names[2] = {"num", "den"};
        const double *c[2] = {tf->num, tf->den};
        int nc[2] = {tf->nzeros + 1, tf->npoles + 1};
        for (int q = 0; q < 2; q++) {
            val[0] = '\0';
            for (int i = 0; i < nc[q]; i++) {
                char part[40];
                trike_fmt_num(part, sizeof part, c[q][i], dg);
                strncat(val, i ? " " : "", sizeof val - strlen(val) - 1);
                strncat(val, part, sizeof val - strlen(val) - 1);
            }
            snprintf(key, sizeof key, "%s (s^%d ... s^0)", names[q], nc[q] - 1);
            if (rc == TRIKE_OK) rc = trike_table_add_row(t, row);
        }
        if (tf->coeff_warning)
            ROW("warning", "order %d > %d: the coefficients cannot reproduce H accurately; use "
                "poles, zeros and gain", tf->npoles, TRIKE_TF_COEFF_MAX_ORDER);
    }
    if (fmt != TRIKE_FORMAT_CSV && tf->fit > 1e-6)
        ROW("warning", "the poles, zeros and gain reproduce H only to %.2g of its size (ill-conditioned "
            "zeros); trike bode evaluates H itself", tf->fit);
#undef ROW
    if (rc == TRIKE_OK)
        rc = trike_table_write(t, fmt, fp);
    trike_table_free(t);
    return rc;
}

/* ---- bode ------------------------------------------------------------------------------- */

/* the columns of a Bode result, k-th value of column c */
typedef struct {
    const trike_bode *b;
    int c;
} bode_col;

static double bode_value(const trike_bode *b, int c, size_t k)
{
    switch (c) {
    case 0: return b->w[k] / TRIKE_TWO_PI;
    case 1: return b->w[k];
    case 2: return creal(b->h[k]);
    case 3: return cimag(b->h[k]);
    case 4: return b->mag[k];
    case 5: return b->mag_db[k];
    default: return b->phase_deg[k];
    }
}

static double bode_get(const void *ctx, size_t k)
{
    const bode_col *bc = ctx;
    return bode_value(bc->b, bc->c, k);
}

/* one response as a JSON object, in w's document */
static void bode_json(trike_jw *w, const trike_bode *b, const trike_channel_info *ch)
{
    static const char *const keys[] = {"freq_hz", "w_rad_s", "re", "im", "mag", "mag_db", "phase_deg"};
    trike_jw_open(w, '{');
    trike_jw_key(w, "speed");
    trike_jw_num(w, ch->speed);
    trike_jw_key(w, "input");
    trike_jw_str(w, ch->input_name);
    trike_jw_key(w, "output");
    trike_jw_str(w, ch->output_name);
    for (int c = 0; c < 7; c++) {
        const bode_col bc = {b, c};
        trike_jw_key(w, keys[c]);
        /* re, im, mag, mag_db: "inf" strings for infinities (at a pole) */
        trike_jw_num_array(w, (size_t)b->nw, bode_get, &bc, c >= 2 && c <= 5);
    }
    trike_jw_close(w, '}');
}

/* Written row by row (CSV) or column by column (JSON) from the results, without building a
 * table or a document: 10^4 frequencies took 30 ms and 50 MB through libfyaml's document. */
int trike_bode_write_many(const trike_bode *b, const trike_channel_info *ch, int nb, trike_format fmt, FILE *fp)
{
    static const char *const keys[] = {"speed_m_s", "freq_hz", "w_rad_s", "re", "im", "mag", "mag_db", "phase_deg"};
    static const char *const hdr_t[] = {"f [Hz]", "w [rad/s]", "re", "im", "|H|", "|H| [dB]", "phase [deg]"};
    static const int numeric[8] = {1, 1, 1, 1, 1, 1, 1, 1};
    if (nb < 1)
        return TRIKE_EINVAL;
    if (fmt == TRIKE_FORMAT_JSON) {
        trike_jw w;
        trike_jw_init(&w, fp);
        if (nb > 1)
            trike_jw_open(&w, '[');
        for (int r = 0; r < nb; r++)
            bode_json(&w, &b[r], &ch[r]);
        if (nb > 1)
            trike_jw_close(&w, ']');
        trike_jw_end(&w);
        return ferror(fp) ? TRIKE_EIO : TRIKE_OK;
    }
    if (fmt != TRIKE_FORMAT_CSV && fmt != TRIKE_FORMAT_TABLE && fmt != TRIKE_FORMAT_MD)
        return TRIKE_EINVAL;
    if (fmt == TRIKE_FORMAT_CSV) { /* a line at a time; with several speeds, the speed first */
        const int sp = nb > 1, nc = 7 + sp;
        trike_table_write_row(fp, fmt, nc, keys + 1 - sp, numeric, numeric, 1);
        char line[8 * (TRIKE_DTOA_SIZE + 1) + 2];
        for (int r = 0; r < nb; r++)
            for (int k = 0; k < b[r].nw; k++) {
                size_t len = 0;
                for (int i = 0; i < nc; i++) {
                    len += trike_fmt_exact(line + len, sp && i == 0 ? ch[r].speed : bode_value(&b[r], i - sp, (size_t)k));
                    line[len++] = i + 1 < nc ? ',' : '\r';
                }
                line[len++] = '\n';
                fwrite(line, 1, len, fp);
            }
        return ferror(fp) ? TRIKE_EIO : TRIKE_OK;
    }
    for (int r = 0; r < nb; r++) { /* text and Markdown: a table per speed, its widths first */
        int w[7] = {0};
        char c[7][48];
        const char *cells[7];
        for (int i = 0; i < 7; i++) {
            cells[i] = c[i];
            w[i] = trike_table_width(hdr_t[i], fmt);
        }
        if (r > 0)
            fputc('\n', fp);
        for (int pass = 0; pass < 2; pass++) {
            if (pass == 1) {
                if (fmt == TRIKE_FORMAT_TABLE)
                    fprintf(fp, "# %s -> %s at u = %g m/s\n", ch[r].input_name, ch[r].output_name, ch[r].speed);
                else if (nb > 1)
                    fprintf(fp, "%s -> %s at u = %g m/s\n\n", ch[r].input_name, ch[r].output_name, ch[r].speed);
                trike_table_write_row(fp, fmt, 7, hdr_t, w, numeric, 1);
                trike_table_write_rule(fp, fmt, 7, w, numeric);
            }
            for (int k = 0; k < b[r].nw; k++) {
                for (int i = 0; i < 7; i++)
                    trike_fmt_num(c[i], sizeof c[i], bode_value(&b[r], i, (size_t)k), 6);
                if (pass == 1) {
                    trike_table_write_row(fp, fmt, 7, cells, w, numeric, 0);
                    continue;
                }
                for (int i = 0; i < 7; i++)
                    if ((int)strlen(c[i]) > w[i])
                        w[i] = (int)strlen(c[i]);
            }
        }
    }
    return ferror(fp) ? TRIKE_EIO : TRIKE_OK;
}

int trike_bode_write(const trike_bode *b, const trike_channel_info *ch, trike_format fmt, FILE *fp)
{
    return trike_bode_write_many(b, ch, 1, fmt, fp);
}

/* ---- margins ---------------------------------------------------------------------------- */

static struct fy_node *margins_json(trike_json *j, const trike_margins *mg, const trike_channel_info *ch)
{
    struct fy_node *o = trike_json_map(j);
    channel_json(j, o, ch);
    trike_json_put(j, o, "gm", mg->has_gm ? trike_json_num(j, mg->gm) : trike_json_null(j));
    trike_json_put(j, o, "gm_db", mg->has_gm ? trike_json_num_or_inf(j, mg->gm_db) : trike_json_null(j));
    trike_json_put(j, o, "w_pc", mg->has_gm ? trike_json_num_or_inf(j, mg->w_pc) : trike_json_null(j));
    trike_json_put(j, o, "gm_lower", mg->has_gm_lower ? trike_json_num(j, mg->gm_lower) : trike_json_null(j));
    trike_json_put(j, o, "w_lower", mg->has_gm_lower ? trike_json_num_or_inf(j, mg->w_lower) : trike_json_null(j));
    trike_json_put(j, o, "gm_upper", mg->has_gm_upper ? trike_json_num(j, mg->gm_upper) : trike_json_null(j));
    trike_json_put(j, o, "w_upper", mg->has_gm_upper ? trike_json_num_or_inf(j, mg->w_upper) : trike_json_null(j));
    trike_json_put(j, o, "pm_deg", mg->has_pm ? trike_json_num(j, mg->pm_deg) : trike_json_null(j));
    trike_json_put(j, o, "w_gc", mg->has_pm ? trike_json_num(j, mg->w_gc) : trike_json_null(j));
    trike_json_put(j, o, "delay_margin", mg->has_pm ? trike_json_num(j, mg->delay_margin) : trike_json_null(j));
    trike_json_put(j, o, "stable", trike_json_bool(j, mg->stable));
    struct fy_node *cr = trike_json_seq(j);
    for (int i = 0; i < mg->ncross; i++) {
        const trike_crossing *x = &mg->cross[i];
        struct fy_node *c = trike_json_map(j);
        trike_json_put(j, c, "kind", trike_json_str(j, x->kind == TRIKE_CROSS_GAIN ? "gain" : "phase"));
        trike_json_put(j, c, "w", trike_json_num_or_inf(j, x->w));
        trike_json_put(j, c, "mag", trike_json_num_or_inf(j, x->mag));
        trike_json_put(j, c, "phase_deg", trike_json_num(j, x->phase_deg));
        if (x->kind == TRIKE_CROSS_GAIN) {
            trike_json_put(j, c, "pm_deg", trike_json_num(j, x->margin));
            trike_json_put(j, c, "delay_margin", trike_json_num(j, x->delay));
        } else {
            trike_json_put(j, c, "gm", trike_json_num_or_inf(j, x->margin));
            trike_json_put(j, c, "gm_db", trike_json_num_or_inf(j, 20.0 * log10(x->margin)));
        }
        trike_json_push(j, cr, c);
    }
    trike_json_put(j, o, "crossings", cr);
    return o;
}

int trike_margins_write(const trike_margins *mg, const trike_channel_info *ch, int n,
                        trike_format fmt, FILE *fp)
{
    if (fmt == TRIKE_FORMAT_JSON) {
        trike_json j;
        if (trike_json_begin(&j) != TRIKE_OK)
            return TRIKE_ENOMEM;
        struct fy_node *root = n == 1 ? margins_json(&j, mg, ch) : trike_json_seq(&j);
        for (int i = 0; n > 1 && i < n; i++)
            trike_json_push(&j, root, margins_json(&j, &mg[i], &ch[i]));
        return trike_json_finish(&j, root, fp);
    }
    const int dg = fmt == TRIKE_FORMAT_CSV ? TRIKE_FMT_EXACT : 6;
    int rc;
    trike_table *t;
    if (n > 1) {
        static const char *const hdr_t[] = {"speed [m/s]", "gm", "gm [dB]", "w_pc [rad/s]", "pm [deg]",
                                            "w_gc [rad/s]", "delay [s]", "crossings", "closed loop"};
        static const char *const hdr_c[] = {"speed_m_s", "gm", "gm_db", "w_pc_rad_s", "pm_deg",
                                            "w_gc_rad_s", "delay_margin_s", "crossings", "stable"};
        rc = trike_table_alloc(&t, 9, fmt == TRIKE_FORMAT_CSV ? hdr_c : hdr_t);
        if (rc != TRIKE_OK)
            return rc;
        for (int k = 0; k < 8; k++)
            trike_table_set_numeric(t, k);
        for (int i = 0; i < n && rc == TRIKE_OK; i++) {
            char c[9][48];
            const char *cells[9];
            const trike_margins *m = &mg[i];
            trike_fmt_num(c[0], sizeof c[0], ch[i].speed, dg);
            trike_fmt_num(c[1], sizeof c[1], m->gm, dg);
            trike_fmt_num(c[2], sizeof c[2], m->has_gm ? m->gm_db : INFINITY, dg);
            trike_fmt_num(c[3], sizeof c[3], m->has_gm ? m->w_pc : NAN, dg);
            trike_fmt_num(c[4], sizeof c[4], m->pm_deg, dg);
            trike_fmt_num(c[5], sizeof c[5], m->has_pm ? m->w_gc : NAN, dg);
            trike_fmt_num(c[6], sizeof c[6], m->has_pm ? m->delay_margin : INFINITY, dg);
            snprintf(c[7], sizeof c[7], "%d", m->ncross);
            snprintf(c[8], sizeof c[8], "%s", m->stable ? "stable" : "UNSTABLE");
            for (int k = 0; k < 9; k++)
                cells[k] = c[k];
            rc = trike_table_add_row(t, cells);
        }
    } else {
        static const char *const hdr_t[] = {"crossing", "w [rad/s]", "f [Hz]", "|L|", "phase [deg]", "margin"};
        static const char *const hdr_c[] = {"kind", "w_rad_s", "freq_hz", "mag", "phase_deg", "margin"};
        rc = trike_table_alloc(&t, 6, fmt == TRIKE_FORMAT_CSV ? hdr_c : hdr_t);
        if (rc != TRIKE_OK)
            return rc;
        for (int k = 1; k < 5; k++)
            trike_table_set_numeric(t, k);
        for (int i = 0; i < mg->ncross && rc == TRIKE_OK; i++) {
            const trike_crossing *x = &mg->cross[i];
            char c[6][64];
            const char *cells[6];
            snprintf(c[0], sizeof c[0], "%s", x->kind == TRIKE_CROSS_GAIN ? "gain (|L| = 1)" : "phase (-180 deg)");
            if (fmt == TRIKE_FORMAT_CSV)
                snprintf(c[0], sizeof c[0], "%s", x->kind == TRIKE_CROSS_GAIN ? "gain" : "phase");
            trike_fmt_num(c[1], sizeof c[1], x->w, dg);
            trike_fmt_num(c[2], sizeof c[2], x->w / TRIKE_TWO_PI, dg);
            trike_fmt_num(c[3], sizeof c[3], x->mag, dg);
            trike_fmt_num(c[4], sizeof c[4], x->phase_deg, dg);
            if (fmt == TRIKE_FORMAT_CSV)
                trike_fmt_num(c[5], sizeof c[5], x->margin, TRIKE_FMT_EXACT);
            else if (x->kind == TRIKE_CROSS_GAIN)
                snprintf(c[5], sizeof c[5], "pm %.6g deg, delay %.6g s", x->margin, x->delay);
            else
                snprintf(c[5], sizeof c[5], "gm %.6g (%.4g dB)", x->margin, 20.0 * log10(x->margin));
            for (int k = 0; k < 6; k++)
                cells[k] = c[k];
            rc = trike_table_add_row(t, cells);
        }
        if (rc == TRIKE_OK && fmt != TRIKE_FORMAT_CSV) {
            char gm[256], pm[64], dm[64];
            char lim[160] = "";
            if (mg->has_gm)
                snprintf(gm, sizeof gm, "%.6g (%.4g dB) at %.6g rad/s", mg->gm, mg->gm_db, mg->w_pc);
            else
                snprintf(gm, sizeof gm, "none (inf): the phase never reaches -180 deg");
            if (mg->has_gm_lower && mg->has_gm_upper) /* the headline is one of them */
                snprintf(lim, sizeof lim, "; lower %.6g at %.6g rad/s, upper %.6g at %.6g rad/s", mg->gm_lower,
                         mg->w_lower, mg->gm_upper, mg->w_upper);
            strncat(gm, lim, sizeof gm - strlen(gm) - 1);
            if (mg->has_pm)
                snprintf(pm, sizeof pm, "%.6g deg at %.6g rad/s", mg->pm_deg, mg->w_gc);
            else
                snprintf(pm, sizeof pm, "none (inf): |L| never crosses 1");
            if (mg->has_pm)
                snprintf(dm, sizeof dm, "%.6g s", mg->delay_margin);
            else
                snprintf(dm, sizeof dm, "inf");
            fprintf(fp, "%s%s -> %s at u = %g m/s (loop L, negative feedback)\n"
                        "gain margin   %s\nphase margin  %s\ndelay margin  %s\nclosed loop   %s\n\n",
                    fmt == TRIKE_FORMAT_MD ? "" : "", ch->input_name, ch->output_name, ch->speed, gm,
                    pm, dm, mg->well_posed ? (mg->stable ? "stable" : "UNSTABLE") : "ill-posed (1 + d = 0)");
        }
    }
    if (rc == TRIKE_OK)
        rc = trike_table_write(t, fmt, fp);
    trike_table_free(t);
    return rc;
}

/* ---- limits ------------------------------------------------------------------------------ */
#include "trike/limits.h"

int trike_limits_write(const trike_limits *lim, trike_format fmt, FILE *fp)
{
    const int has_r = lim->radius > 0;
    if (fmt == TRIKE_FORMAT_JSON) {
        trike_json j;
        if (trike_json_begin(&j) != TRIKE_OK)
            return TRIKE_ENOMEM;
        struct fy_node *o = trike_json_map(&j), *sf = trike_json_seq(&j), *yg = trike_json_map(&j);
        trike_json_put(&j, o, "speed", lim->speed > 0 ? trike_json_num(&j, lim->speed) : trike_json_null(&j));
        trike_json_put(&j, o, "radius", has_r ? trike_json_num(&j, lim->radius) : trike_json_null(&j));
        trike_json_put(&j, o, "tip_ay", trike_json_num(&j, lim->tip_ay));
        trike_json_put(&j, o, "tip_ay_g", trike_json_num(&j, lim->tip_ay / TRIKE_G_ACC));
        trike_json_put(&j, o, "tip_speed", has_r ? trike_json_num(&j, lim->tip_speed) : trike_json_null(&j));
        trike_json_put(&j, o, "roll_gradient", trike_json_num(&j, lim->roll_gradient));
        trike_json_put(&j, o, "tip_ay_roll", trike_json_num(&j, lim->tip_ay_roll));
        trike_json_put(&j, o, "tip_speed_roll", has_r ? trike_json_num(&j, lim->tip_speed_roll) : trike_json_null(&j));
        trike_json_put(&j, o, "liftoff_ay", trike_json_num_or_inf(&j, lim->liftoff_ay));
        trike_json_put(&j, o, "liftoff_wheel", trike_json_str(&j, lim->liftoff_wheel));
        trike_json_put(&j, o, "liftoff_speed", has_r ? trike_json_num_or_inf(&j, lim->liftoff_speed) : trike_json_null(&j));
        for (int i = 0; i < lim->nsurf; i++) {
            struct fy_node *s = trike_json_map(&j);
            trike_json_put(&j, s, "surface", trike_json_str(&j, lim->surface[i]));
            trike_json_put(&j, s, "mu", trike_json_num(&j, lim->mu[i]));
            trike_json_put(&j, s, "skid_ay", trike_json_num(&j, lim->skid_ay[i]));
            trike_json_put(&j, s, "skid_speed", has_r ? trike_json_num(&j, lim->skid_speed[i]) : trike_json_null(&j));
            trike_json_put(&j, s, "first", trike_json_str(&j, lim->tips_first[i] ? "lift-off" : "skid"));
            trike_json_push(&j, sf, s);
        }
        trike_json_put(&j, o, "surfaces", sf);
        if (lim->has_understeer) {
            trike_json_put(&j, o, "understeer_gradient", trike_json_num(&j, lim->understeer));
            trike_json_put(&j, o, "understeer_tolerance", trike_json_num(&j, lim->understeer_tol));
            trike_json_put(&j, o, "steer",
                           trike_json_str(&j, lim->neutral ? "neutral" : lim->oversteer ? "oversteer" : "understeer"));
            trike_json_put(&j, o, lim->oversteer ? "critical_speed" : "characteristic_speed",
                           trike_json_num_or_inf(&j, lim->char_speed));
        } else {
            trike_json_put(&j, o, "understeer_gradient", trike_json_null(&j));
        }
        for (int i = 0; i < lim->ninputs; i++)
            trike_json_put(&j, yg, lim->input[i], trike_json_num_or_inf(&j, lim->yaw_gain[i]));
        trike_json_put(&j, o, "yaw_rate_gain", yg);
        return trike_json_finish(&j, o, fp);
    }
    const int dg = fmt == TRIKE_FORMAT_CSV ? TRIKE_FMT_EXACT : 4;
    static const char *const hdr_t[] = {"surface", "mu", "skid a_y [m/s^2]", "skid speed [m/s]", "first"};
    static const char *const hdr_c[] = {"surface", "mu", "skid_ay", "skid_speed", "first"};
    trike_table *t;
    int rc = trike_table_alloc(&t, 5, fmt == TRIKE_FORMAT_CSV ? hdr_c : hdr_t);
    if (rc != TRIKE_OK)
        return rc;
    for (int k = 1; k < 4; k++)
        trike_table_set_numeric(t, k);
    for (int i = 0; i < lim->nsurf && rc == TRIKE_OK; i++) {
        char c[5][48];
        const char *cells[5] = {c[0], c[1], c[2], c[3], c[4]};
        snprintf(c[0], sizeof c[0], "%s", lim->surface[i]);
        trike_fmt_num(c[1], sizeof c[1], lim->mu[i], dg);
        trike_fmt_num(c[2], sizeof c[2], lim->skid_ay[i], dg);
        if (has_r)
            trike_fmt_num(c[3], sizeof c[3], lim->skid_speed[i], dg);
        else
            snprintf(c[3], sizeof c[3], "-");
        snprintf(c[4], sizeof c[4], "%s", lim->tips_first[i] ? "lift-off" : "skid");
        rc = trike_table_add_row(t, cells);
    }
    if (rc == TRIKE_OK && fmt != TRIKE_FORMAT_CSV) {
        const double g = TRIKE_G_ACC;
        fprintf(fp, "tip-over, rigid  a_y = %.4g m/s^2 (%.3g g): T l_s / (2 L h) with T = %.4g m, l_s = %.4g m, "
                    "L = %.4g m, h = %.4g m",
                lim->tip_ay, lim->tip_ay / g, lim->track, lim->cg_to_single_axle, lim->wheelbase, lim->cg_height);
        if (has_r)
            fprintf(fp, "; on R = %g m at %.4g m/s (%.4g km/h)", lim->radius, lim->tip_speed, lim->tip_speed * 3.6);
        fprintf(fp, "\ntip-over, roll   a_y = %.4g m/s^2 (%.3g g): the CG shifted by the roll, %.4g deg per m/s^2",
                lim->tip_ay_roll, lim->tip_ay_roll / g, lim->roll_gradient * 57.29577951308232);
        if (has_r)
            fprintf(fp, "; at %.4g m/s (%.4g km/h)", lim->tip_speed_roll, lim->tip_speed_roll * 3.6);
        fprintf(fp, "\nlift-off         a_y = %.4g m/s^2 (%.3g g): wheel %s, from the steady tyre loads",
                lim->liftoff_ay, lim->liftoff_ay / g, lim->liftoff_wheel);
        if (has_r)
            fprintf(fp, "; at %.4g m/s (%.4g km/h)", lim->liftoff_speed, lim->liftoff_speed * 3.6);
        fputc('\n', fp);
        if (lim->has_understeer && lim->neutral)
            fprintf(fp, "understeer       K = 0 within its rounding level %.2g rad/(m/s^2) (neutral) at u = %g m/s\n",
                    lim->understeer_tol, lim->speed);
        else if (lim->has_understeer)
            fprintf(fp, "understeer       K = %.4g rad/(m/s^2) (%s) at u = %g m/s; %s speed %.4g m/s (%.4g km/h)\n",
                    lim->understeer, lim->oversteer ? "oversteer" : "understeer", lim->speed,
                    lim->oversteer ? "critical" : "characteristic", lim->char_speed, lim->char_speed * 3.6);
        else
            fprintf(fp, "understeer       not computed (%s)\n", lim->speed > 0 ? "no steer input" : "no speed: give --speed");
        if (lim->ninputs > 0) {
            fprintf(fp, "yaw-rate gains   at u = %g m/s:", lim->speed);
            for (int i = 0; i < lim->ninputs; i++)
                fprintf(fp, "%s %s %.4g", i ? "," : "", lim->input[i], lim->yaw_gain[i]);
            fprintf(fp, " ((rad/s) per input unit)\n");
        }
        fputc('\n', fp);
    }
    if (rc == TRIKE_OK)
        rc = trike_table_write(t, fmt, fp);
    trike_table_free(t);
    return rc;
}

/* ---- sweep ------------------------------------------------------------------------------- */
#include "trike/sweep.h"

/* The sweep's JSON is written as it goes, in the layout libfyaml's emitter gives the other
 * writers (two-space indent, one value per line): a 10^5-speed sweep has 3.4 million numbers,
 * and building them into a document first took 24 s where this takes a few. */
static const char spaces[] = "                                "; /* 16 levels */

static void json_indent(FILE *fp, int level)
{
    fwrite(spaces, 1, (size_t)(2 * level), fp);
}

/* "<indent>v,\n" at buf; returns its length */
static size_t num_line(char *buf, int level, double v, int last)
{
    memcpy(buf, spaces, (size_t)(2 * level));
    size_t k = (size_t)(2 * level);
    k += trike_json_format_num(v, buf + k);
    if (!last)
        buf[k++] = ',';
    buf[k++] = '\n';
    return k;
}

static void json_num_line(FILE *fp, int level, double v, int last)
{
    char buf[128];
    fwrite(buf, 1, num_line(buf, level, v, last), fp);
}

/* [re, im] on four lines at buf; returns the length (at most 4 * level + 2 * 40 + 12) */
static size_t complex_lines(char *buf, int level, double complex z, int last)
{
    size_t k = (size_t)(2 * level);
    memcpy(buf, spaces, k);
    buf[k++] = '[';
    buf[k++] = '\n';
    k += num_line(buf + k, level + 1, creal(z), 0);
    k += num_line(buf + k, level + 1, cimag(z), 1);
    memcpy(buf + k, spaces, (size_t)(2 * level));
    k += (size_t)(2 * level);
    buf[k++] = ']';
    if (!last)
        buf[k++] = ',';
    buf[k++] = '\n';
    return k;
}

static void json_str_field(FILE *fp, int level, const char *key, const char *val)
{
    char buf[6 * sizeof(((trike_sweep_provenance *)0)->model) + 64]; /* labels, kinds, the model's name */
    trike_json_quote(val, buf, sizeof buf);
    json_indent(fp, level);
    fprintf(fp, "\"%s\": %s,\n", key, buf);
}

/* a spooled sweep is read a block at a time */
enum { SWEEP_BLOCK = 4096, POINT_TEXT = 256 };

/* A block of a branch's eigenvalues as JSON lines. Formatting is most of the JSON's cost
   beyond the sweep, and the machine's other cores are idle by then: two blocks are formatted
   at once (one by a helper thread) while a third thread writes the two before them; the bytes
   are written in order, the same for any number of cores. */
typedef struct eig_text {
    const double complex *z;
    int m, last; /* values; whether the block ends the branch */
    char *text;
    size_t len;
    FILE *fp;
} eig_text;

static void *format_eigs(void *arg)
{
    eig_text *t = arg;
    t->len = 0;
    for (int k = 0; k < t->m; k++)
        t->len += complex_lines(t->text + t->len, 4, t->z[k], t->last && k + 1 == t->m);
    return NULL;
}

static void *write_eigs(void *arg)
{
    eig_text *t = arg;
    fwrite(t[0].text, 1, t[0].len, t[0].fp);
    fwrite(t[1].text, 1, t[1].len, t[1].fp);
    return NULL;
}

/* branch b's "eigenvalues" lines; eb: 4 x SWEEP_BLOCK values, text: 4 x SWEEP_BLOCK x
   POINT_TEXT bytes (two pairs of blocks: one being formatted, one being written) */
static int branch_lines(const trike_sweep *sw, int b, double complex *eb, char *text, int threads, FILE *fp)
{
    int rc = TRIKE_OK, writing = 0, par = 0;
    eig_text t[2][2];
    pthread_t wr;
    for (int k0 = 0; rc == TRIKE_OK && k0 < sw->npts; k0 += 2 * SWEEP_BLOCK, par ^= 1) {
        eig_text *p = t[par];
        for (int h = 0; h < 2; h++) {
            const size_t slot = (size_t)(2 * par + h);
            const int a = k0 + h * SWEEP_BLOCK, m = a >= sw->npts ? 0 : sw->npts - a < SWEEP_BLOCK ? sw->npts - a : SWEEP_BLOCK;
            p[h] = (eig_text){eb + slot * SWEEP_BLOCK, m, a + m == sw->npts, text + slot * SWEEP_BLOCK * POINT_TEXT, 0, fp};
            if (m > 0 && rc == TRIKE_OK)
                rc = trike_sweep_branch(sw, b, a, m, eb + slot * SWEEP_BLOCK);
        }
        if (rc != TRIKE_OK)
            break;
        pthread_t th;
        const int two = threads > 1 && p[1].m > 0 && pthread_create(&th, NULL, format_eigs, &p[1]) == 0;
        format_eigs(&p[0]);
        if (two)
            pthread_join(th, NULL);
        else
            format_eigs(&p[1]);
        if (writing)
            pthread_join(wr, NULL);
        writing = threads > 1 && pthread_create(&wr, NULL, write_eigs, p) == 0;
        if (!writing)
            write_eigs(p);
    }
    if (writing)
        pthread_join(wr, NULL);
    return rc;
}

static int sweep_json(const trike_sweep *sw, int nk, const char *const *keys, const double *dudp, FILE *fp)
{
    const int n = sw->n;
    double *ub = malloc(SWEEP_BLOCK * sizeof *ub);
    double complex *eb = malloc(4 * SWEEP_BLOCK * sizeof *eb);
    char *text = malloc((size_t)4 * SWEEP_BLOCK * POINT_TEXT);
    const long cores = sysconf(_SC_NPROCESSORS_ONLN);
    int rc = ub && eb && text ? TRIKE_OK : TRIKE_ENOMEM;
    fputs("{\n  \"speeds\": [", fp);
    fputs(sw->npts ? "\n" : "]", fp);
    for (int k0 = 0; rc == TRIKE_OK && k0 < sw->npts; k0 += SWEEP_BLOCK) {
        const int m = sw->npts - k0 < SWEEP_BLOCK ? sw->npts - k0 : SWEEP_BLOCK;
        rc = trike_sweep_points(sw, k0, m, ub, NULL);
        for (int k = 0; rc == TRIKE_OK && k < m; k++)
            json_num_line(fp, 2, ub[k], k0 + k + 1 == sw->npts);
    }
    if (sw->npts)
        fputs("  ]", fp);
    fputs(",\n  \"branches\": [", fp);
    fputs(n ? "\n" : "]", fp);
    for (int b = 0; rc == TRIKE_OK && b < n; b++) {
        fputs("    {\n", fp);
        json_str_field(fp, 3, "label", sw->label[b]);
        fputs("      \"eigenvalues\": [", fp);
        fputs(sw->npts ? "\n" : "]", fp);
        rc = branch_lines(sw, b, eb, text, cores > 1 ? 2 : 1, fp);
        fputs(sw->npts ? "      ]\n" : "\n", fp);
        fputs(b + 1 < n ? "    },\n" : "    }\n", fp);
    }
    free(ub);
    free(eb);
    free(text);
    if (rc != TRIKE_OK)
        return rc;
    if (n)
        fputs("  ]", fp);
    fputs(",\n  \"critical_speeds\": [", fp);
    fputs(sw->ncrit ? "\n" : "]", fp);
    for (int i = 0; i < sw->ncrit; i++) {
        const trike_critical *c = &sw->crit[i];
        fputs("    {\n", fp);
        fprintf(fp, "      \"branch\": %d,\n", c->branch);
        json_str_field(fp, 3, "label", c->label);
        json_str_field(fp, 3, "kind", trike_critical_kind_name(c->kind));
        char buf[40];
        trike_json_format_num(c->speed, buf);
        fprintf(fp, "      \"speed\": %s,\n      \"eigenvalue\": [\n", buf);
        json_num_line(fp, 4, creal(c->eigenvalue), 0);
        json_num_line(fp, 4, cimag(c->eigenvalue), 1);
        fputs(nk ? "      ],\n      \"sensitivity\": {\n" : "      ]\n", fp);
        for (int q = 0; q < nk; q++) {
            const double v = dudp[(size_t)i * nk + q];
            trike_json_format_num(v, buf);
            char key[6 * 96 + 8];
            trike_json_quote(keys[q], key, sizeof key);
            json_indent(fp, 4);
            fprintf(fp, "%s: %s%s\n", key, buf, q + 1 < nk ? "," : ""); /* null if not finite */
        }
        if (nk)
            fputs("      }\n", fp);
        fputs(i + 1 < sw->ncrit ? "    },\n" : "    }\n", fp);
    }
    if (sw->ncrit)
        fputs("  ]", fp);
    if (sw->prov.present) { /* where the sweep came from (trike merge checks it) */
        const trike_sweep_provenance *p = &sw->prov;
        char buf[40];
        fputs(",\n  \"provenance\": {\n", fp);
        json_str_field(fp, 2, "trike", p->version);
        json_str_field(fp, 2, "model", p->model);
        fprintf(fp, "    \"model_hash\": \"%016llx\",\n", p->model_hash);
        char set[6 * sizeof p->set + 8];
        trike_json_quote(p->set, set, sizeof set);
        fprintf(fp, "    \"set\": %s,\n    \"grid\": {\n      \"count\": %d,\n", set, p->grid_count);
        trike_json_format_num(p->grid_first, buf);
        fprintf(fp, "      \"first\": %s,\n", buf);
        trike_json_format_num(p->grid_last, buf);
        fprintf(fp, "      \"last\": %s,\n      \"hash\": \"%016llx\"\n    }", buf, p->grid_hash);
        if (p->nshard > 0)
            fprintf(fp, ",\n    \"shard\": [\n      %d,\n      %d\n    ]", p->shard, p->nshard);
        fputs("\n  }", fp);
    }
    fputs("\n}\n", fp);
    return ferror(fp) ? TRIKE_EIO : TRIKE_OK;
}

int trike_sweep_write(const trike_sweep *sw, trike_format fmt, FILE *fp)
{
    return trike_sweep_write_sens(sw, 0, NULL, NULL, fmt, fp);
}

int trike_sweep_write_sens(const trike_sweep *sw, int nk, const char *const *keys, const double *dudp,
                           trike_format fmt, FILE *fp)
{
    const int n = sw->n;
    if (nk < 0 || nk > TRIKE_MODES_MAX_SENS || (nk && fmt == TRIKE_FORMAT_CSV))
        return TRIKE_EINVAL;
    if (fmt == TRIKE_FORMAT_JSON)
        return sweep_json(sw, nk, keys, dudp, fp);
    trike_table *t;
    int rc;
    if (fmt == TRIKE_FORMAT_CSV) { /* a row at a time (a table of strings took 380 MB for 10^5 speeds) */
        static const char *const hdr[] = {"speed_m_s", "branch", "label", "re", "im"};
        static const int none[5];
        trike_table_write_row(fp, fmt, 5, hdr, none, none, 1);
        double *ub = malloc(SWEEP_BLOCK * sizeof *ub);
        double complex *eb = malloc((size_t)SWEEP_BLOCK * (size_t)(n > 0 ? n : 1) * sizeof *eb);
        rc = ub && eb ? TRIKE_OK : TRIKE_ENOMEM;
        for (int k0 = 0; rc == TRIKE_OK && k0 < sw->npts; k0 += SWEEP_BLOCK) {
            const int m = sw->npts - k0 < SWEEP_BLOCK ? sw->npts - k0 : SWEEP_BLOCK;
            rc = trike_sweep_points(sw, k0, m, ub, eb);
            for (int k = 0; rc == TRIKE_OK && k < m; k++)
                for (int b = 0; b < n; b++) {
                    char c[5][64];
                    const char *cells[5] = {c[0], c[1], sw->label[b], c[3], c[4]};
                    trike_fmt_exact(c[0], ub[k]);
                    snprintf(c[1], sizeof c[1], "%d", b);
                    trike_fmt_exact(c[3], creal(eb[(size_t)k * n + b]));
                    trike_fmt_exact(c[4], cimag(eb[(size_t)k * n + b]));
                    trike_table_write_row(fp, fmt, 5, cells, none, none, 0);
                }
        }
        free(ub);
        free(eb);
        if (rc != TRIKE_OK)
            return rc;
        return ferror(fp) ? TRIKE_EIO : TRIKE_OK;
    } else {
        const char *hdr[5 + TRIKE_MODES_MAX_SENS] = {"critical speed [m/s]", "[km/h]", "mode", "what happens",
                                                     "eigenvalue there [1/s]"};
        char sh[TRIKE_MODES_MAX_SENS][96];
        for (int q = 0; q < nk; q++) {
            snprintf(sh[q], sizeof sh[q], "d(speed)/d(%s)", keys[q]);
            hdr[5 + q] = sh[q];
        }
        rc = trike_table_alloc(&t, 5 + nk, hdr);
        if (rc == TRIKE_OK) {
            trike_table_set_numeric(t, 0);
            trike_table_set_numeric(t, 1);
            for (int q = 0; q < nk; q++)
                trike_table_set_numeric(t, 5 + q);
        }
        for (int i = 0; rc == TRIKE_OK && i < sw->ncrit; i++) {
            const trike_critical *c = &sw->crit[i];
            char cc[5 + TRIKE_MODES_MAX_SENS][96];
            const char *cells[5 + TRIKE_MODES_MAX_SENS];
            for (int q = 0; q < 5 + nk; q++)
                cells[q] = cc[q];
            for (int q = 0; q < nk; q++) {
                const double v = dudp[(size_t)i * nk + q];
                if (isfinite(v))
                    snprintf(cc[5 + q], sizeof cc[0], "%.6g", v);
                else
                    snprintf(cc[5 + q], sizeof cc[0], "-");
            }
            snprintf(cc[0], sizeof cc[0], "%.10g", c->speed);
            snprintf(cc[1], sizeof cc[1], "%.6g", c->speed * 3.6);
            snprintf(cc[2], sizeof cc[2], "%s", c->label);
            snprintf(cc[3], sizeof cc[3], "%s",
                     c->kind == TRIKE_CRIT_DESTABILISING ? "becomes unstable"
                     : c->kind == TRIKE_CRIT_STABILISING ? "becomes stable"
                     : c->kind == TRIKE_CRIT_REAL_TO_COMPLEX ? "real pair turns oscillatory"
                                                             : "oscillation turns into a real pair");
            snprintf(cc[4], sizeof cc[4], "%.6g %c %.6gi", creal(c->eigenvalue), cimag(c->eigenvalue) < 0 ? '-' : '+',
                     fabs(cimag(c->eigenvalue)));
            rc = trike_table_add_row(t, cells);
        }
        double ua = 0.0, ub = 0.0;
        if (rc == TRIKE_OK && sw->npts > 0) rc = trike_sweep_points(sw, 0, 1, &ua, NULL);
        if (rc == TRIKE_OK && sw->npts > 0) rc = trike_sweep_points(sw, sw->npts - 1, 1, &ub, NULL);
        if (rc == TRIKE_OK)
            fprintf(fp, "critical speeds over %.6g..%.6g m/s (%d speeds after refinement)%s\n",
                    ua, ub, sw->npts, sw->ncrit ? "" : ": none");
    }
    if (rc == TRIKE_OK && (fmt == TRIKE_FORMAT_CSV || sw->ncrit > 0))
        rc = trike_table_write(t, fmt, fp);
    trike_table_free(t);
    return rc;
}

/* ---- ride --------------------------------------------------------------------------------- */
#include "trike/ride.h"

static double ride_at(const void *ctx, size_t k)
{
    return ((const double *)ctx)[k];
}

/* the samples of a ride, from its arrays or from its stream */
typedef struct {
    const trike_ride *r;     /* the metrics, and the histories when rs is NULL */
    trike_ride_stream *rs;
    double *blk;             /* a block of 5 + 2 ntravel columns */
} ride_src;

/* samples k0 .. k0 + nk: column c (0 t, 1 road, 2 body, 3 acc, 4 accw) at
 * dst[c * TRIKE_RIDE_BLOCK + k], then travel and tyre (nk x ntravel each) */
static int ride_block(ride_src *s, int k0, int nk, double *dst)
{
    const int nq = s->r->ntravel;
    double *col[5];
    for (int c = 0; c < 5; c++)
        col[c] = dst + (size_t)c * TRIKE_RIDE_BLOCK;
    double *trav = dst + (size_t)5 * TRIKE_RIDE_BLOCK, *tyre = trav + (size_t)nq * TRIKE_RIDE_BLOCK;
    if (s->rs)
        return trike_ride_stream_fill(s->rs, k0, nk, col[0], col[1], col[2], col[3], col[4], trav, tyre);
    const double *src[5] = {s->r->t, s->r->road, s->r->body, s->r->acc, s->r->accw};
    for (int c = 0; c < 5; c++)
        memcpy(col[c], src[c] + k0, (size_t)nk * sizeof(double));
    memcpy(trav, s->r->travel + (size_t)k0 * nq, (size_t)nk * nq * sizeof(double));
    memcpy(tyre, s->r->tyre + (size_t)k0 * nq, (size_t)nk * nq * sizeof(double));
    return TRIKE_OK;
}

static int ride_write(ride_src *s, double speed, trike_format fmt, FILE *fp)
{
    const trike_ride *r = s->r;
    const int nq = r->ntravel, nt = r->nt;
    int rc = TRIKE_OK;
    if (fmt == TRIKE_FORMAT_JSON) {
        trike_jw w;
        trike_jw_init(&w, fp);
        trike_jw_open(&w, '{');
        const char *const mk[] = {"speed", "road_amplitude", "peak_ratio", "settling_time", "peak_acc",
                                  "rms_acc", "aw_rms", "aw_rms_freq", "vdv"};
        const double mv[] = {speed, r->road_amplitude, r->peak_ratio, r->settling_time, r->peak_acc,
                             r->rms_acc, r->aw_rms, r->aw_rms_freq, r->vdv};
        for (int i = 0; i < 9; i++) {
            trike_jw_key(&w, mk[i]);
            trike_jw_num(&w, mv[i]);
        }
        trike_jw_key(&w, "comfort");
        trike_jw_str(&w, r->comfort);
        for (int part = 0; part < 2; part++) {
            trike_jw_key(&w, part ? "max_tyre_force" : "max_travel");
            trike_jw_open(&w, '{');
            for (int q = 0; q < nq; q++) {
                trike_jw_key(&w, r->travel_name[q]);
                trike_jw_num(&w, part ? r->max_tyre[q] : r->max_travel[q]);
            }
            trike_jw_close(&w, '}');
        }
        fputs(",\n", fp);
        /* the five series are columns: as many per pass over the samples as fit the budget */
        const char *const sk[] = {"t", "road", "body", "body_acc", "body_acc_weighted"};
        const long per = TRIKE_SIM_STREAM_BUDGET / (nt > 0 ? nt : 1);
        const int group = per < 1 ? 1 : per > 5 ? 5 : (int)per;
        double *cols = malloc((size_t)group * (size_t)(nt > 0 ? nt : 1) * sizeof *cols);
        if (!cols)
            return TRIKE_ENOMEM;
        for (int c0 = 0; c0 < 5 && rc == TRIKE_OK; c0 += group) {
            const int c1 = c0 + group < 5 ? c0 + group : 5;
            for (int k0 = 0, nk; rc == TRIKE_OK && k0 < nt; k0 += nk) {
                nk = nt - k0 < TRIKE_RIDE_BLOCK ? nt - k0 : TRIKE_RIDE_BLOCK;
                if ((rc = ride_block(s, k0, nk, s->blk)) != TRIKE_OK)
                    break;
                for (int c = c0; c < c1; c++)
                    memcpy(cols + (size_t)(c - c0) * nt + k0, s->blk + (size_t)c * TRIKE_RIDE_BLOCK,
                           (size_t)nk * sizeof(double));
            }
            for (int c = c0; c < c1 && rc == TRIKE_OK; c++) {
                trike_json_write_key(fp, 1, sk[c]);
                trike_json_write_array(fp, 1, (size_t)nt, ride_at, cols + (size_t)(c - c0) * nt, 0, c == 4);
            }
        }
        free(cols);
        if (rc == TRIKE_OK)
            fputs("}\n", fp);
        return rc == TRIKE_OK && ferror(fp) ? TRIKE_EIO : rc;
    }
    trike_table *t;
    if (fmt == TRIKE_FORMAT_CSV) {
        const char *hdr[5 + 16] = {"t_s", "road_m", "body_m", "body_acc_m_s2", "body_acc_weighted_m_s2"};
        char hn[16][64];
        for (int q = 0; q < nq; q++) {
            snprintf(hn[2 * q], sizeof hn[0], "travel_%s_m", r->travel_name[q]);
            snprintf(hn[2 * q + 1], sizeof hn[0], "tyre_force_%s_N", r->travel_name[q]);
            hdr[5 + 2 * q] = hn[2 * q];
            hdr[6 + 2 * q] = hn[2 * q + 1];
        }
        const int nc = 5 + 2 * nq;
        static const int none[21];
        trike_table_write_row(fp, fmt, nc, hdr, none, none, 1);
        char line[21 * (TRIKE_DTOA_SIZE + 1) + 2];
        const double *trav = s->blk + (size_t)5 * TRIKE_RIDE_BLOCK, *tyre = trav + (size_t)nq * TRIKE_RIDE_BLOCK;
        for (int k0 = 0, nk; rc == TRIKE_OK && k0 < nt; k0 += nk) {
            nk = nt - k0 < TRIKE_RIDE_BLOCK ? nt - k0 : TRIKE_RIDE_BLOCK;
            if ((rc = ride_block(s, k0, nk, s->blk)) != TRIKE_OK)
                break;
            for (int k = 0; k < nk; k++) {
                size_t len = 0;
                for (int i = 0; i < nc; i++) {
                    const size_t at = (size_t)k * nq + (size_t)(i - 5) / 2;
                    const double v = i < 5 ? s->blk[(size_t)i * TRIKE_RIDE_BLOCK + k] : (i - 5) % 2 ? tyre[at] : trav[at];
                    len += trike_fmt_exact(line + len, v);
                    line[len++] = i + 1 < nc ? ',' : '\r';
                }
                line[len++] = '\n';
                fwrite(line, 1, len, fp);
            }
            if (ferror(fp))
                rc = TRIKE_EIO;
        }
        return rc;
    } else {
        static const char *const hdr[] = {"metric", "value"};
        rc = trike_table_alloc(&t, 2, hdr);
        char v[128], k[96];
        const char *row[2] = {k, v};
#define MROW(name, ...)                                     \
    do {                                                    \
        snprintf(k, sizeof k, "%s", name);                  \
        snprintf(v, sizeof v, __VA_ARGS__);                 \
        if (rc == TRIKE_OK) rc = trike_table_add_row(t, row); \
    } while (0)
        MROW("speed", "%g m/s (%g km/h)", speed, speed * 3.6);
        MROW("road amplitude", "%.4g m", r->road_amplitude);
        MROW("peak body displacement / road", "%.4g", r->peak_ratio);
        if (!isnan(r->settling_time))
            MROW("settling time (2 % band)", "%.4g s after the bump", r->settling_time);
        MROW("peak body acceleration", "%.4g m/s^2", r->peak_acc);
        MROW("RMS body acceleration", "%.4g m/s^2", r->rms_acc);
        MROW("Wk-weighted RMS (ISO 2631-1)", "%.4g m/s^2 (%s)", r->aw_rms, r->comfort);
        if (!isnan(r->aw_rms_freq))
            MROW("Wk-weighted RMS from the road PSD", "%.4g m/s^2", r->aw_rms_freq);
        MROW("VDV", "%.4g m/s^1.75", r->vdv);
        for (int q = 0; q < r->ntravel; q++) {
            char nm[96];
            snprintf(nm, sizeof nm, "max suspension travel %s", r->travel_name[q]);
            MROW(nm, "%.4g m", r->max_travel[q]);
            snprintf(nm, sizeof nm, "max dynamic tyre load %s", r->travel_name[q]);
            MROW(nm, "%.4g N", r->max_tyre[q]);
        }
#undef MROW
    }
    if (rc == TRIKE_OK)
        rc = trike_table_write(t, fmt, fp);
    trike_table_free(t);
    return rc;
}

/* The histories are written a line (CSV) or a column (JSON) at a time, from the result or as
 * the stream produces them: a 10^6-step ride took 520 MB through a table of strings. */
int trike_ride_write(const trike_ride *r, double speed, trike_format fmt, FILE *fp)
{
    if (r->ntravel < 0 || r->ntravel > 8)
        return TRIKE_EINVAL;
    ride_src s = {r, NULL, malloc((size_t)(5 + 2 * r->ntravel) * TRIKE_RIDE_BLOCK * sizeof(double))};
    int rc = s.blk ? ride_write(&s, speed, fmt, fp) : TRIKE_ENOMEM;
    free(s.blk);
    return rc;
}

int trike_ride_write_stream(trike_ride_stream *rs, const trike_ride *metrics, double speed, trike_format fmt,
                            FILE *fp)
{
    if (metrics->ntravel < 0 || metrics->ntravel > 8 || metrics->ntravel != trike_ride_stream_ntravel(rs))
        return TRIKE_EINVAL;
    ride_src s = {metrics, rs, malloc((size_t)(5 + 2 * metrics->ntravel) * TRIKE_RIDE_BLOCK * sizeof(double))};
    int rc = s.blk ? ride_write(&s, speed, fmt, fp) : TRIKE_ENOMEM;
    free(s.blk);
    return rc;
}
