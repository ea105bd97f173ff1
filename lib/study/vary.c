/* Critical speeds against one or two model parameters, and Monte Carlo studies (trike/vary.h):
 * the sweep at each point of a grid of parameter values or of a sample of their distributions,
 * each point's model built from the base model (trike_model_with_param). The writers are
 * lib/io/vary_write.c. */
#include <complex.h>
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

/* splitmix64 (S. Vigna; Steele, Lea and Flood, OOPSLA 2014): a counter-based stream */
static unsigned long long splitmix(unsigned long long x)
{
    x += 0x9E3779B97F4A7C15ULL;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
    return x ^ (x >> 31);
}

/* a uniform double in (0, 1): the 53 high bits and a half */
static double unit(unsigned long long x) { return ((double)(x >> 11) + 0.5) * 0x1.0p-53; }

void trike_vary_sample_values(const trike_vary_axis *axes, int naxes, unsigned long long seed, long i, double *value)
{
    const unsigned long long base = splitmix(seed ^ splitmix((unsigned long long)i));
    for (int k = 0; k < naxes; k++) {
        const double u1 = unit(splitmix(base + 2ULL * (unsigned long long)k)),
                     u2 = unit(splitmix(base + 2ULL * (unsigned long long)k + 1ULL));
        if (axes[k].dist == TRIKE_VARY_NORMAL)
            value[k] = axes[k].a + axes[k].b * sqrt(-2.0 * log(u1)) * cos(2.0 * M_PI * u2);
        else if (axes[k].dist == TRIKE_VARY_UNIFORM)
            value[k] = axes[k].a + (axes[k].b - axes[k].a) * u1;
        else
            value[k] = axes[k].a;
    }
}

static void wilson(long k, long n, double *p, double *ci)
{
    const double z = 1.959963984540054; /* the 97.5 % point of the normal distribution */
    if (n <= 0) {
        *p = ci[0] = ci[1] = NAN;
        return;
    }
    const double ph = (double)k / (double)n, z2 = z * z, den = 1.0 + z2 / n;
    const double centre = (ph + z2 / (2.0 * n)) / den, half = z * sqrt(ph * (1.0 - ph) / n + z2 / (4.0 * n * n)) / den;
    *p = ph;
    ci[0] = k == 0 ? 0.0 : fmax(0.0, centre - half);
    ci[1] = k == n ? 1.0 : fmin(1.0, centre + half);
}

void trike_vary_summarize(const trike_vary *v, trike_vary_summary *out)
{
    memset(out, 0, sizeof *out);
    out->n = v->npts;
    for (int i = 0; i < v->npts; i++) {
        out->unstable_any += v->pt[i].unstable_any;
        out->unstable_wobble += v->pt[i].unstable_wobble;
    }
    wilson(out->unstable_any, out->n, &out->p_any, out->ci_any);
    wilson(out->unstable_wobble, out->n, &out->p_wobble, out->ci_wobble);
}

void trike_vary_shard_range(long total, int k, int nshard, long *first, long *count)
{
    const long a = (long)((long double)total * k / nshard), b = (long)((long double)total * (k + 1) / nshard);
    *first = a;
    *count = b - a;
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

/* branch b unstable at the sweep's point k: Re lambda above its rounding level, 64 eps times the
   largest eigenvalue there (an integrator's zero, computed as +1e-17, is neutral, not unstable:
   a review's neutral model came out unstable with P = 1) */
static int unstable_at(const trike_sweep *sw, int k, int b)
{
    if (!(creal(sw->eig[(size_t)k * sw->n + b]) > 0.0))
        return 0; /* below any level: the moduli are not needed */
    double scale = 0.0;
    for (int q = 0; q < sw->n; q++)
        scale = fmax(scale, cabs(sw->eig[(size_t)k * sw->n + q]));
    return creal(sw->eig[(size_t)k * sw->n + b]) > 64.0 * 2.220446049250313e-16 * scale;
}

/* the sweep at one point: the model with the overrides, over the speeds or its default range */
static int point(const trike_model *base, const double *value, const double *speeds, int ns,
                 const trike_sweep_opts *opts, trike_vary_point *pt, double *umin, double *umax, int *nwarn,
                 trike_diag *warning, char *name_out, const trike_vary_axis *axes, int naxes, char (*units)[32],
                 trike_diag *diag)
{
    trike_model *model = NULL, *step = NULL;
    int rc = trike_model_with_param(base, axes[0].key, value[0], &model, diag);
    for (int k = 1; rc == TRIKE_OK && k < naxes; k++) {
        rc = trike_model_with_param(model, axes[k].key, value[k], &step, diag);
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
                u |= unstable_at(&sw, k, b);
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
        /* a sample's summary: unstable anywhere (as the intervals above: Re > 0 on the grid),
           the wobble unstable, the least damping ratio of an oscillatory eigenvalue */
        pt->least_zeta = NAN;
        for (int b = 0; b < sw.n; b++) {
            const int wobble = !strncmp(sw.label[b], "wobble", 6) && (sw.label[b][6] == '\0' || sw.label[b][6] == ' ');
            for (int k = 0; k < sw.npts; k++) {
                const double complex l = sw.eig[(size_t)k * sw.n + b];
                pt->unstable_any |= unstable_at(&sw, k, b);
                pt->unstable_wobble |= wobble && unstable_at(&sw, k, b);
                if (cimag(l) != 0.0 && !(-creal(l) / cabs(l) >= pt->least_zeta))
                    pt->least_zeta = -creal(l) / cabs(l);
            }
        }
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
    long nsamples;
    unsigned long long seed;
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
    pt->index = j->out->first + i;
    if (j->nsamples)
        trike_vary_sample_values(axes, naxes, j->seed, pt->index, pt->value);
    for (long k = 0, rest = pt->index; k < naxes; k++) {
        if (!j->nsamples) { /* the first axis slowest: i = i0 n1 + i1 */
            const long stride = k + 1 < naxes ? axes[k + 1].n : 1, ik = rest / stride;
            rest -= ik * stride;
            pt->value[k] = trike_vary_value(&axes[k], (int)ik);
        }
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
        char where[400] = " (at ";
        if (j->nsamples)
            snprintf(where, sizeof where, " (sample %ld: ", pt->index);
        for (int k = 0; k < naxes && k < 3; k++) {
            const size_t at = strlen(where);
            snprintf(where + at, sizeof where - at, "%s%.100s=%s", k ? ", " : "", axes[k].key, val[k]);
        }
        const size_t at = strlen(where);
        snprintf(where + at, sizeof where - at, "%s)", naxes > 3 ? ", ..." : "");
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

static int check_axes(const trike_vary_axis *axes, int naxes, long nsamples, long *total)
{
    if (naxes < 1 || naxes > (nsamples ? TRIKE_VARY_MAX_AXES : TRIKE_VARY_MAX_GRID) || nsamples < 0 ||
        nsamples > TRIKE_VARY_MAX_POINTS)
        return TRIKE_EINVAL;
    long npts = 1;
    for (int k = 0; k < naxes; k++) {
        const trike_vary_axis *ax = &axes[k];
        if (!isfinite(ax->a) || !isfinite(ax->b) || !ax->key[0])
            return TRIKE_EINVAL;
        if (nsamples ? (ax->dist == TRIKE_VARY_GRID || (ax->dist == TRIKE_VARY_NORMAL && !(ax->b >= 0.0)) ||
                        (ax->dist == TRIKE_VARY_UNIFORM && !(ax->b >= ax->a)))
                     : (ax->dist != TRIKE_VARY_GRID || ax->n < 1))
            return TRIKE_EINVAL;
        for (int q = 0; q < k; q++)
            if (!strcmp(ax->key, axes[q].key))
                return TRIKE_EINVAL;
        if (!nsamples && (npts *= ax->n) > TRIKE_VARY_MAX_POINTS)
            return TRIKE_EINVAL;
    }
    *total = nsamples ? nsamples : npts;
    return TRIKE_OK;
}

int trike_vary_run(const trike_model *model, const trike_vary_axis *axes, int naxes, const double *speeds, int ns,
                   const trike_sweep_opts *opts, trike_vary *out, trike_diag *diag)
{
    return trike_vary_run_part(model, axes, naxes, 0, 0, speeds, ns, opts, 0, -1, out, diag);
}

int trike_vary_run_part(const trike_model *model, const trike_vary_axis *axes, int naxes, long nsamples,
                        unsigned long long seed, const double *speeds, int ns, const trike_sweep_opts *opts,
                        long first, long count, trike_vary *out, trike_diag *diag)
{
    memset(out, 0, sizeof *out);
    long total = 0;
    if (ns < 0 || check_axes(axes, naxes, nsamples, &total) != TRIKE_OK)
        return TRIKE_EINVAL;
    if (count < 0)
        count = total - first;
    if (first < 0 || count < 1 || first + count > total)
        return TRIKE_EINVAL;
    for (int k = 0; k < naxes; k++)
        out->axis[k] = axes[k];
    out->naxes = naxes;
    out->nsamples = nsamples;
    out->seed = seed;
    out->total = total;
    out->first = first;
    const long npts = count;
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
    vary_job job = {.model = model, .nsamples = nsamples, .seed = seed, .axes = axes, .naxes = naxes,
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


static int merge_fail(trike_diag *diag, const char *fmt, int a, int b)
{
    if (diag) {
        memset(diag, 0, sizeof *diag);
        snprintf(diag->message, sizeof diag->message, fmt, a, b);
    }
    return TRIKE_EINVAL;
}

/* the shard's points are the study's: their indices in order, their values the grid's or the
   seed's at those indices (a point removed, moved or edited is refused) */
static int check_points(const trike_vary *s, int k, trike_diag *diag)
{
    for (int i = 0; i < s->npts; i++) {
        const trike_vary_point *pt = &s->pt[i];
        if (pt->index != s->first + i)
            return merge_fail(diag, "shard %d: point %d is not the study's next point", k + 1, i + 1);
        double want[TRIKE_VARY_MAX_AXES];
        if (s->nsamples)
            trike_vary_sample_values(s->axis, s->naxes, s->seed, pt->index, want);
        for (long q = 0, rest = pt->index; !s->nsamples && q < s->naxes; q++) {
            const long stride = q + 1 < s->naxes ? s->axis[q + 1].n : 1, iq = rest / stride;
            rest -= iq * stride;
            want[q] = trike_vary_value(&s->axis[q], (int)iq);
        }
        for (int q = 0; q < s->naxes; q++)
            if (memcmp(&want[q], &pt->value[q], sizeof want[q]))
                return merge_fail(diag, "shard %d: point %d's values are not the study's at its index", k + 1, i + 1);
    }
    return TRIKE_OK;
}

int trike_vary_merge(trike_vary *sh, int nshard, trike_vary *out, trike_diag *diag)
{
    memset(out, 0, sizeof *out);
    if (nshard < 1)
        return merge_fail(diag, "no shards%.0d%.0d", 0, 0);
    const trike_vary *s0 = &sh[0];
    const int N = s0->prov.nshard;
    for (int k = 0; k < nshard; k++) {
        const trike_vary *s = &sh[k];
        if (!s->prov.present || s->prov.nshard < 1)
            return merge_fail(diag, "file %d is not a shard (it records no K/N)%.0d", k + 1, 0);
        if (s->prov.nshard != N)
            return merge_fail(diag, "a shard of %d and a shard of %d", N, s->prov.nshard);
        if (strcmp(s->prov.version, s0->prov.version) || s->prov.model_hash != s0->prov.model_hash ||
            s->prov.grid_count != s0->prov.grid_count || s->prov.grid_hash != s0->prov.grid_hash)
            return merge_fail(diag, "shards %d and %d are of different models, --set, speeds or trike versions", 1,
                              k + 1);
        if (s->naxes != s0->naxes || s->nsamples != s0->nsamples || s->seed != s0->seed || s->total != s0->total ||
            memcmp(s->axis, s0->axis, sizeof s->axis))
            return merge_fail(diag, "shards %d and %d are of different studies (their --vary, --sample or --seed)", 1,
                              k + 1);
        for (int q = 0; q < k; q++)
            if (sh[q].prov.shard == s->prov.shard)
                return merge_fail(diag, "shard %d/%d is given twice", s->prov.shard, N);
        long first, count;
        trike_vary_shard_range(s->total, s->prov.shard - 1, N, &first, &count);
        if (s->first != first || s->npts != count)
            return merge_fail(diag, "shard %d/%d does not hold its part of the study's points", s->prov.shard, N);
        int rc = check_points(s, s->prov.shard - 1, diag);
        if (rc != TRIKE_OK)
            return rc;
    }
    for (int K = 1; K <= N; K++) {
        int have = 0;
        for (int k = 0; k < nshard; k++)
            have |= sh[k].prov.shard == K;
        if (!have)
            return merge_fail(diag, "shard %d/%d is missing", K, N);
    }
    *out = *s0;
    out->pt = calloc((size_t)s0->total, sizeof *out->pt);
    if (!out->pt) {
        memset(out, 0, sizeof *out);
        return TRIKE_ENOMEM;
    }
    out->first = 0;
    out->npts = (int)s0->total;
    out->umin = INFINITY;
    out->umax = -INFINITY;
    for (int k = 0; k < nshard; k++) { /* the points move to the whole study */
        trike_vary *s = &sh[k];
        memcpy(out->pt + s->first, s->pt, (size_t)s->npts * sizeof *s->pt);
        out->umin = fmin(out->umin, s->umin);
        out->umax = fmax(out->umax, s->umax);
        free(s->pt);
        s->pt = NULL;
        s->npts = 0;
    }
    out->prov.shard = out->prov.nshard = 0;
    return TRIKE_OK;
}
