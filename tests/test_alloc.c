/* Fault injection: the whole read-evaluate-analyse-write pipeline is run again and again,
 * with the k-th allocation made by trike's own code failing, for k = 1, 2, ... until a run
 * makes no failing allocation. Every run must end in TRIKE_OK or TRIKE_ENOMEM (never a
 * crash), and under AddressSanitizer none may leak. libfyaml's and OpenBLAS's internal
 * allocations are not wrapped (they are shared libraries); their failures surface through
 * their own return values, which trike checks. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "cli_parse.h"
#include "support.h"

void *__real_malloc(size_t n);
void *__real_calloc(size_t k, size_t n);
void *__real_realloc(void *p, size_t n);

static long counter, fail_at = -1;
static int failed;

static int should_fail(void)
{
    counter++;
    if (counter == fail_at) {
        failed = 1;
        return 1;
    }
    return 0;
}

void *__wrap_malloc(size_t n) { return should_fail() ? NULL : __real_malloc(n); }
void *__wrap_calloc(size_t k, size_t n) { return should_fail() ? NULL : __real_calloc(k, n); }
void *__wrap_realloc(void *p, size_t n) { return should_fail() ? NULL : __real_realloc(p, n); }

static const char text[] = "format: trike/1\nkind: second_order\nspeed: 2\n"
                           "coordinates: [a, b]\ninputs: [f]\n"
                           "M: [[2.0, 0.5], [0.5, 1.0]]\nC: {1: [[0.3, -0.1], [0.2, 0.4]]}\n"
                           "K: [[50, -10], [-10, 30]]\nF: [[1], [0]]\n";

static const char ss_text[] = "format: trike/1\nkind: state_space\n"
                              "A: [[0, 1], [-4, -0.4]]\nB: [[0], [1]]\nE: [[1, 0], [0, 2]]\n";

/* a baseline of the default model that test_three_wheeler checks and updates in place (one
   mode with a shape, one without, a margin, a comment, a --set recorded) */
static char baseline_path[64];
static const char baseline_text[] =
    "format: trike-check/1\nmodel: default  # the embedded vehicle\nreport_new_modes: false\nmodes:\n"
    "  - {speed: 5, label: weave, frequency_hz: 1.1, damping: 0.3, shape: {steer: [1, 0], roll: [0.6, -110]}}\n"
    "  - speed: 5\n    label: wobble\n    frequency_hz: 5.8\n    damping: 0.1\n"
    "margins:\n  - {input: T_steer, output: yaw_rate, speed: 5, gm_db: 40}\n";

/* the baseline checked with an override and updated in place */
static int check_baseline(FILE *sink)
{
    trike_check_result res;
    const trike_override set = {"steering.trail", "0.06"};
    int rc = trike_check_run(baseline_path, &set, 1, &res, sink, NULL);
    if (rc == TRIKE_OK)
        trike_check_free(&res);
    return rc;
}

/* src NULL: the baseline check alone */
static int pipeline(const char *src, FILE *sink)
{
    if (!src)
        return check_baseline(sink);
    trike_model *m = NULL;
    trike_eval *ev = NULL;
    trike_modal_ws *ws = NULL;
    trike_modes modes = {0};
    trike_override ov[] = {{"speed", "3"}, {"name", "x"}};
    int rc = trike_model_read_string(src, strlen(src), "t.yaml", ov, 2, &m, NULL);
    if (rc == TRIKE_OK) rc = trike_eval_alloc(m, &ev);
    if (rc == TRIKE_OK) rc = trike_modal_ws_alloc(&ws, trike_model_nstates(m));
    if (rc == TRIKE_OK) rc = trike_modes_alloc(&modes, trike_model_nstates(m), trike_model_ncoords(m));
    const trike_ss *sys = NULL;
    if (rc == TRIKE_OK) rc = trike_eval_at(ev, 3.0, &sys, NULL);
    if (rc == TRIKE_OK) rc = trike_modal(&sys->A, 0, &modes, ws);
    /* what the analyses say about the modes, for the writer */
    trike_mode_dominance *dom = rc == TRIKE_OK ? calloc((size_t)modes.count + 1, sizeof *dom) : NULL;
    trike_label *lab = rc == TRIKE_OK ? calloc((size_t)modes.count + 1, sizeof *lab) : NULL;
    if (rc == TRIKE_OK && (!dom || !lab))
        rc = TRIKE_ENOMEM;
    if (rc == TRIKE_OK)
        trike_model_modes_dominance(m, &modes, dom);
    if (rc == TRIKE_OK) rc = trike_model_label_modes(m, 3.0, &modes, lab);
    trike_modes_report rep = {.speed = 3.0, .modes = &modes, .coords = m ? trike_model_coords(m) : NULL, .labels = m ? trike_model_labels(m) : NULL, .mode_labels = lab, .dominance = dom};
    for (int f = 0; rc == TRIKE_OK && f < 4; f++)
        rc = trike_io_write_modes(&rep, 1, (trike_format)f, sink);
    for (int f = 0; rc == TRIKE_OK && f < 4; f++)
        rc = trike_io_write_info(m, (trike_format)f, sink);
    double *u = NULL;
    int nu;
    if (rc == TRIKE_OK) rc = cli_parse_speeds("1:5:9", &u, &nu);
    free(u);
    /* transfer function, Bode data, margins and their writers */
    trike_tf_ws *tws = NULL;
    trike_tf tf = {0};
    trike_freq_ws *fw = NULL;
    trike_bode bode = {0};
    trike_margins_ws *mws = NULL;
    trike_margins mg = {0};
    double w[3] = {0.1, 1.0, 10.0};
    if (rc == TRIKE_OK) rc = trike_tf_ws_alloc(&tws, sys->n, sys->m, sys->p);
    if (rc == TRIKE_OK) rc = trike_tf_alloc(&tf, sys->n);
    if (rc == TRIKE_OK) rc = trike_tf_compute(sys, 0, 0, &tf, tws);
    if (rc == TRIKE_OK) rc = trike_freq_ws_alloc(&fw, sys->n, sys->m, sys->p);
    if (rc == TRIKE_OK) rc = trike_freq_setup(sys, fw);
    if (rc == TRIKE_OK) rc = trike_bode_alloc(&bode, 3, sys->m, sys->p);
    if (rc == TRIKE_OK) rc = trike_bode_compute(&tf, fw, w, 3, &bode);
    if (rc == TRIKE_OK) rc = trike_margins_ws_alloc(&mws, sys->n, sys->m, sys->p);
    if (rc == TRIKE_OK) rc = trike_margins_alloc(&mg, sys->n);
    if (rc == TRIKE_OK) rc = trike_margins_compute(sys, 0, 0, &mg, mws);
    trike_channel_info ch = {3.0, "in", "out", NULL, NULL, NULL, NULL};
    for (int f = 0; rc == TRIKE_OK && f < 4; f++) {
        rc = trike_io_write_tf(&tf, &ch, (trike_format)f, sink);
        if (rc == TRIKE_OK) rc = trike_io_write_bode(&bode, &ch, (trike_format)f, sink);
        if (rc == TRIKE_OK) rc = trike_io_write_margins(&mg, &ch, 1, (trike_format)f, sink);
    }
    if (rc == TRIKE_OK) rc = cli_parse_freqs("0.1:10:5", 0, &u, &nu);
    if (rc == TRIKE_OK)
        free(u);
    /* the sweep (in memory on two threads, and spooled), its writers; a step response; for
       the vehicle kinds a ride over a bump and the limits; a fresh baseline */
    const double us[5] = {1.0, 2.0, 3.0, 4.0, 5.0};
    for (int spool = 0; rc == TRIKE_OK && spool < 2; spool++) {
        trike_sweep sw = {0};
        trike_sweep_opts so = {2, 10, 1e-12, spool, NULL, NULL};
        rc = trike_sweep_run(m, us, 5, &so, &sw, NULL);
        for (int f = 0; rc == TRIKE_OK && f < 4; f++)
            rc = trike_io_write_sweep(&sw, (trike_format)f, sink);
        trike_sweep_free(&sw);
    }
    trike_sim_ws *sim = NULL;
    double *y = NULL;
    if (rc == TRIKE_OK) rc = trike_sim_ws_alloc(&sim, sys->n, sys->m, sys->p);
    if (rc == TRIKE_OK) rc = trike_sim_discretize(sys, 0.01, sim);
    if (rc == TRIKE_OK) rc = (y = malloc((size_t)50 * sys->p * sizeof *y)) ? TRIKE_OK : TRIKE_ENOMEM;
    if (rc == TRIKE_OK) rc = trike_sim_step(sim, 0, 50, y);
    free(y);
    trike_sim_ws_free(sim);
    const trike_kind kind = m ? trike_model_kind(m) : TRIKE_KIND_STATE_SPACE;
    if (rc == TRIKE_OK && (kind == TRIKE_KIND_THREE_WHEELER || kind == TRIKE_KIND_QUARTER_CAR)) {
        trike_road road;
        char msg[256];
        trike_ride ride = {0};
        rc = trike_road_parse("haversine:height=0.05,length=2", 3.0, &road, msg, sizeof msg);
        if (rc == TRIKE_EINVAL && strstr(msg, "memory"))
            rc = TRIKE_ENOMEM;
        if (rc == TRIKE_OK) {
            rc = trike_ride_run(m, 3.0, &road, 0.005, 200, &ride, NULL);
            if (rc == TRIKE_OK) rc = trike_io_write_ride(&ride, 3.0, TRIKE_FORMAT_JSON, sink);
            trike_ride_free(&ride);
            trike_road_free(&road);
        }
    }
    if (rc == TRIKE_OK && kind == TRIKE_KIND_THREE_WHEELER) {
        trike_limits lim;
        rc = trike_limits_compute(m, 3.0, 20.0, NULL, 0, &lim);
        if (rc == TRIKE_OK) rc = trike_io_write_limits(&lim, TRIKE_FORMAT_JSON, sink);
    }
    if (rc == TRIKE_OK) rc = trike_check_init(m, "default", us, 2, sink);
    if (rc == TRIKE_OK && baseline_path[0])
        rc = check_baseline(sink);
    trike_margins_free(&mg);
    trike_margins_ws_free(mws);
    trike_bode_free(&bode);
    trike_freq_ws_free(fw);
    trike_tf_free(&tf);
    trike_tf_ws_free(tws);
    trike_modes_free(&modes);
    free(dom);
    free(lab);
    trike_modal_ws_free(ws);
    trike_eval_free(ev);
    trike_model_free(m);
    return rc;
}

/* Every allocation failed in turn; a pipeline with more than 3000 (a vehicle's, with its
   sweep, ride and limits: 16000) has its first 300 and then 300 spread evenly over the rest
   failed, which keeps the run to seconds and still reaches every phase. */
static void run_all(const char *src)
{
    FILE *sink = fopen("/dev/null", "w");
    assert_non_null(sink);
    counter = 0;
    failed = 0;
    fail_at = -1;
    assert_int_equal(pipeline(src, sink), TRIKE_OK);
    const long total = counter, stride = total > 3000 ? (total - 300) / 300 + 1 : 1;
    long runs = 0;
    for (long k = 1; k <= total; k += k < 300 || stride == 1 ? 1 : stride, runs++) {
        counter = 0;
        failed = 0;
        fail_at = k;
        int rc = pipeline(src, sink);
        if (!failed)
            fail_msg("allocation %ld of %ld was not made the second time", k, total);
        if (rc != TRIKE_ENOMEM && rc != TRIKE_OK)
            fail_msg("allocation %ld failed: got %s, expected TRIKE_ENOMEM", k, trike_status_name(rc));
    }
    fail_at = -1;
    print_message("%ld allocations, %ld of them failed in turn\n", total, runs);
    assert_true(total > 10);
    fclose(sink);
}

static void test_second_order(void **state)
{
    (void)state;
    run_all(text);
}

static void test_descriptor(void **state)
{
    (void)state;
    run_all(ss_text);
}

/* the vehicle kinds: the default three-wheeler (its builder left trike_mat_alloc unchecked)
   and a quarter car */
static void test_three_wheeler(void **state)
{
    (void)state;
    snprintf(baseline_path, sizeof baseline_path, "/tmp/trike-alloc-%ld.yaml", (long)getpid());
    FILE *fp = fopen(baseline_path, "w");
    assert_non_null(fp);
    fputs(baseline_text, fp);
    fclose(fp);
    run_all(trike_model_default_text());
    run_all(NULL); /* the check and its in-place update, every allocation failed in turn */
    remove(baseline_path);
    baseline_path[0] = '\0';
}

static const char qc_text[] = "format: trike/1\nkind: quarter_car\nspeed: 8.33\nsprung_mass: 180\n"
                              "unsprung_mass: 22\nspring_stiffness: 12000\ndamping: 900\ntyre_stiffness: 150000\n";

static void test_quarter_car(void **state)
{
    (void)state;
    run_all(qc_text);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_second_order), cmocka_unit_test(test_descriptor),
                                       cmocka_unit_test(test_three_wheeler), cmocka_unit_test(test_quarter_car)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
