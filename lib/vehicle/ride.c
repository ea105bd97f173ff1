/* Road profiles, the ISO 2631-1 Wk weighting and comfort categories (trike/ride.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "trike/io.h"
#include "trike/ride.h"
#include "trike/status.h"

#define TWO_PI 6.283185307179586476925286766559

double trike_iso8608_psd(int k, double n)
{
    return 16e-6 * pow(4.0, k) * pow(n / 0.1, -2.0);
}

void trike_road_free(trike_road *road)
{
    if (!road)
        return;
    free(road->px);
    free(road->ph);
    road->px = road->ph = NULL;
}

static int bad(char *msg, size_t size, const char *spec, const char *why)
{
    snprintf(msg, size, "--road '%s': %s", spec, why);
    return TRIKE_EINVAL;
}

/* The KEY=NUMBER pairs of a spec's tail, strictly: every key one of keys[0..nk-1], given at
 * most once, every value a whole finite number ("0.1m" and "abc" are errors, not defaults).
 * have[i] = 1 and val[i] for the keys given. */
static int parse_kv(const char *spec, const char *tail, const char *const *keys, int nk, double *val, int *have,
                    char *msg, size_t size)
{
    for (int i = 0; i < nk; i++)
        have[i] = 0;
    for (const char *p = tail; *p;) {
        const char *eq = strchr(p, '='), *comma = strchr(p, ',');
        if (!comma)
            comma = p + strlen(p);
        if (!eq || eq > comma) {
            char why[96];
            snprintf(why, sizeof why, "'%.*s' is not KEY=VALUE", (int)(comma - p), p);
            return bad(msg, size, spec, why);
        }
        int k = -1;
        for (int i = 0; i < nk; i++)
            if ((size_t)(eq - p) == strlen(keys[i]) && !strncmp(p, keys[i], (size_t)(eq - p)))
                k = i;
        if (k < 0) {
            char why[256] = "";
            snprintf(why, sizeof why, "unknown key '%.*s' (", (int)(eq - p), p);
            for (int i = 0; i < nk; i++) {
                strncat(why, keys[i], sizeof why - strlen(why) - 1);
                strncat(why, i + 1 < nk ? ", " : ")", sizeof why - strlen(why) - 1);
            }
            return bad(msg, size, spec, why);
        }
        if (have[k]) {
            char why[96];
            snprintf(why, sizeof why, "'%s' is given twice", keys[k]);
            return bad(msg, size, spec, why);
        }
        char *end;
        val[k] = strtod(eq + 1, &end);
        if (end == eq + 1 || end != comma || !isfinite(val[k])) {
            char why[128];
            snprintf(why, sizeof why, "%s: '%.*s' is not a finite number (SI units, no unit suffix)", keys[k],
                     (int)(comma - eq - 1), eq + 1);
            return bad(msg, size, spec, why);
        }
        have[k] = 1;
        p = *comma ? comma + 1 : comma;
    }
    return TRIKE_OK;
}

int trike_road_parse(const char *spec, double u, trike_road *r, char *msg, size_t size)
{
    memset(r, 0, sizeof *r);
    const char *colon = strchr(spec, ':');
    const char *tail = colon ? colon + 1 : "";
    size_t kl = colon ? (size_t)(colon - spec) : strlen(spec);
    double h = 0.05, len = 0.0, dur = 0.25, st = 0.0, stt = 0.5, gap = 0.0;
    if ((kl == 9 && !strncmp(spec, "haversine", 9)) || (kl == 16 && !strncmp(spec, "double-haversine", 16))) {
        r->kind = TRIKE_ROAD_HAVERSINE;
        static const char *const keys[] = {"height", "length", "duration", "start", "start_time", "gap"};
        double kv[6];
        int have[6];
        int rc = parse_kv(spec, tail, keys, 6, kv, have, msg, size);
        if (rc != TRIKE_OK)
            return rc;
        if (have[0]) h = kv[0];
        if (have[1]) len = kv[1];
        if (have[2]) dur = kv[2];
        if (have[3]) st = kv[3];
        if (have[4]) stt = kv[4];
        if (have[5]) gap = kv[5];
        if (!have[1])
            len = dur * u;
        if (!have[3])
            st = stt * u;
        if (!(len > 0.0) || !(u > 0.0 || have[1]))
            return bad(msg, size, spec, "the bump needs length > 0 (or duration > 0 and a speed > 0)");
        r->nbumps = 1;
        r->height[0] = h;
        r->length[0] = len;
        r->start[0] = st;
        if (kl == 16) {
            if (!(gap > 0.0))
                gap = 2.0 * len; /* default: the second bump starts a bump length after the first ends */
            r->nbumps = 2;
            r->height[1] = h;
            r->length[1] = len;
            r->start[1] = st + gap;
        }
        return TRIKE_OK;
    }
    if (kl == 4 && !strncmp(spec, "sine", 4)) {
        r->kind = TRIKE_ROAD_SINE;
        r->amplitude = 0.01;
        r->wavelength = 5.0;
        static const char *const keys[] = {"amplitude", "wavelength"};
        double kv[2];
        int have[2];
        int rc = parse_kv(spec, tail, keys, 2, kv, have, msg, size);
        if (rc != TRIKE_OK)
            return rc;
        if (have[0]) r->amplitude = kv[0];
        if (have[1]) r->wavelength = kv[1];
        if (!(r->wavelength > 0.0))
            return bad(msg, size, spec, "wavelength must be > 0 m");
        return TRIKE_OK;
    }
    if (kl == 7 && !strncmp(spec, "iso8608", 7)) {
        r->kind = TRIKE_ROAD_ISO8608;
        char c = tail[0];
        if (c >= 'a' && c <= 'h')
            c = (char)(c - 'a' + 'A');
        if (c < 'A' || c > 'H' || (tail[1] && tail[1] != ','))
            return bad(msg, size, spec, "give a class A..H, e.g. iso8608:C");
        r->iso_class = c - 'A';
        r->seed = 1;
        static const char *const keys[] = {"seed"};
        double kv[1];
        int have[1];
        int rc = parse_kv(spec, tail[1] == ',' ? tail + 2 : "", keys, 1, kv, have, msg, size);
        if (rc != TRIKE_OK)
            return rc;
        if (have[0] && !(kv[0] >= 0.0 && kv[0] <= 4294967295.0 && kv[0] == floor(kv[0])))
            return bad(msg, size, spec, "seed must be a whole number from 0 to 4294967295");
        if (have[0])
            r->seed = (unsigned long)kv[0];
        /* harmonic superposition, log-spaced bands over the ISO range 0.011 .. 2.83 cycles/m */
        unsigned long long s = 0x9E3779B97F4A7C15ULL ^ (unsigned long long)r->seed;
        const double n0 = 0.011, n1 = 2.83;
        for (int i = 0; i < TRIKE_ROAD_HARMONICS; i++) {
            double a = n0 * pow(n1 / n0, (double)i / TRIKE_ROAD_HARMONICS);
            double b = n0 * pow(n1 / n0, (double)(i + 1) / TRIKE_ROAD_HARMONICS);
            double nc = sqrt(a * b);
            r->n[i] = nc;
            r->amp[i] = sqrt(2.0 * trike_iso8608_psd(r->iso_class, nc) * (b - a));
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            r->phase[i] = TWO_PI * (double)(s >> 11) / 9007199254740992.0;
        }
        return TRIKE_OK;
    }
    if (kl == 4 && !strncmp(spec, "file", 4)) {
        r->kind = TRIKE_ROAD_PROFILE;
        int rc = trike_csv_read_pairs(tail, &r->px, &r->ph, &r->nprof, msg, size);
        for (int i = 1; rc == TRIKE_OK && i < r->nprof; i++)
            if (!(r->px[i] > r->px[i - 1])) {
                snprintf(msg, size, "%s: row %d: the distances must increase", tail, i + 1);
                rc = TRIKE_EINVAL;
            }
        if (rc == TRIKE_OK && r->nprof < 2) {
            snprintf(msg, size, "%s: a profile needs two points", tail);
            rc = TRIKE_EINVAL;
        }
        if (rc != TRIKE_OK)
            trike_road_free(r);
        return rc;
    }
    return bad(msg, size, spec, "expected haversine:..., double-haversine:..., sine:..., iso8608:C or file:PATH");
}

double trike_road_height(const trike_road *r, double x)
{
    switch (r->kind) {
    case TRIKE_ROAD_HAVERSINE: {
        double z = 0.0;
        for (int i = 0; i < r->nbumps; i++) {
            double s = (x - r->start[i]) / r->length[i];
            if (s >= 0.0 && s <= 1.0)
                z += r->height[i] * 0.5 * (1.0 - cos(TWO_PI * s));
        }
        return z;
    }
    case TRIKE_ROAD_SINE:
        return x >= 0.0 ? r->amplitude * sin(TWO_PI * x / r->wavelength) : 0.0;
    case TRIKE_ROAD_ISO8608: {
        double z = 0.0;
        for (int i = 0; i < TRIKE_ROAD_HARMONICS; i++)
            z += r->amp[i] * cos(TWO_PI * r->n[i] * x + r->phase[i]);
        return z;
    }
    case TRIKE_ROAD_PROFILE: {
        if (x <= r->px[0])
            return r->ph[0];
        if (x >= r->px[r->nprof - 1])
            return r->ph[r->nprof - 1];
        int lo = 0, hi = r->nprof - 1;
        while (hi - lo > 1) {
            int mid = (lo + hi) / 2;
            if (r->px[mid] <= x)
                lo = mid;
            else
                hi = mid;
        }
        double t = (x - r->px[lo]) / (r->px[hi] - r->px[lo]);
        return r->ph[lo] + t * (r->ph[hi] - r->ph[lo]);
    }
    }
    return 0.0;
}

double trike_road_amplitude(const trike_road *r)
{
    double a = 0.0;
    switch (r->kind) {
    case TRIKE_ROAD_HAVERSINE:
        for (int i = 0; i < r->nbumps; i++)
            a = fmax(a, fabs(r->height[i]));
        return a;
    case TRIKE_ROAD_SINE:
        return fabs(r->amplitude);
    case TRIKE_ROAD_ISO8608:
        for (int i = 0; i < TRIKE_ROAD_HARMONICS; i++)
            a += 0.5 * r->amp[i] * r->amp[i];
        return sqrt(a);
    case TRIKE_ROAD_PROFILE:
        for (int i = 0; i < r->nprof; i++)
            a = fmax(a, fabs(r->ph[i]));
        return a;
    }
    return a;
}

/* ---- ISO 2631-1 Wk ------------------------------------------------------------------------- */

/* section k as (b2 s^2 + b1 s + b0) / (s^2 + a1 s + a0) */
static void wk_sections(double b[4][3], double a[4][2])
{
    const double Q1 = 1.0 / sqrt(2.0), w1 = TWO_PI * 0.4, w2 = TWO_PI * 100.0, w3 = TWO_PI * 12.5,
                 w4 = TWO_PI * 12.5, Q4 = 0.63, w5 = TWO_PI * 2.37, Q5 = 0.91, w6 = TWO_PI * 3.35, Q6 = 0.91;
    /* high pass s^2 / (s^2 + w1 s / Q1 + w1^2) */
    b[0][2] = 1; b[0][1] = 0; b[0][0] = 0; a[0][1] = w1 / Q1; a[0][0] = w1 * w1;
    /* low pass w2^2 / (s^2 + w2 s / Q1 + w2^2) */
    b[1][2] = 0; b[1][1] = 0; b[1][0] = w2 * w2; a[1][1] = w2 / Q1; a[1][0] = w2 * w2;
    /* a-v transition (1 + s / w3) / (1 + s / (Q4 w4) + s^2 / w4^2) = (w4^2 / w3)(s + w3) / (s^2 + w4 s / Q4 + w4^2) */
    b[2][2] = 0; b[2][1] = w4 * w4 / w3; b[2][0] = w4 * w4; a[2][1] = w4 / Q4; a[2][0] = w4 * w4;
    /* upward step ((s / w5)^2 + s / (Q5 w5) + 1) / ((s / w6)^2 + s / (Q6 w6) + 1) (w5 / w6)^2
       = (s^2 + w5 s / Q5 + w5^2) / (s^2 + w6 s / Q6 + w6^2) */
    double g = 1.0;
    b[3][2] = g; b[3][1] = g * w5 / Q5; b[3][0] = g * w5 * w5; a[3][1] = w6 / Q6; a[3][0] = w6 * w6;
}

double complex trike_wk(double f)
{
    double b[4][3], a[4][2];
    wk_sections(b, a);
    double complex s = I * TWO_PI * f, h = 1.0;
    for (int k = 0; k < 4; k++)
        h *= (b[k][2] * s * s + b[k][1] * s + b[k][0]) / (s * s + a[k][1] * s + a[k][0]);
    return h;
}

int trike_wk_ss(trike_ss *sys)
{
    int rc = trike_ss_alloc(sys, 8, 1, 1, 0);
    if (rc != TRIKE_OK)
        return rc;
    double b[4][3], a[4][2];
    wk_sections(b, a);
    /* series: u -> section 0 -> 1 -> 2 -> 3 -> y; section k: x' = [0 1; -a0 -a1] x + [0; 1] in,
       out = [b0 - b2 a0, b1 - b2 a1] x + b2 in */
    double cin[8] = {0}, din = 1.0; /* the input of the current section as c . x + d u */
    for (int k = 0; k < 4; k++) {
        int i0 = 2 * k;
        TRIKE_MAT_AT(sys->A, i0, i0 + 1) = 1.0;
        TRIKE_MAT_AT(sys->A, i0 + 1, i0) = -a[k][0];
        TRIKE_MAT_AT(sys->A, i0 + 1, i0 + 1) = -a[k][1];
        for (int j = 0; j < 8; j++)
            TRIKE_MAT_AT(sys->A, i0 + 1, j) += cin[j];
        TRIKE_MAT_AT(sys->B, i0 + 1, 0) = din;
        double c0 = b[k][0] - b[k][2] * a[k][0], c1 = b[k][1] - b[k][2] * a[k][1];
        double cn[8];
        for (int j = 0; j < 8; j++)
            cn[j] = b[k][2] * cin[j];
        cn[i0] += c0;
        cn[i0 + 1] += c1;
        memcpy(cin, cn, sizeof cin);
        din *= b[k][2];
    }
    for (int j = 0; j < 8; j++)
        TRIKE_MAT_AT(sys->C, 0, j) = cin[j];
    TRIKE_MAT_AT(sys->D, 0, 0) = din;
    return TRIKE_OK;
}

const char *trike_comfort_category(double a)
{
    /* ISO 2631-1:1997 Annex C.2.3 (public transport), the ranges' lower ends as thresholds */
    return a < 0.315 ? "not uncomfortable"
           : a < 0.63 ? "a little uncomfortable"
           : a < 1.0  ? "fairly uncomfortable"
           : a < 1.6  ? "uncomfortable"
           : a < 2.5  ? "very uncomfortable"
                      : "extremely uncomfortable";
}

/* ---- the ride ------------------------------------------------------------------------------- */
#include "trike/freq.h"
#include "trike/io.h"
#include "trike/vehicle.h"
#include "trike/sim.h"

void trike_ride_free(trike_ride *r)
{
    if (!r)
        return;
    free(r->t);
    free(r->road);
    free(r->body);
    free(r->acc);
    free(r->accw);
    free(r->travel);
    free(r->tyre);
    memset(r, 0, sizeof *r);
}

/* The ride as a stream (trike/ride.h): the vehicle with Wk in series, discretized once,
 * simulated a block at a time from rest whenever sample 0 is asked for. */
struct trike_ride_stream {
    const trike_road *road;
    double u, h, delay[64];
    int nt, n, m, p, oacc, obody, ntravel, trav[8], tyr[8], k_next;
    char travel_name[8][48];
    trike_eval *ev;
    const trike_ss *sys;
    trike_ss aug, wk;
    trike_sim_ws *ws;
    double *w, *y, wnext[64]; /* a block of inputs and outputs; the input after the block */
};

void trike_ride_stream_free(trike_ride_stream *rs)
{
    if (!rs)
        return;
    trike_sim_ws_free(rs->ws);
    free(rs->w);
    free(rs->y);
    trike_ss_free(&rs->aug);
    trike_ss_free(&rs->wk);
    trike_eval_free(rs->ev);
    free(rs);
}

int trike_ride_stream_ntravel(const trike_ride_stream *rs) { return rs->ntravel; }
const char *trike_ride_stream_travel_name(const trike_ride_stream *rs, int q) { return rs->travel_name[q]; }

/* the road inputs of sample k into w (m entries) */
static void road_inputs(const trike_ride_stream *rs, int k, double *w)
{
    const double tk = k * rs->h;
    for (int j = 0; j < rs->m; j++)
        w[j] = j < 64 && rs->delay[j] >= 0.0 ? trike_road_height(rs->road, rs->u * tk - rs->delay[j]) : 0.0;
}

int trike_ride_stream_open(const trike_model *md, double u, const trike_road *road, double h, int nt,
                           trike_ride_stream **out, trike_diag *diag)
{
    *out = NULL;
    if (!(u > 0.0) || !(h > 0.0) || nt < 2)
        return TRIKE_EDOMAIN;
    trike_ride_stream *rs = calloc(1, sizeof *rs);
    if (!rs)
        return TRIKE_ENOMEM;
    rs->road = road;
    rs->u = u;
    rs->h = h;
    rs->nt = nt;
    const trike_ss *sys;
    int rc = trike_eval_alloc(md, &rs->ev);
    if (rc == TRIKE_OK) rc = trike_eval_at(rs->ev, u, &sys, diag);
    if (rc != TRIKE_OK) {
        trike_ride_stream_free(rs);
        return rc;
    }
    rs->sys = sys;
    const int n = sys->n, m = sys->m, p = sys->p;
    rs->n = n;
    rs->m = m;
    rs->p = p;
    rs->oacc = trike_names_find(&sys->outputs, "body_acc");
    rs->obody = trike_names_find(&sys->outputs, "body");
    if (rs->obody < 0)
        rs->obody = trike_names_find(&sys->outputs, "heave");
    int nroad = 0;
    const trike_three_wheeler *tw = trike_model_three_wheeler(md);
    double xf = -INFINITY; /* the front-most wheel */
    for (int w = 0; tw && w < TRIKE_TW_WHEELS; w++)
        xf = fmax(xf, tw->wheel[w].x);
    for (int j = 0; j < m && j < 64; j++) {
        const char *nm = sys->inputs.name[j];
        rs->delay[j] = -1.0;
        if (!strcmp(nm, "road"))
            rs->delay[j] = 0.0;
        else if (!strncmp(nm, "road_", 5) && tw) {
            /* each wheel meets the road its distance behind the front-most wheel later */
            rs->delay[j] = 0.0;
            for (int w = 0; w < TRIKE_TW_WHEELS; w++)
                if (!strcmp(tw->wheel[w].name, nm + 5))
                    rs->delay[j] = xf - tw->wheel[w].x;
        }
        nroad += rs->delay[j] >= 0.0;
    }
    if (nroad == 0 || rs->oacc < 0 || rs->obody < 0 || m > 64) {
        trike_ride_stream_free(rs);
        if (diag) {
            snprintf(diag->file, sizeof diag->file, "%s", trike_model_source(md));
            diag->line = diag->column = 0;
            snprintf(diag->message, sizeof diag->message,
                     "ride needs road inputs (road or road_<wheel>) and body/heave and body_acc outputs");
        }
        return TRIKE_ENOTSUP;
    }
    /* the vehicle with Wk in series on body_acc: one more output, 8 more states */
    trike_ss *aug = &rs->aug, *wk = &rs->wk;
    const int oacc = rs->oacc;
    rc = trike_wk_ss(wk);
    if (rc == TRIKE_OK) rc = trike_ss_alloc(aug, n + 8, m, p + 1, 0);
    if (rc != TRIKE_OK) {
        trike_ride_stream_free(rs);
        return rc;
    }
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < n; j++)
            TRIKE_MAT_AT(aug->A, i, j) = TRIKE_MAT_AT(sys->A, i, j);
        for (int j = 0; j < m; j++)
            TRIKE_MAT_AT(aug->B, i, j) = TRIKE_MAT_AT(sys->B, i, j);
    }
    for (int i = 0; i < 8; i++) {
        for (int j = 0; j < 8; j++)
            TRIKE_MAT_AT(aug->A, n + i, n + j) = TRIKE_MAT_AT(wk->A, i, j);
        for (int j = 0; j < n; j++)
            TRIKE_MAT_AT(aug->A, n + i, j) = TRIKE_MAT_AT(wk->B, i, 0) * TRIKE_MAT_AT(sys->C, oacc, j);
        for (int j = 0; j < m; j++)
            TRIKE_MAT_AT(aug->B, n + i, j) = TRIKE_MAT_AT(wk->B, i, 0) * TRIKE_MAT_AT(sys->D, oacc, j);
    }
    for (int r = 0; r < p; r++) {
        for (int j = 0; j < n; j++)
            TRIKE_MAT_AT(aug->C, r, j) = TRIKE_MAT_AT(sys->C, r, j);
        for (int j = 0; j < m; j++)
            TRIKE_MAT_AT(aug->D, r, j) = TRIKE_MAT_AT(sys->D, r, j);
    }
    for (int j = 0; j < n; j++)
        TRIKE_MAT_AT(aug->C, p, j) = TRIKE_MAT_AT(wk->D, 0, 0) * TRIKE_MAT_AT(sys->C, oacc, j);
    for (int j = 0; j < 8; j++)
        TRIKE_MAT_AT(aug->C, p, n + j) = TRIKE_MAT_AT(wk->C, 0, j);
    for (int j = 0; j < m; j++)
        TRIKE_MAT_AT(aug->D, p, j) = TRIKE_MAT_AT(wk->D, 0, 0) * TRIKE_MAT_AT(sys->D, oacc, j);
    for (int r = 0; r < p && rs->ntravel < 8; r++) {
        const char *nm = sys->outputs.name[r];
        if (!strcmp(nm, "travel") || !strncmp(nm, "travel_", 7)) {
            rs->trav[rs->ntravel] = r;
            char tf[64];
            snprintf(tf, sizeof tf, "tyre_force%s", nm + 6);
            rs->tyr[rs->ntravel] = trike_names_find(&sys->outputs, tf);
            snprintf(rs->travel_name[rs->ntravel], sizeof rs->travel_name[0], "%s", nm[6] ? nm + 7 : "wheel");
            rs->ntravel++;
        }
    }
    rs->w = malloc((size_t)TRIKE_RIDE_BLOCK * m * sizeof *rs->w);
    rs->y = malloc((size_t)TRIKE_RIDE_BLOCK * (p + 1) * sizeof *rs->y);
    rc = rs->w && rs->y ? TRIKE_OK : TRIKE_ENOMEM;
    if (rc == TRIKE_OK) rc = trike_sim_ws_alloc(&rs->ws, n + 8, m, p + 1);
    if (rc == TRIKE_OK) rc = trike_sim_discretize_foh(aug, h, rs->ws); /* roads vary continuously */
    if (rc != TRIKE_OK) {
        trike_ride_stream_free(rs);
        return rc;
    }
    rs->k_next = -1;
    *out = rs;
    return TRIKE_OK;
}

int trike_ride_stream_fill(trike_ride_stream *rs, int k0, int nk, double *t, double *road, double *body,
                           double *acc, double *accw, double *travel, double *tyre)
{
    if (nk < 0 || nk > TRIKE_RIDE_BLOCK || k0 < 0 || k0 + nk > rs->nt || (k0 != 0 && k0 != rs->k_next))
        return TRIKE_EINVAL; /* blocks in order, from 0 */
    int rc = k0 == 0 ? trike_sim_start(rs->ws, NULL) : TRIKE_OK;
    const int m = rs->m, p1 = rs->p + 1, nq = rs->ntravel;
    for (int k = 0; k < nk; k++)
        road_inputs(rs, k0 + k, rs->w + (size_t)k * m);
    const int more = k0 + nk < rs->nt;
    if (more)
        road_inputs(rs, k0 + nk, rs->wnext);
    if (rc == TRIKE_OK) rc = trike_sim_advance(rs->ws, rs->w, nk, more ? rs->wnext : NULL, rs->y);
    if (rc != TRIKE_OK)
        return rc;
    rs->k_next = k0 + nk;
    for (int k = 0; k < nk; k++) {
        const double *yk = rs->y + (size_t)k * p1, tk = (k0 + k) * rs->h;
        if (t) t[k] = tk;
        if (road) road[k] = trike_road_height(rs->road, rs->u * tk);
        if (body) body[k] = yk[rs->obody];
        if (acc) acc[k] = yk[rs->oacc];
        if (accw) accw[k] = yk[rs->p];
        for (int q = 0; q < nq; q++) {
            if (travel) travel[(size_t)k * nq + q] = yk[rs->trav[q]];
            if (tyre) tyre[(size_t)k * nq + q] = rs->tyr[q] >= 0 ? yk[rs->tyr[q]] : NAN;
        }
    }
    return TRIKE_OK;
}

/* the ride's metrics from a pass over its samples (and a second over the body for the
 * settling time of a bump, which needs the peak first); with keep, the histories too */
static int ride_metrics(trike_ride_stream *rs, trike_ride *out, int keep)
{
    const trike_road *road = rs->road;
    const int nt = rs->nt, nq = rs->ntravel, m = rs->m, n = rs->n, p = rs->p;
    const double u = rs->u, h = rs->h;
    memset(out, 0, sizeof *out);
    out->ntravel = nq;
    for (int q = 0; q < nq; q++)
        memcpy(out->travel_name[q], rs->travel_name[q], sizeof out->travel_name[q]);
    const size_t len = keep ? (size_t)nt : TRIKE_RIDE_BLOCK, qlen = len * (nq ? nq : 1);
    out->t = malloc(len * sizeof(double));
    out->road = malloc(len * sizeof(double));
    out->body = malloc(len * sizeof(double));
    out->acc = malloc(len * sizeof(double));
    out->accw = malloc(len * sizeof(double));
    out->travel = calloc(qlen, sizeof(double));
    out->tyre = calloc(qlen, sizeof(double));
    int rc = out->t && out->road && out->body && out->acc && out->accw && out->travel && out->tyre ? TRIKE_OK
                                                                                                     : TRIKE_ENOMEM;
    double zmax = 0.0, a4 = 0.0, a2 = 0.0, aw2 = 0.0;
    for (int k0 = 0, nk; rc == TRIKE_OK && k0 < nt; k0 += nk) {
        nk = nt - k0 < TRIKE_RIDE_BLOCK ? nt - k0 : TRIKE_RIDE_BLOCK;
        const size_t at = keep ? (size_t)k0 : 0;
        rc = trike_ride_stream_fill(rs, k0, nk, out->t + at, out->road + at, out->body + at, out->acc + at,
                                    out->accw + at, out->travel + at * nq, out->tyre + at * nq);
        for (int k = 0; rc == TRIKE_OK && k < nk; k++) {
            const size_t i = at + (size_t)k;
            for (int q = 0; q < nq; q++) {
                out->max_travel[q] = fmax(out->max_travel[q], fabs(out->travel[i * nq + q]));
                if (rs->tyr[q] >= 0)
                    out->max_tyre[q] = fmax(out->max_tyre[q], fabs(out->tyre[i * nq + q]));
            }
            zmax = fmax(zmax, fabs(out->body[i]));
            out->peak_acc = fmax(out->peak_acc, fabs(out->acc[i]));
            a2 += out->acc[i] * out->acc[i];
            aw2 += out->accw[i] * out->accw[i];
            a4 += pow(out->accw[i], 4.0);
        }
    }
    if (rc == TRIKE_OK) {
        out->nt = nt;
        out->h = h;
        out->road_amplitude = trike_road_amplitude(road);
        out->peak_ratio = out->road_amplitude > 0 ? zmax / out->road_amplitude : NAN;
        out->rms_acc = sqrt(a2 / nt);
        out->aw_rms = sqrt(aw2 / nt);
        out->vdv = pow(a4 * h, 0.25);
        out->comfort = trike_comfort_category(out->aw_rms);
        /* settling: the last time the body is outside 2 % of its peak */
        out->settling_time = NAN;
        if (road->kind == TRIKE_ROAD_HAVERSINE) {
            int last = -1;
            for (int k0 = 0, nk; rc == TRIKE_OK && k0 < nt; k0 += nk) {
                nk = nt - k0 < TRIKE_RIDE_BLOCK ? nt - k0 : TRIKE_RIDE_BLOCK;
                const size_t at = keep ? (size_t)k0 : 0;
                if (!keep)
                    rc = trike_ride_stream_fill(rs, k0, nk, NULL, NULL, out->body, NULL, NULL, NULL, NULL);
                for (int k = 0; rc == TRIKE_OK && k < nk; k++)
                    if (fabs(out->body[at + (size_t)k]) > 0.02 * zmax)
                        last = k0 + k;
            }
            const double tb = road->start[0] / u;
            out->settling_time = last >= 0 && last < nt - 1 ? (last + 1) * h - tb : NAN;
        }
    }
    /* random road: the frequency-domain RMS of the weighted acceleration */
    out->aw_rms_freq = NAN;
    if (rc == TRIKE_OK && road->kind == TRIKE_ROAD_ISO8608) {
        const trike_ss *sys = rs->sys;
        trike_freq_ws *fw = NULL;
        double complex *G = malloc((size_t)p * m * sizeof *G);
        rc = G ? trike_freq_ws_alloc(&fw, n, m, p) : TRIKE_ENOMEM;
        if (rc == TRIKE_OK) rc = trike_freq_setup(sys, fw);
        const int NF = 4000;
        double f0 = 0.011 * u, f1 = 2.83 * u, sum = 0.0, prev = 0.0, fprev = f0;
        for (int i = 0; rc == TRIKE_OK && i < NF; i++) {
            double f = f0 * pow(f1 / f0, (double)i / (NF - 1));
            rc = trike_freq_eval(fw, I * TWO_PI * f, G);
            double complex hsum = 0.0;
            for (int j = 0; j < m && j < 64; j++)
                if (rs->delay[j] >= 0.0)
                    hsum += G[rs->oacc + (size_t)j * p] * cexp(-I * TWO_PI * f * rs->delay[j] / u);
            double g = pow(cabs(trike_wk(f) * hsum), 2.0) * trike_iso8608_psd(road->iso_class, f / u) / u;
            if (i > 0)
                sum += 0.5 * (g + prev) * (f - fprev);
            prev = g;
            fprev = f;
        }
        out->aw_rms_freq = sqrt(sum);
        trike_freq_ws_free(fw);
        free(G);
    }
    if (!keep) { /* the metrics only: the block buffers go */
        free(out->t);
        free(out->road);
        free(out->body);
        free(out->acc);
        free(out->accw);
        free(out->travel);
        free(out->tyre);
        out->t = out->road = out->body = out->acc = out->accw = out->travel = out->tyre = NULL;
    }
    if (rc != TRIKE_OK)
        trike_ride_free(out);
    return rc;
}

int trike_ride_stream_metrics(trike_ride_stream *rs, trike_ride *out)
{
    return ride_metrics(rs, out, 0);
}

int trike_ride_run(const trike_model *md, double u, const trike_road *road, double h, int nt,
                   trike_ride *out, trike_diag *diag)
{
    memset(out, 0, sizeof *out);
    trike_ride_stream *rs;
    int rc = trike_ride_stream_open(md, u, road, h, nt, &rs, diag);
    if (rc == TRIKE_OK)
        rc = ride_metrics(rs, out, 1);
    trike_ride_stream_free(rs);
    return rc;
}
