/* Speed sweeps: the benchmark bicycle's weave speed 4.29238253634111 m/s, capsize speed
 * 6.02426201538837 m/s and real-to-complex bifurcation 0.68428307889246 m/s (Meijaard et al.
 * 2007; meijaard-2007.json, with the corrected model file) to 1e-10 relative, and branch
 * identity through the transition against Table 2; a synthetic crossing and a synthetic
 * veering against their closed forms; the same result for any thread count. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "support.h"

static trike_model *load_file(const char *path)
{
    trike_model *m;
    trike_diag d;
    if (trike_model_read_file(path, NULL, 0, &m, &d) != TRIKE_OK)
        fail_msg("%s:%d:%d: %s", d.file, d.line, d.column, d.message);
    return m;
}

static trike_model *load_text(const char *text)
{
    trike_model *m;
    trike_diag d;
    if (trike_model_read_string(text, strlen(text), "t.yaml", NULL, 0, &m, &d) != TRIKE_OK)
        fail_msg("%d:%d: %s", d.line, d.column, d.message);
    return m;
}

/* on a coarse grid (every point a fresh decomposition) and on a fine one (continuation, with
 * chains restarted at the transition) */
static void check_bicycle(int ns)
{
    trike_model *m = load_file(TRIKE_TEST_DATA "/bicycle-benchmark.yaml");
    double *u = malloc((size_t)ns * sizeof *u);
    for (int k = 0; k < ns; k++)
        u[k] = 10.0 * k / (ns - 1);
    trike_sweep sw;
    trike_sweep_opts o = {2, 10, 1e-12, 0, NULL, NULL};
    assert_int_equal(trike_sweep_run(m, u, ns, &o, &sw, NULL), TRIKE_OK);
    free(u);
    const double ref[3] = {0.68428307889246, 4.29238253634111, 6.02426201538837};
    const trike_critical_kind kind[3] = {TRIKE_CRIT_REAL_TO_COMPLEX, TRIKE_CRIT_STABILISING,
                                         TRIKE_CRIT_DESTABILISING};
    int weave = -1;
    for (int q = 0; q < 3; q++) {
        int found = 0;
        for (int i = 0; i < sw.ncrit; i++)
            if (sw.crit[i].kind == kind[q] && fabs(sw.crit[i].speed - ref[q]) <= 1e-10 * ref[q]) {
                found++;
                if (q == 1)
                    weave = sw.crit[i].branch;
            }
        if (found != 1)
            fail_msg("critical speed %.14g (%s) found %d times", ref[q], trike_critical_kind_name(kind[q]), found);
    }
    assert_int_equal(sw.ncrit, 3);
    /* the weave branch: at integer speeds 1..10 Table 2's complex eigenvalue with Im > 0; at 0
     * one of the two positive real eigenvalues it is born from */
    struct fy_document *doc = ts_load("meijaard-2007.json");
    for (int k = 0; k < sw.npts; k++) {
        double s = sw.speeds[k];
        if (s != floor(s))
            continue;
        char path[64];
        snprintf(path, sizeof path, "/eigenvalues_by_speed/%d", (int)s);
        struct fy_node *n = ts_at(fy_document_root(doc), path);
        double complex lam = sw.eig[(size_t)k * sw.n + weave];
        if (s == 0.0) {
            double a = ts_num(ts_at(n, "/0/0")), b = ts_num(ts_at(n, "/2/0"));
            assert_true(cimag(lam) == 0.0);
            assert_true(fabs(creal(lam) - a) <= 1e-12 * a || fabs(creal(lam) - b) <= 1e-12 * b);
        } else {
            double complex r = ts_complex(ts_at(n, "/0"));
            assert_true(cabs(lam - r) <= 1e-12 * cabs(r));
        }
    }
    fy_document_destroy(doc);
    trike_sweep_free(&sw);
    trike_model_free(m);
}

static void test_bicycle(void **state)
{
    (void)state;
    check_bicycle(21);
    check_bicycle(2001);
}

/* lambda_1 = -1 - u and lambda_2 = -3 + u cross at u = 1; with eps = 0.05 coupling they veer:
 * lambda = -2 +- sqrt((1 - u)^2 + eps^2) never meet */
static void test_crossing_and_veering(void **state)
{
    (void)state;
    for (int veer = 0; veer < 2; veer++) {
        const char *text = veer ? "format: trike/1\nkind: state_space\nA: {0: [[-1, 0.05], [0.05, -3]], 1: [[-1, 0], [0, 1]]}\nB: [[1], [0]]\n"
                                : "format: trike/1\nkind: state_space\nA: {0: [[-1, 0], [0, -3]], 1: [[-1, 0], [0, 1]]}\nB: [[1], [0]]\n";
        trike_model *m = load_text(text);
        double u[5] = {0.0, 0.5, 1.0, 1.5, 2.0};
        trike_sweep sw;
        assert_int_equal(trike_sweep_run(m, u, 5, NULL, &sw, NULL), TRIKE_OK);
        int b0 = creal(sw.eig[0]) > creal(sw.eig[1]) ? 0 : 1; /* the branch starting at the top */
        for (int k = 0; k < sw.npts; k++) {
            double s = sw.speeds[k];
            double complex lam = sw.eig[(size_t)k * 2 + b0];
            double exact = veer ? -2.0 + sqrt((1.0 - s) * (1.0 - s) + 0.0025) : -1.0 - s;
            if (!(fabs(creal(lam) - exact) <= 1e-14 * 4))
                fail_msg("%s at u = %g: %.17g vs %.17g", veer ? "veering" : "crossing", s, creal(lam), exact);
        }
        assert_int_equal(sw.ncrit, 0);
        trike_sweep_free(&sw);
        trike_model_free(m);
    }
}

/* a critical speed exactly on a grid point (issue 29 item 3): A = u - 5 over 0..10 in 11 points
   has its root at the grid point 5, found once, destabilising; A = -(u - 5)^2 touches zero
   there without crossing: nothing; a grid that ends on the root reports it */
static void test_critical_on_grid_point(void **state)
{
    (void)state;
    static const char *const texts[2] = {
        "format: trike/1\nkind: state_space\nA: {0: [[-5]], 1: [[1]]}\nB: [[1]]\n",
        "format: trike/1\nkind: state_space\nA: {0: [[-25]], 1: [[10]], 2: [[-1]]}\nB: [[1]]\n"};
    for (int q = 0; q < 2; q++) {
        trike_model *m = load_text(texts[q]);
        for (int g = 0; g < 3; g++) {
            double u[12];
            const int n = g == 0 ? 11 : g == 1 ? 3 : 6;
            const double hi = g == 2 ? 5.0 : 10.0;
            for (int k = 0; k < n; k++)
                u[k] = hi * k / (n - 1);
            trike_sweep sw;
            assert_int_equal(trike_sweep_run(m, u, n, NULL, &sw, NULL), TRIKE_OK);
            if (q == 0) {
                assert_int_equal(sw.ncrit, 1);
                assert_true(sw.crit[0].speed == 5.0 && sw.crit[0].kind == TRIKE_CRIT_DESTABILISING);
            } else {
                assert_int_equal(sw.ncrit, 0);
            }
            trike_sweep_free(&sw);
        }
        trike_model_free(m);
    }
}

static void test_threads(void **state)
{
    (void)state;
    trike_model *m = load_file(TRIKE_TEST_DATA "/auto-rickshaw.yaml");
    enum { NS = 300 }; /* several continuation segments, so that two threads share them */
    double u[NS];
    for (int k = 0; k < NS; k++)
        u[k] = 1.0 + 14.5 * k / (NS - 1);
    trike_sweep a, b;
    trike_sweep_opts o1 = {1, 10, 1e-12, 0, NULL, NULL}, o2 = {2, 10, 1e-12, 0, NULL, NULL};
    assert_int_equal(trike_sweep_run(m, u, NS, &o1, &a, NULL), TRIKE_OK);
    assert_int_equal(trike_sweep_run(m, u, NS, &o2, &b, NULL), TRIKE_OK);
    assert_int_equal(a.npts, b.npts);
    assert_memory_equal(a.speeds, b.speeds, (size_t)a.npts * sizeof *a.speeds);
    assert_memory_equal(a.eig, b.eig, (size_t)a.npts * a.n * sizeof *a.eig);
    assert_int_equal(a.ncrit, b.ncrit);
    for (int i = 0; i < a.ncrit; i++)
        assert_true(a.crit[i].speed == b.crit[i].speed);
    /* with the contact point's steer-rate slip (theory.md 8.2) the default vehicle's wobble is
       damped at every speed, as Karanam & Ghosal's rigid model is (docs/validation.md): no
       critical speed of the wobble, and its branch stays in the left half-plane */
    for (int i = 0; i < a.ncrit; i++)
        assert_true(strcmp(a.crit[i].label, "wobble") != 0);
    int wob = -1;
    for (int b2 = 0; b2 < a.n; b2++)
        if (!strcmp(a.label[b2], "wobble"))
            wob = b2;
    assert_true(wob >= 0);
    for (int k = 0; k < a.npts; k++)
        assert_true(creal(a.eig[(size_t)k * a.n + wob]) < 0.0);
    trike_sweep_free(&a);
    trike_sweep_free(&b);
    trike_model_free(m);
}

/* The continuation's eigenvalues against a fresh eigendecomposition (trike_modal) at every
 * speed of fine grids of every kind of model: each within 1e-13 |lambda| + 4 eps ||A||_F of
 * the nearest fresh one, i.e. as accurate as the fresh computation itself. */
static void check_continuation(const char *path, double u0, double u1)
{
    trike_model *m = load_file(path);
    enum { NS = 2000 };
    double *u = malloc(NS * sizeof *u);
    for (int k = 0; k < NS; k++)
        u[k] = u0 + (u1 - u0) * k / (NS - 1);
    trike_sweep sw;
    assert_int_equal(trike_sweep_run(m, u, NS, NULL, &sw, NULL), TRIKE_OK);
    const int n = sw.n;
    trike_eval *ev;
    trike_modal_ws *ws;
    trike_modes modes;
    assert_int_equal(trike_eval_alloc(m, &ev), TRIKE_OK);
    assert_int_equal(trike_modal_ws_alloc(&ws, n), TRIKE_OK);
    assert_int_equal(trike_modes_alloc(&modes, n, n), TRIKE_OK);
    double worst = 0.0;
    for (int k = 0; k < sw.npts; k++) {
        const trike_ss *sys;
        assert_int_equal(trike_eval_at(ev, sw.speeds[k], &sys, NULL), TRIKE_OK);
        assert_int_equal(trike_modal(&sys->A, TRIKE_MODAL_VALUES_ONLY, &modes, ws), TRIKE_OK);
        double na = 0.0;
        for (int j = 0; j < n; j++)
            for (int i = 0; i < n; i++)
                na = hypot(na, TRIKE_MAT_AT(sys->A, i, j));
        for (int b = 0; b < n; b++) {
            double complex lam = sw.eig[(size_t)k * n + b], key = cimag(lam) < 0 ? conj(lam) : lam;
            double best = INFINITY;
            for (int q = 0; q < modes.count; q++)
                best = fmin(best, cabs(modes.mode[q].eigenvalue - key));
            /* 1e-13 relative to |lambda|, or the backward-error floor 4 eps ||A||_F of any
             * eigensolver for eigenvalues much smaller than ||A|| */
            double rel = best / (1e-13 * cabs(lam) + 4.0 * DBL_EPSILON * na);
            worst = fmax(worst, rel);
            if (!(rel <= 1.0))
                fail_msg("u = %.17g branch %d: %.17g%+.17gi is %.3g from the nearest fresh eigenvalue",
                         sw.speeds[k], b, creal(lam), cimag(lam), best);
        }
    }
    print_message("%s: %d speeds: worst distance to a fresh eigenvalue %.3g of its tolerance\n",
                  strrchr(path, '/') + 1, sw.npts, worst);
    trike_modes_free(&modes);
    trike_modal_ws_free(ws);
    trike_eval_free(ev);
    trike_sweep_free(&sw);
    free(u);
    trike_model_free(m);
}

static void test_continuation_accuracy(void **state)
{
    (void)state;
    check_continuation(TRIKE_TEST_DATA "/auto-rickshaw.yaml", 1.0, 20.0);
    check_continuation(TRIKE_TEST_DATA "/bicycle-benchmark.yaml", 0.1, 10.0);
    check_continuation(TRIKE_TEST_DATA "/golden-car.yaml", 1.0, 30.0);
    check_continuation(TRIKE_EXAMPLES "/tadpole.yaml", 1.0, 25.0);
    check_continuation(TRIKE_EXAMPLES "/quarter-car.yaml", 1.0, 25.0);
}

/* sharding: the shards' sweeps (trike_sweep_run_range on the whole grid) merged equal the
 * single run exactly */
static void test_shard_merge(void **state)
{
    (void)state;
    trike_model *m = load_file(TRIKE_TEST_DATA "/auto-rickshaw.yaml");
    enum { NS = 301 }; /* shards that cut the 64-speed continuation segments in the middle */
    double u[NS];
    for (int k = 0; k < NS; k++)
        u[k] = 1.0 + 19.0 * k / (NS - 1);
    trike_sweep full, sh[4], merged;
    assert_int_equal(trike_sweep_run(m, u, NS, NULL, &full, NULL), TRIKE_OK);
    for (int s = 0; s < 4; s++) {
        int a, b;
        trike_sweep_shard_range(NS, s, 4, &a, &b);
        assert_int_equal(trike_sweep_run_range(m, u, NS, a, b, NULL, &sh[s], NULL), TRIKE_OK);
    }
    assert_int_equal(trike_sweep_merge(m, sh, 4, &merged, NULL), TRIKE_OK);
    assert_int_equal(merged.npts, full.npts);
    assert_memory_equal(merged.speeds, full.speeds, (size_t)full.npts * sizeof *full.speeds);
    assert_memory_equal(merged.eig, full.eig, (size_t)full.npts * full.n * sizeof *full.eig);
    assert_int_equal(merged.ncrit, full.ncrit);
    for (int i = 0; i < full.ncrit; i++) {
        assert_true(merged.crit[i].speed == full.crit[i].speed);
        assert_int_equal(merged.crit[i].branch, full.crit[i].branch);
        assert_string_equal(merged.crit[i].label, full.crit[i].label);
    }
    for (int b = 0; b < full.n; b++)
        assert_string_equal(merged.label[b], full.label[b]);
    /* out of order: refused */
    trike_sweep bad[2] = {sh[0], sh[2]}, junk;
    assert_int_equal(trike_sweep_merge(m, bad, 2, &junk, NULL), TRIKE_EINVAL);
    for (int s = 0; s < 4; s++)
        trike_sweep_free(&sh[s]);
    trike_sweep_free(&merged);
    trike_sweep_free(&full);
    trike_model_free(m);
}

/* A sweep written as JSON reads back exactly, by the fast path (trike_io_write_sweep's own
 * layout) and by the general reader (the same document laid out otherwise: keys reordered,
 * an escaped label, other whitespace); a malformed file is refused with its line. */
static void write_text(const char *path, const char *text)
{
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    fputs(text, fp);
    fclose(fp);
}

static void assert_same_sweep(const trike_sweep *a, const trike_sweep *b)
{
    assert_int_equal(a->n, b->n);
    assert_int_equal(a->npts, b->npts);
    assert_memory_equal(a->speeds, b->speeds, (size_t)a->npts * sizeof *a->speeds);
    assert_memory_equal(a->eig, b->eig, (size_t)a->npts * a->n * sizeof *a->eig);
    for (int i = 0; i < a->n; i++)
        assert_string_equal(a->label[i], b->label[i]);
    assert_int_equal(a->ncrit, b->ncrit);
    for (int i = 0; i < a->ncrit; i++) {
        assert_int_equal(a->crit[i].branch, b->crit[i].branch);
        assert_int_equal(a->crit[i].kind, b->crit[i].kind);
        assert_true(a->crit[i].speed == b->crit[i].speed);
        assert_true(a->crit[i].eigenvalue == b->crit[i].eigenvalue);
        assert_string_equal(a->crit[i].label, b->crit[i].label);
    }
}

static void test_json_round_trip(void **state)
{
    (void)state;
    trike_model *m = load_file(TRIKE_TEST_DATA "/bicycle-benchmark.yaml");
    double u[41];
    for (int k = 0; k < 41; k++)
        u[k] = 0.25 * k;
    trike_sweep sw, back;
    assert_int_equal(trike_sweep_run(m, u, 41, NULL, &sw, NULL), TRIKE_OK);
    char path[64];
    snprintf(path, sizeof path, "/tmp/trike-test-%d-sweep.json", (int)getpid());
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    assert_int_equal(trike_io_write_sweep(&sw, TRIKE_FORMAT_JSON, fp), TRIKE_OK);
    fclose(fp);
    assert_int_equal(trike_io_read_sweep(path, &back, NULL), TRIKE_OK);
    assert_same_sweep(&sw, &back);
    assert_false(back.prov.present);
    trike_sweep_free(&back);
    /* a shard's provenance reads back, by the fast path and by the general reader */
    sw.prov = (trike_sweep_provenance){1, "0.1.0", "bicycle", 0x0123456789abcdefULL, "a=1; b=[2, 3]", 41, 0.0, 10.0,
                                       trike_sweep_grid_hash(u, 41), 2, 3, 0, 0};
    for (int general = 0; general < 2; general++) {
        fp = fopen(path, "w");
        assert_non_null(fp);
        assert_int_equal(trike_io_write_sweep(&sw, TRIKE_FORMAT_JSON, fp), TRIKE_OK);
        if (general)
            fputs("# not JSON: the fast path gives up, the general (YAML) reader takes it\n", fp);
        fclose(fp);
        assert_int_equal(trike_io_read_sweep(path, &back, NULL), TRIKE_OK);
        assert_same_sweep(&sw, &back);
        assert_true(back.prov.present);
        assert_string_equal(back.prov.version, "0.1.0");
        assert_string_equal(back.prov.model, "bicycle");
        assert_string_equal(back.prov.set, "a=1; b=[2, 3]");
        assert_true(back.prov.model_hash == 0x0123456789abcdefULL && back.prov.grid_hash == sw.prov.grid_hash);
        assert_true(back.prov.grid_count == 41 && back.prov.grid_first == 0.0 && back.prov.grid_last == 10.0);
        assert_true(back.prov.shard == 2 && back.prov.nshard == 3);
        trike_sweep_free(&back);
    }
    memset(&sw.prov, 0, sizeof sw.prov);
    /* the general reader: a hand-written two-speed sweep, keys in another order */
    write_text(path, "{\"critical_speeds\": [{\"kind\": \"stabilising\", \"branch\": 1, \"speed\": 1.5,\n"
                     "  \"label\": \"we\\\"ave\", \"eigenvalue\": [0, 2]}],\n"
                     " \"speeds\": [1, 2], \"branches\": [{\"eigenvalues\": [[-1, 0], [-2, 0]], \"label\": \"a\"},\n"
                     "  {\"label\": \"we\\\"ave\", \"eigenvalues\": [[0.5, 2], [-0.5, 2]]}]}\n");
    assert_int_equal(trike_io_read_sweep(path, &back, NULL), TRIKE_OK);
    assert_int_equal(back.n, 2);
    assert_int_equal(back.npts, 2);
    assert_true(back.eig[3] == -0.5 + 2.0 * I);
    assert_string_equal(back.label[1], "we\"ave");
    assert_int_equal(back.ncrit, 1);
    assert_true(back.crit[0].kind == TRIKE_CRIT_STABILISING && back.crit[0].speed == 1.5);
    /* -0.0 is written "-0" and reads back as -0.0 (issue 29 item 18: it was written "0") */
    back.eig[0] = -0.0 + I * -0.0;
    fp = fopen(path, "w");
    assert_non_null(fp);
    assert_int_equal(trike_io_write_sweep(&back, TRIKE_FORMAT_JSON, fp), TRIKE_OK);
    fclose(fp);
    trike_sweep z;
    assert_int_equal(trike_io_read_sweep(path, &z, NULL), TRIKE_OK);
    assert_true(creal(z.eig[0]) == 0.0 && signbit(creal(z.eig[0])) && signbit(cimag(z.eig[0])));
    assert_same_sweep(&back, &z);
    trike_sweep_free(&z);
    trike_sweep_free(&back);
    /* a branch one eigenvalue short: refused, naming the line */
    write_text(path, "{\"speeds\": [1, 2],\n \"branches\": [{\"label\": \"a\", \"eigenvalues\": [[-1, 0]]}],\n"
                     " \"critical_speeds\": []}\n");
    trike_diag d = {0};
    assert_int_equal(trike_io_read_sweep(path, &back, &d), TRIKE_EMODEL);
    assert_int_equal(d.line, 2);
    assert_non_null(strstr(d.message, "one [re, im] per speed"));
    unlink(path);
    trike_sweep_free(&sw);
    trike_model_free(m);
}

/* a spooled sweep (points on disk, issue 13) as an in-memory one: its points, read through
   trike_sweep_points and trike_sweep_branch, compared bit for bit with the in-memory arrays */
static void assert_spooled_equals(const trike_sweep *sp, const trike_sweep *mem)
{
    assert_null(sp->eig);
    assert_null(sp->speeds);
    assert_non_null(sp->store);
    assert_int_equal(sp->n, mem->n);
    assert_int_equal(sp->npts, mem->npts);
    const int n = mem->n, np = mem->npts;
    double *u = malloc((size_t)np * sizeof *u);
    double complex *e = malloc((size_t)np * n * sizeof *e), *col = malloc((size_t)np * sizeof *col);
    assert_non_null(u);
    assert_non_null(e);
    assert_non_null(col);
    /* the whole, then in odd pieces that straddle the blocks */
    assert_int_equal(trike_sweep_points(sp, 0, np, u, e), TRIKE_OK);
    assert_memory_equal(u, mem->speeds, (size_t)np * sizeof *u);
    assert_memory_equal(e, mem->eig, (size_t)np * n * sizeof *e);
    memset(e, 0, (size_t)np * n * sizeof *e);
    for (int k0 = 0; k0 < np; k0 += 777) {
        const int m = np - k0 < 777 ? np - k0 : 777;
        assert_int_equal(trike_sweep_points(sp, k0, m, NULL, e + (size_t)k0 * n), TRIKE_OK);
    }
    assert_memory_equal(e, mem->eig, (size_t)np * n * sizeof *e);
    for (int b = 0; b < n; b++) {
        assert_int_equal(trike_sweep_branch(sp, b, 1, np - 1, col), TRIKE_OK);
        for (int k = 1; k < np; k++)
            assert_true(memcmp(&col[k - 1], &mem->eig[(size_t)k * n + b], sizeof *col) == 0);
    }
    assert_int_equal(trike_sweep_points(sp, np - 1, 2, u, NULL), TRIKE_EINVAL);
    for (int b = 0; b < n; b++)
        assert_string_equal(sp->label[b], mem->label[b]);
    assert_int_equal(sp->ncrit, mem->ncrit);
    for (int i = 0; i < mem->ncrit; i++) {
        assert_int_equal(sp->crit[i].branch, mem->crit[i].branch);
        assert_int_equal(sp->crit[i].kind, mem->crit[i].kind);
        assert_true(sp->crit[i].speed == mem->crit[i].speed);
        assert_true(sp->crit[i].eigenvalue == mem->crit[i].eigenvalue);
        assert_string_equal(sp->crit[i].label, mem->crit[i].label);
    }
    free(u);
    free(e);
    free(col);
}

/* the bytes a sweep writes in a format */
static char *written(const trike_sweep *sw, trike_format fmt, size_t *len)
{
    char *buf = NULL;
    FILE *fp = open_memstream(&buf, len);
    assert_non_null(fp);
    assert_int_equal(trike_io_write_sweep(sw, fmt, fp), TRIKE_OK);
    fclose(fp);
    return buf;
}

/* Spooled sweeps (issue 13): 5000 speeds are three blocks of the store and several windows of
 * the parallel grid. Spooled and in memory, with one thread and two, the points, branches,
 * labels, critical speeds and every output format are the same; so are spooled shards, their
 * JSON read back spooled, and their merge. A temporary directory that cannot be written is an
 * error, except for a sweep of at most one block, which never needs the file. */
static void test_spooled(void **state)
{
    (void)state;
    trike_model *m = load_file(TRIKE_TEST_DATA "/auto-rickshaw.yaml");
    enum { NS = 5000 };
    double *u = malloc(NS * sizeof *u);
    assert_non_null(u);
    for (int k = 0; k < NS; k++)
        u[k] = 1.0 + 19.0 * k / (NS - 1);
    trike_sweep mem, sp1, sp2;
    trike_sweep_opts om = {2, 10, 1e-12, 0, NULL, NULL}, o1 = {1, 10, 1e-12, 1, NULL, NULL}, o2 = {2, 10, 1e-12, 1, NULL, NULL};
    assert_int_equal(trike_sweep_run(m, u, NS, &om, &mem, NULL), TRIKE_OK);
    assert_true(mem.ncrit > 0);
    assert_int_equal(trike_sweep_run(m, u, NS, &o1, &sp1, NULL), TRIKE_OK);
    assert_int_equal(trike_sweep_run(m, u, NS, &o2, &sp2, NULL), TRIKE_OK);
    assert_spooled_equals(&sp1, &mem);
    assert_spooled_equals(&sp2, &mem);
    static const trike_format fmts[] = {TRIKE_FORMAT_JSON, TRIKE_FORMAT_CSV, TRIKE_FORMAT_TABLE, TRIKE_FORMAT_MD};
    for (size_t f = 0; f < sizeof fmts / sizeof fmts[0]; f++) {
        size_t la, lb;
        char *a = written(&mem, fmts[f], &la), *b = written(&sp2, fmts[f], &lb);
        assert_int_equal(la, lb);
        assert_memory_equal(a, b, la);
        free(a);
        free(b);
    }
    /* shards, spooled, through their JSON read back spooled, merged */
    trike_sweep sh[3], back[3], merged;
    char path[3][64];
    for (int s = 0; s < 3; s++) {
        int a, b;
        trike_sweep_shard_range(NS, s, 3, &a, &b);
        assert_int_equal(trike_sweep_run_range(m, u, NS, a, b, &o2, &sh[s], NULL), TRIKE_OK);
        snprintf(path[s], sizeof path[s], "/tmp/trike-test-%d-shard%d.json", (int)getpid(), s);
        FILE *fp = fopen(path[s], "w");
        assert_non_null(fp);
        assert_int_equal(trike_io_write_sweep(&sh[s], TRIKE_FORMAT_JSON, fp), TRIKE_OK);
        fclose(fp);
        assert_int_equal(trike_io_read_sweep_spooled(path[s], &back[s], NULL), TRIKE_OK);
        assert_non_null(back[s].store);
        unlink(path[s]);
    }
    assert_int_equal(trike_sweep_merge(m, back, 3, &merged, NULL), TRIKE_OK);
    assert_spooled_equals(&merged, &mem);
    trike_sweep_free(&merged);
    assert_int_equal(trike_sweep_merge(m, sh, 3, &merged, NULL), TRIKE_OK);
    assert_spooled_equals(&merged, &mem);
    trike_sweep_free(&merged);
    for (int s = 0; s < 3; s++) {
        trike_sweep_free(&sh[s]);
        trike_sweep_free(&back[s]);
    }
    /* no temporary directory */
    const char *old = getenv("TMPDIR");
    char keep[4096] = "";
    if (old)
        snprintf(keep, sizeof keep, "%s", old);
    setenv("TMPDIR", "/nonexistent/trike", 1);
    trike_sweep bad, small;
    trike_diag d = {0};
    assert_int_equal(trike_sweep_run(m, u, NS, &o2, &bad, &d), TRIKE_EIO);
    assert_non_null(strstr(d.message, "/nonexistent/trike"));
    assert_null(bad.store);
    assert_int_equal(trike_sweep_run(m, u, 40, &o2, &small, NULL), TRIKE_OK);
    trike_sweep_free(&small);
    if (old)
        setenv("TMPDIR", keep, 1);
    else
        unsetenv("TMPDIR");
    trike_sweep_free(&sp1);
    trike_sweep_free(&sp2);
    trike_sweep_free(&mem);
    free(u);
    trike_model_free(m);
}

/* numbers longer than the reader's lookahead (150 zeros written out), in a file larger than
   its 1 MB buffer, so that some straddle the buffer's end: read by the fast path all the same */
static void test_long_numbers(void **state)
{
    (void)state;
    char path[64];
    snprintf(path, sizeof path, "/tmp/trike-test-%d-long.json", (int)getpid());
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    enum { NP = 8000 };
    char zeros[151];
    memset(zeros, '0', 150);
    zeros[150] = '\0';
    fputs("{\n  \"speeds\": [\n", fp);
    for (int k = 0; k < NP; k++)
        fprintf(fp, "    %d.%s%s\n", k + 1, zeros, k + 1 < NP ? "," : "");
    fputs("  ],\n  \"branches\": [\n    {\n      \"label\": \"a\",\n      \"eigenvalues\": [\n", fp);
    for (int k = 0; k < NP; k++)
        fprintf(fp, "        [\n          -%d.5%s,\n          0\n        ]%s\n", k + 1, zeros, k + 1 < NP ? "," : "");
    fputs("      ]\n    }\n  ],\n  \"critical_speeds\": []\n}\n", fp);
    fclose(fp);
    for (int spool = 0; spool < 2; spool++) {
        trike_sweep sw;
        trike_diag d = {0};
        int rc = spool ? trike_io_read_sweep_spooled(path, &sw, &d) : trike_io_read_sweep(path, &sw, &d);
        if (rc != TRIKE_OK)
            fail_msg("%s", d.message);
        assert_int_equal(sw.npts, NP);
        for (int k = 0; k < NP; k += 97) {
            double u;
            double complex e;
            assert_int_equal(trike_sweep_points(&sw, k, 1, &u, &e), TRIKE_OK);
            assert_true(u == k + 1.0 && e == -(k + 1.5));
        }
        assert_true(spool ? sw.store != NULL : sw.eig != NULL);
        trike_sweep_free(&sw);
    }
    unlink(path);
}

/* a shard that claims more eigenvalues than it can hold (65536 speeds x 65537 branches in
   330 kB: the product overflowed an int and the reader wrote past its block) is refused before
   anything is allocated for it */
static void test_shard_too_large(void **state)
{
    (void)state;
    char path[] = "/tmp/trike-shard-XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *fp = fdopen(fd, "w");
    fputs("{\"speeds\": [", fp);
    for (int k = 0; k < 65536; k++)
        fputs(k ? ",1" : "1", fp);
    fputs("], \"branches\": [", fp);
    for (int b = 0; b < 65537; b++)
        fputs(b ? ",{}" : "{}", fp);
    fputs("], \"critical_speeds\": []}", fp);
    fclose(fp);
    trike_sweep sw;
    trike_diag d;
    assert_int_equal(trike_io_read_sweep(path, &sw, &d), TRIKE_EMODEL);
    assert_non_null(strstr(d.message, "65536 speeds x 65537 branches cannot be listed"));
    unlink(path);
}

/* a progress callback that counts its calls and keeps the last count done */
static void count_progress(void *ctx, long done, long total)
{
    long *c = ctx;
    c[0]++;
    c[1] = done;
    assert_true(done >= 1 && done <= total);
}

/* A map over two parameters: every grid point's critical speeds are those of a single sweep
 * of the model read with both --set overrides (the same computation: equal bit for bit), and
 * its onset of instability is the lowest speed where the single sweep has an eigenvalue with
 * Re > 0, found here from the eigenvalues themselves (between the last stable grid speed and
 * the first unstable one); the CLI writes it, plots it and refuses what it cannot do. */
static void test_vary_map(void **state)
{
    (void)state;
    trike_vary_axis ax[2] = {{"steering.damping", 0.0, 3.0, 3, TRIKE_VARY_GRID}, {"steering.column_stiffness", 500.0, 4000.0, 3, TRIKE_VARY_GRID}};
    const int ns = 30;
    double us[30];
    for (int i = 0; i < ns; i++)
        us[i] = 1.0 + 19.0 * i / (ns - 1);
    trike_sweep_opts so = {2, 10, 1e-12, 0, NULL, NULL};
    trike_vary v;
    trike_diag d;
    trike_model *base;
    assert_int_equal(trike_model_read_default(NULL, 0, &base, &d), TRIKE_OK);
    assert_int_equal(trike_vary_run(base, ax, 2, us, ns, &so, &v, &d), TRIKE_OK);
    assert_int_equal(v.npts, 9);
    int unstable = 0;
    for (int i = 0; i < 9; i++) {
        const trike_vary_point *pt = &v.pt[i];
        assert_true(pt->value[0] == trike_vary_value(&ax[0], i / 3) && pt->value[1] == trike_vary_value(&ax[1], i % 3));
        char v0[32], v1[32];
        trike_dtoa(pt->value[0], v0);
        trike_dtoa(pt->value[1], v1);
        trike_override ov[2] = {{ax[0].key, v0}, {ax[1].key, v1}};
        trike_model *m;
        assert_int_equal(trike_model_read_default(ov, 2, &m, &d), TRIKE_OK);
        trike_sweep sw;
        assert_int_equal(trike_sweep_run(m, us, ns, &so, &sw, &d), TRIKE_OK);
        assert_int_equal(pt->ncrit, sw.ncrit);
        for (int c = 0; c < sw.ncrit; c++) {
            assert_true(pt->crit[c].speed == sw.crit[c].speed && pt->crit[c].kind == sw.crit[c].kind);
            assert_string_equal(pt->crit[c].label, sw.crit[c].label);
        }
        /* the onset from the eigenvalues: the first speed of the sweep's grid with Re > 0 */
        int k1 = -1;
        for (int k = 0; k < sw.npts && k1 < 0; k++)
            for (int b = 0; b < sw.n; b++)
                if (creal(sw.eig[(size_t)k * sw.n + b]) > 0.0)
                    k1 = k;
        if (k1 < 0) {
            assert_true(isnan(pt->onset));
        } else {
            unstable++;
            const double lo = k1 > 0 ? sw.speeds[k1 - 1] : sw.speeds[0];
            assert_true(pt->onset >= lo && pt->onset <= sw.speeds[k1]);
        }
        trike_sweep_free(&sw);
        trike_model_free(m);
    }
    print_message("map: %d of 9 points become unstable below 20 m/s\n", unstable);
    assert_true(unstable >= 2 && unstable <= 7);
    /* the points on 1 and 3 threads (issue 25: --vary ignored --threads): the same result, and
       progress reported once a point, up to the total */
    for (int th = 1; th <= 3; th += 2) {
        trike_sweep_opts sot = {th, 10, 1e-12, 0, count_progress, NULL};
        long calls[2] = {0, 0};
        sot.progress_ctx = calls;
        trike_vary w;
        assert_int_equal(trike_vary_run(base, ax, 2, us, ns, &sot, &w, &d), TRIKE_OK);
        assert_true(calls[0] == 9 && calls[1] == 9);
        assert_true(w.npts == v.npts && w.umin == v.umin && w.umax == v.umax && w.nwarn == v.nwarn);
        assert_string_equal(w.model_name, v.model_name);
        for (int i = 0; i < v.npts; i++) {
            const trike_vary_point *a = &v.pt[i], *b = &w.pt[i];
            assert_true(a->ncrit == b->ncrit && a->nunstable == b->nunstable &&
                        (a->onset == b->onset || (isnan(a->onset) && isnan(b->onset))));
            for (int c = 0; c < a->ncrit; c++)
                assert_true(a->crit[c].speed == b->crit[c].speed && a->crit[c].kind == b->crit[c].kind &&
                            a->crit[c].eigenvalue == b->crit[c].eigenvalue);
            for (int q = 0; q < a->nunstable; q++)
                assert_true(a->unstable[q][0] == b->unstable[q][0] && a->unstable[q][1] == b->unstable[q][1]);
        }
        trike_vary_free(&w);
    }
    trike_vary_free(&v);
    /* errors: the same key twice, no axis */
    trike_vary_axis same[2] = {ax[0], ax[0]};
    assert_int_equal(trike_vary_run(base, same, 2, us, ns, &so, &v, &d), TRIKE_EINVAL);
    assert_int_equal(trike_vary_run(base, ax, 0, us, ns, &so, &v, &d), TRIKE_EINVAL);
    trike_model_free(base);
    /* the CLI */
    static char out[1 << 17], err[2048];
    const char *j[] = {"sweep", "--vary", "steering.damping=0:3:3", "--vary", "steering.column_stiffness=500:4000:3",
                       "--speeds", "1:20:30", "-f", "json", NULL};
    assert_int_equal(ts_run_cli(j, out, sizeof out, err, sizeof err), 0);
    assert_non_null(strstr(out, "\"axes\": ["));
    assert_non_null(strstr(out, "\"key\": \"steering.column_stiffness\""));
    assert_non_null(strstr(out, "\"onset\": "));
    char png[] = "/tmp/trike-test-XXXXXX.png";
    close(mkstemps(png, 4));
    const char *p[] = {"sweep", "--vary", "steering.damping=0:3:3", "--vary", "steering.column_stiffness=500:4000:3",
                       "--speeds", "1:20:30", "--plot", png, "-o", "/dev/null", NULL};
    assert_int_equal(ts_run_cli(p, out, sizeof out, err, sizeof err), 0);
    FILE *f = fopen(png, "rb");
    assert_non_null(f);
    unsigned char sig[8] = {0};
    assert_int_equal(fread(sig, 1, 8, f), 8);
    fclose(f);
    assert_true(sig[1] == 'P' && sig[2] == 'N' && sig[3] == 'G');
    unlink(png);
    static const struct {
        const char *args[12], *needle;
    } bad[] = {
        {{"sweep", "--vary", "a=1:2:2", "--vary", "b=1:2:2", "--vary", "c=1:2:2", NULL}, "at most 2 --vary"},
        {{"sweep", "--vary", "steering.trail=0.06:0.08:2", "--shard", "1/2", "-f", "csv", NULL}, "written as JSON"},
        {{"sweep", "--vary", "steering.trail=0.06:0.08:2", "--shard", "3/3", NULL}, "cannot make 3 shards"},
        {{"sweep", "--vary", "steering.trail=1:2:2", "--vary", "steering.trail=1:2:2", NULL}, "given twice"},
        {{"sweep", "--vary", "steering.trail=0.06:0.08", NULL}, "expected KEY=A:B:N"},
        {{"sweep", "--vary", "steering.trail=normal:0.07:0.01", NULL}, "goes with --sample"},
        {{"sweep", "--vary", "steering.trail=0.06:0.08:2", "--sample", "10", NULL}, "each --vary is a distribution"},
        {{"sweep", "--vary", "steering.trail=normal:0.07:-1", "--sample", "10", NULL}, "deviation must be >= 0"},
        {{"sweep", "--vary", "steering.trail=uniform:0.08:0.07", "--sample", "10", NULL}, "must not exceed"},
        {{"sweep", "--sample", "10", NULL}, "go with --vary"},
        {{"sweep", "--vary", "steering.trail=normal:0.07:0.01", "--seed", "3", NULL}, "goes with --sample"},
        {{"sweep", "--vary", "steering.trail=normal:0.07:0.01", "--sample", "0", NULL}, "expected 1.."},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        int rc = ts_run_cli(bad[i].args, out, sizeof out, err, sizeof err);
        if (rc != 2 || !strstr(err, bad[i].needle))
            fail_msg("case %zu: exit %d, '%s' (wanted '%s')", i, rc, err, bad[i].needle);
    }
}

/* The benchmark bicycle's self-stable window through --vary's unstable intervals: at its own
 * M11 (an override equal to the file's value) the speeds 0.1..10 m/s are unstable below the
 * weave speed 4.29238253634111 m/s and above the capsize speed 6.02426201538837 m/s (Meijaard
 * et al. 2007, tests/data/meijaard-2007.json), each end refined to 1e-12 by the sweep: 2e-12
 * relative (the refinement's tolerance, twice); and a real pair merging into the weave pair does not leave a mode counted twice
 * (the interval ends at the weave speed) */
static void test_vary_bicycle_window(void **state)
{
    (void)state;
    trike_vary_axis ax = {"M.1.1", 80.81722, 80.81722, 1, TRIKE_VARY_GRID};
    double us[100];
    for (int i = 0; i < 100; i++)
        us[i] = 0.1 + 9.9 * i / 99.0;
    trike_sweep_opts so = {2, 10, 1e-12, 0, NULL, NULL};
    trike_vary v;
    trike_diag d;
    trike_model *base;
    assert_int_equal(trike_model_read_file(TRIKE_TEST_DATA "/bicycle-benchmark.yaml", NULL, 0, &base, &d), TRIKE_OK);
    assert_int_equal(trike_vary_run(base, &ax, 1, us, 100, &so, &v, &d), TRIKE_OK);
    trike_model_free(base);
    assert_int_equal(v.npts, 1);
    const trike_vary_point *pt = &v.pt[0];
    assert_int_equal(pt->nunstable, 2);
    const double weave = 4.29238253634111, capsize = 6.02426201538837;
    print_message("bicycle window: unstable [%.15g, %.15g] and [%.15g, %.15g]\n", pt->unstable[0][0],
                  pt->unstable[0][1], pt->unstable[1][0], pt->unstable[1][1]);
    assert_true(pt->unstable[0][0] == 0.1 && pt->onset == 0.1);
    assert_true(fabs(pt->unstable[0][1] - weave) <= 2e-12 * weave);
    assert_true(fabs(pt->unstable[1][0] - capsize) <= 2e-12 * capsize);
    assert_true(pt->unstable[1][1] == 10.0);
    trike_vary_free(&v);
}


/* a study written to memory as JSON */
static char *study_json(const trike_vary *v, size_t *len)
{
    char *buf = NULL;
    FILE *fp = open_memstream(&buf, len);
    assert_non_null(fp);
    assert_int_equal(trike_io_write_vary(v, TRIKE_FORMAT_JSON, fp), TRIKE_OK);
    fclose(fp);
    return buf;
}

/* issue 28: Monte Carlo over a damping c ~ normal(m, s) of q'' + c q' + 4 q = 0, unstable
   exactly when c < 0: the probability Phi(-m/s) lies in the study's own 95 % interval; two
   threads and three shards merged give the single run's bytes; merge refuses another seed, a
   missing shard and an edited point */
static void test_sample_closed_form(void **state)
{
    (void)state;
    trike_model *m;
    trike_diag d;
    assert_int_equal(trike_model_read_file(TRIKE_TEST_DATA "/damped-oscillator.yaml", NULL, 0, &m, &d), TRIKE_OK);
    const double us[3] = {1.0, 2.0, 3.0};
    const double ratio[4] = {0.0, 0.5, 1.0, 2.0};
    trike_sweep_opts so = {2, 10, 1e-12, 0, NULL, NULL};
    for (int c = 0; c < 4; c++) {
        trike_vary_axis ax = {"C.1.1", ratio[c] * 0.3, 0.3, 0, TRIKE_VARY_NORMAL};
        trike_vary v;
        assert_int_equal(trike_vary_run_part(m, &ax, 1, 4000, 11, us, 3, &so, 0, -1, &v, &d), TRIKE_OK);
        trike_vary_summary sm;
        trike_vary_summarize(&v, &sm);
        const double P = 0.5 * erfc(ratio[c] / sqrt(2.0));
        printf("m/s = %g: P = %.4f, estimate %.4f in [%.4f, %.4f]\n", ratio[c], P, sm.p_any, sm.ci_any[0], sm.ci_any[1]);
        assert_true(sm.n == 4000 && sm.ci_any[0] <= P && P <= sm.ci_any[1]);
        for (int i = 0; i < v.npts; i++) /* each sample: unstable exactly when its damping is negative */
            assert_int_equal(v.pt[i].unstable_any, v.pt[i].value[0] < 0.0);
        trike_vary_free(&v);
    }
    /* the Wilson interval against independent values (k = 1 of 10: [0.0178762131, 0.4041500268];
       0 of 40: upper end 0.0876216012; scipy-free: the closed formula evaluated by hand in
       Python's decimal module) */
    trike_vary syn = {0};
    trike_vary_point pts[40];
    memset(pts, 0, sizeof pts);
    syn.pt = pts;
    syn.npts = 10;
    pts[3].unstable_any = 1;
    trike_vary_summary ws;
    trike_vary_summarize(&syn, &ws);
    assert_true(fabs(ws.ci_any[0] - 0.0178762131) < 1e-9 && fabs(ws.ci_any[1] - 0.4041500268) < 1e-9);
    pts[3].unstable_any = 0;
    syn.npts = 40;
    trike_vary_summarize(&syn, &ws);
    assert_true(ws.ci_any[0] == 0.0 && fabs(ws.ci_any[1] - 0.0876216012) < 1e-9);
    /* threads and shards: the same bytes */
    trike_vary_axis ax = {"C.1.1", 0.3, 0.3, 0, TRIKE_VARY_NORMAL};
    trike_vary one, sh[3], merged, other;
    trike_sweep_opts s1 = {1, 10, 1e-12, 0, NULL, NULL};
    assert_int_equal(trike_vary_run_part(m, &ax, 1, 500, 3, us, 3, &s1, 0, -1, &one, &d), TRIKE_OK);
    size_t n1, n2, n3;
    char *j1 = study_json(&one, &n1);
    trike_vary two;
    assert_int_equal(trike_vary_run_part(m, &ax, 1, 500, 3, us, 3, &so, 0, -1, &two, &d), TRIKE_OK);
    char *j2 = study_json(&two, &n2);
    assert_true(n1 == n2 && !memcmp(j1, j2, n1));
    for (int k = 0; k < 3; k++) {
        long first, count;
        trike_vary_shard_range(500, k, 3, &first, &count);
        assert_int_equal(trike_vary_run_part(m, &ax, 1, 500, 3, us, 3, &s1, first, count, &sh[k], &d), TRIKE_OK);
        sh[k].prov.present = 1;
        sh[k].prov.shard = k + 1;
        sh[k].prov.nshard = 3;
    }
    /* another seed's shard, a missing shard, an edited point: refused */
    long f2, c2;
    trike_vary_shard_range(500, 1, 3, &f2, &c2);
    assert_int_equal(trike_vary_run_part(m, &ax, 1, 500, 4, us, 3, &s1, f2, c2, &other, &d), TRIKE_OK);
    other.prov = sh[1].prov;
    trike_vary mix[3] = {sh[0], other, sh[2]};
    assert_int_equal(trike_vary_merge(mix, 3, &merged, &d), TRIKE_EINVAL);
    assert_non_null(strstr(d.message, "different studies"));
    other.seed = 3; /* the seed claimed, the values not: the points are checked */
    mix[1] = other;
    assert_int_equal(trike_vary_merge(mix, 3, &merged, &d), TRIKE_EINVAL);
    assert_non_null(strstr(d.message, "values"));
    assert_int_equal(trike_vary_merge(sh, 2, &merged, &d), TRIKE_EINVAL);
    assert_non_null(strstr(d.message, "missing"));
    trike_vary_free(&other);
    assert_int_equal(trike_vary_merge(sh, 3, &merged, &d), TRIKE_OK);
    for (int k = 0; k < 3; k++)
        trike_vary_free(&sh[k]);
    merged.prov = one.prov;
    char *j3 = study_json(&merged, &n3);
    assert_true(n1 == n3 && !memcmp(j1, j3, n1));
    free(j1);
    free(j2);
    free(j3);
    trike_vary_free(&merged);
    trike_vary_free(&one);
    trike_vary_free(&two);
    trike_model_free(m);
}


/* issue 29 item 12: a shard edited after trike wrote it (speeds removed, a speed changed, a
   critical speed injected) no longer matches the digest its provenance records: refused */
static void test_shard_digest(void **state)
{
    (void)state;
    static char out[1 << 16], err[2048];
    char dir[] = "/tmp/trike-digest-XXXXXX";
    assert_non_null(mkdtemp(dir));
    char p1[64], p2[64], bad[64];
    snprintf(p1, sizeof p1, "%s/p1.json", dir);
    snprintf(p2, sizeof p2, "%s/p2.json", dir);
    snprintf(bad, sizeof bad, "%s/bad.json", dir);
    /* the bicycle: its second shard holds the capsize speed, so the third edit has one to change */
    const char *a1[] = {"sweep", TRIKE_TEST_DATA "/bicycle-benchmark.yaml", "--speeds", "0.5:10:200", "--shard", "1/2", "-o", p1, NULL};
    const char *a2[] = {"sweep", TRIKE_TEST_DATA "/bicycle-benchmark.yaml", "--speeds", "0.5:10:200", "--shard", "2/2", "-o", p2, NULL};
    assert_int_equal(ts_run_cli(a1, out, sizeof out, err, sizeof err), 0);
    assert_int_equal(ts_run_cli(a2, out, sizeof out, err, sizeof err), 0);
    FILE *f = fopen(p2, "rb");
    assert_non_null(f);
    static char text[1 << 22];
    const size_t n = fread(text, 1, sizeof text - 1, f);
    fclose(f);
    text[n] = '\0';
    for (int edit = 0; edit < 3; edit++) {
        static char t2[1 << 22];
        memcpy(t2, text, n + 1);
        char *sp = strstr(t2, "\"speeds\": [\n") + 12;
        if (edit == 0) { /* the first speed's line gone: one speed fewer (the branches keep theirs) */
            char *nl = strchr(sp, '\n');
            memmove(sp, nl + 1, strlen(nl + 1) + 1);
        } else if (edit == 1) { /* the third speed changed */
            char *l3 = strchr(strchr(sp, '\n') + 1, '\n') + 1;
            l3[strspn(l3, " ")] = '9';
        } else { /* a critical speed's speed changed: "speed": X -> 9X */
            char *cs = strstr(t2, "\"critical_speeds\"");
            char *s = cs ? strstr(cs, "\"speed\": ") : NULL;
            assert_non_null(s); /* the edit happens */
            s[9] = s[9] == '7' ? '8' : '7';
        }
        f = fopen(bad, "wb");
        fwrite(t2, 1, strlen(t2), f);
        fclose(f);
        const char *m[] = {"merge", TRIKE_TEST_DATA "/bicycle-benchmark.yaml", p1, bad, "-o", "/dev/null", NULL};
        const int rc = ts_run_cli(m, out, sizeof out, err, sizeof err);
        if (rc != 2 || !strstr(err, "digest"))
            fail_msg("edit %d: merge exit %d, '%s'", edit, rc, err);
    }
    const char *ok[] = {"merge", TRIKE_TEST_DATA "/bicycle-benchmark.yaml", p1, p2, "-o", "/dev/null", NULL};
    assert_int_equal(ts_run_cli(ok, out, sizeof out, err, sizeof err), 0);
    unlink(p1);
    unlink(p2);
    unlink(bad);
    rmdir(dir);
}

/* A steering damping of 1e20 (issue 29 item 16): the eigenvalues' rounding level is
 * 64 eps max|lambda| = 1.6e6, far above every eigenvalue but the locked steer's, so no real
 * part below it is a critical speed (the sweep found thousands: zero eigenvalues flickering at
 * 1e-12 + 0i, a noise pair of 1e3 splitting and merging); and the labels are carried from the
 * reference along its parameters (a geometric path, the noise below the level not bisected),
 * so every one is one of the reference's names (the budget of solves ran out and the shapes
 * named "roll" and "yaw/sideslip 3", names the reference does not have). */
static void test_stiff_damping(void **state)
{
    (void)state;
    trike_model *m0, *m;
    trike_diag d;
    assert_int_equal(trike_model_read_default(NULL, 0, &m0, &d), TRIKE_OK);
    assert_int_equal(trike_model_with_param(m0, "steering.damping", 1e20, &m, &d), TRIKE_OK);
    double us[20];
    for (int k = 0; k < 20; k++)
        us[k] = 1.0 + k;
    trike_sweep_opts so = {1, 10, 1e-12, 0, NULL, NULL};
    trike_sweep sw;
    assert_int_equal(trike_sweep_run(m, us, 20, &so, &sw, &d), TRIKE_OK);
    if (sw.ncrit != 0)
        fail_msg("%d critical speeds below the rounding level, the first at %.17g m/s", sw.ncrit, sw.crit[0].speed);
    trike_sweep_free(&sw);

    /* and a crossing is not hidden by the level: an oscillator's damping -0.005 + 0.001 u
       beside a mode at -1e10 (level 1.4e-4) crosses at u = 5 whatever the grid (on 100 speeds
       the points either side, Re = -+5e-5, are both within the level: it was lost) */
    trike_model *st;
    assert_int_equal(trike_model_read_file(TRIKE_TEST_DATA "/stiff-oscillator.yaml", NULL, 0, &st, &d), TRIKE_OK);
    const int grids[3] = {11, 100, 1000};
    for (int g = 0; g < 3; g++) {
        const int ng = grids[g];
        double *ug = malloc((size_t)ng * sizeof *ug);
        for (int k = 0; k < ng; k++)
            ug[k] = 10.0 * k / (ng - 1);
        trike_sweep sg;
        assert_int_equal(trike_sweep_run(st, ug, ng, &so, &sg, &d), TRIKE_OK);
        if (sg.ncrit != 1 || sg.crit[0].kind != TRIKE_CRIT_DESTABILISING || !(fabs(sg.crit[0].speed - 5.0) <= 1e-10))
            fail_msg("%d speeds: %d critical speeds, the first at %.17g", ng, sg.ncrit, sg.ncrit ? sg.crit[0].speed : NAN);
        trike_sweep_free(&sg);
        free(ug);
    }
    trike_model_free(st);

    trike_model_modes *r0, *r;
    trike_modes_report p0, p;
    assert_int_equal(trike_model_modes_alloc(m0, &r0), TRIKE_OK);
    assert_int_equal(trike_model_modes_alloc(m, &r), TRIKE_OK);
    assert_int_equal(trike_model_modes_at(r0, 8.33, &p0, &d), TRIKE_OK);
    assert_int_equal(trike_model_modes_at(r, 8.33, &p, &d), TRIKE_OK);
    for (int k = 0; k < p.modes->count; k++) {
        int known = 0;
        for (int q = 0; q < p0.modes->count && !known; q++) {
            const size_t len = strlen(p0.mode_labels[q]);
            known = !strncmp(p.mode_labels[k], p0.mode_labels[q], len) &&
                    (p.mode_labels[k][len] == '\0' || p.mode_labels[k][len] == ' ');
        }
        if (!known)
            fail_msg("mode %d at a damping of 1e20 is \"%s\", no name of the reference's", k + 1, p.mode_labels[k]);
    }
    trike_model_modes_free(r);
    trike_model_modes_free(r0);
    trike_model_free(m);
    trike_model_free(m0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bicycle),
        cmocka_unit_test(test_crossing_and_veering),
        cmocka_unit_test(test_critical_on_grid_point),
        cmocka_unit_test(test_threads),
        cmocka_unit_test(test_shard_merge),
        cmocka_unit_test(test_continuation_accuracy),
        cmocka_unit_test(test_json_round_trip),
        cmocka_unit_test(test_spooled),
        cmocka_unit_test(test_long_numbers),
        cmocka_unit_test(test_shard_too_large),
        cmocka_unit_test(test_vary_map),
        cmocka_unit_test(test_vary_bicycle_window),
        cmocka_unit_test(test_sample_closed_form),
        cmocka_unit_test(test_shard_digest),
        cmocka_unit_test(test_stiff_damping),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
