/* Critical speeds against one or two model parameters (trike/vary.h): the sweep at each
 * point of a grid of parameter values, each point's model built from the base model
 * (trike_model_with_param). The writers are lib/io/vary_write.c. */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "trike/vehicle.h"
#include "trike/vary.h"

double trike_vary_value(const trike_vary_axis *ax, int i)
{
    return ax->n > 1 ? ax->a + (ax->b - ax->a) * i / (ax->n - 1) : ax->a;
}

void trike_vary_free(trike_vary *v)
{
    if (!v)
        return;
    for (int i = 0; v->pt && i < v->npts; i++) {
        free(v->pt[i].crit);
        free(v->pt[i].unstable);
    }
    free(v->pt);
    v->pt = NULL;
    v->npts = 0;
}

/* the sweep at one point: the model with the overrides, over the speeds or its default range */
static int point(const trike_model *base, const double *value, const double *speeds, int ns,
                 const trike_sweep_opts *opts, trike_vary_point *pt, double *umin, double *umax, int *nwarn,
                 trike_diag *warning, char *name_out, const trike_vary_axis *axes, int naxes, char (*units)[32],
                 trike_diag *diag)
{
    trike_model *model = NULL, *step = NULL;
    int rc = trike_model_with_param(base, axes[0].key, value[0], &model, diag);
    if (rc == TRIKE_OK && naxes == 2) {
        rc = trike_model_with_param(model, axes[1].key, value[1], &step, diag);
        trike_model_free(model);
        model = step;
    }
    if (rc != TRIKE_OK)
        return rc;
    if (!name_out[0]) {
        snprintf(name_out, 128, "%s", trike_model_name(model));
        for (int k = 0; k < naxes; k++)
            snprintf(units[k], 32, "%s", trike_param_unit(model, axes[k].key));
    }
    const trike_diag *w;
    for (int i = 0; trike_model_warning(model, i, &w); i++)
        if ((*nwarn)++ == 0)
            *warning = *w;
    double *own = NULL;
    if (ns == 0) {
        double unom = 0.0;
        const int has = trike_model_speed(model, &unom);
        const double lo = has && unom > 0 ? 0.5 * unom : 1.0, hi = has && unom > 0 ? 2.0 * unom : 20.0;
        ns = 40;
        own = malloc((size_t)ns * sizeof *own);
        for (int q = 0; own && q < ns; q++)
            own[q] = lo + (hi - lo) * q / (ns - 1);
        speeds = own;
    }
    trike_sweep sw = {0};
    trike_sweep_opts so = {1, 10, 1e-12, 0, NULL, NULL};
    if (opts)
        so = *opts;
    so.spool = 0; /* the eigenvalues are read below from sw.eig */
    rc = speeds ? trike_sweep_run(model, speeds, ns, &so, &sw, diag) : TRIKE_ENOMEM;
    if (rc == TRIKE_OK) {
        /* the speeds with a mode unstable, from the eigenvalues on the sweep's grid; each
           change of stability between grid speeds k - 1 and k placed at the critical speed
           of that kind between them (the first one going unstable, the last going stable) */
        pt->unstable = malloc(((size_t)sw.npts / 2 + 2) * sizeof *pt->unstable);
        rc = pt->unstable ? TRIKE_OK : TRIKE_ENOMEM;
        int state = 0;
        double from = sw.speeds[0];
        for (int k = 0; rc == TRIKE_OK && k < sw.npts; k++) {
            int u = 0;
            for (int b = 0; b < sw.n; b++)
                u |= creal(sw.eig[(size_t)k * sw.n + b]) > 0.0;
            if (k > 0 && u != state) {
                double at = sw.speeds[k];
                for (int c = 0; c < sw.ncrit; c++) {
                    const trike_critical *cr = &sw.crit[c];
                    if (cr->speed > sw.speeds[k - 1] && cr->speed <= sw.speeds[k] &&
                        cr->kind == (u ? TRIKE_CRIT_DESTABILISING : TRIKE_CRIT_STABILISING)) {
                        at = cr->speed;
                        if (u)
                            break; /* the first going unstable; the last going stable */
                    }
                }
                if (u)
                    from = at;
                else {
                    pt->unstable[pt->nunstable][0] = from;
                    pt->unstable[pt->nunstable++][1] = at;
                }
            }
            state = u;
        }
        if (rc == TRIKE_OK && state) {
            pt->unstable[pt->nunstable][0] = from;
            pt->unstable[pt->nunstable++][1] = sw.speeds[sw.npts - 1];
        }
        pt->onset = pt->nunstable ? pt->unstable[0][0] : NAN;
        *umin = fmin(*umin, speeds[0]);
        *umax = fmax(*umax, speeds[ns - 1]);
        pt->ncrit = sw.ncrit;
        pt->crit = malloc(((size_t)sw.ncrit + 1) * sizeof *pt->crit);
        if (pt->crit)
            memcpy(pt->crit, sw.crit, (size_t)sw.ncrit * sizeof *pt->crit);
        else
            rc = TRIKE_ENOMEM;
    }
    trike_sweep_free(&sw);
    free(own);
    trike_model_free(model);
    return rc;
}

/* the grid's points shared by the workers of trike_vary_run */
typedef struct {
    const trike_model *model;
    const trike_vary_axis *axes;
    int naxes;
    const double *speeds;
    int ns;
    trike_sweep_opts so; /* each point's sweep: one thread, no progress */
    trike_vary *out;
    void (*progress)(void *ctx, long done, long total);
    void *progress_ctx;
    pthread_mutex_t lock;
    int next, done, stop_at; /* under lock: the next point to take; points past stop_at are skipped */
    int err_at, err_rc;      /* the lowest failing point, its status and diagnostic */
    trike_diag err_diag;
    int nwarn, warn_at;      /* the warnings over the points; the lowest point's first */
    trike_diag warn_diag;
} vary_job;

/* point i of the grid: its values, its overrides, its sweep; errors and the first warning
   named with the point */
static int vary_point(vary_job *j, int i, int *nwarn, trike_diag *warning, trike_diag *diag)
{
    const trike_vary_axis *axes = j->axes;
    const int naxes = j->naxes;
    trike_vary_point *pt = &j->out->pt[i];
    char val[TRIKE_VARY_MAX_AXES][32];
    for (int k = 0, rest = i; k < naxes; k++) {
        /* the first axis slowest: i = i0 n1 + i1 */
        const int stride = k + 1 < naxes ? axes[k + 1].n : 1, ik = rest / stride;
        rest -= ik * stride;
        pt->value[k] = trike_vary_value(&axes[k], ik);
        snprintf(val[k], sizeof val[k], "%.15g", pt->value[k]); /* for messages: 15 digits, or 17 */
        if (strtod(val[k], NULL) != pt->value[k])
            snprintf(val[k], sizeof val[k], "%.17g", pt->value[k]);
    }
    pt->umin_ = INFINITY;
    pt->umax_ = -INFINITY;
    char name_buf[128] = "x"; /* only point 0 names the model and the units */
    char units_buf[TRIKE_VARY_MAX_AXES][32];
    *nwarn = 0;
    int rc = point(j->model, pt->value, j->speeds, j->ns, &j->so, pt, &pt->umin_,
                   &pt->umax_, nwarn, warning, i == 0 ? j->out->model_name : name_buf, axes, naxes,
                   i == 0 ? j->out->unit : units_buf, diag);
    trike_diag *named = rc != TRIKE_OK ? diag : *nwarn > 0 ? warning : NULL;
    if (named) { /* which point */
        char where[360];
        if (naxes == 1)
            snprintf(where, sizeof where, " (at %s=%s)", axes[0].key, val[0]);
        else
            snprintf(where, sizeof where, " (at %s=%s, %s=%s)", axes[0].key, val[0], axes[1].key, val[1]);
        size_t ml = strlen(named->message);
        snprintf(named->message + ml, sizeof named->message - ml, "%s", where);
    }
    return rc;
}

static void *vary_worker(void *arg)
{
    vary_job *j = arg;
    for (;;) {
        pthread_mutex_lock(&j->lock);
        const int i = j->next < j->stop_at ? j->next++ : -1;
        pthread_mutex_unlock(&j->lock);
        if (i < 0)
            break;
        trike_diag d = {0}, w = {0};
        int nw = 0;
        const int rc = vary_point(j, i, &nw, &w, &d);
        pthread_mutex_lock(&j->lock);
        if (rc != TRIKE_OK && i < j->err_at) {
            j->err_at = i;
            j->err_rc = rc;
            j->err_diag = d;
            j->stop_at = i; /* the points before it still finish: the error is the lowest one's */
        }
        j->nwarn += nw;
        if (nw > 0 && i < j->warn_at) {
            j->warn_at = i;
            j->warn_diag = w;
        }
        j->done++;
        if (j->progress && rc == TRIKE_OK)
            j->progress(j->progress_ctx, j->done, j->out->npts);
        pthread_mutex_unlock(&j->lock);
    }
    return NULL;
}

int trike_vary_run(const trike_model *model, const trike_vary_axis *axes, int naxes, const double *speeds, int ns,
                   const trike_sweep_opts *opts, trike_vary *out, trike_diag *diag)
{
    memset(out, 0, sizeof *out);
    if (naxes < 1 || naxes > TRIKE_VARY_MAX_AXES || ns < 0)
        return TRIKE_EINVAL;
    long npts = 1;
    for (int k = 0; k < naxes; k++) {
        if (axes[k].n < 1 || !isfinite(axes[k].a) || !isfinite(axes[k].b) || !axes[k].key[0])
            return TRIKE_EINVAL;
        npts *= axes[k].n;
        if (npts > TRIKE_VARY_MAX_POINTS)
            return TRIKE_EINVAL;
        out->axis[k] = axes[k];
    }
    if (naxes == 2 && !strcmp(axes[0].key, axes[1].key))
        return TRIKE_EINVAL;
    out->naxes = naxes;
    out->umin = INFINITY;
    out->umax = -INFINITY;
    out->pt = calloc((size_t)npts, sizeof *out->pt);
    if (!out->pt) {
        trike_vary_free(out);
        return TRIKE_ENOMEM;
    }
    out->npts = (int)npts;
    /* the points on opts->threads workers, each point's sweep on one thread: a 20-speed sweep
       gains nothing from more, and --vary ran on one core whatever --threads said (issue 25).
       Every point's result goes to its own slot, and the error and the warning reported are
       the lowest point's, so the result is the same for any number of threads. */
    vary_job job = {.model = model, .axes = axes, .naxes = naxes,
                    .speeds = speeds, .ns = ns, .out = out, .stop_at = out->npts, .err_at = out->npts,
                    .warn_at = out->npts};
    job.so = opts ? *opts : (trike_sweep_opts){1, 10, 1e-12, 0, NULL, NULL};
    const int nthreads = job.so.threads < 1 ? 1 : job.so.threads > out->npts ? out->npts : job.so.threads;
    job.so.threads = 1;
    job.so.progress = NULL;
    job.progress = opts ? opts->progress : NULL;
    job.progress_ctx = opts ? opts->progress_ctx : NULL;
    pthread_mutex_init(&job.lock, NULL);
    pthread_t tid[64];
    int started = 0;
    for (; started < nthreads - 1 && started < 64; started++)
        if (pthread_create(&tid[started], NULL, vary_worker, &job) != 0)
            break; /* fewer workers: the same result */
    vary_worker(&job);
    for (int t = 0; t < started; t++)
        pthread_join(tid[t], NULL);
    pthread_mutex_destroy(&job.lock);
    int rc = job.err_at < out->npts ? job.err_rc : TRIKE_OK;
    if (rc != TRIKE_OK && diag)
        *diag = job.err_diag;
    for (int i = 0; i < out->npts && rc == TRIKE_OK; i++) {
        out->umin = fmin(out->umin, out->pt[i].umin_);
        out->umax = fmax(out->umax, out->pt[i].umax_);
    }
    out->nwarn = job.nwarn;
    if (job.warn_at < out->npts)
        out->warning = job.warn_diag;
    if (rc != TRIKE_OK)
        trike_vary_free(out);
    return rc;
}

