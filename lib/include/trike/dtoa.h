/* trike/dtoa.h - shortest round-trip decimal text of a double
 *
 * trike_dtoa writes the decimal with the fewest significant digits that strtod reads back as
 * exactly v (of several such, the one closest to v; ties to an even last digit), by
 * Giulietti's Schubfach method: R. Giulietti, "The Schubfach way to render doubles" (2020,
 * revised 2022), with 126-bit powers of ten (lib/io/dtoa_table.py writes them). Every text
 * writer of trike prints exact numbers through it (docs/file-format.md, "Numbers").
 *
 * Layout, the one C's %g gives at P = max(15, digits) significant digits: fixed notation for
 * decimal exponents -5 < X < P, otherwise d.ddde+XX (two exponent digits at least); no
 * trailing zeros, no trailing point. So the text is the shortest of %.15g, %.16g, %.17g that
 * reads back exactly, except in the rare cases where that form is not the closest of the
 * shortest (docs/file-format.md). -0 prints as "-0"; non-finite values as "inf", "-inf",
 * "nan". Thread-safe, allocates nothing.
 */
#ifndef TRIKE_DTOA_H
#define TRIKE_DTOA_H

#include <stddef.h>

#include "trike/export.h"

#ifdef __cplusplus
extern "C" {
#endif
TRIKE_API_BEGIN

#define TRIKE_DTOA_SIZE 32 /* bytes buf needs: "-2.2250738585072014e-308" and its NUL fit */

/* Writes the text of v and a NUL into buf; returns its length (without the NUL). */
size_t trike_dtoa(double v, char *buf);

/* The decimal itself: v = +-digits 10^exp10 with digits free of trailing zeros (0 for v = 0).
 * Returns 0 for a finite v, -1 for inf/nan (digits and exp10 then 0). *neg: the sign bit. */
int trike_dtoa_decimal(double v, unsigned long long *digits, int *exp10, int *neg);

TRIKE_API_END
#ifdef __cplusplus
}
#endif
#endif
