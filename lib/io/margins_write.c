/* The stability-margin writer (trike/io.h): gain, phase and delay margins and their
 * crossovers, at one speed or across speeds. Infinite margins print as "inf" in tables and as
 * the documented JSON null / "inf" strings, never as NaN. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "io/format.h"
#include "io/json.h"
#include "io/table.h"
#include "trike/io.h"
#include "linalg/consts.h"

static struct fy_node *margins_json(trike_json *j, const trike_margins *mg, const trike_channel_info *ch)
{
    struct fy_node *o = trike_json_map(j);
    trike_json_channel(j, o, ch);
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

int trike_io_write_margins(const trike_margins *mg, const trike_channel_info *ch, int n,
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
            else {
                int at_inf = 0; /* a phase crossing only in the limit w -> inf, where |L| -> 0 */
                for (int i = 0; i < mg->ncross; i++)
                    at_inf |= mg->cross[i].kind == TRIKE_CROSS_PHASE && !isfinite(mg->cross[i].margin);
                snprintf(gm, sizeof gm, "%s", at_inf ? "inf: the phase reaches -180 deg only as w -> inf, where |L| -> 0"
                                                      : "none (inf): the phase never reaches -180 deg");
            }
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
            if (ch->loop_law && ch->loop_law[0])
                fprintf(fp, "loop %s, broken at its input, at u = %g m/s (loop L, negative feedback)\n", ch->loop_law,
                        ch->speed);
            else
                fprintf(fp, "%s -> %s at u = %g m/s (loop L, negative feedback)\n", ch->input_name, ch->output_name,
                        ch->speed);
            fprintf(fp, "gain margin   %s\nphase margin  %s\ndelay margin  %s\nclosed loop   %s\n\n", gm, pm, dm,
                    mg->well_posed ? (mg->stable ? "stable" : "UNSTABLE") : "ill-posed (1 + d = 0)");
        }
    }
    if (rc == TRIKE_OK)
        rc = trike_table_write(t, fmt, fp);
    trike_table_free(t);
    return rc;
}
