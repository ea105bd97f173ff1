/* The design commands' shared options (tools/cli_design.c): --param KEY=LO:HI, the speed window
 * of --speed A:B[:N], and the own options each takes out of argv before the common parser. */
#ifndef TRIKE_TOOLS_CLI_DESIGN_H
#define TRIKE_TOOLS_CLI_DESIGN_H

#include "cli.h"

/* --param KEY=LO:HI (need_range), or KEY / KEY=LO:HI. -1, or the exit code after the message. */
int cli_parse_param(const char *s, int need_range, trike_design_param *p);
/* The speed window: --speed A:B or A:B:N (units as for --speed, a unit on one end the window's;
 * N the speeds of each sweep of the window, 2..2000), else half to twice the model's nominal
 * speed (1..20 m/s without one), N = *n as given. Checks u > 0 where the model needs it. -1, or the exit code. */
int cli_window(const cli_opts *o, const trike_model *model, double *umin, double *umax, int *n);

#endif
