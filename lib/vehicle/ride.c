/* The ISO 2631-1 Wk weighting, comfort categories and the ride over a road (trike/ride.h). */
#include <math.h>
#include <float.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "trike/ride.h"
#include "trike/status.h"
#include "linalg/consts.h"
#include "linalg/solve.h"
#include "trike/vehicle.h"
#include "trike/model.h"


/* ---- ISO 2631-1 Wk ------------------------------------------------------------------------- */

/* section k as (b2 s^2 + b1 s + b0) / (s^2 + a1 s + a0) */
static void wk_sections(double b[4][3], double a[4][2])
{
    const double Q1 = 1.0 / sqrt(2.0), w1 = TRIKE_TWO_PI * 0.4, w2 = TRIKE_TWO_PI * 100.0, w3 = TRIKE_TWO_PI * 12.5,
                 w4 = TRIKE_TWO_PI * 12.5, Q4 = 0.63, w5 = TRIKE_TWO_PI * 2.37, Q5 = 0.91, w6 = TRIKE_TWO_PI * 3.35, Q6 = 0.91;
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
    double complex s = I * TRIKE_TWO_PI * f, h = 1.0;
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
#include "trike/vehicle.h"
#include "trike/sim.h"
#include "linalg/solve.h"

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
    trike_road road;          /* the caller's, realized with the wheels' paths and distance */
    double u, h, delay[64], ylat[64];
    int path[64];
    int nt, n, m, p, oacc, obody, ntravel, trav[8], tyr[8], k_next;
    char travel_name[8][48];
    trike_eval *ev;
    const trike_ss *sys;
    trike_ss aug, wk;
    trike_sim_ws *ws;
    double *w, *y, wnext[64]; /* a block of inputs and outputs; the input after the block */
    double *x0;               /* the start: the steady state under the road at t = 0 (n + 8) */
    int start_rest;           /* 1: from rest, the model has no steady state under a constant road */
    double static_load[8];    /* N, each travel's wheel; NAN where unknown */
};

void trike_ride_stream_free(trike_ride_stream *rs)
{
    if (!rs)
        return;
    trike_sim_ws_free(rs->ws);
    free(rs->x0);
    free(rs->w);
    free(rs->y);
    trike_ss_free(&rs->aug);
    trike_ss_free(&rs->wk);
    trike_eval_free(rs->ev);
    trike_road_free(&rs->road);
    free(rs);
}

int trike_ride_stream_ntravel(const trike_ride_stream *rs) { return rs->ntravel; }
const char *trike_ride_stream_travel_name(const trike_ride_stream *rs, int q) { return rs->travel_name[q]; }

/* the road inputs of sample k into w (m entries) */
static void road_inputs(const trike_ride_stream *rs, int k, double *w)
{
    const double tk = k * rs->h;
    for (int j = 0; j < rs->m; j++)
        w[j] = j < 64 && rs->delay[j] >= 0.0 ? trike_road_height_on(&rs->road, rs->path[j], rs->u * tk - rs->delay[j])
                                              : 0.0;
}

/* The start (the design contract, MODELS.md "Inputs, road and ride"; docs/theory.md 12): the state the vehicle and its Wk filter
 * have when they have long been on a road that rises as it does at t = 0, w(t) = w0 + w1 t
 * (w1 the slope of the first step, which the first-order hold follows): x = p + q t with
 * q = -A^-1 B w1 and p = A^-1 (q - B w0). From rest, a road that is not at zero there is a
 * step: an ISO 8608 class C road at -0.026 m under the front wheel gave a peak body
 * acceleration of 9.3 m/s^2 against 2.55 past the first second (issue 25). A model with no
 * such state (A singular to working precision: a free coordinate such as a lateral position)
 * starts from rest, and the result says so (start_rest). */
static int steady_start(trike_ride_stream *rs)
{
    const int na = rs->n + 8, m = rs->m;
    double w0[64], w1[64];
    road_inputs(rs, 0, w0);
    road_inputs(rs, 1, w1);
    if (!(rs->x0 = calloc((size_t)na, sizeof *rs->x0)))
        return TRIKE_ENOMEM;
    int any = 0;
    for (int j = 0; j < m; j++) {
        w1[j] = (w1[j] - w0[j]) / rs->h;
        any |= w0[j] != 0.0 || w1[j] != 0.0;
    }
    if (!any)
        return TRIKE_OK; /* a bump: the road is flat at zero at the start, and so is the vehicle */
    trike_lsolver ls;
    trike_mat b = {0};
    int rc = trike_lsolve_alloc(&ls, na, 1);
    if (rc == TRIKE_OK) rc = trike_mat_alloc(&b, na, 1);
    const trike_mat *bb[1] = {&b};
    double rcond = 0.0;
    for (int pass = 0; rc == TRIKE_OK && pass < 2; pass++) { /* q, then p */
        for (int i = 0; i < na; i++) {
            double sw = 0.0;
            for (int j = 0; j < m; j++)
                sw += TRIKE_MAT_AT(rs->aug.B, i, j) * (pass ? w0[j] : w1[j]);
            TRIKE_MAT_AT(b, i, 0) = pass ? rs->x0[i] - sw : -sw;
        }
        const int src = trike_lsolve(&ls, &rs->aug.A, bb, 1, 1e3 * DBL_EPSILON, &rcond);
        if (src == TRIKE_OK) {
            memcpy(rs->x0, ls.x, (size_t)na * sizeof *rs->x0);
        } else {
            memset(rs->x0, 0, (size_t)na * sizeof *rs->x0);
            rs->start_rest = src == TRIKE_ESINGULAR;
            rc = src == TRIKE_ESINGULAR ? TRIKE_OK : src;
            break;
        }
    }
    trike_mat_free(&b);
    trike_lsolve_free(&ls);
    return rc;
}

/* the static load of each travel's wheel, for the lift-off check (NAN: unknown) */
static void static_loads(trike_ride_stream *rs, const trike_model *md)
{
    const trike_three_wheeler *tw = trike_model_three_wheeler(md);
    const trike_tw_geometry *g = trike_model_tw_geometry(md);
    const trike_quarter_car *qc = trike_model_quarter_car(md);
    for (int q = 0; q < rs->ntravel; q++) {
        rs->static_load[q] = NAN;
        if (qc)
            rs->static_load[q] = (qc->sprung_mass + qc->unsprung_mass) * TRIKE_G_ACC;
        for (int w = 0; tw && g && w < TRIKE_TW_WHEELS; w++)
            if (!strcmp(tw->wheel[w].name, rs->travel_name[q]))
                rs->static_load[q] = g->static_load[w];
    }
}

/* a ride the road cannot carry: the stream freed, diag's message (no file position), EDOMAIN */
__attribute__((format(printf, 3, 4))) static int refuse(trike_ride_stream *rs, trike_diag *diag, const char *fmt, ...)
{
    trike_ride_stream_free(rs);
    if (diag) {
        diag->file[0] = '\0';
        diag->line = diag->column = 0;
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(diag->message, sizeof diag->message, fmt, ap);
        va_end(ap);
    }
    return TRIKE_EDOMAIN;
}

double trike_ride_max_step(const trike_road *road, double u)
{
    double hmax = INFINITY;
    for (int b = 0; road->kind == TRIKE_ROAD_HAVERSINE && b < road->nbumps; b++)
        hmax = fmin(hmax, road->length[b] / (8.0 * u));
    if (road->kind == TRIKE_ROAD_SINE)
        hmax = road->wavelength / (8.0 * u);
    if (road->kind == TRIKE_ROAD_ISO8608)
        hmax = 1.0 / (2.83 * 8.0 * u);
    return hmax;
}

double trike_road_end(const trike_road *road)
{
    return road->kind == TRIKE_ROAD_PROFILE && road->nprof > 0 ? road->px[road->nprof - 1] : INFINITY;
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
        rs->ylat[j] = 0.0;
        if (!strcmp(nm, "road"))
            rs->delay[j] = 0.0;
        else if (!strncmp(nm, "road_", 5) && tw) {
            /* each wheel meets the road its distance behind the front-most wheel later, on
               its own path */
            rs->delay[j] = 0.0;
            for (int w = 0; w < TRIKE_TW_WHEELS; w++)
                if (!strcmp(tw->wheel[w].name, nm + 5)) {
                    rs->delay[j] = xf - tw->wheel[w].x;
                    rs->ylat[j] = tw->wheel[w].y;
                }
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
    /* a time step the road cannot be seen at (issue 29 item 4: the default bump on
       --t 0:5:11 gave peak ratio 0 and a_w 0, a sine of 1 m wavelength a_w 0.019 for 2.58):
       at least 8 steps over each bump, over a sine's wavelength and over the shortest
       wavelength of the ISO 8608 band (1 / 2.83 m); and a file profile must reach as far as
       the ride (it held its last height) */
    const double need = trike_ride_max_step(road, u), end = trike_road_end(road);
    const char *coarse = h > need ? (road->kind == TRIKE_ROAD_HAVERSINE ? "a bump"
                                     : road->kind == TRIKE_ROAD_SINE    ? "the sine's wavelength"
                                                                        : "the ISO 8608 band's shortest wavelength, 0.35 m")
                                  : NULL;
    const double reach = u * h * (nt - 1);
    if (reach > end * (1.0 + 1e-9)) /* exactly to the end, to rounding, is not past it */
        return refuse(rs, diag,
                      "the ride runs to %.6g m, past the road profile's end at %.6g m: give a shorter time (--t) or a "
                      "longer profile", reach, end);
    if (coarse)
        return refuse(rs, diag,
                      "the time step %.6g s is too coarse for %s at %.6g m/s: it needs 8 steps over it, a step of at "
                      "most %.6g s; give more samples (--t 0:T:N)", h, coarse, u, need);
    /* the road over the ride's distance, with a path for each wheel */
    double ys[64], dmax = 0.0;
    int ny = 0;
    for (int j = 0; j < m && j < 64; j++)
        if (rs->delay[j] >= 0.0) {
            ys[ny++] = rs->ylat[j];
            dmax = fmax(dmax, rs->delay[j]);
        }
    char why[256];
    rc = trike_road_realize(road, ny, ys, u * h * (nt - 1) + dmax, &rs->road, why, sizeof why);
    if (rc != TRIKE_OK) {
        trike_ride_stream_free(rs);
        if (rc == TRIKE_EINVAL && diag) {
            diag->file[0] = '\0';
            diag->line = diag->column = 0;
            snprintf(diag->message, sizeof diag->message, "%s", why);
        }
        return rc;
    }
    for (int j = 0; j < m && j < 64; j++)
        rs->path[j] = rs->delay[j] >= 0.0 ? trike_road_path(&rs->road, rs->ylat[j]) : 0;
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
    if ((rc = steady_start(rs)) != TRIKE_OK) {
        trike_ride_stream_free(rs);
        return rc;
    }
    static_loads(rs, md);
    rs->k_next = -1;
    *out = rs;
    return TRIKE_OK;
}

int trike_ride_stream_fill(trike_ride_stream *rs, int k0, int nk, double *t, double *road, double *body,
                           double *acc, double *accw, double *travel, double *tyre)
{
    if (nk < 0 || nk > TRIKE_RIDE_BLOCK || k0 < 0 || k0 + nk > rs->nt || (k0 != 0 && k0 != rs->k_next))
        return TRIKE_EINVAL; /* blocks in order, from 0 */
    int rc = k0 == 0 ? trike_sim_start(rs->ws, rs->x0) : TRIKE_OK;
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
        if (road) road[k] = trike_road_height(&rs->road, rs->u * tk);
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
    const trike_road *road = &rs->road;
    const int nt = rs->nt, nq = rs->ntravel, m = rs->m, n = rs->n, p = rs->p;
    const double u = rs->u, h = rs->h;
    memset(out, 0, sizeof *out);
    out->ntravel = nq;
    out->start_rest = rs->start_rest;
    for (int q = 0; q < nq; q++) {
        memcpy(out->travel_name[q], rs->travel_name[q], sizeof out->travel_name[q]);
        out->static_tyre[q] = rs->static_load[q];
        out->lift_time[q] = NAN;
    }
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
                /* the wheel lifts where the load's fall passes the static load (compression
                   positive): the first time, beyond which the linear model does not hold */
                if (rs->tyr[q] >= 0 && isnan(out->lift_time[q]) && -out->tyre[i * nq + q] > out->static_tyre[q])
                    out->lift_time[q] = (double)(k0 + k) * h;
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
            rc = trike_freq_eval(fw, I * TRIKE_TWO_PI * f, G);
            /* sum_jk H_j conj(H_k) gamma(n, |y_j - y_k|), H_j with its wheel's delay */
            double complex hj[64];
            double hh = 0.0;
            for (int j = 0; j < m && j < 64; j++)
                hj[j] = rs->delay[j] >= 0.0 ? G[rs->oacc + (size_t)j * p] * cexp(-I * TRIKE_TWO_PI * f * rs->delay[j] / u) : 0.0;
            for (int j = 0; j < m && j < 64; j++)
                for (int k = 0; k < m && k < 64; k++)
                    if (rs->delay[j] >= 0.0 && rs->delay[k] >= 0.0)
                        hh += creal(hj[j] * conj(hj[k])) * trike_road_coherence(road, f / u, rs->ylat[j] - rs->ylat[k]);
            double g = pow(cabs(trike_wk(f)), 2.0) * hh * trike_iso8608_psd(road->iso_class, f / u) / u;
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
