/* Private: number formatting shared by the writers. */
#ifndef TRIKE_IO_FORMAT_H
#define TRIKE_IO_FORMAT_H

#include <stddef.h>

/* v with `digits` significant digits into buf; "inf"/"-inf" for infinities and "-" for NaN
 * (a value that does not exist), never "nan"; -0 prints as 0. */
void trike_fmt_num(char *buf, size_t size, double v, int digits);

#endif
