/* Private: the rows of text, CSV and Markdown tables, for the writers that stream their rows
 * (io/sim_write.c) as well as for trike_table_write. */
#ifndef TRIKE_IO_TABLE_H
#define TRIKE_IO_TABLE_H

#include <stdio.h>
#include "trike/io.h"

/* display width of UTF-8 text (code points; '|' counts 2 in Markdown, where it is escaped) */
int trike_table_width(const char *s, trike_format fmt);
/* one CSV cell, quoted (RFC 4180) when it holds a comma, quote or line break */
void trike_csv_cell(FILE *fp, const char *s);
/* One row of nc cells: CSV, or text/Markdown padded to the column widths w (numeric columns
 * right-aligned, except in the header row). */
void trike_table_write_row(FILE *fp, trike_format fmt, int nc, const char *const *cells, const int *w,
                           const int *numeric, int header);
/* the line under a text or Markdown header (nothing for CSV) */
void trike_table_write_rule(FILE *fp, trike_format fmt, int nc, const int *w, const int *numeric);

#endif
