/* Private: which computed mode is which baseline mode (docs/ci.md "Matching modes"). */
#ifndef TRIKE_CHECK_MATCH_H
#define TRIKE_CHECK_MATCH_H

#include "io/baseline.h"

/* The modal assurance criterion of two recorded shapes, over the union of their
 * coordinates: |a^H b|^2 / (|a|^2 |b|^2), in [0, 1]; -1 when either is empty or zero. */
double trike_check_mac(const trike_bl_shape *a, const trike_bl_shape *b);

/* Pairs the baseline's modes bm[0..nb) (all at one speed) with the computed modes at that
 * speed (labels[k] and shapes[k] of modes->mode[k]): pair[i] = the mode of bm[i], or -1
 * (missing). The pairing minimises the sum of costs (optimal assignment) over the pairs
 * allowed: a pair is allowed when the labels agree or, where both have shapes, when the
 * shapes' MAC >= TRIKE_CHECK_MAC_MIN; it costs the eigenvalues' relative distance
 * |lambda - lambda_b| / max(|lambda|, |lambda_b|) (lambda_b from the row's frequency and
 * damping; with damping 0 the nearer of i w and +-w, as a neutral real mode has damping 0 too;
 * 2 where they overflow), plus 1 - MAC where both have shapes, plus
 * TRIKE_CHECK_RENAME_COST when the labels differ. TRIKE_OK, TRIKE_ENOMEM. */
#define TRIKE_CHECK_MAC_MIN 0.5
#define TRIKE_CHECK_RENAME_COST 0.01
int trike_check_match(const trike_bl_mode *const *bm, int nb, const trike_modes *modes, const trike_label *labels,
                      const trike_bl_shape *shapes, int *pair);

#endif
