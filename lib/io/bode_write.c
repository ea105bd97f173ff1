/* The frequency-response writer (trike/io.h): a Bode table of one or more channels, written
 * as the rows are formed. Tables for people print 6 significant digits, CSV and JSON the
 * shortest text that reads back exactly. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "io/format.h"
#include "io/json.h"
#include "io/table.h"
#include "trike/dtoa.h"
#include "trike/io.h"
#include "linalg/consts.h"

/* The frequency in Hz of a grid point w (rad/s). w / 2 pi is rarely the number typed: --freq
 * 5.57 gives w = fl(5.57 * 2 pi), whose w / 2 pi is 5.570000000000001 (issue 25). When the
 * 15-digit rounding of w / 2 pi gives back w exactly as the CLI forms it (f * 2 pi), that is
 * the frequency the grid was made from, and it is printed; it reads back to the same w. */
static double hz_of(double w)
{
    const double f = w / TRIKE_TWO_PI;
    char buf[40];
    snprintf(buf, sizeof buf, "%.15g", f);
    const double g = strtod(buf, NULL);
    return g != f && g * TRIKE_TWO_PI == w ? g : f;
}

/* the columns of a Bode result, k-th value of column c */
typedef struct {
    const trike_bode *b;
    int c;
} bode_col;

static double bode_value(const trike_bode *b, int c, size_t k)
{
    switch (c) {
    case 0: return hz_of(b->w[k]);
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
int trike_io_write_bodes(const trike_bode *b, const trike_channel_info *ch, int nb, trike_format fmt, FILE *fp)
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

int trike_io_write_bode(const trike_bode *b, const trike_channel_info *ch, trike_format fmt, FILE *fp)
{
    return trike_io_write_bodes(b, ch, 1, fmt, fp);
}
