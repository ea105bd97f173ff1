/* Shared pieces of the trike subcommands: option parsing, model loading, output, errors. */
#ifndef TRIKE_TOOLS_CLI_H
#define TRIKE_TOOLS_CLI_H

#include <stdio.h>
#include "cli_parse.h"
#include "trike/trike.h"

enum { EXIT_OK = 0, EXIT_CHECK = 1, EXIT_USAGE = 2, EXIT_NUMERIC = 3 };

enum { CLI_MAX_SET = 64 };

typedef struct cli_opts {
    const char *cmd;
    const char *model_path; /* NULL: the embedded default */
    trike_format fmt;
    const char *out_path;   /* NULL: stdout */
    trike_override ov[CLI_MAX_SET];
    size_t nov;
    const char *speed;      /* --speed text or NULL */
    const char *input;      /* --input channel (name or 1-based index) or NULL */
    const char *output;     /* --output channel or NULL */
    const char *freq;       /* --freq or NULL */
    int rad;                /* --rad */
    double rtol;            /* --rtol: the frequency response's modal-path tolerance */
    const char *plot;       /* --plot FILE or NULL */
    const char *loop;       /* --loop camber | INPUT:OUTPUT:GAIN[,...] or NULL */
    int quiet;
    int strict; /* --strict: plausibility warnings are errors (exit 2) */
    FILE *out;
    char out_tmp[4096];     /* the temporary file -o writes, renamed onto out_final when done */
    char out_final[4096];   /* out_path, or the file it links to */
    char *out_buffer;       /* the stream buffer of a file output */
    int out_copy;           /* out_final has other hard links: the result is copied into it, not renamed */
} cli_opts;

/* Option flags a subcommand accepts beyond --format/-o/--set/-q/--help. */
enum { CLI_SPEED = 1, CLI_CHANNEL = 2, CLI_FREQ = 4, CLI_PLOT = 8, CLI_LOOP = 16 };

/* Parses argv[1..] (argv[0] is the subcommand). Returns -1 to go on, else an exit code
 * (0 after --help). */
int cli_parse(int argc, char **argv, cli_opts *o, unsigned accept, const char *usage);

/* "trike: " + message on stderr; returns EXIT_USAGE. */
int cli_fail(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
/* Prints a library diagnostic ("trike: file:line:col: message") and maps the status to an
 * exit code (2 for bad input, 3 for numerical failure). */
int cli_fail_diag(int status, const trike_diag *d);
/* Splits a comma-separated list in place into at most cap keys; the count, or -1 after
 * "trike: CMD: OPT takes at most CAP keys" on stderr. */
int cli_split_keys(char *list, const char **keys, int cap, const char *cmd, const char *opt);
/* cli_fail_diag for a plot: a write that failed (TRIKE_EIO) exits 3, like a failed -o. */
int cli_fail_plot(int status, const trike_diag *d);
/* The exit code for a library status. */
int cli_exit_code(int status);

/* Loads the model named by o (or the default), applying --set. Returns -1 or an exit code. */
int cli_load_model(const cli_opts *o, trike_model **model);

/* The speeds to analyse: --speed (one, a list or a range), else the model's nominal speed,
 * else 0 m/s. Checks u > 0 where the model needs it. Returns -1 or an exit code. */
int cli_speeds(const cli_opts *o, const trike_model *model, double **u, int *n);

/* The channel selected by --input/--output (default 1, 1) as 0-based indices. Returns -1 or
 * an exit code. */
int cli_channel(const cli_opts *o, const trike_model *model, int *input, int *output);

/* The channel named s (a name or a 1-based index) among names; -1 or the exit code after a
 * message with the nearest name. what: "input" or "output". */
int cli_find_channel(const char *what, const char *s, const trike_names *names, int *idx);

/* tools/cli_loop.c. --loop: sets the loop up on the model (called by cli_load_model); -1 or
 * the exit code after the message. */
int cli_loop_setup(const cli_opts *o, const trike_model *model);
/* The system at speed u: the model's, or with --loop the loop's (one channel, 0 -> 0). */
int cli_eval(trike_eval *ev, double u, const trike_ss **sys, trike_diag *d);
/* The channel's names: the model's, or the loop's. */
const char *cli_input_name(const trike_model *model, int in);
/* With no MODEL, a model waiting on standard input is named on stderr, not read. */
void cli_stdin_unread_note(void);
/* The --loop law as a title shows it ("T_steer = -300 steer"), NULL without --loop. */
const char *cli_loop_law(void);
const char *cli_output_name(const trike_model *model, int out);

/* --t 0:T:N: N uniform samples from 0 to T seconds (time: no speed units), 2 <= N <=
 * CLI_MAX_SAMPLES. 0, or -1 when s is not such a grid. */
#define CLI_MAX_SAMPLES 100000000
int cli_parse_time_grid(const char *s, double *tend, int *nt);

/* The state-space system at one speed (the first of --speed, or the nominal one), with ev
 * allocated here. Returns -1 or an exit code; *u gets the speed. */
int cli_system_at(const cli_opts *o, const trike_model *model, trike_eval **ev,
                  const trike_ss **sys, double *u);

/* Opens o->out (the --output file or stdout). Returns -1 or an exit code. */
int cli_open_output(cli_opts *o);
/* Closes the output; returns code, or EXIT_NUMERIC (3) when writing failed. A file given with
 * -o is written to a temporary file in its directory, flushed and checked, then renamed onto
 * it: a failure (or a code other than EXIT_OK) leaves the old file as it was. */
int cli_close_output(cli_opts *o, int code);
/* cli_close_output after a writer that returned rc: a write error (the stream's error flag
 * set) is reported as one (exit 3), another failure as "CMD: message" (exit 2). */
int cli_finish_output(cli_opts *o, int rc, const char *cmd);
/* After text written to stdout outside an output (help, version): EXIT_OK, or exit 3 with the
 * reason when the write failed. */
int cli_stdout_done(void);

/* tools/cli_freq.c: the frequency response of channel in -> out at each of nu speeds on one
 * grid (--freq, or 400 points from a decade below the slowest pole or zero of any speed's
 * channel to a decade above the fastest), into bode[0..nu) (allocated here; free them) and
 * ch. -1, or the exit code after the message. */
/* The same a block at a time (trike_bode_source): open sets up the grid and the channel
 * names (-1, or the exit code after the message); fill is the source's fill (each speed's
 * transfer function set up when it is first asked for); finish takes the writer's status and
 * gives -1 or the exit code after the message (and the note that the grid hits a pole). */
typedef struct cli_freqrun {
    const cli_opts *o;
    int in, out, nu, nw, at, singular;
    const double *us;
    double *w;
    trike_channel_info *ch;
    trike_eval *ev;
    trike_tf_ws *ws;
    trike_freq_ws *fw;
    trike_ss siso;
    trike_tf tf;
    trike_diag d;
} cli_freqrun;
int cli_freqrun_open(cli_freqrun *f, const cli_opts *o, const trike_model *model, int in, int out,
                     const double *us, int nu);
int cli_freqrun_fill(void *ctx, int r, int k0, int k1, trike_bode *blk);
int cli_freqrun_finish(cli_freqrun *f, int rc);
void cli_freqrun_close(cli_freqrun *f);
int cli_responses(const cli_opts *o, const trike_model *model, int in, int out, const double *us, int nu,
                  trike_bode *bode, trike_channel_info *ch);

/* A sweep's provenance (trike/sweep.h) from the command's model, --set and speed grid. */
void cli_provenance(const cli_opts *o, const trike_model *model, const double *u, int nu, int shard, int nshard,
                    trike_sweep_provenance *pv);

#endif
