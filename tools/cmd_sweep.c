/* trike sweep: modes against speed, tracked branches and critical speeds (docs/cli.md#sweep). */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include "cli.h"

static const char usage[] =
    "usage: trike sweep [MODEL.yaml] [--speeds A:B:N | U1,U2,...] [--threads T (1..64; default: the cores)]\n"
    "                   [--format table|csv|md|json] [-o FILE] [--set KEY=VALUE]\n"
    "Eigenvalues over speed tracked into branches (optimal assignment with an eigenvector\n"
    "tie-break and adaptive refinement), and the critical speeds: where a mode becomes\n"
    "unstable or stable, and where a real pair turns oscillatory. The table shows the modes at\n"
    "the nominal speed and the critical speeds; CSV and JSON give every branch.\n"
    "Default speeds: 0.5 .. 2 x nominal (or 1..20 m/s), 40 points.\n"
    "  --vary KEY=A:B:N  repeat for N values of a model parameter: critical speeds against it;\n"
    "                    twice: a map over the grid of both (--plot: the onset of instability);\n"
    "                    the points run on --threads, with the same result for any count\n"
    "  --sample N [--seed S]  a Monte Carlo study of N samples of the --vary distributions\n"
    "                    KEY=normal:MEAN:SD or KEY=uniform:LO:HI (up to 8 keys): per sample the\n"
    "                    critical speeds and least damping, overall the probability that any mode\n"
    "                    or the wobble is unstable over the speeds, with its 95 % interval\n"
    "  --progress        the points done, on stderr (default when stderr is a terminal)\n"
    "  --shard K/N       compute part K of N of the speeds, or of the --vary or --sample points\n"
    "                    (JSON), for trike merge\n"
    "  --plot FILE.svg|png  frequency, damping ratio and root locus against speed (with --vary: the\n"
    "                    critical speeds against the parameter, or the map)\n"
    "  --sensitivity KEY[,KEY...]  d(critical speed)/d(parameter) of each critical speed where a\n"
    "                    mode changes stability (implicit function theorem; theory.md 3.6); at most\n"
    "                    8 keys, with a plain sweep written as a table, md or json\n";

/* --vary KEY=A:B:N (a grid), KEY=normal:MEAN:SD or KEY=uniform:LO:HI (a distribution) */
static int parse_vary(const char *vary, trike_vary_axis *ax)
{
    memset(ax, 0, sizeof *ax);
    const char *eq = strchr(vary, '=');
    if (!eq || eq == vary || (size_t)(eq - vary) >= sizeof ax->key)
        return cli_fail("--vary '%s': expected KEY=A:B:N, KEY=normal:MEAN:SD or KEY=uniform:LO:HI", vary);
    memcpy(ax->key, vary, (size_t)(eq - vary));
    ax->key[eq - vary] = '\0';
    const char *v = eq + 1;
    if (!strncmp(v, "normal:", 7) || !strncmp(v, "uniform:", 8)) {
        ax->dist = v[0] == 'n' ? TRIKE_VARY_NORMAL : TRIKE_VARY_UNIFORM;
        v += v[0] == 'n' ? 7 : 8;
        char *end;
        ax->a = strtod(v, &end);
        if (end == v || *end != ':' || !isfinite(ax->a))
            return cli_fail("--vary '%s': expected %s", vary, ax->dist == TRIKE_VARY_NORMAL ? "KEY=normal:MEAN:SD" : "KEY=uniform:LO:HI");
        const char *b = end + 1;
        ax->b = strtod(b, &end);
        if (end == b || *end || !isfinite(ax->b))
            return cli_fail("--vary '%s': expected %s", vary, ax->dist == TRIKE_VARY_NORMAL ? "KEY=normal:MEAN:SD" : "KEY=uniform:LO:HI");
        if (ax->dist == TRIKE_VARY_NORMAL ? !(ax->b >= 0.0) : !(ax->b >= ax->a))
            return cli_fail("--vary '%s': %s", vary, ax->dist == TRIKE_VARY_NORMAL ? "the deviation must be >= 0" : "LO must not exceed HI");
        return -1;
    }
    char *end;
    ax->a = strtod(v, &end);
    if (*end != ':' || !isfinite(ax->a))
        return cli_fail("--vary '%s': expected KEY=A:B:N", vary);
    ax->b = strtod(end + 1, &end);
    long n = 0;
    if (*end != ':' || !isfinite(ax->b) || (n = strtol(end + 1, &end, 10)) < 1 || *end || n > 100000)
        return cli_fail("--vary '%s': expected KEY=A:B:N (N from 1 to 100000)", vary);
    ax->n = (int)n;
    return -1;
}

/* "points done/total" on stderr, rewritten in place at most ten times a second and at the end
   (a 31 x 31 map printed nothing for 23 s: issue 25) */
typedef struct {
    struct timespec last;
    int open; /* a progress line is on stderr without its line end */
} progress_state;

static void vary_progress(void *ctx, long done, long total)
{
    progress_state *ps = ctx;
    struct timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    const double dt = (double)(now.tv_sec - ps->last.tv_sec) + 1e-9 * (double)(now.tv_nsec - ps->last.tv_nsec);
    if (done < total && dt < 0.1)
        return;
    ps->last = now;
    fprintf(stderr, "\rtrike: sweep --vary: %ld/%ld points%s", done, total, done == total ? "\n" : "");
    ps->open = done < total;
    fflush(stderr);
}

/* --vary once or twice: the sweep at each value (each grid point), critical speeds against
   the parameters (trike/vary.h) */
typedef struct {
    long nsamples;
    unsigned long long seed;
    int shard_k, shard_n;
} study_opts;

static int sweep_vary(cli_opts *o, const trike_vary_axis *axes, int naxes, const study_opts *st, int threads,
                      int progress)
{
    for (int k = 0; k < naxes; k++) {
        for (int q = 0; q < k; q++)
            if (!strcmp(axes[k].key, axes[q].key))
                return cli_fail("--vary: the key '%s' is given twice", axes[k].key);
        if (st->nsamples && axes[k].dist == TRIKE_VARY_GRID)
            return cli_fail("--vary %s: with --sample each --vary is a distribution (KEY=normal:MEAN:SD or "
                            "KEY=uniform:LO:HI)", axes[k].key);
        if (!st->nsamples && axes[k].dist != TRIKE_VARY_GRID)
            return cli_fail("--vary %s: a distribution goes with --sample N", axes[k].key);
    }
    if (!st->nsamples && naxes > TRIKE_VARY_MAX_GRID)
        return cli_fail("sweep: at most %d --vary (a map over two parameters); more with --sample", TRIKE_VARY_MAX_GRID);
    if (!st->nsamples && (long)axes[0].n * (naxes > 1 ? axes[1].n : 1) > TRIKE_VARY_MAX_POINTS)
        return cli_fail("--vary: at most %d points", TRIKE_VARY_MAX_POINTS);
    double *u = NULL;
    int nu = 0;
    if (o->speed) {
        int rc = cli_parse_speeds(o->speed, &u, &nu);
        if (rc != TRIKE_OK)
            return cli_fail("--speed '%s': expected a speed (8.33, 30km/h), a list (1,2,5) or a range A:B:N (N from 1 to 10^7)", o->speed);
    }
    trike_sweep_opts so = {threads, 10, 1e-12, 0, NULL, NULL};
    progress_state ps = {{0, 0}, 0};
    if (progress > 0 || (progress < 0 && !o->quiet && isatty(STDERR_FILENO))) {
        so.progress = vary_progress;
        so.progress_ctx = &ps;
    }
    /* the model once; each point's model is built from it with the point's values (its
       warnings are the points', below) */
    trike_model *base = NULL;
    trike_diag d = {0};
    int rc = o->model_path ? trike_model_read_file(o->model_path, o->ov, o->nov, &base, &d)
                           : trike_model_read_default(o->ov, o->nov, &base, &d);
    if (rc != TRIKE_OK) {
        free(u);
        return cli_fail_diag(rc, &d);
    }
    if (!o->model_path)
        cli_stdin_unread_note();
    trike_vary v;
    const long total = st->nsamples ? st->nsamples : (long)axes[0].n * (naxes > 1 ? axes[1].n : 1);
    long first = 0, count = total;
    if (st->shard_n && total < st->shard_n) {
        free(u);
        trike_model_free(base);
        return cli_fail("--shard %d/%d: %ld points cannot make %d shards", st->shard_k, st->shard_n, total, st->shard_n);
    }
    if (st->shard_n)
        trike_vary_shard_range(total, st->shard_k - 1, st->shard_n, &first, &count);
    rc = trike_vary_run_part(base, axes, naxes, st->nsamples, st->seed, u, nu, &so, first, count, &v, &d);
    if (rc == TRIKE_OK) { /* where it came from, for trike merge */
        trike_sweep_provenance sp;
        const double none = 0.0;
        cli_provenance(o, base, nu ? u : &none, nu ? nu : 1, st->shard_k, st->shard_n, &sp);
        v.prov.present = 1;
        snprintf(v.prov.version, sizeof v.prov.version, "%s", sp.version);
        snprintf(v.prov.model, sizeof v.prov.model, "%s", sp.model);
        v.prov.model_hash = sp.model_hash;
        snprintf(v.prov.set, sizeof v.prov.set, "%s", sp.set);
        v.prov.grid_count = nu;
        v.prov.grid_hash = nu ? sp.grid_hash : 0;
        v.prov.shard = st->shard_k;
        v.prov.nshard = st->shard_n;
    }
    trike_model_free(base);
    int code = -1;
    if (ps.open) /* a point failed before the last: the error starts its own line */
        fputc('\n', stderr);
    free(u);
    if (rc != TRIKE_OK)
        return d.message[0] ? cli_fail_diag(rc, &d)
                            : cli_fail("sweep: %s%s", trike_strerror(rc), rc == TRIKE_EINVAL ? " (speeds must increase)" : "");
    /* the models' plausibility warnings: the first (with its point), as cli_load_model does */
    if (v.nwarn > 0 && (!o->quiet || o->strict)) {
        char buf[1024];
        trike_diag_format(&v.warning, buf, sizeof buf);
        fprintf(stderr, "trike: %s%s", o->strict ? "" : "warning: ", buf);
        if (v.nwarn > 1)
            fprintf(stderr, " (and %d more over the points)", v.nwarn - 1);
        fputc('\n', stderr);
    }
    if (v.nwarn > 0 && o->strict) {
        trike_vary_free(&v);
        return EXIT_USAGE;
    }
    if (o->plot && (st->nsamples || st->shard_n)) {
        code = cli_fail("sweep: --plot draws a whole map (not a shard or a sample)");
    } else if (o->plot) {
        trike_diag pd = {0};
        if ((rc = trike_plot_vary(&v, o->plot, &pd)) != TRIKE_OK)
            code = cli_fail_plot(rc, &pd);
    }
    if (code < 0 && (code = cli_open_output(o)) < 0) {
        rc = trike_io_write_vary(&v, o->fmt, o->out);
        code = cli_finish_output(o, rc, "sweep");
    }
    trike_vary_free(&v);
    return code;
}

/* the table's head: the modes at the nominal speed (or the middle of the sweep) u0 */
static int nominal_modes(const cli_opts *o, const trike_model *model, double u0, trike_diag *d)
{
    trike_model_modes *mm = NULL;
    trike_modes_report rep;
    int rc = trike_model_modes_alloc(model, &mm);
    if (rc == TRIKE_OK) rc = trike_model_modes_at(mm, u0, &rep, d);
    if (rc == TRIKE_OK) {
        fprintf(o->out, "modes at %g m/s (%g km/h)\n", u0, u0 * 3.6);
        rc = trike_io_write_modes(&rep, 1, o->fmt, o->out);
        fputc('\n', o->out);
    }
    trike_model_modes_free(mm);
    return rc;
}

/* --sensitivity: d(critical speed)/dp of each key where a mode changes stability (NaN for the
   other transitions), into *dudp (ncrit x nkeys); -1, or the exit code with the message given */
static int critical_derivatives(cli_opts *o, const trike_model *model, const trike_sweep *sw, const char *const *keys,
                                int nkeys, double **dudp)
{
    double *v = malloc(((size_t)sw->ncrit * nkeys + 1) * sizeof *v);
    if (!v)
        return cli_finish_output(o, TRIKE_ENOMEM, "sweep");
    int rc = TRIKE_OK;
    for (int q = 0; rc == TRIKE_OK && q < nkeys; q++) {
        trike_param_deriv *pd = NULL;
        trike_diag pdg = {0};
        rc = trike_param_deriv_alloc(model, keys[q], &pd, &pdg);
        if (rc != TRIKE_OK) {
            free(v);
            return cli_close_output(o, cli_fail_diag(rc, &pdg));
        }
        for (int i = 0; rc == TRIKE_OK && i < sw->ncrit; i++) {
            const trike_critical *c = &sw->crit[i];
            v[(size_t)i * nkeys + q] = NAN;
            if (c->kind == TRIKE_CRIT_STABILISING || c->kind == TRIKE_CRIT_DESTABILISING)
                rc = trike_param_deriv_critical(pd, model, c->speed, c->eigenvalue, &v[(size_t)i * nkeys + q], &pdg);
        }
        trike_param_deriv_free(pd);
        if (rc != TRIKE_OK) {
            free(v);
            return cli_finish_output(o, rc, "sweep");
        }
    }
    *dudp = v;
    return -1;
}

int cmd_sweep(int argc, char **argv)
{
    int threads = (int)sysconf(_SC_NPROCESSORS_ONLN), progress = -1; /* -1: when stderr is a terminal */
    const char *shard = NULL;
    study_opts st = {0, 1, 0, 0};
    int seed_given = 0;
    trike_vary_axis axes[TRIKE_VARY_MAX_AXES];
    int naxes = 0;
    char sens_buf[512] = "";
    char *args[256];
    int k = 1;
    args[0] = argv[0];
    for (int i = 1; i < argc; i++) {
        if (k >= 255)
            return cli_fail("%s: too many arguments (at most 254)", argv[0]);
        if (!strcmp(argv[i], "--threads") && i + 1 < argc) {
            char *end;
            threads = (int)strtol(argv[++i], &end, 10);
            if (*end || threads < 1 || threads > 64)
                return cli_fail("--threads '%s': expected 1..64", argv[i]);
            continue;
        }
        if (!strcmp(argv[i], "--vary") && i + 1 < argc) {
            if (naxes == TRIKE_VARY_MAX_AXES)
                return cli_fail("sweep: at most %d --vary", TRIKE_VARY_MAX_AXES);
            int code = parse_vary(argv[++i], &axes[naxes++]);
            if (code >= 0)
                return code;
            continue;
        }
        if ((!strcmp(argv[i], "--sample") || !strcmp(argv[i], "--seed")) && i + 1 < argc) {
            const int is_seed = argv[i][3] == 'e';
            char *end;
            const char *val = argv[++i];
            errno = 0;
            const unsigned long long x = strtoull(val, &end, 10);
            if (end == val || *end || errno || val[0] == '-' ||
                (is_seed ? x > 9007199254740992ULL : x < 1 || x > TRIKE_VARY_MAX_POINTS))
                return is_seed ? cli_fail("--seed '%s': expected a whole number 0..2^53 (JSON keeps it exactly)", val)
                               : cli_fail("--sample '%s': expected 1..%d samples", val, TRIKE_VARY_MAX_POINTS);
            if (is_seed) {
                st.seed = x;
                seed_given = 1;
            } else {
                st.nsamples = (long)x;
            }
            continue;
        }
        if (!strcmp(argv[i], "--progress")) {
            progress = 1;
            continue;
        }
        if (!strcmp(argv[i], "--shard") && i + 1 < argc) {
            shard = argv[++i];
            continue;
        }
        if (!strcmp(argv[i], "--sensitivity") && i + 1 < argc) {
            if (sens_buf[0] || strlen(argv[i + 1]) >= sizeof sens_buf)
                return cli_fail("sweep: give --sensitivity once, a comma-separated list of keys");
            snprintf(sens_buf, sizeof sens_buf, "%s", argv[++i]);
            continue;
        }
        args[k++] = argv[i];
    }
    args[k] = NULL;
    cli_opts o = {0};
    int code = cli_parse(k, args, &o, CLI_SPEED | CLI_PLOT, usage);
    if (code >= 0)
        return code;
    const char *keys[TRIKE_MODES_MAX_SENS];
    const int nkeys = cli_split_keys(sens_buf, keys, TRIKE_MODES_MAX_SENS, "sweep", "--sensitivity");
    if (nkeys < 0)
        return EXIT_USAGE;
    if (nkeys && (naxes || shard || o.fmt == TRIKE_FORMAT_CSV))
        return cli_fail("sweep: --sensitivity goes with a plain sweep written as a table, md or json");
    if ((st.nsamples || seed_given) && !naxes)
        return cli_fail("sweep: --sample and --seed go with --vary KEY=normal:MEAN:SD or KEY=uniform:LO:HI");
    if (seed_given && !st.nsamples)
        return cli_fail("sweep: --seed goes with --sample N");
    int shard_k = 0, shard_n = 0;
    if (shard) {
        char *end;
        shard_k = (int)strtol(shard, &end, 10);
        if (*end != '/' || (shard_n = (int)strtol(end + 1, &end, 10)) < 1 || *end || shard_k < 1 || shard_k > shard_n)
            return cli_fail("--shard '%s': expected K/N with 1 <= K <= N", shard);
        if (o.fmt == TRIKE_FORMAT_TABLE)
            o.fmt = TRIKE_FORMAT_JSON;
        if (o.fmt != TRIKE_FORMAT_JSON)
            return cli_fail("--shard: shards are written as JSON (for trike merge)");
    }
    if (naxes) {
        st.shard_k = shard_k;
        st.shard_n = shard_n;
        return sweep_vary(&o, axes, naxes, &st, threads, progress);
    }
    trike_model *model = NULL;
    if ((code = cli_load_model(&o, &model)) >= 0)
        return code;
    double *u = NULL, unom = 0.0;
    int nu = 0, has_nom = trike_model_speed(model, &unom);
    trike_sweep sw = {0};
    if (o.speed) {
        if ((code = cli_speeds(&o, model, &u, &nu)) >= 0)
            goto done;
    } else {
        double a = has_nom && unom > 0 ? 0.5 * unom : 1.0, b = has_nom && unom > 0 ? 2.0 * unom : 20.0;
        nu = 40;
        u = malloc((size_t)nu * sizeof *u);
        if (!u) {
            code = cli_fail("out of memory");
            goto done;
        }
        for (int i = 0; i < nu; i++)
            u[i] = a + (b - a) * i / (nu - 1);
    }
    trike_sweep_opts so = {threads, 10, 1e-12, 1, NULL, NULL};
    trike_diag d = {0};
    int first = 0, last = nu - 1;
    if (shard_n) {
        if (nu < shard_n + 1) {
            code = cli_fail("--shard %d/%d: %d speeds cannot make %d shards", shard_k, shard_n, nu, shard_n);
            goto done;
        }
        trike_sweep_shard_range(nu, shard_k - 1, shard_n, &first, &last);
    }
    int rc = trike_sweep_run_range(model, u, nu, first, last, &so, &sw, &d);
    if (rc != TRIKE_OK) {
        code = d.message[0] ? cli_fail_diag(rc, &d)
                            : cli_fail("sweep: %s%s", trike_strerror(rc),
                                       rc == TRIKE_EINVAL ? " (speeds must increase)" : "");
        if (rc == TRIKE_EIO) /* the model was read: this is the points' temporary file */
            code = EXIT_NUMERIC;
        goto done;
    }
    cli_provenance(&o, model, u, nu, shard_n ? shard_k : 0, shard_n, &sw.prov);
    if ((code = cli_open_output(&o)) >= 0)
        goto done;
    if (o.fmt == TRIKE_FORMAT_TABLE || o.fmt == TRIKE_FORMAT_MD)
        rc = nominal_modes(&o, model, has_nom && unom > 0 ? unom : u[nu / 2], &d);
    double *dudp = NULL;
    if (rc == TRIKE_OK && nkeys && (code = critical_derivatives(&o, model, &sw, keys, nkeys, &dudp)) >= 0)
        goto done;
    if (rc == TRIKE_OK)
        rc = trike_io_write_sweep_sens(&sw, nkeys, keys, dudp, o.fmt, o.out);
    free(dudp);
    if (rc == TRIKE_OK && o.plot) {
        trike_diag pd = {0};
        rc = trike_plot_sweep_named(&sw, trike_model_name(model), o.plot, &pd);
        if (rc != TRIKE_OK) {
            code = cli_close_output(&o, cli_fail_plot(rc, &pd));
            goto done;
        }
    }
    code = cli_finish_output(&o, rc, "sweep");
done:
    trike_sweep_free(&sw);
    free(u);
    trike_model_free(model);
    return code;
}
