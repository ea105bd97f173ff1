/* trike/plot.h - plots with PLplot (SVG or PNG by the file's extension)
 *
 * White background, the Okabe-Ito colour-blind-safe palette, grid lines and units on every
 * axis. PLplot keeps global state and exits on fatal errors: trike checks the file and the
 * device before it starts, and serialises plot calls on a lock, so these functions are safe
 * to call from several threads (one plot at a time) and never exit.
 */
#ifndef TRIKE_PLOT_H
#define TRIKE_PLOT_H

#include <complex.h>
#include "trike/status.h"
#include "trike/tf.h"
#include "trike/io.h"
#include "trike/vary.h"
#include "trike/design.h"

#include "trike/export.h"

#ifdef __cplusplus
extern "C" {
#endif
TRIKE_API_BEGIN

/* Bode plot: magnitude (dB) and phase (deg) panes on a log frequency axis in Hz.
 * The plot is drawn beside path and renamed onto it once complete (a device is copied to),
 * so a failure leaves the old file. TRIKE_EINVAL (extension not .svg/.png, or no file can be
 * created there), TRIKE_EIO (writing failed: a full disk), TRIKE_ENOTSUP (PLplot device
 * missing: install plplot-driver-cairo for PNG); diag says which. */
int trike_plot_bode(const trike_bode *b, const trike_channel_info *ch, const char *path,
                    trike_diag *diag);
/* nb (1..8) responses of one channel, b[r] at ch[r] (the speeds), overlaid: a colour each in
 * both panes and a legend of the speeds. nb = 1 is trike_plot_bode. */
int trike_plot_bode_many(const trike_bode *b, const trike_channel_info *ch, int nb, const char *path,
                         trike_diag *diag);
/* The same with the margins of each response taken as a loop in negative feedback
 * (trike_margins_compute, nb of them, or NULL) marked: the gain margin as a line from the
 * magnitude at the phase crossover up to 0 dB, the phase margin from -180 deg to the phase at
 * the gain crossover, each labelled, with the 0 dB and -180 deg lines. */
struct trike_margins;
int trike_plot_bode_margins(const trike_bode *b, const trike_channel_info *ch, int nb,
                            const struct trike_margins *mg, const char *path, trike_diag *diag);

/* Pole map: the n eigenvalues eig[r * n + k] at each of ns speeds in the complex plane, a
 * cross each with its conjugate (a pair given once, as trike_modes lists it, is drawn whole;
 * NaN entries are skipped), the imaginary axis drawn; a colour per speed (a legend for up to
 * 7, blue to red beyond). */
int trike_plot_pz(const double complex *eig, int n, const double *speeds, int ns, const char *title,
                  const char *path, trike_diag *diag);

/* Pole-zero map of one channel, as MATLAB's pzmap with sgrid: its poles as crosses and its
 * zeros as circles (the minimal realization's, trike/tf.h; the modes it cannot see are not
 * drawn), over guides of constant damping ratio (rays at zeta = 0.1 .. 0.9, labelled) and
 * constant natural frequency (circles at 1-2-5 steps, labelled in rad/s), with the
 * imaginary axis. The window holds every finite pole and zero. */
struct trike_tf;
int trike_plot_pzmap(const struct trike_tf *tf, const trike_channel_info *ch, const char *path, trike_diag *diag);

/* Nyquist plot of nb (1..7) loops L(jw) = b[r].h at the speeds ch[r]: the curve for w > 0
 * (thick, arrows the way w rises) and its mirror for w < 0 (thin), the critical point -1
 * and the unit circle, in a window of radius min(1.1 max |L|, 5): a loop inside |L| < 0.95
 * at its own size, the legend saying that -1 is off the window. */
int trike_plot_nyquist(const trike_bode *b, const trike_channel_info *ch, int nb, const char *path,
                       trike_diag *diag);

/* Time responses: each selected output against time, one pane per output in a grid (one
 * column up to 6, then columns of up to 6 rows), each named over it; more than
 * TRIKE_PLOT_TIME_MAX outputs is TRIKE_EINVAL with the limit in diag. */
#define TRIKE_PLOT_TIME_MAX 24
int trike_plot_time(const double *t, int nt, const double *y, int p, const int *sel, int nsel,
                    const trike_names *names, const char *title, const char *path, trike_diag *diag);

struct trike_sweep;
/* Sweep plot: natural frequency (Hz) and damping ratio (with the zero line) against speed of
 * the oscillatory branches, a legend naming them, and the root locus over speed over the
 * oscillatory modes' range (Re against Im, points coloured from blue at the lowest speed to
 * red at the highest, with a colour bar; at most 64 speeds marked). */
int trike_plot_sweep(const struct trike_sweep *sw, const char *path, trike_diag *diag);
/* The same with the model's name (NULL or "": none) leading the panes' titles. */
int trike_plot_sweep_named(const struct trike_sweep *sw, const char *model_name, const char *path, trike_diag *diag);

/* Plots the map (trike/plot.h conventions; .svg or .png): one parameter, the critical speeds
 * against it (destabilising, stabilising and real/complex marked apart) over the region where
 * a mode is unstable, shaded; two, the parameter plane with each grid cell coloured by its
 * onset speed of instability (white: stable over the speeds) and a colour bar. */
int trike_plot_vary(const trike_vary *v, const char *path, trike_diag *diag);

/* Plots a stability boundary (trike/design.h; .svg or .png): one parameter, the (p, u) plane
 * with its curves, folds, meetings and crossings over the unstable region, shaded from shade
 * (nx x ny points from trike_boundary_shade, row-major by u; NULL: no shading); two
 * parameters, the (p1, p2) plane, the cells unstable somewhere in the speed window shaded. */
int trike_plot_boundary(const trike_boundary *b, const unsigned char *shade, int nx, int ny, const char *path,
                        trike_diag *diag);

TRIKE_API_END
#ifdef __cplusplus
}
#endif
#endif
