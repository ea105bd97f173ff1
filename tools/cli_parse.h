/* The CLI's parsers of command-line values (tools/cli_parse.c): speeds with units, speed
 * lists and ranges, frequency lists and ranges. They are the CLI's, not the library's: the
 * library takes numbers in SI units. */
#ifndef TRIKE_CLI_PARSE_H
#define TRIKE_CLI_PARSE_H

/* Parses a speed "8.33", "8.33m/s", "30km/h", "30 kph", "20 mph" into m/s. TRIKE_EINVAL. */
int cli_parse_speed(const char *s, double *u);
/* Parses a speed list "1,2,5" (each as cli_parse_speed) or a range "A:B:N" (N linearly
 * spaced points from A to B inclusive, units on A and B allowed; a unit written on one end
 * only, or on a list's last item only, is the whole range's or list's) into a newly allocated
 * array *u of *n speeds (free with free()). TRIKE_EINVAL, TRIKE_ENOMEM. */
int cli_parse_speeds(const char *s, double **u, int *n);
/* Parses frequencies: a list "0.5,1,2" or a range "A:B:N" (N log-spaced points from A to B,
 * both > 0), in Hz, or in rad/s when rad != 0; *w (rad/s) is newly allocated (free()).
 * TRIKE_EINVAL, TRIKE_ENOMEM. */
int cli_parse_freqs(const char *s, int rad, double **w, int *n);
/* The most points a range A:B:N gives: 10^7, 80 MB of values (a sweep of them spools 3.4 GB
 * for the default vehicle); more is refused before anything is allocated (the fuzzer found
 * 10^8, 800 MB a call, accepted). */
#define CLI_MAX_SPEEDS 10000000
#define CLI_MAX_FREQS 10000000

#endif
