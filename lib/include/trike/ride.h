/* trike/ride.h - ISO 2631-1 weighting and ride metrics over a road (theory.md section 12)
 *
 * Roads: trike/road.h.
 * Weighting: ISO 2631-1:1997 Annex A Wk (band limits f1 0.4, f2 100 Hz; a-v transition
 * f3 = f4 12.5 Hz, Q4 0.63; upward step f5 2.37, Q5 0.91, f6 3.35, Q6 0.91 Hz) as four
 * second-order sections in series.
 */
#ifndef TRIKE_RIDE_H
#define TRIKE_RIDE_H

#include <complex.h>
#include "trike/road.h"
#include "trike/ss.h"
#include "trike/status.h"

#include "trike/export.h"

#ifdef __cplusplus
extern "C" {
#endif
TRIKE_API_BEGIN

/* |Wk| and Wk(j 2 pi f) of ISO 2631-1 at f Hz. */
double complex trike_wk(double f);
/* The Wk filter as an 8-state SISO system (allocates sys). */
int trike_wk_ss(trike_ss *sys);

/* A ride over a road at speed u (m/s): the model's road inputs (named "road" or
 * "road_<wheel>") see the profile delayed by each wheel's distance behind the front wheel
 * (three_wheeler) over u; the body acceleration is also weighted by Wk (the filter in series,
 * discretized with the vehicle, so the weighting is exact too). */
typedef struct trike_ride {
    int nt;
    double h;                 /* s */
    double *t, *road;         /* nt: time, the front wheel's road height */
    double *body, *acc, *accw; /* nt: body displacement (heave), acceleration, Wk-weighted */
    int ntravel;
    char travel_name[8][48];
    double *travel;           /* nt x ntravel */
    double *tyre;             /* nt x ntravel: dynamic tyre force (N) */
    /* metrics */
    double road_amplitude, peak_ratio, settling_time, peak_acc, rms_acc, aw_rms, vdv;
    double aw_rms_freq;       /* random roads: from |Wk H|^2 times the road PSD; NAN otherwise */
    double max_travel[8], max_tyre[8];
    double static_tyre[8];    /* N: each travel's wheel's static load (NAN: unknown) */
    double lift_time[8];      /* s: the first time the wheel's load falls below zero (its dynamic
                                 load under -static_tyre), where the linear model stops holding;
                                 NAN: it never does */
    int start_rest;           /* 0: started in the steady state under the road at t = 0; 1: from
                                 rest (the model has no steady state under a constant road) */
    const char *comfort;
} trike_ride;

struct trike_model;
/* The largest time step (s) a ride over road at speed u may take (INFINITY: no bound): 8 steps
 * over each bump, over a sine's wavelength and over the ISO 8608 band's shortest wavelength
 * (1/2.83 m). And the distance a file profile reaches (INFINITY for other roads). A ride
 * past either is refused (TRIKE_EDOMAIN). */
double trike_ride_max_step(const trike_road *road, double u);
double trike_road_end(const trike_road *road);
/* Computes the ride on nt samples of step h (s) at speed u. TRIKE_ENOTSUP (no road input or
 * no body acceleration output), TRIKE_EDOMAIN, TRIKE_ENOMEM; allocates the result. */
int trike_ride_run(const struct trike_model *model, double u, const trike_road *road, double h,
                   int nt, trike_ride *out, trike_diag *diag);
void trike_ride_free(trike_ride *r);

/* The same ride as a stream, for runs longer than memory: open sets it up (the result of
 * trike_ride_run without the run); fill gives samples k0 .. k0 + nk - 1 (nk <= TRIKE_RIDE_BLOCK,
 * blocks in order, starting again from rest at k0 = 0) into the arrays that are not NULL:
 * t, road, body, acc, accw (nk each), travel and tyre (nk x ntravel); metrics makes its own
 * passes and fills a trike_ride's metrics with its histories NULL (trike_ride_free it).
 * Blocks give the bits of trike_ride_run's histories. */
#define TRIKE_RIDE_BLOCK 4096
typedef struct trike_ride_stream trike_ride_stream;
int trike_ride_stream_open(const struct trike_model *model, double u, const trike_road *road, double h, int nt,
                           trike_ride_stream **rs, trike_diag *diag);
int trike_ride_stream_fill(trike_ride_stream *rs, int k0, int nk, double *t, double *road, double *body,
                           double *acc, double *accw, double *travel, double *tyre);
int trike_ride_stream_metrics(trike_ride_stream *rs, trike_ride *out);
int trike_ride_stream_ntravel(const trike_ride_stream *rs);
const char *trike_ride_stream_travel_name(const trike_ride_stream *rs, int q);
void trike_ride_stream_free(trike_ride_stream *rs);

/* ISO 2631-1 Annex C comfort category of a weighted RMS acceleration (m/s^2). */
const char *trike_comfort_category(double aw_rms);

TRIKE_API_END
#ifdef __cplusplus
}
#endif
#endif
