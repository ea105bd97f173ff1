/* Poles of the 43 systems of statespace-octave.json (GNU Octave 7.3 control 3.4, SLICOT;
 * tests/data/README.md) to 1e-10 relative, matched without regard to order. Where an
 * eigenvalue is ill-conditioned the attainable accuracy is eps x cond x ||A|| (Golub & Van
 * Loan, 4th ed., 7.2.2) for Octave as for trike, so the tolerance is the larger of 1e-10 |p|
 * and 2 x that bound with trike's own condition estimate; poles at the origin (integrators)
 * are compared absolutely against 1e-10 ||A||. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include "support.h"

static void test_poles(void **state)
{
    (void)state;
    struct fy_document *doc = ts_load("statespace-octave.json");
    struct fy_node *cases = ts_at(fy_document_root(doc), "/cases");
    int ncases = ts_count(cases), loose = 0;
    assert_int_equal(ncases, 43);
    double worst_rel = 0.0;
    for (int c = 0; c < ncases; c++) {
        struct fy_node *cs = fy_node_sequence_get_by_index(cases, c);
        size_t len;
        const char *name = fy_node_get_scalar(ts_at(cs, "/name"), &len);
        trike_mat A;
        ts_matrix(ts_at(cs, "/A"), &A);
        int n = A.rows;
        struct fy_node *pn = ts_at(cs, "/poles");
        assert_int_equal(ts_count(pn), n);
        double complex *ref = malloc((size_t)n * sizeof *ref);
        assert_non_null(ref);
        for (int i = 0; i < n; i++)
            ref[i] = ts_complex(fy_node_sequence_get_by_index(pn, i));
        trike_modal_ws *ws;
        trike_modes modes;
        assert_int_equal(trike_modal_ws_alloc(&ws, n), TRIKE_OK);
        assert_int_equal(trike_modes_alloc(&modes, n, n), TRIKE_OK);
        assert_int_equal(trike_modal(&A, TRIKE_MODAL_FULL, &modes, ws), TRIKE_OK);
        double anorm = trike_mat_max_abs(&A) * n;
        /* each reference pole against its nearest computed one, each with its own bound */
        int *used = calloc((size_t)n, sizeof(int));
        for (int i = 0; i < n; i++) {
            int best = -1;
            double bd = INFINITY;
            for (int j = 0; j < n; j++)
                if (!used[j] && cabs(modes.eigenvalues[j] - ref[i]) < bd) {
                    bd = cabs(modes.eigenvalues[j] - ref[i]);
                    best = j;
                }
            used[best] = 1;
            /* the mode holding eigenvalue best: pairs occupy two slots */
            double cond = 1.0;
            double complex lam = modes.eigenvalues[best];
            for (int k = 0; k < modes.count; k++)
                if (modes.mode[k].eigenvalue == lam || conj(modes.mode[k].eigenvalue) == lam)
                    cond = modes.mode[k].cond;
            double mag = cabs(ref[i]);
            double tol_rel = 1e-10 * (mag > 1e-10 * anorm ? mag : anorm);
            double tol_cond = 2.0 * DBL_EPSILON * cond * anorm;
            double tol = tol_rel > tol_cond ? tol_rel : tol_cond;
            if (bd > tol_rel)
                loose++;
            if (!(bd <= tol))
                fail_msg("%.*s: pole %d (%.17g%+.17gi): error %.3g > tol %.3g (cond %.3g)",
                         (int)len, name, i, creal(ref[i]), cimag(ref[i]), bd, tol, cond);
            double rel = bd / (mag > 0 ? mag : anorm);
            if (rel > worst_rel)
                worst_rel = rel;
        }
        free(used);
        free(ref);
        trike_modes_free(&modes);
        trike_modal_ws_free(ws);
        trike_mat_free(&A);
    }
    print_message("43 systems: worst relative pole difference from Octave %.3g; %d poles "
                  "differ by more than 1e-10 relative (within eps x cond x ||A||)\n", worst_rel, loose);
    fy_document_destroy(doc);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_poles)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
