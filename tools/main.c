/* trike: command-line front end of libtrike (docs/cli.md). */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"

int cmd_info(int argc, char **argv);
int cmd_modes(int argc, char **argv);
int cmd_tf(int argc, char **argv);
int cmd_bode(int argc, char **argv);
int cmd_margins(int argc, char **argv);
int cmd_limits(int argc, char **argv);
int cmd_sweep(int argc, char **argv);
int cmd_merge(int argc, char **argv);
int cmd_check(int argc, char **argv);
int cmd_sim(int argc, char **argv);
int cmd_ride(int argc, char **argv);
int cmd_export(int argc, char **argv);
int cmd_boundary(int argc, char **argv);
int cmd_tune(int argc, char **argv);

static const struct {
    const char *name;
    int (*run)(int, char **);
    const char *summary;
} commands[] = {
    {"info", cmd_info, "states, inputs, outputs, matrices and speed dependence of a model"},
    {"modes", cmd_modes, "eigenvalues at --speed: frequency, damping, stability, mode shapes"},
    {"sweep", cmd_sweep, "modes against --speeds: tracked branches and critical speeds"},
    {"boundary", cmd_boundary, "critical speeds against a parameter, traced exactly; stable regions in two"},
    {"tune", cmd_tune, "parameter ranges meeting a requirement (stable, zeta>=Z) over a speed window"},
    {"check", cmd_check, "compare modes, critical speeds, margins against a baseline (CI)"},
    {"merge", cmd_merge, "join the outputs of trike sweep --shard K/N into the single-run result"},
    {"tf", cmd_tf, "poles, zeros, gain, coefficients and DC gain of one channel"},
    {"bode", cmd_bode, "frequency response table (and --plot) of one channel"},
    {"margins", cmd_margins, "gain/phase/delay margins and crossovers, at --speed or across speeds"},
    {"sim", cmd_sim, "time response to a step, impulse, sine or signal file (exact ZOH)"},
    {"ride", cmd_ride, "ride over a bump or road: peak ratio, settling, ISO 2631 weighted RMS, VDV"},
    {"limits", cmd_limits, "skid and tip-over thresholds, which comes first, understeer, yaw gains"},
    {"export", cmd_export, "A, B, C, D at --speed with names, as JSON, a MATLAB/Octave script or CSV"},
};

static void usage(FILE *fp)
{
    fprintf(fp, "usage: trike COMMAND [MODEL.yaml|-] [options]\n"
                "       trike --version | -V | --help | help\n\n"
                "MODEL omitted: the model compiled into trike (trike info shows it).\n\n"
                "commands:\n");
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        fprintf(fp, "  %-8s %s\n", commands[i].name, commands[i].summary);
    fprintf(fp, "\ncommon options: -f, --format table|csv|md|json  -o, --output-file FILE (also --output FILE,\n"
                "  except in tf, bode, margins and sim, where --output is the channel)  -s, --set KEY=VALUE\n"
                "  -q, --quiet  --strict (plausibility warnings are errors)  --help\n"
                "exit status: 0 ok, 1 check failed, 2 bad usage or input, 3 numerical failure\n"
                "see docs/cli.md\n");
}

/* OpenBLAS's own threads: trike's matrices are small (tens of states), and handing a block
 * product of the simulation, or a product inside a sweep's threads, to OpenBLAS's pool costs
 * more than it saves (10^6 simulation steps: 1.5 s of CPU with the pool, 0.8 s without), and
 * an idle worker spins in sched_yield on the other core. So: one thread, unless the user set
 * OPENBLAS_NUM_THREADS. The static CLI links OpenBLAS into this executable, where this
 * constructor (priority 101) runs before OpenBLAS's own (no priority) reads the variable and
 * starts its pool; a shared OpenBLAS is initialized before any of the executable's code, so
 * there the pool is only told to use one thread. */
#ifdef TRIKE_CLI_STATIC_BLAS
__attribute__((constructor(101))) static void blas_one_thread_early(void)
{
    setenv("OPENBLAS_NUM_THREADS", "1", 0);
}
static void blas_one_thread(void) {}
#else
#include <dlfcn.h>
static void blas_one_thread(void)
{
    void (*set)(int);
    if (getenv("OPENBLAS_NUM_THREADS"))
        return;
    *(void **)&set = dlsym(RTLD_DEFAULT, "openblas_set_num_threads");
    if (set)
        set(1);
}
#endif

int main(int argc, char **argv)
{
    blas_one_thread();
    /* a reader that goes away (trike ... | head) is a failed write: EPIPE, reported with
     * exit 3 by cli_close_output, not a silent death by SIGPIPE */
    signal(SIGPIPE, SIG_IGN);
    if (argc < 2) {
        usage(stderr);
        return EXIT_USAGE;
    }
    if (!strcmp(argv[1], "--version") || !strcmp(argv[1], "-V")) {
        printf("trike %s\n", trike_version());
        return cli_stdout_done();
    }
    if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) {
        usage(stdout);
        return cli_stdout_done();
    }
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        if (!strcmp(argv[1], commands[i].name))
            return commands[i].run(argc - 1, argv + 1);
    const char *names[sizeof commands / sizeof commands[0]];
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        names[i] = commands[i].name;
    const char *near = trike_closest(argv[1], names, (int)(sizeof names / sizeof names[0]));
    if (near)
        return cli_fail("unknown command '%s': did you mean '%s'? (see trike --help)", argv[1], near);
    return cli_fail("unknown command '%s' (see trike --help)", argv[1]);
}
