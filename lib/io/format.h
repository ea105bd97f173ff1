/* Private: number formatting shared by the writers. */
#ifndef TRIKE_IO_FORMAT_H
#define TRIKE_IO_FORMAT_H

#include <stddef.h>

/* digits for the exact form: the shortest text that reads back as v (trike/dtoa.h) */
#define TRIKE_FMT_EXACT 17

/* v with `digits` significant digits into buf, or exactly (trike_dtoa) for TRIKE_FMT_EXACT;
 * "inf"/"-inf" for infinities and "-" for NaN (a value that does not exist), never "nan";
 * -0 prints as 0. */
void trike_fmt_num(char *buf, size_t size, double v, int digits);

/* v as trike_fmt_num(buf, ., v, TRIKE_FMT_EXACT) prints it, into buf (TRIKE_DTOA_SIZE bytes)
 * without a size check, returning the length: for the writers' inner loops */
size_t trike_fmt_exact(char *buf, double v);

#endif
