/* The time-response writer (trike/io.h: trike_io_write_sim, trike_io_write_sim_stream): the samples
 * are written as they are produced, a block at a time, so that a run of any length needs
 * the memory of one block. CSV is one pass; text and Markdown need the widths of their
 * columns first (a measuring pass); JSON holds its columns ("t", then each output) and takes
 * as many passes as groups of columns fit in TRIKE_SIM_STREAM_BUDGET numbers. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "io/format.h"
#include "io/json.h"
#include "io/table.h"
#include "trike/dtoa.h"
#include "trike/io.h"
#include "trike/sim.h"
#include "trike/status.h"

#define BLOCK TRIKE_SIM_STREAM_BLOCK

typedef struct {
    trike_sim_source src;
    void *ctx;
    int nt, p;
    double *t, *y; /* one block */
} stream;

/* samples k0 .. k0 + nk of the response into s->t, s->y */
static int block(stream *s, int k0, int *nk)
{
    *nk = s->nt - k0 < BLOCK ? s->nt - k0 : BLOCK;
    return s->src(s->ctx, k0, *nk, s->t, s->y);
}

static int write_csv(stream *s, const int *sel, int nsel, const char *const *hdr, FILE *fp)
{
    static const int none[TRIKE_SIM_MAX_OUTPUTS + 1];
    trike_table_write_row(fp, TRIKE_FORMAT_CSV, nsel + 1, hdr, none, none, 1);
    char *line = malloc((size_t)(nsel + 1) * (TRIKE_DTOA_SIZE + 1) + 2);
    if (!line)
        return TRIKE_ENOMEM;
    int rc = TRIKE_OK;
    for (int k0 = 0, nk; rc == TRIKE_OK && k0 < s->nt; k0 += nk) {
        if ((rc = block(s, k0, &nk)) != TRIKE_OK)
            break;
        for (int k = 0; k < nk; k++) {
            const double *yk = s->y + (size_t)k * s->p;
            size_t len = trike_fmt_exact(line, s->t[k]);
            for (int q = 0; q < nsel; q++) {
                line[len++] = ',';
                len += trike_fmt_exact(line + len, yk[sel[q]]);
            }
            line[len++] = '\r';
            line[len++] = '\n';
            fwrite(line, 1, len, fp);
        }
        if (ferror(fp))
            rc = TRIKE_EIO;
    }
    free(line);
    return rc;
}

/* text and Markdown: 6 significant digits, columns as wide as their widest cell */
static int write_text(stream *s, const int *sel, int nsel, const char *const *hdr, trike_format fmt, FILE *fp)
{
    const int nc = nsel + 1;
    int w[TRIKE_SIM_MAX_OUTPUTS + 1], numeric[TRIKE_SIM_MAX_OUTPUTS + 1];
    char cells[TRIKE_SIM_MAX_OUTPUTS + 1][40];
    const char *row[TRIKE_SIM_MAX_OUTPUTS + 1];
    for (int q = 0; q < nc; q++) {
        w[q] = trike_table_width(hdr[q], fmt);
        numeric[q] = 1;
        row[q] = cells[q];
    }
    int rc = TRIKE_OK;
    for (int pass = 0; pass < 2 && rc == TRIKE_OK; pass++) {
        if (pass == 1) {
            trike_table_write_row(fp, fmt, nc, hdr, w, numeric, 1);
            trike_table_write_rule(fp, fmt, nc, w, numeric);
        }
        for (int k0 = 0, nk; rc == TRIKE_OK && k0 < s->nt; k0 += nk) {
            if ((rc = block(s, k0, &nk)) != TRIKE_OK)
                break;
            for (int k = 0; k < nk; k++) {
                trike_fmt_num(cells[0], sizeof cells[0], s->t[k], 6);
                for (int q = 0; q < nsel; q++)
                    trike_fmt_num(cells[q + 1], sizeof cells[0], s->y[(size_t)k * s->p + sel[q]], 6);
                if (pass == 1) {
                    trike_table_write_row(fp, fmt, nc, row, w, numeric, 0);
                    continue;
                }
                for (int q = 0; q < nc; q++) {
                    const int cw = (int)strlen(cells[q]); /* numbers: one byte a character */
                    if (cw > w[q])
                        w[q] = cw;
                }
            }
            if (pass == 1 && ferror(fp))
                rc = TRIKE_EIO;
        }
    }
    return rc;
}

static void json_values(FILE *fp, const double *v, int n, const char *indent)
{
    char buf[TRIKE_DTOA_SIZE + 8];
    for (int k = 0; k < n; k++) {
        fputs(indent, fp);
        trike_json_format_num(v[k], buf);
        fputs(buf, fp);
        fputs(k + 1 < n ? ",\n" : "\n", fp);
    }
}

static void json_key(FILE *fp, const char *indent, const char *name)
{
    char key[6 * 128 + 3];
    fputs(indent, fp);
    if (6 * strlen(name) + 3 <= sizeof key) {
        trike_json_quote(name, key, sizeof key);
        fputs(key, fp);
    } else {
        char *big = malloc(6 * strlen(name) + 3);
        if (big) {
            trike_json_quote(name, big, 6 * strlen(name) + 3);
            fputs(big, fp);
        }
        free(big);
    }
    fputs(": ", fp);
}

static void json_step_info(FILE *fp, const trike_step_info *si, const int *sel, int nsel, const trike_names *names)
{
    static const char *const keys[] = {"final_value", "peak", "peak_time", "overshoot_pct",
                                       "undershoot_pct", "rise_time", "settling_time"};
    fputs(",\n  \"step_info\": {\n", fp);
    for (int q = 0; q < nsel; q++) {
        const double v[7] = {si[q].final_value, si[q].peak, si[q].peak_time, si[q].overshoot_pct,
                             si[q].undershoot_pct, si[q].rise_time, si[q].settling_time};
        json_key(fp, "    ", names->name[sel[q]]);
        fputs("{\n", fp);
        for (int i = 0; i < 7; i++) {
            char buf[TRIKE_DTOA_SIZE + 8];
            trike_json_format_num(v[i], buf);
            fprintf(fp, "      \"%s\": %s,\n", keys[i], buf);
        }
        /* why figures are null: an unstable, marginal or ramping response (null: it settles) */
        char why[256];
        trike_step_kind_text(si[q].kind, si[q].pole_re, si[q].pole_im, why, sizeof why);
        char quoted[6 * sizeof why + 3];
        if (why[0])
            trike_json_quote(why, quoted, sizeof quoted);
        fprintf(fp, "      \"reason\": %s\n", why[0] ? quoted : "null");
        fputs(q + 1 < nsel ? "    },\n" : "    }\n", fp);
    }
    fputs("  }", fp);
}

/* {"t": [...], "outputs": {"name": [...], ...}[, "step_info": {...}]} in the emitter's layout
 * (two-space indent, one value per line); column c = 0 is t, c > 0 output sel[c - 1] */
static int write_json(stream *s, const int *sel, int nsel, const trike_names *names, const trike_step_info *si,
                      FILE *fp)
{
    const int ncol = nsel + 1;
    long per = TRIKE_SIM_STREAM_BUDGET / s->nt;
    const int group = per < 1 ? 1 : per > ncol ? ncol : (int)per;
    double *cols = malloc((size_t)group * (size_t)s->nt * sizeof *cols);
    if (!cols)
        return TRIKE_ENOMEM;
    int rc = TRIKE_OK;
    fputs("{\n", fp);
    for (int c0 = 0; c0 < ncol && rc == TRIKE_OK; c0 += group) {
        const int c1 = c0 + group < ncol ? c0 + group : ncol;
        for (int k0 = 0, nk; rc == TRIKE_OK && k0 < s->nt; k0 += nk) {
            if ((rc = block(s, k0, &nk)) != TRIKE_OK)
                break;
            for (int c = c0; c < c1; c++) {
                double *dst = cols + (size_t)(c - c0) * s->nt + k0;
                for (int k = 0; k < nk; k++)
                    dst[k] = c == 0 ? s->t[k] : s->y[(size_t)k * s->p + sel[c - 1]];
            }
        }
        for (int c = c0; c < c1 && rc == TRIKE_OK; c++) {
            const double *v = cols + (size_t)(c - c0) * s->nt;
            if (c == 0) {
                fputs("  \"t\": [\n", fp);
                json_values(fp, v, s->nt, "    ");
                fputs(nsel ? "  ],\n  \"outputs\": {\n" : "  ],\n  \"outputs\": {}", fp);
                continue;
            }
            json_key(fp, "    ", names->name[sel[c - 1]]);
            fputs("[\n", fp);
            json_values(fp, v, s->nt, "      ");
            fputs(c + 1 < ncol ? "    ],\n" : "    ]\n  }", fp);
            if (ferror(fp))
                rc = TRIKE_EIO;
        }
    }
    free(cols);
    if (rc != TRIKE_OK)
        return rc;
    if (si)
        json_step_info(fp, si, sel, nsel, names);
    fputs("\n}\n", fp);
    return ferror(fp) ? TRIKE_EIO : TRIKE_OK;
}

/* the step figures before the samples (text and Markdown) */
static int write_figures(const trike_step_info *si, const int *sel, int nsel, const trike_names *names,
                         trike_format fmt, FILE *fp)
{
    static const char *const sh[] = {"output", "final value", "peak", "peak time [s]", "overshoot [%]",
                                     "undershoot [%]", "rise time [s]", "settling time [s]"};
    trike_table *st;
    int rc = trike_table_alloc(&st, 8, sh);
    for (int c = 1; rc == TRIKE_OK && c < 8; c++)
        trike_table_set_numeric(st, c);
    for (int q = 0; rc == TRIKE_OK && q < nsel; q++) {
        char c[8][48];
        const char *cells[8];
        const double v[7] = {si[q].final_value, si[q].peak, si[q].peak_time, si[q].overshoot_pct,
                             si[q].undershoot_pct, si[q].rise_time, si[q].settling_time};
        cells[0] = names->name[sel[q]];
        for (int k = 0; k < 7; k++) { /* "-" where a figure is undefined or not finite */
            if (isfinite(v[k]))
                trike_fmt_num(c[k + 1], sizeof c[0], v[k], 6);
            else
                snprintf(c[k + 1], sizeof c[0], "-");
        }
        for (int k = 1; k < 8; k++)
            cells[k] = c[k];
        rc = trike_table_add_row(st, cells); /* the name whole: no cut inside a UTF-8 character */
    }
    if (rc == TRIKE_OK)
        rc = trike_table_write(st, fmt, fp);
    trike_table_free(st);
    for (int q = 0; rc == TRIKE_OK && q < nsel; q++) { /* why a row's figures are "-" */
        char why[256];
        trike_step_kind_text(si[q].kind, si[q].pole_re, si[q].pole_im, why, sizeof why);
        if (!why[0])
            continue;
        char *line = malloc(strlen(names->name[sel[q]]) + strlen(why) + 3);
        if (!line) {
            rc = TRIKE_ENOMEM;
            break;
        }
        sprintf(line, "%s: %s", names->name[sel[q]], why);
        const char *cell[1] = {line};
        static const int w0[1] = {0}, num0[1] = {0};
        if (fmt == TRIKE_FORMAT_MD)
            fputc('\n', fp);
        trike_table_write_row(fp, TRIKE_FORMAT_TABLE, 1, cell, w0, num0, 0); /* the name escaped */
        free(line);
    }
    if (rc == TRIKE_OK)
        fputc('\n', fp);
    return rc;
}

int trike_io_write_sim_stream(trike_sim_source src, void *ctx, int nt, int p, const int *sel, int nsel,
                              const trike_names *names, const trike_step_info *si, trike_format fmt, FILE *fp)
{
    if (!src || nt < 1 || p < 1 || nsel < 0 || nsel > TRIKE_SIM_MAX_OUTPUTS)
        return TRIKE_EINVAL;
    for (int q = 0; q < nsel; q++)
        if (sel[q] < 0 || sel[q] >= p || sel[q] >= names->count)
            return TRIKE_EINVAL;
    if (fmt != TRIKE_FORMAT_CSV && fmt != TRIKE_FORMAT_TABLE && fmt != TRIKE_FORMAT_MD && fmt != TRIKE_FORMAT_JSON)
        return TRIKE_EINVAL;
    stream s = {src, ctx, nt, p, malloc(BLOCK * sizeof(double)), malloc((size_t)BLOCK * p * sizeof(double))};
    int rc = s.t && s.y ? TRIKE_OK : TRIKE_ENOMEM;
    const char *hdr[TRIKE_SIM_MAX_OUTPUTS + 1];
    hdr[0] = fmt == TRIKE_FORMAT_CSV ? "t_s" : "t [s]";
    for (int q = 0; q < nsel; q++)
        hdr[q + 1] = names->name[sel[q]];
    if (rc == TRIKE_OK && si && (fmt == TRIKE_FORMAT_TABLE || fmt == TRIKE_FORMAT_MD))
        rc = write_figures(si, sel, nsel, names, fmt, fp);
    if (rc == TRIKE_OK)
        rc = fmt == TRIKE_FORMAT_JSON  ? write_json(&s, sel, nsel, names, si, fp)
             : fmt == TRIKE_FORMAT_CSV ? write_csv(&s, sel, nsel, hdr, fp)
                                       : write_text(&s, sel, nsel, hdr, fmt, fp);
    free(s.t);
    free(s.y);
    if (rc == TRIKE_OK && ferror(fp))
        rc = TRIKE_EIO;
    return rc;
}

/* ---- the whole response in memory ---------------------------------------------------------- */

typedef struct {
    const double *t, *y;
    int p;
} arrays;

static int from_arrays(void *ctx, int k0, int nk, double *t, double *y)
{
    const arrays *a = ctx;
    memcpy(t, a->t + k0, (size_t)nk * sizeof *t);
    memcpy(y, a->y + (size_t)k0 * a->p, (size_t)nk * a->p * sizeof *y);
    return TRIKE_OK;
}

int trike_io_write_sim(const double *t, int nt, const double *y, int p, const int *sel, int nsel,
                       const trike_names *names, trike_format fmt, FILE *fp)
{
    return trike_io_write_sim_step(t, nt, y, p, sel, nsel, names, NULL, fmt, fp);
}

int trike_io_write_sim_step(const double *t, int nt, const double *y, int p, const int *sel, int nsel,
                            const trike_names *names, const trike_step_info *si, trike_format fmt, FILE *fp)
{
    arrays a = {t, y, p};
    return trike_io_write_sim_stream(from_arrays, &a, nt, p, sel, nsel, names, si, fmt, fp);
}
