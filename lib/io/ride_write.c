/* The ride writer (trike/io.h): the metrics of a ride over a road and its time history,
 * streamed as it is computed. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "io/format.h"
#include "io/json.h"
#include "io/table.h"
#include "trike/dtoa.h"
#include "trike/io.h"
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
        trike_jw_key(&w, "start");
        trike_jw_str(&w, r->start_rest ? "rest" : "steady");
        static const char *const part_key[] = {"max_travel", "max_tyre_force", "static_tyre_load", "lift_time"};
        for (int part = 0; part < 4; part++) {
            trike_jw_key(&w, part_key[part]);
            trike_jw_open(&w, '{');
            for (int q = 0; q < nq; q++) {
                trike_jw_key(&w, r->travel_name[q]);
                const double v[4] = {r->max_travel[q], r->max_tyre[q], r->static_tyre[q], r->lift_time[q]};
                trike_jw_num(&w, v[part]); /* NAN: null (never lifts, or unknown) */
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
        MROW("start", "%s", r->start_rest ? "from rest (the model has no steady state under a constant road)"
                                          : "in the steady state under the road at t = 0");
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
            if (isfinite(r->static_tyre[q]))
                MROW(nm, "%.4g N (static %.4g N)", r->max_tyre[q], r->static_tyre[q]);
            else
                MROW(nm, "%.4g N", r->max_tyre[q]);
            if (!isnan(r->lift_time[q])) {
                snprintf(nm, sizeof nm, "WHEEL LIFTS %s", r->travel_name[q]);
                MROW(nm, "at t = %.4g s: the linear model does not hold after that", r->lift_time[q]);
            }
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
int trike_io_write_ride(const trike_ride *r, double speed, trike_format fmt, FILE *fp)
{
    if (r->ntravel < 0 || r->ntravel > 8)
        return TRIKE_EINVAL;
    ride_src s = {r, NULL, malloc((size_t)(5 + 2 * r->ntravel) * TRIKE_RIDE_BLOCK * sizeof(double))};
    int rc = s.blk ? ride_write(&s, speed, fmt, fp) : TRIKE_ENOMEM;
    free(s.blk);
    return rc;
}

int trike_io_write_ride_stream(trike_ride_stream *rs, const trike_ride *metrics, double speed, trike_format fmt,
                               FILE *fp)
{
    if (metrics->ntravel < 0 || metrics->ntravel > 8 || metrics->ntravel != trike_ride_stream_ntravel(rs))
        return TRIKE_EINVAL;
    ride_src s = {metrics, rs, malloc((size_t)(5 + 2 * metrics->ntravel) * TRIKE_RIDE_BLOCK * sizeof(double))};
    int rc = s.blk ? ride_write(&s, speed, fmt, fp) : TRIKE_ENOMEM;
    free(s.blk);
    return rc;
}
