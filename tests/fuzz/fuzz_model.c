/* The model reader, then what every command does with a model: evaluation at the nominal
 * speed and twice it, a full modal analysis with labels, and a baseline written by
 * trike_check_init that must pass trike_check_run (--init then check). */
#include <math.h>
#include <string.h>
#include <unistd.h>
#include "fuzz.h"
#include "trike/trike.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    trike_model *m = NULL;
    trike_diag d = {0};
    int rc = trike_model_read_string((const char *)data, size, "fuzz.yaml", NULL, 0, &m, &d);
    if (rc != TRIKE_OK) {
        FZ_ASSERT(m == NULL, "a failed read returned a model");
        FZ_ONE_LINE(d.message);
        return 0;
    }
    const int n = trike_model_nstates(m);
    double u0 = 0.0;
    if (!trike_model_speed(m, &u0) || !(u0 > 0.0))
        u0 = 5.0;
    trike_eval *ev = NULL;
    trike_modal_ws *ws = NULL;
    trike_modes modes = {0};
    trike_label *labels = calloc((size_t)n + 1, sizeof *labels);
    int ok = n <= 64 && labels && trike_eval_alloc(m, &ev) == TRIKE_OK && trike_modal_ws_alloc(&ws, n) == TRIKE_OK &&
             trike_modes_alloc(&modes, n, trike_model_ncoords(m)) == TRIKE_OK;
    int analysed = 0;
    for (int k = 0; ok && k < 2; k++) {
        const double u = u0 * (k + 1);
        const trike_ss *sys;
        trike_diag de = {0};
        rc = trike_eval_at(ev, u, &sys, &de);
        if (rc != TRIKE_OK) {
            FZ_ONE_LINE(de.message[0] ? de.message : trike_strerror(rc));
            continue;
        }
        if (trike_modal(&sys->A, TRIKE_MODAL_FULL, &modes, ws) != TRIKE_OK)
            continue;
        analysed += k == 0;
        for (int i = 0; i < modes.count; i++)
            FZ_ASSERT(!isnan(creal(modes.mode[i].eigenvalue)) && !isnan(cimag(modes.mode[i].eigenvalue)),
                      "a NaN eigenvalue at %g m/s", u);
        trike_model_label_modes(m, u, &modes, labels);
    }
    /* --init, then check: a fresh baseline passes (the model read from the same bytes) */
    if (analysed) {
        char mpath[32], bpath[32];
        int mfd = fz_file(data, size, mpath);
        char *text = NULL;
        size_t len = 0;
        FILE *fp = mfd >= 0 ? open_memstream(&text, &len) : NULL;
        if (fp && trike_check_init(m, mpath, &u0, 1, fp) == TRIKE_OK) {
            fclose(fp);
            fp = NULL;
            int bfd = fz_file(text, len, bpath);
            trike_check_result res = {0};
            trike_diag dc = {0};
            if (bfd >= 0) {
                rc = trike_check_run(bpath, NULL, 0, &res, NULL, &dc);
                FZ_ASSERT(rc == TRIKE_OK, "check of a fresh baseline failed: %s", dc.message);
                FZ_ASSERT(res.nfail == 0, "a fresh baseline fails %d of its %d rows", res.nfail, res.nrows);
                trike_check_free(&res);
                close(bfd);
            }
        }
        if (fp)
            fclose(fp);
        free(text);
        if (mfd >= 0)
            close(mfd);
    }
    free(labels);
    trike_modes_free(&modes);
    trike_modal_ws_free(ws);
    trike_eval_free(ev);
    trike_model_free(m);
    return 0;
}
