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

/* where the numbers come from: nb stored responses, or a source that fills a block at a time */
typedef struct {
    const trike_bode *stored;
    const trike_bode_source *src;
    int r, k0, loaded; /* the source's block held: response r's points from k0 */
    int rc;
} cursor;

static int cur_nw(const cursor *c, int r) { return c->stored ? c->stored[r].nw : c->src->nw; }

/* the block of response r that holds point k */
static int cur_load(cursor *c, int r, size_t k)
{
    if (c->stored || c->rc != TRIKE_OK)
        return c->rc;
    /* blocks of the storage's size in whole TRIKE_BODE_BLOCKs, or the whole grid */
    const int nw = c->src->nw, cap = c->src->blk->cap;
    const int len = cap >= nw ? nw : cap / TRIKE_BODE_BLOCK * TRIKE_BODE_BLOCK;
    const int k0 = (int)(k / (size_t)len) * len;
    if (c->loaded && c->r == r && c->k0 == k0)
        return TRIKE_OK;
    const int k1 = nw - k0 < len ? nw : k0 + len;
    c->loaded = 0;
    c->rc = c->src->fill(c->src->ctx, r, k0, k1, c->src->blk);
    if (c->rc == TRIKE_OK && c->src->blk->nw != k1 - k0)
        c->rc = TRIKE_EDIM;
    c->r = r;
    c->k0 = k0;
    c->loaded = c->rc == TRIKE_OK;
    return c->rc;
}

/* response r's k-th value of column c (NaN once a fill failed: the writer stops there) */
static double cur_value(cursor *c, int r, int col, size_t k)
{
    if (c->stored)
        return bode_value(&c->stored[r], col, k);
    if (col <= 1)
        return col == 0 ? hz_of(c->src->w[k]) : c->src->w[k];
    if (cur_load(c, r, k) != TRIKE_OK)
        return NAN;
    return bode_value(c->src->blk, col, k - (size_t)c->k0);
}

typedef struct {
    cursor *c;
    int r, col;
} bode_col;

static double bode_get(const void *ctx, size_t k)
{
    const bode_col *bc = ctx;
    return cur_value(bc->c, bc->r, bc->col, k);
}

/* response r as a JSON object, in w's document */
static void bode_json(trike_jw *w, cursor *c, int r, const trike_channel_info *ch)
{
    static const char *const keys[] = {"freq_hz", "w_rad_s", "re", "im", "mag", "mag_db", "phase_deg"};
    trike_jw_open(w, '{');
    trike_jw_key(w, "speed");
    trike_jw_num(w, ch->speed);
    trike_jw_key(w, "input");
    trike_jw_str(w, ch->input_name);
    trike_jw_key(w, "output");
    trike_jw_str(w, ch->output_name);
    for (int col = 0; col < 7; col++) {
        const bode_col bc = {c, r, col};
        trike_jw_key(w, keys[col]);
        /* re, im, mag, mag_db: "inf" strings for infinities (at a pole) */
        trike_jw_num_array(w, (size_t)cur_nw(c, r), bode_get, &bc, col >= 2 && col <= 5);
    }
    trike_jw_close(w, '}');
}

/* Written row by row (CSV) or column by column (JSON) from the results, without building a
 * table or a document: 10^4 frequencies took 30 ms and 50 MB through libfyaml's document. */
static int write_bodes(cursor *c, const trike_channel_info *ch, int nb, trike_format fmt, FILE *fp)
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
        for (int r = 0; r < nb && cur_load(c, r, 0) == TRIKE_OK; r++)
            bode_json(&w, c, r, &ch[r]);
        if (c->rc != TRIKE_OK)
            return c->rc;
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
            for (int k = 0; k < cur_nw(c, r); k++) {
                if (cur_load(c, r, (size_t)k) != TRIKE_OK)
                    return c->rc;
                size_t len = 0;
                for (int i = 0; i < nc; i++) {
                    len += trike_fmt_exact(line + len, sp && i == 0 ? ch[r].speed : cur_value(c, r, i - sp, (size_t)k));
                    line[len++] = i + 1 < nc ? ',' : '\r';
                }
                line[len++] = '\n';
                fwrite(line, 1, len, fp);
            }
        return ferror(fp) ? TRIKE_EIO : TRIKE_OK;
    }
    for (int r = 0; r < nb; r++) { /* text and Markdown: a table per speed, its widths first */
        int w[7] = {0};
        char cell[7][48];
        const char *cells[7];
        for (int i = 0; i < 7; i++) {
            cells[i] = cell[i];
            w[i] = trike_table_width(hdr_t[i], fmt);
        }
        for (int pass = 0; pass < 2; pass++) {
            if (cur_load(c, r, 0) != TRIKE_OK)
                return c->rc;
            if (pass == 1) {
                if (r > 0)
                    fputc('\n', fp);
                if (fmt == TRIKE_FORMAT_TABLE)
                    fprintf(fp, "# %s -> %s at u = %g m/s\n", ch[r].input_name, ch[r].output_name, ch[r].speed);
                else if (nb > 1)
                    fprintf(fp, "%s -> %s at u = %g m/s\n\n", ch[r].input_name, ch[r].output_name, ch[r].speed);
                trike_table_write_row(fp, fmt, 7, hdr_t, w, numeric, 1);
                trike_table_write_rule(fp, fmt, 7, w, numeric);
            }
            for (int k = 0; k < cur_nw(c, r); k++) {
                if (cur_load(c, r, (size_t)k) != TRIKE_OK)
                    return c->rc;
                for (int i = 0; i < 7; i++)
                    trike_fmt_num(cell[i], sizeof cell[i], cur_value(c, r, i, (size_t)k), 6);
                if (pass == 1) {
                    trike_table_write_row(fp, fmt, 7, cells, w, numeric, 0);
                    continue;
                }
                for (int i = 0; i < 7; i++)
                    if ((int)strlen(cell[i]) > w[i])
                        w[i] = (int)strlen(cell[i]);
            }
        }
    }
    return ferror(fp) ? TRIKE_EIO : TRIKE_OK;
}

int trike_io_write_bodes(const trike_bode *b, const trike_channel_info *ch, int nb, trike_format fmt, FILE *fp)
{
    cursor c = {b, NULL, 0, 0, 0, TRIKE_OK};
    return write_bodes(&c, ch, nb, fmt, fp);
}

int trike_io_write_bode_source(const trike_bode_source *src, trike_format fmt, FILE *fp)
{
    if (!src || !src->fill || !src->blk || !src->w || src->nw < 1 ||
        src->blk->cap < (src->nw < TRIKE_BODE_BLOCK ? src->nw : TRIKE_BODE_BLOCK))
        return TRIKE_EINVAL;
    cursor c = {NULL, src, 0, 0, 0, TRIKE_OK};
    return write_bodes(&c, src->ch, src->nb, fmt, fp);
}

int trike_io_write_bode(const trike_bode *b, const trike_channel_info *ch, trike_format fmt, FILE *fp)
{
    return trike_io_write_bodes(b, ch, 1, fmt, fp);
}
