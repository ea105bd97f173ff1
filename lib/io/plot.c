/* Plots through PLplot (trike/plot.h). */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include "io/plplot_load.h"
#include "trike/io.h"
#include "trike/margin.h"
#include "trike/plot.h"
#include "trike/tf.h"
#include "trike/sweep.h"
#include "trike/vary.h"
#include "linalg/consts.h"

static pthread_mutex_t plot_lock = PTHREAD_MUTEX_INITIALIZER;
static const trike_plplot *P; /* PLplot, loaded by the first plot_open */

/* Okabe & Ito (2008), "Color universal design": black, blue, vermillion, bluish green,
 * orange, sky blue, reddish purple, yellow */
static const int palette[][3] = {{0, 0, 0},     {0, 114, 178},  {213, 94, 0},  {0, 158, 115},
                                 {230, 159, 0}, {86, 180, 233}, {204, 121, 167}, {240, 228, 66}};

static void quiet_abort(PLCHAR_VECTOR msg) { (void)msg; }

static int fail(trike_diag *d, const char *path, int status, const char *msg)
{
    if (d) {
        snprintf(d->file, sizeof d->file, "%s", path);
        d->line = d->column = 0;
        snprintf(d->message, sizeof d->message, "%s", msg);
    }
    return status;
}

/* The plot is drawn into a temporary file beside the target (in TMPDIR for a device or pipe
 * target), checked to be complete (an SVG ends with </svg>, a PNG with its IEND chunk: PLplot
 * says nothing when the disk is full), and then renamed onto the target (or copied to the
 * device with checked writes), so a failure leaves the old file and is reported. The target
 * is replaced by -o's rules (trike_file_*): through its links, its mode, owner and group kept,
 * copied into where it has other hard links, refused when read-only; the temporary file is
 * told to the temp hook (the CLI removes it if a signal ends the process). Under plot_lock:
 * one plot at a time. */
static char tmp_path[4096];
static char final_path[4096]; /* the target through its links */
static int to_device, copy_into;

static int plot_open(const char *path, trike_diag *d)
{
    const char *dot = strrchr(path, '.');
    const char *dev = NULL;
    if (dot && (!strcmp(dot, ".svg") || !strcmp(dot, ".SVG")))
        dev = "svg";
    else if (dot && (!strcmp(dot, ".png") || !strcmp(dot, ".PNG")))
        dev = "pngcairo";
    else
        return fail(d, path, TRIKE_EINVAL, "a plot file must end in .svg or .png");
    pthread_mutex_lock(&plot_lock);
    char why[256];
    if (!(P = trike_plplot_get(why, sizeof why))) {
        pthread_mutex_unlock(&plot_lock);
        return fail(d, path, TRIKE_ENOTSUP, why);
    }
    struct stat st;
    to_device = stat(path, &st) == 0 && !S_ISREG(st.st_mode);
    copy_into = 0;
    const char *tmpdir = getenv("TMPDIR");
    if (to_device) {
        snprintf(final_path, sizeof final_path, "%s", path);
        snprintf(tmp_path, sizeof tmp_path, "%s/trike-plot-XXXXXX%s", tmpdir && tmpdir[0] ? tmpdir : "/tmp", dot);
    } else {
        unsigned mode;
        if (trike_file_target(path, final_path, sizeof final_path) != 0) {
            const int e = errno;
            pthread_mutex_unlock(&plot_lock);
            char msg[160];
            snprintf(msg, sizeof msg, "cannot write the plot: %s", e == ELOOP ? "a loop of symbolic links" : strerror(e));
            return fail(d, path, TRIKE_EINVAL, msg);
        }
        if (trike_file_replaceable(final_path, &copy_into, &mode) != 0) {
            char msg[96];
            snprintf(msg, sizeof msg, "cannot write the plot: it is read-only (mode %04o)", mode);
            pthread_mutex_unlock(&plot_lock);
            return fail(d, path, TRIKE_EINVAL, msg);
        }
        const char *slash = strrchr(final_path, '/');
        const int dlen = slash ? (int)(slash - final_path) + 1 : 0;
        const int len = snprintf(tmp_path, sizeof tmp_path, "%.*s.%s.XXXXXX%s", dlen, final_path,
                                 slash ? slash + 1 : final_path, dot);
        if (len < 0 || (size_t)len + 1 >= sizeof tmp_path) /* never a truncated name */
            tmp_path[0] = '\0';
    }
    int fd = tmp_path[0] && strlen(tmp_path) + 1 < sizeof tmp_path ? trike_file_make_temp(tmp_path, (int)strlen(dot)) : -1;
    if (fd < 0) {
        pthread_mutex_unlock(&plot_lock);
        return fail(d, path, TRIKE_EINVAL, "cannot create the plot file there");
    }
    close(fd); /* 0600 while PLplot draws into it (the target's mode could deny its owner
                  reading or writing it: a review's 0200 file), its attributes at the rename */
    const char **menu, **names;
    int ndev = 64;
    const char *menus[64], *devs[64];
    menu = menus;
    names = devs;
    P->plgDevs(&menu, &names, &ndev);
    int have = 0;
    for (int i = 0; i < ndev; i++)
        have |= !strcmp(names[i], dev);
    if (!have) {
        unlink(tmp_path);
        trike_file_temp_gone(tmp_path);
        pthread_mutex_unlock(&plot_lock);
        return fail(d, path, TRIKE_ENOTSUP,
                    !strcmp(dev, "pngcairo") ? "PLplot has no PNG device: install the Debian package plplot-driver-cairo"
                                             : "PLplot has no SVG device");
    }
    P->plsabort(quiet_abort);
    P->plsdev(dev);
    P->plsfnam(tmp_path);
    P->plspage(0.0, 0.0, 960, 720, 0, 0);
    P->plscolbg(255, 255, 255);
    for (int i = 0; i < 8; i++)
        P->plscol0(i + 1, palette[i][0], palette[i][1], palette[i][2]);
    P->plscol0(15, 200, 200, 200); /* grid grey */
    P->plinit();
    P->plfontld(1);
    return TRIKE_OK;
}

/* the drawn file is whole: an SVG's last tag is </svg>, a PNG's last chunk IEND */
static int complete(const char *file, const char *path)
{
    FILE *fp = fopen(file, "rb");
    if (!fp)
        return 0;
    char tail[64] = "";
    long n = 0;
    if (fseek(fp, 0, SEEK_END) == 0 && (n = ftell(fp)) > 0) {
        long k = n < 63 ? n : 63;
        fseek(fp, n - k, SEEK_SET);
        k = (long)fread(tail, 1, (size_t)k, fp);
        tail[k] = '\0';
        n = k;
    }
    fclose(fp);
    const char *dot = strrchr(path, '.');
    if (dot && (dot[1] == 's' || dot[1] == 'S'))
        return strstr(tail, "</svg>") != NULL;
    return n >= 12 && !memcmp(tail + n - 8, "IEND", 4);
}

/* ends the plot without writing it: the temporary file goes, path is left as it was */
static void plot_abandon(void)
{
    P->plend();
    unlink(tmp_path);
    trike_file_temp_gone(tmp_path);
    pthread_mutex_unlock(&plot_lock);
}

/* the target's mode, owner and group onto the drawn file, before it is renamed there */
static void take_attrs(void)
{
    const int fd = open(tmp_path, O_RDONLY);
    if (fd >= 0) {
        trike_file_take_attrs(fd, final_path);
        close(fd);
    }
}

/* the drawn file's bytes onto a device, or into a file with other hard links */
static int copy_out(void)
{
    if (!to_device)
        return trike_file_copy_into(tmp_path, final_path);
    FILE *in = fopen(tmp_path, "rb"), *out = in ? fopen(final_path, "wb") : NULL;
    char buf[65536];
    size_t got;
    int bad = !in || !out;
    while (!bad && (got = fread(buf, 1, sizeof buf, in)) > 0)
        bad = fwrite(buf, 1, got, out) != got;
    if (out)
        bad |= fclose(out) != 0;
    if (in)
        fclose(in);
    return bad ? -1 : 0;
}

static int plot_close(const char *path, trike_diag *d)
{
    P->plend();
    int rc = TRIKE_OK;
    if (!complete(tmp_path, path))
        rc = fail(d, path, TRIKE_EIO, "writing the plot failed (a full disk?): the old file is kept");
    else if ((to_device || copy_into) && copy_out() != 0)
        rc = fail(d, path, TRIKE_EIO, "writing the plot failed");
    else if (!to_device && !copy_into && (take_attrs(), rename(tmp_path, final_path) != 0))
        rc = fail(d, path, TRIKE_EIO, "cannot write the plot file");
    unlink(tmp_path); /* gone already after a rename */
    trike_file_temp_gone(tmp_path);
    pthread_mutex_unlock(&plot_lock);
    return rc;
}

/* Allocates the plot's coordinate buffer (len values, on the heap: a plot may have millions of
 * points) and opens the stream; plot_end closes it and frees the buffer. */
static int plot_begin(const char *path, size_t len, PLFLT **buf, trike_diag *d)
{
    *buf = malloc(len * sizeof **buf);
    if (!*buf)
        return fail(d, path, TRIKE_ENOMEM, "out of memory");
    int rc = plot_open(path, d);
    if (rc != TRIKE_OK) {
        free(*buf);
        *buf = NULL;
    }
    return rc;
}

static int plot_end(PLFLT *buf, const char *path, trike_diag *d)
{
    free(buf);
    return plot_close(path, d);
}

static void range(const double *y, int n, double *lo, double *hi)
{
    *lo = INFINITY;
    *hi = -INFINITY;
    for (int i = 0; i < n; i++)
        if (isfinite(y[i])) {
            *lo = fmin(*lo, y[i]);
            *hi = fmax(*hi, y[i]);
        }
    if (!(*lo <= *hi)) {
        *lo = -1.0;
        *hi = 1.0;
    }
    double pad = 0.05 * (*hi - *lo);
    if (pad == 0.0)
        pad = fabs(*hi) > 0 ? 0.1 * fabs(*hi) : 1.0;
    *lo -= pad;
    *hi += pad;
}

/* One panel: viewport (fractions of the page), world window, light grid, framed axes with
 * ticks and numeric labels (xopt: PLplot's x-axis options, "l" for log), axis labels. */
/* y tick labels written out in full (0.002, not 2 with a "(x10^-3)" that PLplot puts above
   the panel, where a title or the panel above hides it: a single-pane plot read 0-6 for data
   of 0-6e-3); a tick within 1e-9 of the range of zero is 0 */
static void tick_label(PLINT axis, PLFLT value, char *label, PLINT length, PLPointer data)
{
    const double span = *(const double *)data;
    if (axis == PL_X_AXIS) /* a log axis: its decades as 0.01, 0.1, 1, 10, not 10^-2 */
        snprintf(label, (size_t)length, "%.6g", pow(10.0, value));
    else
        snprintf(label, (size_t)length, "%.6g", fabs(value) < 1e-9 * span ? 0.0 : value);
}

static void utf8_trim(char *s);

static double axes_ytick; /* under plot_lock: the next panel's y tick interval (0: PLplot's) */

static void axes(double vx0, double vx1, double vy0, double vy1, double xmin, double xmax, double ymin,
                 double ymax, const char *xopt, const char *xlab, const char *ylab, const char *title)
{
    static double span; /* under plot_lock: one plot at a time */
    span = ymax - ymin;
    P->plvpor(vx0, vx1, vy0, vy1);
    P->plwind(xmin, xmax, ymin, ymax);
    P->plcol0(15);
    /* the grid on the ticks: a phase pane's ticks every 90 deg had grid lines at -100, -200 */
    P->plbox(strchr(xopt, 'l') ? "gl" : "g", 0.0, 0, "g", axes_ytick, 0);
    P->plcol0(1);
    P->plslabelfunc(tick_label, &span);
    char xo[32];
    /* custom labels ("o") for a log x axis; a linear one keeps PLplot's */
    snprintf(xo, sizeof xo, "%s%s", xopt, strchr(xopt, 'l') ? "o" : "");
    P->plbox(xo, 0.0, 0, "bcnstvo", axes_ytick, 0);
    /* the y label clear of the tick labels: their longest text on a 1-2-5 grid of about five
       ticks (PLplot's choice) or the interval given, at about 0.85 of a character height per
       character */
    double step = axes_ytick;
    if (!(step > 0.0)) {
        const double raw = (ymax - ymin) / 5.0, dec = pow(10.0, floor(log10(raw))), f = raw / dec;
        step = dec * (f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0);
    }
    size_t longest = 1;
    for (double v = ceil(ymin / step) * step, k = 0; v <= ymax && k < 64; v += step, k++) {
        char lab[32];
        tick_label(PL_Y_AXIS, v, lab, sizeof lab, &span);
        longest = strlen(lab) > longest ? strlen(lab) : longest;
    }
    axes_ytick = 0.0;
    P->plslabelfunc(NULL, NULL);
    char t[512], xl[256], yl[256];
    snprintf(t, sizeof t, "%s", title);
    snprintf(xl, sizeof xl, "%s", xlab);
    snprintf(yl, sizeof yl, "%s", ylab);
    utf8_trim(t);
    utf8_trim(xl);
    utf8_trim(yl);
    /* a title too long for the page around the panel's centre is drawn smaller: about 78
       characters span the page at PLplot's default height */
    PLFLT def, ht;
    P->plgchr(&def, &ht);
    size_t nch = 0;
    for (const char *p = t; *p; p++)
        nch += ((unsigned char)*p & 0xC0) != 0x80;
    const double c = 0.5 * (vx0 + vx1), room = 2.0 * fmin(c, 1.0 - c), scale = def > 0 ? ht / def : 1.0;
    const double fit = nch > 0 ? 0.97 * room * 78.0 / (double)nch : scale;
    if (fit < scale) {
        P->plschr(0, fit);
        P->pllab("", "", t);
        P->plschr(0, scale);
        P->pllab(xl, "", "");
    } else {
        P->pllab(xl, "", t);
    }
    /* a y label longer than its pane is drawn smaller to fit it: it ran into the title and the
       pane above (issue 25). About 0.0156 of the page's height per character at PLplot's
       default height (measured: 33 characters over 333 of 720 points at 0.9). */
    size_t nyl = 0;
    for (const char *p = yl; *p; p++)
        nyl += ((unsigned char)*p & 0xC0) != 0x80;
    const double yfit = nyl > 0 ? 0.96 * (vy1 - vy0) / (0.0156 * (double)nyl) : scale;
    if (yfit < scale)
        P->plschr(0, yfit);
    P->plmtex("l", (1.2 + 0.85 * (double)longest) * (yfit < scale ? scale / yfit : 1.0), 0.5, 0.5, yl);
    if (yfit < scale)
        P->plschr(0, scale);
}

/* a point as a small cross of two line segments, half-sizes hx, hy in world units: real paths
 * in SVG, where PLplot's point symbols are font glyphs that renderers draw differently */
static void mark(double px, double py, double hx, double hy)
{
    PLFLT x1[2] = {px - hx, px + hx}, y1[2] = {py - hy, py + hy}, y2[2] = {py + hy, py - hy};
    P->plline(2, x1, y1);
    P->plline(2, x1, y2);
}

/* "MODEL: WHATout / in at u = U m/s" (or "at N speeds"), the model's name where it has one */
static void channel_title(char *buf, size_t size, const trike_channel_info *ch, int nb, const char *what)
{
    const char *m = ch[0].model_name && ch[0].model_name[0] ? ch[0].model_name : NULL;
    if (ch[0].loop_law && ch[0].loop_law[0] && nb == 1) /* "loop / loop" said nothing (issue 25) */
        snprintf(buf, size, "%s%s%sloop %s at u = %g m/s", m ? m : "", m ? ": " : "", what, ch[0].loop_law,
                 ch[0].speed);
    else if (ch[0].loop_law && ch[0].loop_law[0])
        snprintf(buf, size, "%s%s%sloop %s at %d speeds", m ? m : "", m ? ": " : "", what, ch[0].loop_law, nb);
    else if (nb == 1)
        snprintf(buf, size, "%s%s%s%s / %s at u = %g m/s", m ? m : "", m ? ": " : "", what, ch[0].output_name,
                 ch[0].input_name, ch[0].speed);
    else
        snprintf(buf, size, "%s%s%s%s / %s at %d speeds", m ? m : "", m ? ": " : "", what, ch[0].output_name,
                 ch[0].input_name, nb);
}

int trike_plot_bode(const trike_bode *b, const trike_channel_info *ch, const char *path,
                    trike_diag *diag)
{
    return trike_plot_bode_many(b, ch, 1, path, diag);
}

int trike_plot_bode_many(const trike_bode *b, const trike_channel_info *ch, int nb, const char *path,
                         trike_diag *diag)
{
    return trike_plot_bode_margins(b, ch, nb, NULL, path, diag);
}

/* x (log10 Hz) of w (rad/s) on response b's grid, and its phase there by interpolation */
static double phase_at(const trike_bode *b, double w)
{
    if (w <= b->w[0])
        return b->phase_deg[0];
    for (int k = 1; k < b->nw; k++)
        if (w <= b->w[k]) {
            const double t = (log(w) - log(b->w[k - 1])) / (log(b->w[k]) - log(b->w[k - 1]));
            return b->phase_deg[k - 1] + t * (b->phase_deg[k] - b->phase_deg[k - 1]);
        }
    return b->phase_deg[b->nw - 1];
}

static void branch_colour(int b, int nb);

/* response r's colour among nb: one response black marks; several, a colour each, distinct
   for up to 8 (Okabe & Ito's seven, then hues around the wheel) */
static void response_colour(int r, int nb)
{
    if (nb == 1)
        P->plcol0(1);
    else
        branch_colour(r, nb);
}

/* The margins of response r in pane 0 (magnitude) or 1 (phase), in its colour: a line from
 * the reference to the curve; the values beside it for one response, in the legend for
 * several (labels at nearby crossings stacked on each other's lines: issue 25). */
static void mark_margins(const trike_bode *b, const trike_margins *mg, int r, int nb, int pane, double xlo,
                         double xhi, double lo, double hi)
{
    char lab[64];
    response_colour(r, nb);
    P->plschr(0, 0.65);
    P->plwidth(1.5);
    if (pane == 0 && mg->has_gm && mg->w_pc > 0.0 && isfinite(mg->w_pc)) {
        const double xv = log10(mg->w_pc / TRIKE_TWO_PI);
        if (xv >= xlo && xv <= xhi) {
            PLFLT sx[2] = {xv, xv}, sy[2] = {fmax(fmin(-mg->gm_db, hi), lo), fmax(fmin(0.0, hi), lo)};
            P->plline(2, sx, sy);
            snprintf(lab, sizeof lab, "GM %.3g dB", mg->gm_db);
            if (nb == 1)
                P->plptex(xv, 0.5 * (sy[0] + sy[1]), 1.0, 0.0, -0.1, lab);
        }
    }
    if (pane == 1 && mg->has_pm && mg->w_gc > 0.0 && isfinite(mg->w_gc)) {
        const double xv = log10(mg->w_gc / TRIKE_TWO_PI);
        if (xv >= xlo && xv <= xhi) {
            const double ph = phase_at(&b[r], mg->w_gc), ref = -180.0 + 360.0 * round((ph + 180.0) / 360.0);
            PLFLT sx[2] = {xv, xv}, sy[2] = {fmax(fmin(ref, hi), lo), fmax(fmin(ph, hi), lo)};
            P->plline(2, sx, sy);
            snprintf(lab, sizeof lab, "PM %.3g deg", mg->pm_deg);
            if (nb == 1)
                P->plptex(xv, 0.5 * (sy[0] + sy[1]), 1.0, 0.0, -0.1, lab);
        }
    }
    P->plwidth(1.0);
    P->plschr(0, 0.9);
}

/* a margin's text for a legend: "GM 12.3 dB" and where it is off the log axis, "at w = 0" */
static void margin_text(char *buf, size_t size, const trike_margins *mg)
{
    char gm[64] = "", pm[64] = "";
    if (mg->has_gm)
        snprintf(gm, sizeof gm, "GM %.3g dB%s", mg->gm_db,
                 mg->w_pc == 0.0 ? " at w = 0" : isinf(mg->w_pc) ? " at w = inf" : "");
    if (mg->has_pm)
        snprintf(pm, sizeof pm, "PM %.3g deg", mg->pm_deg);
    snprintf(buf, size, "%s%s%s", gm, gm[0] && pm[0] ? ", " : "", pm);
}

/* The magnitude pane's legend, right of the panes: each speed in its colour with its margins
 * (several responses); for one, only margins the axis cannot show (at w = 0 or inf). */
static void bode_legend(const trike_channel_info *ch, int nb, const trike_margins *mg, double xlo, double xhi)
{
    P->plvpor(0.80, 0.99, 0.56, 0.92);
    P->plwind(0.0, 1.0, 0.0, 1.0);
    P->plschr(0, 0.6);
    for (int r = 0; r < nb; r++) {
        char leg[160], m[128] = "";
        if (mg)
            margin_text(m, sizeof m, &mg[r]);
        if (nb == 1) {
            const int off = mg && mg->has_gm && (mg->w_pc == 0.0 || isinf(mg->w_pc));
            if (off) {
                snprintf(leg, sizeof leg, "GM %.3g dB at w = %s", mg->gm_db, mg->w_pc == 0.0 ? "0" : "inf");
                P->plcol0(1);
                P->plptex(0.02, 0.95, 1.0, 0.0, 0.0, leg);
                P->plptex(0.02, 0.88, 1.0, 0.0, 0.0, "(off the log axis)");
            }
            continue;
        }
        response_colour(r, nb);
        PLFLT lx[2] = {0.0, 0.08}, ly[2] = {0.95 - 0.12 * r, 0.95 - 0.12 * r};
        P->plwidth(2.0);
        P->plline(2, lx, ly);
        P->plwidth(1.0);
        snprintf(leg, sizeof leg, "u = %g m/s", ch[r].speed);
        P->plptex(0.11, 0.95 - 0.12 * r, 1.0, 0.0, 0.0, leg);
        if (m[0])
            P->plptex(0.11, 0.95 - 0.12 * r - 0.055, 1.0, 0.0, 0.0, m);
    }
    (void)xlo;
    (void)xhi;
    P->plschr(0, 0.9);
}

int trike_plot_bode_margins(const trike_bode *b, const trike_channel_info *ch, int nb, const trike_margins *mg,
                            const char *path, trike_diag *diag)
{
    if (nb < 1 || nb > 8)
        return fail(diag, path, TRIKE_EINVAL, "a Bode plot overlays 1 to 8 responses");
    size_t total = 0;
    for (int r = 0; r < nb; r++) {
        if (b[r].nw < 2)
            return fail(diag, path, TRIKE_EINVAL, "a Bode plot needs at least two frequencies");
        for (int k = 0; k < b[r].nw; k++)
            if (!(b[r].w[k] > 0.0))
                return fail(diag, path, TRIKE_EINVAL, "a Bode plot needs frequencies > 0 (log axis)");
        total += (size_t)b[r].nw;
    }
    PLFLT *x;
    int rc = plot_begin(path, 3 * total, &x, diag);
    if (rc != TRIKE_OK)
        return rc;
    PLFLT *ym = x + total, *yp = ym + total;
    for (size_t k0 = 0, r = 0; r < (size_t)nb; k0 += (size_t)b[r].nw, r++)
        for (int k = 0; k < b[r].nw; k++) {
            x[k0 + k] = log10(b[r].w[k] / TRIKE_TWO_PI);
            ym[k0 + k] = isfinite(b[r].mag_db[k]) ? b[r].mag_db[k] : NAN;
            yp[k0 + k] = b[r].phase_deg[k];
        }
    double xlo = x[0], xhi = x[0];
    for (size_t k = 1; k < total; k++) {
        xlo = fmin(xlo, x[k]);
        xhi = fmax(xhi, x[k]);
    }
    double lo, hi;
    char title[256];
    channel_title(title, sizeof title, ch, nb, "");
    P->pladv(0);
    for (int pane = 0; pane < 2; pane++) {
        PLFLT *y = pane ? yp : ym;
        P->plschr(0, 0.9);
        range(y, (int)total, &lo, &hi);
        if (pane == 0) {
            /* dB of |H| in the channel's units, where they are known */
            const char *iu = ch[0].input_unit, *ou = ch[0].output_unit;
            char ml[128] = "magnitude [dB]";
            if (iu && ou && (iu[0] || ou[0])) {
                const int pi = strchr(iu, ' ') || strchr(iu, '/'), po = strchr(ou, ' ') || strchr(ou, '/');
                snprintf(ml, sizeof ml, "magnitude [dB re 1 %s%s%s/%s%s%s]", po ? "(" : "", ou[0] ? ou : "1",
                         po ? ")" : "", pi ? "(" : "", iu[0] ? iu : "1", pi ? ")" : "");
            }
            axes(0.11, 0.78, 0.56, 0.92, xlo, xhi, lo, hi, "bclnst", "", ml, title);
        }
        else {
            axes_ytick = hi - lo <= 1440.0 ? 90.0 : 0.0; /* a tick every quarter turn */
            axes(0.11, 0.78, 0.10, 0.46, xlo, xhi, lo, hi, "bcnlst", "frequency [Hz]", "phase [deg]", "");
        }
        if (mg) { /* the references: 0 dB; -180 deg and its turns within the pane */
            P->plcol0(1);
            if (pane == 0 && lo < 0.0 && hi > 0.0) {
                PLFLT rx[2] = {xlo, xhi}, ry[2] = {0.0, 0.0};
                P->plline(2, rx, ry);
            }
            for (double ref = -180.0 + 360.0 * ceil((lo + 180.0) / 360.0); pane == 1 && ref < hi; ref += 360.0) {
                PLFLT rx[2] = {xlo, xhi}, ry[2] = {ref, ref};
                P->plline(2, rx, ry);
            }
        }
        /* one response: magnitude vermillion, phase bluish green, as before; several: a colour
         * each (Okabe & Ito) in both panes, named in the magnitude pane's legend */
        for (size_t k0 = 0, r = 0; r < (size_t)nb; k0 += (size_t)b[r].nw, r++) {
            if (nb == 1)
                P->plcol0(2 + pane);
            else
                response_colour((int)r, nb);
            P->plwidth(2.0);
            P->plline(b[r].nw, x + k0, y + k0);
            P->plwidth(1.0);
            if (mg)
                mark_margins(b, &mg[r], (int)r, nb, pane, xlo, xhi, lo, hi);
        }
        if (pane == 0)
            bode_legend(ch, nb, mg, xlo, xhi);
    }
    return plot_end(x, path, diag);
}

/* Arrowheads along a curve (x, y) in the direction of its points, at a quarter, half and
 * three quarters of its length within the window of radius R: which way w runs. */
static void nyquist_arrows(const PLFLT *x, const PLFLT *y, int n, double R)
{
    double len = 0.0;
    for (int k = 1; k < n; k++)
        if (isfinite(x[k]) && isfinite(x[k - 1]) && fabs(x[k]) <= R && fabs(y[k]) <= R)
            len += hypot(x[k] - x[k - 1], y[k] - y[k - 1]);
    if (!(len > 0.0))
        return;
    double at = 0.0;
    int next = 1;
    for (int k = 1; k < n && next < 4; k++) {
        if (!(isfinite(x[k]) && isfinite(x[k - 1]) && fabs(x[k]) <= R && fabs(y[k]) <= R))
            continue;
        const double d = hypot(x[k] - x[k - 1], y[k] - y[k - 1]);
        at += d;
        if (at < next * len / 4.0 || d == 0.0)
            continue;
        next++;
        const double ux = (x[k] - x[k - 1]) / d, uy = (y[k] - y[k - 1]) / d, a = 0.04 * R;
        PLFLT hx[3] = {x[k] - a * (ux - 0.5 * uy), x[k], x[k] - a * (ux + 0.5 * uy)};
        PLFLT hy[3] = {y[k] - a * (uy + 0.5 * ux), y[k], y[k] - a * (uy - 0.5 * ux)};
        P->plline(3, hx, hy);
    }
}

int trike_plot_nyquist(const trike_bode *b, const trike_channel_info *ch, int nb, const char *path,
                       trike_diag *diag)
{
    if (nb < 1 || nb > 7)
        return fail(diag, path, TRIKE_EINVAL, "a Nyquist plot overlays 1 to 7 loops");
    size_t total = 0;
    double rmax = 0.0;
    for (int r = 0; r < nb; r++) {
        if (b[r].nw < 2)
            return fail(diag, path, TRIKE_EINVAL, "a Nyquist plot needs at least two frequencies");
        total += (size_t)b[r].nw;
        for (int k = 0; k < b[r].nw; k++)
            if (isfinite(b[r].mag[k]))
                rmax = fmax(rmax, b[r].mag[k]);
    }
    /* the window: the whole curve, within 5 (an integrator's curve runs off to infinity); a
     * loop that stays small is drawn at its own size, with -1 off the window and said so (a
     * window of radius >= 1.2 made |L| <= 0.01 a dot: issue 25) */
    const double R = rmax > 0.0 ? fmin(1.1 * rmax, 5.0) : 1.2;
    const int minus_one_shown = R >= 1.05;
    PLFLT *x;
    int rc = plot_begin(path, 2 * total, &x, diag);
    if (rc != TRIKE_OK)
        return rc;
    PLFLT *y = x + total;
    char title[256];
    channel_title(title, sizeof title, ch, nb, "Nyquist: L = ");
    P->pladv(0);
    P->plschr(0, 0.9);
    /* square on the 960 x 720 page (0.6 of its width is 0.8 of its height): circles are round */
    axes(0.22, 0.82, 0.10, 0.90, -R, R, -R, R, "bcnst", "Re L", "Im L", title);
    PLFLT ax[2] = {-R, R}, ay[2] = {0.0, 0.0};
    P->plcol0(15);
    P->plline(2, ax, ay);
    P->plline(2, ay, ax);
    /* the unit circle, where the gain crossovers lie */
    PLFLT cx[121], cy[121];
    for (int k = 0; k <= 120; k++) {
        cx[k] = cos(2.0 * M_PI * k / 120.0);
        cy[k] = sin(2.0 * M_PI * k / 120.0);
    }
    if (minus_one_shown)
        P->plline(121, cx, cy);
    for (size_t k0 = 0, r = 0; r < (size_t)nb; k0 += (size_t)b[r].nw, r++) {
        const int n = b[r].nw;
        for (int part = 0; part < 2; part++) { /* w > 0, and its mirror w < 0 */
            for (int k = 0; k < n; k++) {
                const int ok = isfinite(creal(b[r].h[k])) && isfinite(cimag(b[r].h[k]));
                x[k0 + k] = ok ? creal(b[r].h[k]) : NAN;
                y[k0 + k] = ok ? (part ? -cimag(b[r].h[k]) : cimag(b[r].h[k])) : NAN;
            }
            P->plcol0(2 + (int)r % 7);
            P->plwidth(part ? 1.0 : 2.0);
            P->plline(n, x + k0, y + k0);
            if (part == 0)
                nyquist_arrows(x + k0, y + k0, n, R);
        }
        P->plwidth(1.0);
    }
    /* the critical point, or where it is */
    P->plcol0(1);
    if (minus_one_shown) {
        P->plwidth(2.0);
        mark(-1.0, 0.0, 0.025 * R, 0.025 * R);
        P->plwidth(1.0);
        P->plschr(0, 0.7);
        P->plptex(-1.0, -0.08 * R, 1.0, 0.0, 0.5, "-1");
    }
    /* the legend beside the square: the speeds, the arrows, and -1 when it is off the window */
    P->plvpor(0.84, 0.99, 0.50, 0.90);
    P->plwind(0.0, 1.0, 0.0, 1.0);
    P->plschr(0, 0.6);
    double yl = 0.96;
    for (int r = 0; nb > 1 && r < nb; r++, yl -= 0.07) {
        char leg[64];
        snprintf(leg, sizeof leg, "u = %g m/s", ch[r].speed);
        P->plcol0(2 + r % 7);
        PLFLT lx[2] = {0.0, 0.12}, ly[2] = {yl, yl};
        P->plwidth(2.0);
        P->plline(2, lx, ly);
        P->plwidth(1.0);
        P->plcol0(1);
        P->plptex(0.16, yl, 1.0, 0.0, 0.0, leg);
    }
    P->plcol0(1);
    P->plptex(0.0, yl, 1.0, 0.0, 0.0, "arrows: w rising");
    P->plptex(0.0, yl - 0.07, 1.0, 0.0, 0.0, "thin: w < 0");
    if (!minus_one_shown) {
        char m1[64];
        snprintf(m1, sizeof m1, "|L| <= %.3g:", rmax);
        P->plptex(0.0, yl - 0.16, 1.0, 0.0, 0.0, m1);
        P->plptex(0.0, yl - 0.23, 1.0, 0.0, 0.0, "-1 is off the window");
    }
    return plot_end(x, path, diag);
}

static void rect(double x0, double x1, double y0, double y1);

/* the bytes of the first `chars` characters of UTF-8 s (all of s if shorter) */
static size_t utf8_prefix(const char *s, size_t chars)
{
    size_t i = 0, c = 0;
    for (; s[i]; i++)
        if (((unsigned char)s[i] & 0xC0) != 0x80 && c++ == chars)
            break;
    return i;
}

/* s without a UTF-8 sequence cut short at its end (a title truncated by snprintf) */
static void utf8_trim(char *s)
{
    size_t n = strlen(s), k = n;
    while (k > 0 && ((unsigned char)s[k - 1] & 0xC0) == 0x80)
        k--;
    if (k > 0) {
        const unsigned char lead = (unsigned char)s[k - 1];
        const size_t need = lead >= 0xF0 ? 4 : lead >= 0xE0 ? 3 : lead >= 0xC0 ? 2 : 1;
        if (n - (k - 1) < need)
            s[k - 1] = '\0';
    }
}

/* a label in at most three lines of at most 22 characters, broken after a space or a '+'
   (a word longer than a line is cut); UTF-8 kept whole; the number of lines */
static int wrap_label(const char *s, char out[3][100])
{
    int nl = 0;
    while (*s && nl < 3) {
        size_t take = utf8_prefix(s, 22);
        if (s[take]) {
            size_t brk = take;
            while (brk > 0 && s[brk - 1] != ' ' && s[brk - 1] != '+')
                brk--;
            if (brk > utf8_prefix(s, 6))
                take = brk;
        }
        if (nl == 2 && s[take]) /* the last line: as much as fits */
            take = utf8_prefix(s, 31);
        snprintf(out[nl], 100, "%.*s", (int)take, s);
        for (size_t e = strlen(out[nl]); e > 0 && out[nl][e - 1] == ' '; e--)
            out[nl][e - 1] = '\0';
        nl++;
        s += take;
        while (*s == ' ')
            s++;
    }
    return nl ? nl : (snprintf(out[0], 100, "%s", ""), 1);
}

/* branch b's colour among nb shown, into colour 13: Okabe & Ito's seven for up to seven, else
   hues evenly spaced around the colour wheel at a fixed lightness */
static void branch_colour(int b, int nb)
{
    if (nb <= 7) {
        P->plscol0(13, palette[1 + b][0], palette[1 + b][1], palette[1 + b][2]);
    } else {
        const double h = 6.0 * b / nb, c = 0.75, x = c * (1.0 - fabs(fmod(h, 2.0) - 1.0)), m = 0.1;
        double r = 0, g = 0, bl = 0;
        switch ((int)h) {
        case 0: r = c; g = x; break;
        case 1: r = x; g = c; break;
        case 2: g = c; bl = x; break;
        case 3: g = x; bl = c; break;
        case 4: r = x; bl = c; break;
        default: r = c; bl = x; break;
        }
        P->plscol0(13, (int)lround(255 * (r + m)), (int)lround(255 * (g + m)), (int)lround(255 * (bl + m)));
    }
    P->plcol0(13);
}

/* the runs of branch b where it is oscillatory (the member with Im > 0), as frequency (Hz) or
   damping ratio against speed (what 0, 1), or where it is real or the member with Im > 0, as
   its real part (what 2: every mode's stability, real ones too), each run drawn as a line;
   us: the speeds, col: scratch for the branch (read from the sweep, which may be spooled) */
static int branch_runs(const trike_sweep *sw, int b, int what, const double *us, double complex *col, PLFLT *x,
                       PLFLT *y)
{
    int rc = trike_sweep_branch(sw, b, 0, sw->npts, col);
    if (rc != TRIKE_OK)
        return rc;
    int np2 = 0;
    for (int k = 0; what == 2 && k + 1 < sw->npts; k++) { /* each sign change: a line at its speed */
        const double a = creal(col[k]), b2 = creal(col[k + 1]);
        if (cimag(col[k]) >= 0.0 && cimag(col[k + 1]) >= 0.0 && (a > 0.0) != (b2 > 0.0) && a != b2) {
            PLFLT wx0, wx1, wy0, wy1;
            P->plgvpw(&wx0, &wx1, &wy0, &wy1);
            const double uc = us[k] + (us[k + 1] - us[k]) * a / (a - b2);
            PLFLT vx[2] = {uc, uc}, vy[2] = {wy0, wy1};
            P->pllsty(2);
            P->plline(2, vx, vy);
            P->pllsty(1);
        }
    }
    for (int k = 0; k <= sw->npts; k++) {
        const double complex l = k < sw->npts ? col[k] : 0.0;
        if (k < sw->npts && (cimag(l) > 0.0 || (what == 2 && cimag(l) == 0.0))) {
            const double m = cabs(l);
            x[np2] = us[k];
            y[np2++] = what == 2 ? creal(l) : what == 1 ? -creal(l) / m : m / TRIKE_TWO_PI;
            continue;
        }
        if (np2 > 1)
            P->plline(np2, x, y);
        np2 = 0;
    }
    return TRIKE_OK;
}

int trike_plot_sweep(const trike_sweep *sw, const char *path, trike_diag *diag)
{
    return trike_plot_sweep_named(sw, NULL, path, diag);
}

/* the sweep plot's legend: one entry per branch, in its colour, beside the panes; long
   labels wrapped */
static void legend(const trike_sweep *sw, const int *shown, int nshow)
{
    P->plvpor(0.77, 1.0, 0.55, 0.86);
    P->plwind(0.0, 1.0, 0.0, 1.0);
    enum { LEGEND_MAX = 40 };
    const int nleg = nshow > LEGEND_MAX ? LEGEND_MAX - 1 : nshow; /* the last line counts the rest */
    int lines = nshow > nleg;
    static char wrapped[LEGEND_MAX][3][100]; /* under plot_lock */
    int nlines[LEGEND_MAX] = {0};
    for (int q = 0; q < nleg; q++)
        lines += nlines[q] = wrap_label(sw->label[shown[q]], wrapped[q]);
    const double step = lines > 0 ? fmin(0.07, 1.0 / lines) : 0.07;
    P->plschr(0, lines > 14 ? 0.5 : 0.6);
    int at = 0;
    for (int q = 0; q < nleg; q++) {
        branch_colour(q, nshow);
        PLFLT lx[2] = {0.0, 0.09}, ly[2] = {1.0 - (at + 0.5) * step, 1.0 - (at + 0.5) * step};
        P->plwidth(2.0);
        P->plline(2, lx, ly);
        P->plwidth(1.0);
        for (int r = 0; r < nlines[q]; r++, at++)
            P->plptex(0.12, 1.0 - (at + 0.5) * step, 1.0, 0.0, 0.0, wrapped[q][r]);
    }
    if (nshow > nleg) {
        char more[64];
        snprintf(more, sizeof more, "and %d more branches", nshow - nleg);
        P->plcol0(1);
        P->plptex(0.12, 1.0 - (at + 0.5) * step, 1.0, 0.0, 0.0, more);
    }
}

/* the root locus's colour bar of speed */
static void speed_bar(double umin, double umax)
{
    P->plvpor(0.455, 0.47, 0.08, 0.40);
    P->plwind(0.0, 1.0, umin, umax);
    for (int k = 0; k < 64; k++) {
        const double t = (k + 0.5) / 64.0;
        P->plscol0(14, (int)(255 * t), 60, (int)(255 * (1.0 - t)));
        P->plcol0(14);
        rect(0.0, 1.0, umin + (umax - umin) * k / 64.0, umin + (umax - umin) * (k + 1) / 64.0);
    }
    P->plcol0(1);
    P->plbox("bc", 0.0, 0, "bcmstv", 0.0, 0);
    P->plschr(0, 0.65);
    P->plmtex("t", 1.6, 0.5, 0.5, "u [m/s]");
}

int trike_plot_sweep_named(const trike_sweep *sw, const char *model_name, const char *path, trike_diag *diag)
{
    if (sw->npts < 2)
        return fail(diag, path, TRIKE_EINVAL, "a sweep plot needs at least two speeds");
    const int n = sw->n, np = sw->npts;
    /* the speeds, a branch and a point at a time: the sweep may be spooled */
    double *us = malloc((size_t)np * sizeof *us);
    double complex *col = malloc((size_t)np * sizeof *col), *pt = malloc((size_t)n * sizeof *pt);
    int *shown = malloc((size_t)n * sizeof *shown), nshow = 0; /* the oscillatory branches, in drawing order */
    int rd = us && col && pt && shown ? trike_sweep_points(sw, 0, np, us, NULL) : TRIKE_ENOMEM;
    double umin = rd == TRIKE_OK ? us[0] : 0.0, umax = rd == TRIKE_OK ? us[np - 1] : 1.0, fmax_ = 0.0, zmin = 0.0,
           zmax = 0.0;
    double rmin = 0.0, rmax = 0.0, imax = 0.0, rall = 0.0, remax = 0.0;
    /* pass 1: the largest real part of any mode (the real-part pane's top) */
    for (int b = 0; rd == TRIKE_OK && b < n; b++) {
        rd = trike_sweep_branch(sw, b, 0, np, col);
        for (int k = 0; rd == TRIKE_OK && k < np; k++)
            remax = fmax(remax, creal(col[k]));
    }
    /* the real-part pane reaches down to a few times the largest growth rate, at least 5 1/s:
       the modes that can cross zero in the range; faster ones lie below it, said so */
    const double relo = -fmax(5.0, 4.0 * remax);
    char *real_shown = calloc((size_t)n, 1);
    if (rd == TRIKE_OK && !real_shown)
        rd = TRIKE_ENOMEM;
    for (int b = 0; rd == TRIKE_OK && b < n; b++) {
        int osc = 0, real = 0;
        rd = trike_sweep_branch(sw, b, 0, np, col);
        for (int k = 0; rd == TRIKE_OK && k < np; k++) {
            const double complex l = col[k];
            rall = fmin(rall, creal(l));
            real |= cimag(l) == 0.0 && creal(l) >= relo;
            if (!(cimag(l) > 0.0))
                continue;
            osc = 1;
            const double m = cabs(l), z = -creal(l) / m;
            fmax_ = fmax(fmax_, m / TRIKE_TWO_PI);
            zmin = fmin(zmin, z);
            zmax = fmax(zmax, z);
            rmin = fmin(rmin, creal(l));
            rmax = fmax(rmax, creal(l));
            imax = fmax(imax, cimag(l));
        }
        if (osc || real)
            shown[nshow++] = b;
        real_shown[b] = (char)(osc ? 1 : real ? 2 : 0); /* 2: real only: drawn in the real-part pane */
    }
    PLFLT *x = NULL;
    int rc = rd == TRIKE_OK ? plot_begin(path, 2 * (size_t)np, &x, diag) : TRIKE_OK;
    if (rd != TRIKE_OK || rc != TRIKE_OK) {
        free(us);
        free(col);
        free(pt);
        free(shown);
        free(real_shown);
        return rd == TRIKE_ENOMEM ? fail(diag, path, TRIKE_ENOMEM, "out of memory")
               : rd != TRIKE_OK   ? fail(diag, path, rd, "cannot read the sweep's points (its temporary file)")
                                  : rc;
    }
    PLFLT *y = x + np;
    if (nshow == 0) { /* no oscillatory mode: the panes still show their axes */
        fmax_ = 1.0;
        imax = 1.0;
        rmin = rall < 0.0 ? rall : -1.0;
    }
    P->pladv(0);
    P->plschr(0, 0.75);
    /* natural frequency of the oscillatory modes against speed */
    if (model_name && model_name[0]) { /* the model's name over both panes */
        char t1[200];
        snprintf(t1, sizeof t1, "%s", model_name);
        utf8_trim(t1);
        P->plvpor(0.09, 0.75, 0.55, 0.86);
        P->plmtex("t", 3.4, 0.5, 0.5, t1);
    }
    axes(0.09, 0.38, 0.55, 0.86, umin, umax, 0.0, fmax_ * 1.05 + 1e-9, "bcnst", "speed [m/s]",
         "natural frequency [Hz]", "oscillatory modes against speed");
    for (int q = 0; q < nshow; q++) {
        branch_colour(q, nshow);
        if (rd == TRIKE_OK && real_shown[shown[q]] == 1)
            rd = branch_runs(sw, shown[q], 0, us, col, x, y);
    }
    /* their damping ratio */
    axes(0.46, 0.75, 0.55, 0.86, umin, umax, fmax(zmin, -1.0) - 0.05, fmin(zmax, 1.0) + 0.05, "bcnst",
         "speed [m/s]", "damping ratio [-]", "damping (zeta < 0: unstable)");
    PLFLT zx[2] = {umin, umax}, zy[2] = {0.0, 0.0};
    P->plwidth(2.0);
    P->plline(2, zx, zy);
    P->plwidth(1.0);
    for (int q = 0; q < nshow; q++) {
        branch_colour(q, nshow);
        if (rd == TRIKE_OK && real_shown[shown[q]] == 1)
            rd = branch_runs(sw, shown[q], 1, us, col, x, y);
    }
    legend(sw, shown, nshow);
    P->plschr(0, 0.75);
    /* every mode's real part against speed, real modes too: the bicycle's capsize, a real mode
       unstable above 6.02 m/s, was in no pane, and the picture read "stable above 4.29 m/s"
       (issue 25) */
    int below = 0;
    for (int b = 0; b < n; b++)
        below += !real_shown[b];
    char ret[160];
    if (below)
        snprintf(ret, sizeof ret, "real parts, sign changes dashed (%d faster below)", below);
    else
        snprintf(ret, sizeof ret, "real parts (> 0: unstable), sign changes dashed");
    const double rehi = remax > 0.0 ? 1.15 * remax : 0.1 * -relo;
    axes(0.58, 0.97, 0.08, 0.40, umin, umax, relo, rehi, "bcnst", "speed [m/s]", "real part [1/s]", ret);
    P->plwidth(2.0);
    P->plline(2, zx, zy);
    P->plwidth(1.0);
    for (int q = 0; q < nshow; q++) {
        branch_colour(q, nshow);
        if (rd == TRIKE_OK)
            rd = branch_runs(sw, shown[q], 2, us, col, x, y);
    }
    P->plschr(0, 0.75);
    /* root locus over speed, over the oscillatory modes' range (faster real poles lie beyond
       its left edge and are said so); at most 64 speeds marked */
    double pad = 0.05 * (rmax - rmin + 1e-9);
    const double x0 = rmin - pad, x1 = rmax + pad, y1 = imax * 1.05 + 1e-9;
    int beyond = 0;
    if (rd == TRIKE_OK)
        rd = trike_sweep_points(sw, np - 1, 1, NULL, pt);
    for (int b = 0; rd == TRIKE_OK && b < n; b++)
        beyond += creal(pt[b]) < x0 && cimag(pt[b]) == 0.0;
    char rt[160];
    if (beyond)
        snprintf(rt, sizeof rt, "root locus (%d faster real pole%s left)", beyond, beyond > 1 ? "s" : "");
    else
        snprintf(rt, sizeof rt, "root locus over speed");
    axes(0.09, 0.44, 0.08, 0.40, x0, x1, 0.0, y1, "bcnst", "real part [1/s]", "imaginary part [rad/s]", rt);
    PLFLT ry[2] = {0.0, y1}, rx[2] = {0.0, 0.0};
    P->plline(2, rx, ry);
    const int every = np > 64 ? (np + 63) / 64 : 1;
    for (int k = 0; rd == TRIKE_OK && k < np; k += every) {
        const double t = (us[k] - umin) / (umax - umin);
        P->plscol0(14, (int)(255 * t), 60, (int)(255 * (1.0 - t)));
        P->plcol0(14);
        rd = trike_sweep_points(sw, k, 1, NULL, pt);
        for (int b = 0; rd == TRIKE_OK && b < n; b++) {
            const double complex l = pt[b];
            if (cimag(l) < 0 || creal(l) < x0)
                continue;
            mark(creal(l), cimag(l), 0.004 * (x1 - x0), 0.006 * y1);
        }
    }
    speed_bar(umin, umax);
    free(us);
    free(col);
    free(pt);
    free(shown);
    free(real_shown);
    if (rd != TRIKE_OK) { /* a plot missing points is not written: the old file stays */
        free(x);
        plot_abandon();
        return fail(diag, path, rd, "cannot read the sweep's points (its temporary file): the old file is kept");
    }
    return plot_end(x, path, diag);
}

/* a circle of radius rr about (cx, cy) in world units, as a polyline of 96 segments */
static void circle(double cx, double cy, double rx, double ry)
{
    PLFLT x[97], y[97];
    for (int k = 0; k <= 96; k++) {
        x[k] = cx + rx * cos(2.0 * M_PI * k / 96.0);
        y[k] = cy + ry * sin(2.0 * M_PI * k / 96.0);
    }
    P->plline(97, x, y);
}

int trike_plot_pzmap(const trike_tf *tf, const trike_channel_info *ch, const char *path, trike_diag *diag)
{
    if (!tf || tf->npoles + tf->nzeros < 1)
        return fail(diag, path, TRIKE_EINVAL, "a pole-zero map needs a pole or a zero");
    double rmin = 0.0, rmax = 0.0, imax = 0.0;
    for (int i = 0; i < tf->npoles + tf->nzeros; i++) {
        const double complex l = i < tf->npoles ? tf->poles[i] : tf->zeros[i - tf->npoles];
        if (!isfinite(creal(l)) || !isfinite(cimag(l)))
            continue;
        rmin = fmin(rmin, creal(l));
        rmax = fmax(rmax, creal(l));
        imax = fmax(imax, fabs(cimag(l)));
    }
    if (imax == 0.0)
        imax = fmax(1.0, 0.3 * (rmax - rmin));
    /* poles on the imaginary axis (an undamped oscillator) left a real axis of +-1e-9 with
       every zeta ray and label on its edge: the real axis at least 0.4 of the imaginary */
    const double pr = fmax(0.06 * (rmax - rmin), 0.2 * imax) + 1e-9;
    rmin -= pr;
    rmax += pr;
    imax *= 1.1;
    PLFLT *x;
    int rc = plot_begin(path, 2, &x, diag);
    if (rc != TRIKE_OK)
        return rc;
    char title[256];
    channel_title(title, sizeof title, ch, 1, "poles (x) and zeros (o): ");
    P->pladv(0);
    P->plschr(0, 0.9);
    axes(0.11, 0.95, 0.12, 0.90, rmin, rmax, -imax, imax, "bcnst", "real part [1/s]", "imaginary part [rad/s]", title);
    /* sgrid: rays of constant zeta in the left half-plane, circles of constant wn */
    const double reach = hypot(fmax(-rmin, rmax), imax);
    P->plcol0(15);
    P->plschr(0, 0.55);
    for (int z = 1; z <= 9; z++) {
        const double zeta = z / 10.0, c = -zeta, sn = sqrt(1.0 - zeta * zeta);
        PLFLT lx[2] = {0.0, c * reach}, ly[2] = {0.0, sn * reach}, ly2[2] = {0.0, -sn * reach};
        P->plline(2, lx, ly);
        P->plline(2, lx, ly2);
        /* the label where the upper ray leaves the window (top edge or left edge) */
        const double tt = fmin(0.93 * imax / sn, 0.93 * -rmin / zeta);
        if (z % 2 == 1 && tt > 0.0 && c * tt >= rmin && sn * tt <= imax) {
            char lab[16];
            snprintf(lab, sizeof lab, "%.1f", zeta);
            P->plcol0(1);
            P->plptex(c * tt, sn * tt, 1.0, 0.0, 0.5, lab);
            P->plcol0(15);
        }
    }
    const double step10 = pow(10.0, floor(log10(reach / 2.0)));
    static const double mult[3] = {1.0, 2.0, 5.0};
    for (int dec = -1; dec <= 1; dec++)
        for (int m = 0; m < 3; m++) {
            const double wn = step10 * pow(10.0, dec) * mult[m];
            if (wn > reach || wn < reach / 12.0)
                continue;
            circle(0.0, 0.0, wn, wn);
            if (-wn >= rmin) { /* the label where the circle meets the negative real axis */
                char lab[24];
                snprintf(lab, sizeof lab, "%g", wn);
                P->plcol0(1);
                P->plptex(-wn, 0.02 * imax, 1.0, 0.0, 1.1, lab);
                P->plcol0(15);
            }
        }
    P->plcol0(1);
    PLFLT ax[2] = {0.0, 0.0}, ay[2] = {-imax, imax}, rx[2] = {rmin, rmax}, ry[2] = {0.0, 0.0};
    P->plline(2, ax, ay);
    P->plline(2, rx, ry);
    const double hx = 0.009 * (rmax - rmin), hy = 0.012 * 2.0 * imax;
    P->plwidth(2.0);
    P->plcol0(7); /* vermillion: the poles */
    for (int i = 0; i < tf->npoles; i++)
        if (isfinite(creal(tf->poles[i])) && isfinite(cimag(tf->poles[i])))
            mark(creal(tf->poles[i]), cimag(tf->poles[i]), hx, hy);
    P->plcol0(2); /* blue: the zeros */
    for (int i = 0; i < tf->nzeros; i++)
        if (isfinite(creal(tf->zeros[i])) && isfinite(cimag(tf->zeros[i])))
            circle(creal(tf->zeros[i]), cimag(tf->zeros[i]), hx, hy);
    P->plwidth(1.0);
    P->plschr(0, 0.6);
    P->plcol0(1);
    P->plmtex("t", 0.5, 1.0, 1.0, "grey: constant zeta (rays) and w_n [rad/s] (circles)");
    return plot_end(x, path, diag);
}

int trike_plot_pz(const double complex *eig, int n, const double *speeds, int ns, const char *title,
                  const char *path, trike_diag *diag)
{
    if (ns < 1 || n < 1)
        return fail(diag, path, TRIKE_EINVAL, "a pole map needs a speed and an eigenvalue");
    double rmin = 0.0, rmax = 0.0, imin = 0.0, imax = 0.0, umin = speeds[0], umax = speeds[0];
    for (int r = 0; r < ns; r++) {
        umin = fmin(umin, speeds[r]);
        umax = fmax(umax, speeds[r]);
        for (int k = 0; k < n; k++) {
            const double complex l = eig[(size_t)r * n + k];
            if (!isfinite(creal(l)) || !isfinite(cimag(l)))
                continue;
            rmin = fmin(rmin, creal(l));
            rmax = fmax(rmax, creal(l));
            imin = fmin(imin, -fabs(cimag(l)));
            imax = fmax(imax, fabs(cimag(l)));
        }
    }
    const double pr = 0.05 * (rmax - rmin) + 1e-9, pi = 0.05 * (imax - imin) + 1e-9;
    rmin -= pr;
    rmax += pr;
    imin -= pi;
    imax += pi;
    PLFLT *x;
    int rc = plot_begin(path, 2, &x, diag);
    if (rc != TRIKE_OK)
        return rc;
    P->pladv(0);
    P->plschr(0, 0.9);
    axes(0.11, 0.95, 0.12, 0.90, rmin, rmax, imin, imax, "bcnst", "real part [1/s]", "imaginary part [rad/s]",
         title);
    /* the imaginary axis: the stability boundary */
    PLFLT ax[2] = {0.0, 0.0}, ay[2] = {imin, imax};
    P->plcol0(1);
    P->plline(2, ax, ay);
    const double hx = 0.006 * (rmax - rmin), hy = 0.008 * (imax - imin);
    for (int r = 0; r < ns; r++) {
        /* a speed's colour: Okabe & Ito's for up to 7 speeds (legend), else blue to red */
        if (ns <= 7) {
            P->plcol0(2 + r);
        } else {
            const double t = umax > umin ? (speeds[r] - umin) / (umax - umin) : 0.0;
            P->plscol0(14, (int)(255 * t), 60, (int)(255 * (1.0 - t)));
            P->plcol0(14);
        }
        P->plwidth(1.5);
        for (int k = 0; k < n; k++) {
            const double complex l = eig[(size_t)r * n + k];
            if (!isfinite(creal(l)) || !isfinite(cimag(l)))
                continue;
            mark(creal(l), cimag(l), hx, hy);
            if (cimag(l) != 0.0) /* its conjugate (a pair listed once is drawn whole) */
                mark(creal(l), -cimag(l), hx, hy);
        }
        P->plwidth(1.0);
        char leg[64];
        if (ns <= 7)
            snprintf(leg, sizeof leg, "u = %g m/s", speeds[r]);
        else if (r == 0 || r == ns - 1)
            snprintf(leg, sizeof leg, "%s: u = %g m/s", r ? "red" : "blue", speeds[r]);
        else
            continue;
        P->plschr(0, 0.7);
        const int row = ns <= 7 ? r : r ? 1 : 0;
        P->plptex(rmin + 0.02 * (rmax - rmin), imax - (0.05 + 0.05 * row) * (imax - imin), 1.0, 0.0, 0.0, leg);
        P->plschr(0, 0.9);
    }
    return plot_end(x, path, diag);
}

/* Every output asked for, in a grid of panes: one column up to 6, then as many columns of
 * up to 6 rows as it takes, at most TRIKE_PLOT_TIME_MAX (15 outputs were drawn as 6 panes
 * without a word, and their y labels ran into each other: issue 25). Each pane is named by a
 * title over it, level, in its curve's colour; only the bottom row carries the time axis. */
int trike_plot_time(const double *t, int nt, const double *y, int p, const int *sel, int nsel,
                    const trike_names *names, const char *title, const char *path, trike_diag *diag)
{
    if (nt < 2 || nsel < 1)
        return fail(diag, path, TRIKE_EINVAL, "a time plot needs two samples and an output");
    if (nsel > TRIKE_PLOT_TIME_MAX) {
        char msg[128];
        snprintf(msg, sizeof msg, "a time plot draws at most %d outputs, %d asked for: choose them with --output",
                 TRIKE_PLOT_TIME_MAX, nsel);
        return fail(diag, path, TRIKE_EINVAL, msg);
    }
    PLFLT *x;
    int rc = plot_begin(path, 2 * (size_t)nt, &x, diag);
    if (rc != TRIKE_OK)
        return rc;
    PLFLT *v = x + nt;
    for (int k = 0; k < nt; k++)
        x[k] = t[k];
    const int ncol = (nsel + 5) / 6, nrow = (nsel + ncol - 1) / ncol;
    P->pladv(0);
    if (title && title[0]) { /* the plot's title over every pane */
        char t1[256];
        snprintf(t1, sizeof t1, "%s", title);
        utf8_trim(t1);
        P->plschr(0, 0.8);
        P->plvpor(0.05, 0.95, 0.92, 0.97);
        P->plwind(0.0, 1.0, 0.0, 1.0);
        P->plcol0(1);
        P->plptex(0.5, 0.5, 1.0, 0.0, 0.5, t1);
    }
    const double top = 0.87, bottom = 0.08, gap = nrow > 3 ? 0.055 : 0.07, hgt = (top - bottom - gap * (nrow - 1)) / nrow;
    const double left = 0.08, right = 0.97, cgap = 0.07, wid = (right - left - cgap * (ncol - 1)) / ncol;
    for (int q = 0; q < nsel; q++) {
        const int row = q % nrow, col = q / nrow, last = row == nrow - 1 || q == nsel - 1;
        for (int k = 0; k < nt; k++)
            v[k] = y[(size_t)k * p + sel[q]];
        double lo, hi;
        range(v, nt, &lo, &hi);
        const double y1 = top - row * (hgt + gap), x0 = left + col * (wid + cgap);
        P->plschr(0, nrow > 3 || ncol > 1 ? 0.55 : 0.75);
        axes(x0, x0 + wid, y1 - hgt, y1, t[0], t[nt - 1], lo, hi, last ? "bcnst" : "bcst", last ? "time [s]" : "", "",
             "");
        branch_colour(q, nsel);
        char nm[256];
        snprintf(nm, sizeof nm, "%s", names->name[sel[q]]);
        utf8_trim(nm);
        P->plmtex("t", 1.0, 0.0, 0.0, nm);
        P->plwidth(2.0);
        P->plline(nt, x, v);
        P->plwidth(1.0);
    }
    return plot_end(x, path, diag);
}

/* a colour on a perceptual ramp (viridis' anchors, van der Walt and Smith 2015) at t in [0, 1],
   into colour 14 */
static void ramp(double t)
{
    static const int a[5][3] = {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
    t = fmin(fmax(t, 0.0), 1.0) * 4.0;
    const int k = t >= 4.0 ? 3 : (int)t;
    const double f = t - k;
    P->plscol0(14, (int)lround(a[k][0] + f * (a[k + 1][0] - a[k][0])), (int)lround(a[k][1] + f * (a[k + 1][1] - a[k][1])),
               (int)lround(a[k][2] + f * (a[k + 1][2] - a[k][2])));
    P->plcol0(14);
}

static void rect(double x0, double x1, double y0, double y1)
{
    PLFLT x[4] = {x0, x1, x1, x0}, y[4] = {y0, y0, y1, y1};
    P->plfill(4, x, y);
}

/* one parameter: critical speeds against it, over the shaded region where a mode is unstable */
/* "steering.trail [m]": a key with its unit where it has one */
static void key_label(char *buf, size_t size, const char *key, const char *unit)
{
    snprintf(buf, size, "%s%s%s%s", key, unit && unit[0] ? " [" : "", unit && unit[0] ? unit : "",
             unit && unit[0] ? "]" : "");
}

/* One parameter: the critical speeds against it over the region where a mode is unstable,
 * shaded, drawn once (the axes were drawn twice, under and over the shading); the x range a
 * little wider than the values so the end markers are whole; the legend beside the frame,
 * not across it (issue 25). */
static void vary_1d(const trike_vary *v)
{
    const trike_vary_axis *ax = &v->axis[0];
    double x0 = fmin(ax->a, ax->b), x1 = fmax(ax->a, ax->b);
    if (x1 == x0) {
        x0 -= 0.5 * (fabs(x0) + 1.0);
        x1 += 0.5 * (fabs(x1) + 1.0);
    }
    const double xpad = 0.03 * (x1 - x0);
    x0 -= xpad;
    x1 += xpad;
    const double u0 = v->umin, u1 = v->umax > v->umin ? v->umax : v->umin + 1.0;
    char xl[200], title[400];
    key_label(xl, sizeof xl, ax->key, v->unit[0]);
    snprintf(title, sizeof title, "%s%scritical speeds against %s", v->model_name, v->model_name[0] ? ": " : "",
             ax->key);
    /* the unstable region first: each point's speeds with a mode unstable, over a cell
       half-way to its neighbours; the grid and frame over it */
    P->plvpor(0.10, 0.78, 0.12, 0.84);
    P->plwind(x0, x1, u0, u1);
    P->plscol0(13, 250, 215, 200);
    P->plcol0(13);
    for (int i = 0; i < v->npts; i++) {
        const trike_vary_point *pt = &v->pt[i];
        const double xa = v->npts == 1 ? x0 : i > 0 ? 0.5 * (v->pt[i - 1].value[0] + pt->value[0]) : pt->value[0] - xpad;
        const double xb = v->npts == 1 ? x1 : i + 1 < v->npts ? 0.5 * (pt->value[0] + v->pt[i + 1].value[0]) : pt->value[0] + xpad;
        for (int q = 0; q < pt->nunstable; q++)
            if (xb != xa && pt->unstable[q][1] > pt->unstable[q][0])
                rect(fmin(xa, xb), fmax(xa, xb), pt->unstable[q][0], pt->unstable[q][1]);
    }
    axes(0.10, 0.78, 0.12, 0.84, x0, x1, u0, u1, "bcnst", xl, "speed [m/s]", title);
    const double hx = 0.006 * (x1 - x0), hy = 0.008 * (u1 - u0);
    P->plwidth(1.5);
    for (int i = 0; i < v->npts; i++)
        for (int c = 0; c < v->pt[i].ncrit; c++) {
            const trike_critical *cr = &v->pt[i].crit[c];
            P->plcol0(cr->kind == TRIKE_CRIT_DESTABILISING ? 3 : cr->kind == TRIKE_CRIT_STABILISING ? 2 : 15);
            mark(v->pt[i].value[0], cr->speed, hx, hy);
        }
    P->plwidth(1.0);
    /* the legend, right of the frame */
    P->plvpor(0.80, 0.99, 0.60, 0.84);
    P->plwind(0.0, 1.0, 0.0, 1.0);
    P->plschr(0, 0.6);
    static const char *const what[4] = {"turns unstable", "turns stable", "real <-> complex", "unstable"};
    static const int colour[4] = {3, 2, 15, 13};
    for (int k = 0; k < 4; k++) {
        const double yk = 0.92 - 0.2 * k;
        P->plcol0(colour[k]);
        if (k < 3) {
            P->plwidth(1.5);
            mark(0.05, yk, 0.03, 0.03);
            P->plwidth(1.0);
        } else {
            rect(0.01, 0.09, yk - 0.04, yk + 0.04);
        }
        P->plcol0(1);
        P->plptex(0.13, yk, 1.0, 0.0, 0.0, what[k]);
    }
}

/* two parameters: each grid cell coloured by its onset speed, and a colour bar */
static void vary_2d(const trike_vary *v)
{
    const trike_vary_axis *ax = &v->axis[0], *ay = &v->axis[1];
    /* a cell per grid point; an axis of one value (or of equal ends) gets a cell of 10 % */
    const double dx = ax->n > 1 && ax->b != ax->a ? fabs(ax->b - ax->a) / (ax->n - 1) : fabs(ax->a) * 0.1 + 1.0;
    const double dy = ay->n > 1 && ay->b != ay->a ? fabs(ay->b - ay->a) / (ay->n - 1) : fabs(ay->a) * 0.1 + 1.0;
    const double x0 = fmin(ax->a, ax->b) - 0.5 * dx, x1 = fmax(ax->a, ax->b) + 0.5 * dx;
    const double y0 = fmin(ay->a, ay->b) - 0.5 * dy, y1 = fmax(ay->a, ay->b) + 0.5 * dy;
    const double u0 = v->umin, u1 = v->umax > v->umin ? v->umax : v->umin + 1.0;
    char title[260], xl[200], yl[200];
    snprintf(title, sizeof title, "%s%sthe lowest speed with a mode unstable (white: stable to %g m/s)", v->model_name,
             v->model_name[0] ? ": " : "", v->umax);
    key_label(xl, sizeof xl, ax->key, v->unit[0]);
    key_label(yl, sizeof yl, ay->key, v->unit[1]);
    P->plvpor(0.10, 0.80, 0.12, 0.88);
    P->plwind(x0, x1, y0, y1);
    for (int i = 0; i < v->npts; i++) {
        const double on = v->pt[i].onset;
        if (isnan(on))
            continue;
        ramp((on - u0) / (u1 - u0));
        rect(v->pt[i].value[0] - 0.5 * dx, v->pt[i].value[0] + 0.5 * dx, v->pt[i].value[1] - 0.5 * dy,
             v->pt[i].value[1] + 0.5 * dy);
    }
    axes(0.10, 0.80, 0.12, 0.88, x0, x1, y0, y1, "bcnst", xl, yl, title);
    /* the colour bar: the onset speed from u0 (bottom) to u1, named beside it */
    P->plvpor(0.85, 0.88, 0.12, 0.88);
    P->plwind(0.0, 1.0, u0, u1);
    for (int k = 0; k < 64; k++) {
        ramp((k + 0.5) / 64.0);
        rect(0.0, 1.0, u0 + (u1 - u0) * k / 64.0, u0 + (u1 - u0) * (k + 1) / 64.0);
    }
    P->plcol0(1);
    P->plbox("bc", 0.0, 0, "bcmstv", 0.0, 0);
    P->plschr(0, 0.7);
    P->plmtex("r", 5.0, 0.5, 0.5, "lowest unstable speed [m/s]");
}

int trike_plot_vary(const trike_vary *v, const char *path, trike_diag *diag)
{
    if (v->naxes < 1 || v->naxes > 2 || v->npts < 1)
        return fail(diag, path, TRIKE_EINVAL, "a map needs one or two parameters and a point");
    PLFLT *x;
    int rc = plot_begin(path, 2, &x, diag);
    if (rc != TRIKE_OK)
        return rc;
    P->pladv(0);
    P->plschr(0, 0.85);
    if (v->naxes == 1)
        vary_1d(v);
    else
        vary_2d(v);
    return plot_end(x, path, diag);
}

/* A stability boundary (trike/design.h): one parameter, the (p, u) plane with the unstable
 * region shaded from shade (nx x ny points, trike_boundary_shade), each curve in its colour,
 * folds and meetings circled and crossings marked; two parameters, the (p1, p2) plane with the
 * cells unstable somewhere in the speed window shaded and the boundary over them. The legend
 * names every curve beside the frame. */
int trike_plot_boundary(const trike_boundary *b, const unsigned char *shade, int nx, int ny, const char *path,
                        trike_diag *diag)
{
    if (b->nparams < 1 || b->nparams > 2 || (shade && (nx < 2 || ny < 2)))
        return fail(diag, path, TRIKE_EINVAL, "a boundary needs one or two parameters");
    int maxn = 2;
    for (int c = 0; c < b->ncurves; c++)
        maxn = b->curve[c].npts > maxn ? b->curve[c].npts : maxn;
    PLFLT *x;
    int rc = plot_begin(path, 2 * (size_t)maxn, &x, diag);
    if (rc != TRIKE_OK)
        return rc;
    PLFLT *y = x + maxn;
    P->pladv(0);
    P->plschr(0, 0.85);
    const int two = b->nparams == 2;
    const double x0 = b->param[0].lo, x1 = b->param[0].hi;
    const double y0 = two ? b->param[1].lo : b->umin, y1 = two ? b->param[1].hi : b->umax;
    char xl[200], yl[200], title[400];
    key_label(xl, sizeof xl, b->param[0].key, b->unit[0]);
    if (two)
        key_label(yl, sizeof yl, b->param[1].key, b->unit[1]);
    else
        snprintf(yl, sizeof yl, "%s", "speed [m/s]");
    if (two)
        snprintf(title, sizeof title, "%s%sstable over %g..%g m/s: its boundary", b->model_name,
                 b->model_name[0] ? ": " : "", b->umin, b->umax);
    else
        snprintf(title, sizeof title, "%s%scritical speeds against %s", b->model_name, b->model_name[0] ? ": " : "",
                 b->param[0].key);
    P->plvpor(0.10, 0.74, 0.12, 0.84);
    P->plwind(x0, x1, y0, y1);
    P->plscol0(12, 250, 215, 200);
    P->plcol0(12);
    const double dx = shade ? (x1 - x0) / (nx - 1) : 0, dy = shade ? (y1 - y0) / (ny - 1) : 0;
    for (int j = 0; shade && j < ny; j++)
        for (int i = 0; i < nx; i++)
            if (shade[(size_t)j * nx + i])
                rect(fmax(x0, x0 + (i - 0.5) * dx), fmin(x1, x0 + (i + 0.5) * dx), fmax(y0, y0 + (j - 0.5) * dy),
                     fmin(y1, y0 + (j + 0.5) * dy));
    axes(0.10, 0.74, 0.12, 0.84, x0, x1, y0, y1, "bcnst", xl, yl, title);
    P->plwidth(2.0);
    for (int c = 0; c < b->ncurves; c++) {
        for (int i = 0; i < b->curve[c].npts; i++) {
            x[i] = b->curve[c].pt[i][0];
            y[i] = b->curve[c].pt[i][1];
        }
        branch_colour(c, b->ncurves);
        P->plline(b->curve[c].npts, x, y);
    }
    P->plwidth(1.5);
    P->plcol0(1);
    const double rx = 0.012 * (x1 - x0), ry = 0.016 * (y1 - y0);
    for (int f = 0; f < b->nfolds; f++)
        circle(b->fold[f].p, b->fold[f].u, rx, ry);
    for (int k = 0; k < b->ncross; k++)
        mark(b->cross[k].p, b->cross[k].u, 0.6 * rx, 0.6 * ry);
    P->plwidth(1.0);
    /* the legend, right of the frame: the curves, then the marks and the shading */
    P->plvpor(0.76, 0.99, 0.12, 0.84);
    P->plwind(0.0, 1.0, 0.0, 1.0);
    P->plschr(0, 0.55);
    const int shown = b->ncurves < 16 ? b->ncurves : 16;
    const double step = 1.0 / (shown + 5);
    for (int c = 0; c < shown; c++) {
        const double yk = 1.0 - step * (c + 0.5);
        char name[80];
        snprintf(name, sizeof name, "%d %s", c + 1, b->curve[c].mode);
        utf8_trim(name);
        branch_colour(c, b->ncurves);
        PLFLT lx[2] = {0.01, 0.09}, ly[2] = {yk, yk};
        P->plwidth(2.0);
        P->plline(2, lx, ly);
        P->plwidth(1.0);
        P->plcol0(1);
        P->plptex(0.12, yk, 1.0, 0.0, 0.0, name);
    }
    static const char *const what[3] = {"fold or meeting", "crossing", "unstable"};
    for (int k = 0; k < 3; k++) {
        const double yk = 1.0 - step * (shown + 0.5 + k);
        P->plcol0(k == 2 ? 12 : 1);
        /* the legend's viewport is 0.23 of the page wide and 0.72 high, the page 4:3: a round
           mark is 0.23 / (0.72 * 0.75) as high as wide in these units */
        if (k == 0)
            circle(0.05, yk, 0.03, 0.03 * 0.23 / 0.54);
        else if (k == 1)
            mark(0.05, yk, 0.025, 0.025 * 0.23 / 0.54);
        else
            rect(0.01, 0.09, yk - 0.3 * step, yk + 0.3 * step);
        P->plcol0(1);
        P->plptex(0.12, yk, 1.0, 0.0, 0.0, what[k]);
    }
    return plot_end(x, path, diag);
}
