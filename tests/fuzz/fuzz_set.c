/* --set: lines KEY=VALUE (at most 16) applied to the default model, which is then evaluated
 * and analysed at its nominal speed. */
#include <math.h>
#include <string.h>
#include "fuzz.h"
#include "trike/trike.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > 4096)
        return 0;
    char *text = malloc(size + 1);
    if (!text)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    trike_override ov[16];
    size_t nov = 0;
    for (char *line = text, *next; line && *line && nov < 16; line = next) {
        next = strchr(line, '\n');
        if (next)
            *next++ = '\0';
        char *eq = strchr(line, '=');
        if (!eq)
            continue;
        *eq = '\0';
        ov[nov].key = line;
        ov[nov++].value = eq + 1;
    }
    trike_model *m = NULL;
    trike_diag d = {0};
    int rc = trike_model_read_default(ov, nov, &m, &d);
    if (rc != TRIKE_OK) {
        FZ_ONE_LINE(d.message);
    } else {
        double u = 0.0;
        if (!trike_model_speed(m, &u) || !(u > 0.0))
            u = 5.0;
        trike_eval *ev = NULL;
        trike_modal_ws *ws = NULL;
        trike_modes modes = {0};
        const int n = trike_model_nstates(m);
        const trike_ss *sys;
        if (trike_eval_alloc(m, &ev) == TRIKE_OK && trike_modal_ws_alloc(&ws, n) == TRIKE_OK &&
            trike_modes_alloc(&modes, n, trike_model_ncoords(m)) == TRIKE_OK && trike_eval_at(ev, u, &sys, NULL) == TRIKE_OK &&
            trike_modal(&sys->A, TRIKE_MODAL_FULL, &modes, ws) == TRIKE_OK)
            for (int i = 0; i < modes.count; i++)
                FZ_ASSERT(!isnan(creal(modes.mode[i].eigenvalue)), "a NaN eigenvalue");
        trike_modes_free(&modes);
        trike_modal_ws_free(ws);
        trike_eval_free(ev);
        trike_model_free(m);
    }
    free(text);
    return 0;
}
