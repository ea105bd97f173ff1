/* Private: the modal workspace (lib/lti/modal.c), whose eigenvectors the sensitivities
 * (lib/lti/sensitivity.c) reuse. */
#ifndef TRIKE_LTI_MODAL_WS_H
#define TRIKE_LTI_MODAL_WS_H

#include <lapacke.h>

struct trike_modal_ws {
    int n;
    lapack_int lwork;
    double *a, *wr, *wi, *vl, *vr, *scale, *work;
    int have_vectors; /* the last trike_modal left both eigenvector sets in vl, vr */
};

#endif
