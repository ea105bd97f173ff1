/* Shared option handling of the trike subcommands (docs/cli.md). */
#include <fcntl.h>
#include <getopt.h>
#include <poll.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <limits.h>
#include <unistd.h>
#include <sys/stat.h>
#include <errno.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include "cli.h"

int cli_fail(const char *fmt, ...)
{
    char buf[4096];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    fprintf(stderr, "trike: %s\n", buf);
    /* out of memory is the machine's limit, not bad usage: exit 3 wherever a message ends in
       trike_strerror(TRIKE_ENOMEM) (bode's said so with exit 2: issue 29 item 17); a message
       that only quotes it (--format 'out of memory') stays bad usage */
    const size_t nb = strlen(buf), no = strlen(trike_strerror(TRIKE_ENOMEM));
    return nb >= no && !strcmp(buf + nb - no, trike_strerror(TRIKE_ENOMEM)) ? EXIT_NUMERIC : EXIT_USAGE;
}

int cli_exit_code(int status)
{
    switch (status) {
    case TRIKE_OK:
        return EXIT_OK;
    case TRIKE_ENOCONV:
    case TRIKE_ELAPACK:
    case TRIKE_ENOMEM:
        return EXIT_NUMERIC;
    default:
        return EXIT_USAGE;
    }
}

int cli_fail_diag(int status, const trike_diag *d)
{
    char buf[1024];
    trike_diag_format(d, buf, sizeof buf);
    if (!buf[0])
        snprintf(buf, sizeof buf, "%s", trike_strerror(status));
    fprintf(stderr, "trike: %s\n", buf);
    return cli_exit_code(status);
}

int cli_split_keys(char *list, const char **keys, int cap, const char *cmd, const char *opt)
{
    int n = 0;
    char *save = NULL;
    for (char *tok = strtok_r(list, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        if (n == cap) {
            cli_fail("%s: %s takes at most %d keys", cmd, opt, cap);
            return -1;
        }
        keys[n++] = tok;
    }
    return n;
}

int cli_fail_plot(int status, const trike_diag *d)
{
    const int code = cli_fail_diag(status, d);
    return status == TRIKE_EIO ? EXIT_NUMERIC : code;
}

/* A --plot name the plot writer would refuse (lib/io/plot.c): a wrong extension or a folder
 * that is not there or not writable. 1 after the message. */
static int plot_path_bad(const char *path)
{
    const char *dot = strrchr(path, '.'), *slash = strrchr(path, '/');
    if (!dot || (slash && dot < slash) ||
        (strcmp(dot, ".svg") && strcmp(dot, ".SVG") && strcmp(dot, ".png") && strcmp(dot, ".PNG"))) {
        cli_fail("%s: a plot file must end in .svg or .png", path);
        return 1;
    }
    struct stat st;
    if (stat(path, &st) == 0 && S_ISDIR(st.st_mode)) {
        cli_fail("%s: cannot create the plot file there (a folder)", path);
        return 1;
    }
    if (stat(path, &st) == 0 && !S_ISREG(st.st_mode))
        return 0; /* a device or a pipe: written in place */
    /* as -o: through links, a loop refused, a read-only file not replaced (the writer says
       the same after the work: said here before it) */
    char real[4096];
    int copy;
    unsigned mode;
    if (trike_file_target(path, real, sizeof real) != 0) {
        cli_fail("%s: cannot write the plot: %s", path, errno == ELOOP ? "a loop of symbolic links" : strerror(errno));
        return 1;
    }
    if (trike_file_replaceable(real, &copy, &mode) != 0) {
        cli_fail("%s: cannot write the plot: it is read-only (mode %04o)", path, mode);
        return 1;
    }
    const char *given = path;
    path = real;
    slash = strrchr(path, '/');
    char dir[4096];
    const int n = slash ? (int)(slash - path) : 0;
    if (!slash)
        snprintf(dir, sizeof dir, ".");
    else if (n == 0)
        snprintf(dir, sizeof dir, "/");
    else
        snprintf(dir, sizeof dir, "%.*s", n, path);
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode) || access(dir, W_OK | X_OK) != 0) {
        cli_fail("%s: cannot create the plot file there (%s)", given,
                 stat(dir, &st) != 0 ? "no such folder" : !S_ISDIR(st.st_mode) ? "not a folder" : "not writable");
        return 1;
    }
    return 0;
}

static void pending_add(const char *path);
static void pending_drop(const char *path);

int cli_parse(int argc, char **argv, cli_opts *o, unsigned accept, const char *usage)
{
    trike_file_set_temp_hook(pending_add, pending_drop); /* a plot's temporary file too */
    enum { OPT_SPEED = 256, OPT_SPEEDS, OPT_OUTFILE, OPT_INPUT, OPT_FREQ, OPT_RAD, OPT_PLOT,
           OPT_OUTPUT, OPT_RTOL, OPT_STRICT, OPT_LOOP };
    static const struct option longopts[] = {
        {"format", required_argument, NULL, 'f'},
        {"output", required_argument, NULL, OPT_OUTPUT},
        {"output-file", required_argument, NULL, OPT_OUTFILE},
        {"set", required_argument, NULL, 's'},
        {"speed", required_argument, NULL, OPT_SPEED},
        {"speeds", required_argument, NULL, OPT_SPEEDS},
        {"input", required_argument, NULL, OPT_INPUT},
        {"freq", required_argument, NULL, OPT_FREQ},
        {"rad", no_argument, NULL, OPT_RAD},
        {"rtol", required_argument, NULL, OPT_RTOL},
        {"plot", required_argument, NULL, OPT_PLOT},
        {"loop", required_argument, NULL, OPT_LOOP},
        {"quiet", no_argument, NULL, 'q'},
        {"strict", no_argument, NULL, OPT_STRICT},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0}};
    o->cmd = argv[0];
    o->fmt = TRIKE_FORMAT_TABLE;
    int fmt_given = 0;
    o->rtol = TRIKE_FREQ_DEFAULT_RTOL;
    opterr = 0;
    optind = 1;
    int c;
    while ((c = getopt_long(argc, argv, ":f:o:s:qh", longopts, NULL)) != -1) {
        switch (c) {
        case 'f':
            if (trike_format_parse(optarg, &o->fmt) != TRIKE_OK)
                return cli_fail("--format '%s': expected table, csv, md or json", optarg);
            fmt_given = 1;
            break;
        case OPT_OUTPUT:
            if (accept & CLI_CHANNEL)
                o->output = optarg; /* --output names the output channel here */
            else
                o->out_path = strcmp(optarg, "-") ? optarg : NULL;
            break;
        case 'o':
        case OPT_OUTFILE:
            o->out_path = strcmp(optarg, "-") ? optarg : NULL; /* -o -: standard output */
            break;
        case OPT_INPUT:
            if (!(accept & CLI_CHANNEL))
                return cli_fail("%s: '--input' does not apply to this command", o->cmd);
            o->input = optarg;
            break;
        case OPT_FREQ:
            if (!(accept & CLI_FREQ))
                return cli_fail("%s: '--freq' does not apply to this command", o->cmd);
            o->freq = optarg;
            break;
        case OPT_RAD:
            if (!(accept & CLI_FREQ))
                return cli_fail("%s: '--rad' does not apply to this command", o->cmd);
            o->rad = 1;
            break;
        case OPT_RTOL: {
            if (!(accept & CLI_FREQ))
                return cli_fail("%s: '--rtol' does not apply to this command", o->cmd);
            char *end;
            double r = strtod(optarg, &end);
            if (end == optarg || *end || !(r >= 0.0 && r < 1.0))
                return cli_fail("--rtol '%s': expected a relative tolerance 0 <= R < 1 (0: every "
                                "point by the refined Hessenberg solve)", optarg);
            o->rtol = r;
            break;
        }
        case OPT_LOOP:
            if (!(accept & CLI_LOOP))
                return cli_fail("%s: '--loop' does not apply to this command (bode, margins and sim take it)", o->cmd);
            o->loop = optarg;
            break;
        case OPT_PLOT:
            if (!(accept & CLI_PLOT))
                return cli_fail("%s: '--plot' does not apply to this command", o->cmd);
            o->plot = optarg;
            if (plot_path_bad(optarg)) /* before the work, not after the table (issue 25) */
                return EXIT_USAGE;
            break;
        case 's': {
            char *eq = strchr(optarg, '=');
            if (!eq || eq == optarg)
                return cli_fail("--set '%s': expected KEY=VALUE", optarg);
            if (o->nov == CLI_MAX_SET)
                return cli_fail("too many --set options (at most %d)", CLI_MAX_SET);
            *eq = '\0';
            o->ov[o->nov].key = optarg;
            o->ov[o->nov].value = eq + 1;
            o->nov++;
            break;
        }
        case OPT_SPEED:
        case OPT_SPEEDS:
            if (!(accept & CLI_SPEED))
                return cli_fail("%s: '--speed' does not apply to this command", o->cmd);
            o->speed = optarg;
            break;
        case 'q':
            o->quiet = 1;
            break;
        case OPT_STRICT:
            o->strict = 1;
            break;
        case 'h':
            fputs(usage, stdout);
            return cli_stdout_done();
        case ':':
            return cli_fail("%s: option '%s' needs a value (see trike %s --help)", o->cmd,
                            argv[optind - 1], o->cmd);
        default: {
            /* a command's own option given last, without its value: it reaches here unparsed */
            static const char *const valued[] = {"--threads", "--vary", "--shard", "--sensitivity", "--signal",
                                                 "--t", "--x0", "--road", "--junit", "--radius", "--mu",
                                                 "--param", "--seeds", "--require", "--minimize", "--maximize"};
            const char *arg = argv[optind - 1], *cand[32];
            for (size_t i = 0; i < sizeof valued / sizeof valued[0]; i++)
                if (!strcmp(arg, valued[i]) && optind == argc)
                    return cli_fail("%s: option '%s' needs a value (see trike %s --help)", o->cmd, arg, o->cmd);
            /* the command's own options too (--thread was offered nothing: issue 25), and an
               option of another command named as such */
            static const struct {
                const char *cmd, *opts[6];
            } own[] = {{"sweep", {"threads", "vary", "shard", "sensitivity", "progress", NULL}},
                       {"modes", {"sensitivity", NULL}},
                       {"sim", {"signal", "t", "x0", NULL}},
                       {"ride", {"road", "t", NULL}},
                       {"check", {"junit", "update", "prune", "init", NULL}},
                       {"limits", {"radius", "mu", NULL}},
                       {"tf", {"full", NULL}},
                       {"boundary", {"param", "seeds", NULL}},
                       {"tune", {"param", "require", "minimize", "maximize", NULL}}};
            int nc = 0; /* the command's own first: a tie (--rod: rad or road) goes to them */
            for (size_t c = 0; c < sizeof own / sizeof own[0]; c++)
                for (int i = 0; !strcmp(own[c].cmd, o->cmd) && own[c].opts[i] && nc < 32; i++)
                    cand[nc++] = own[c].opts[i];
            for (int i = 0; longopts[i].name && nc < 32; i++)
                cand[nc++] = longopts[i].name;
            for (size_t c = 0; !strncmp(arg, "--", 2) && c < sizeof own / sizeof own[0]; c++)
                for (int i = 0; own[c].opts[i]; i++)
                    if (!strcmp(arg + 2, own[c].opts[i]) && strcmp(own[c].cmd, o->cmd))
                        return cli_fail("%s: option '%s' belongs to trike %s (see trike %s --help)", o->cmd, arg,
                                        own[c].cmd, o->cmd);
            const char *near = !strncmp(arg, "--", 2) ? trike_closest(arg + 2, cand, nc) : NULL;
            if (near)
                return cli_fail("%s: unknown option '%s': did you mean '--%s'? (see trike %s --help)", o->cmd, arg,
                                near, o->cmd);
            return cli_fail("%s: unknown option '%s' (see trike %s --help)", o->cmd, arg, o->cmd);
        }
        }
    }
    /* -o FILE.json|.csv|.md picks the format when --format does not */
    const char *dot = o->out_path ? strrchr(o->out_path, '.') : NULL;
    if (!fmt_given && dot && (!strcmp(dot, ".json") || !strcmp(dot, ".csv") || !strcmp(dot, ".md")))
        trike_format_parse(dot + 1, &o->fmt);
    /* -o m.yaml wrote a text table (issue 25): a name that promises what no format gives is
     * refused unless --format says what to write (check and export name their own files) */
    static const char *const foreign[] = {".yaml", ".yml", ".xml", ".html", ".htm", ".tsv", ".svg", ".png",
                                          ".pdf", ".mat", ".xlsx", ".m"};
    for (size_t i = 0; !fmt_given && dot && strcmp(o->cmd, "check") && strcmp(o->cmd, "export") &&
                       i < sizeof foreign / sizeof foreign[0];
         i++)
        if (!strcasecmp(dot, foreign[i]))
            return cli_fail("%s: -o '%s': trike writes a table, CSV, Markdown or JSON (.json, .csv, .md picks it); "
                            "%sgive --format to write one to this name",
                            o->cmd, o->out_path,
                            !strcmp(foreign[i], ".svg") || !strcmp(foreign[i], ".png") ? "a plot is --plot; " : "");
    if (optind < argc)
        o->model_path = argv[optind++];
    if (optind < argc)
        return cli_fail("%s: unexpected argument '%s' (one model file at most)", o->cmd, argv[optind]);
    return -1;
}

/* `cat bike.yaml | trike modes` analysed the default vehicle without a word (issue 25): with
 * no MODEL, a model waiting on standard input (a file, or a pipe with data) is named, not read.
 * An empty or idle pipe (a CI runner's stdin) says nothing. A pipe is looked at now and, if
 * its writer has not written yet (cat racing the start of trike), once more at exit, after
 * the work: no command waits for it. */
static int stdin_waiting(void)
{
    struct stat st;
    if (isatty(STDIN_FILENO) || fstat(STDIN_FILENO, &st) != 0)
        return 0;
    if (S_ISREG(st.st_mode))
        return st.st_size > 0;
    struct pollfd p = {STDIN_FILENO, POLLIN, 0};
    return S_ISFIFO(st.st_mode) && poll(&p, 1, 0) == 1 && (p.revents & POLLIN);
}

static void stdin_note(void)
{
    fputs("trike: note: no MODEL given, so the embedded default vehicle is analysed and standard input is not "
          "read (give - to read the model from it)\n",
          stderr);
}

static void stdin_note_at_exit(void)
{
    if (stdin_waiting())
        stdin_note();
}

void cli_stdin_unread_note(void)
{
    static int done;
    if (done++)
        return;
    struct stat st;
    if (stdin_waiting())
        stdin_note();
    else if (!isatty(STDIN_FILENO) && fstat(STDIN_FILENO, &st) == 0 && S_ISFIFO(st.st_mode))
        atexit(stdin_note_at_exit);
}

int cli_load_model(const cli_opts *o, trike_model **model)
{
    trike_diag d;
    int rc = o->model_path ? trike_model_read_file(o->model_path, o->ov, o->nov, model, &d)
                           : trike_model_read_default(o->ov, o->nov, model, &d);
    if (rc != TRIKE_OK)
        return cli_fail_diag(rc, &d);
    if (!o->model_path)
        cli_stdin_unread_note();
    /* plausibility warnings: printed (unless -q), and errors with --strict */
    const trike_diag *w;
    int nw = 0;
    for (int i = 0; trike_model_warning(*model, i, &w); i++, nw++) {
        char buf[1024];
        trike_diag_format(w, buf, sizeof buf);
        if (!o->quiet || o->strict)
            fprintf(stderr, "trike: %s%s\n", o->strict ? "" : "warning: ", buf);
    }
    int code = nw > 0 && o->strict ? EXIT_USAGE : cli_loop_setup(o, *model);
    if (code >= 0) {
        trike_model_free(*model);
        *model = NULL;
    }
    return code;
}

int cli_speeds(const cli_opts *o, const trike_model *model, double **u, int *n)
{
    if (o->speed) {
        int rc = cli_parse_speeds(o->speed, u, n);
        if (rc == TRIKE_ENOMEM)
            return cli_fail("out of memory");
        if (rc != TRIKE_OK)
            return cli_fail("--speed '%s': expected a speed (8.33, 30km/h), a list (1,2,5) or a "
                            "range A:B:N (N from 1 to 10^7)", o->speed);
    } else {
        *u = malloc(sizeof(double));
        if (!*u)
            return cli_fail("out of memory");
        trike_model_speed(model, *u);
        *n = 1;
    }
    for (int i = 0; i < *n; i++) {
        double ui = (*u)[i];
        if (ui < 0.0) {
            free(*u);
            *u = NULL;
            return cli_fail("--speed: speeds must be >= 0 m/s, got %g", ui);
        }
        if (ui == 0.0 && trike_model_needs_speed(model)) {
            free(*u);
            *u = NULL;
            return cli_fail("%s: the model has negative powers of speed and is undefined at "
                            "u = 0; give --speed > 0", trike_model_source(model));
        }
    }
    return -1;
}

/* Results of hundreds of MB go out in large writes: 256 KiB buffers for the output streams
 * (stdio's default is 4 KiB; a terminal stays line-buffered). stdout's is set once, before
 * anything is written to it. */
#define OUT_BUFFER (1 << 18)
static char stdout_buffer[OUT_BUFFER];

/* The temporary files being written (at most three: check --update's, -o's and a plot's, the
   last told by the library's temp hook), unlinked if a
   signal ends the process (SIGINT, SIGTERM, SIGHUP), which then dies of that signal as it
   would have: a hidden file of hundreds of MB is not left beside the target. */
#define NPENDING 3
static char pending[NPENDING][4096];
static volatile sig_atomic_t npending_set[NPENDING];

static void on_fatal_signal(int sig)
{
    for (int i = 0; i < NPENDING; i++)
        if (npending_set[i])
            unlink(pending[i]); /* async-signal-safe */
    signal(sig, SIG_DFL);
    raise(sig);
}

static void pending_add(const char *path)
{
    static int installed;
    if (!installed) {
        struct sigaction sa;
        memset(&sa, 0, sizeof sa);
        sa.sa_handler = on_fatal_signal;
        sigemptyset(&sa.sa_mask);
        const int sigs[3] = {SIGINT, SIGTERM, SIGHUP};
        for (int k = 0; k < 3; k++) {
            struct sigaction old;
            /* a signal the caller ignores (nohup) stays ignored */
            if (sigaction(sigs[k], NULL, &old) == 0 && old.sa_handler != SIG_IGN)
                sigaction(sigs[k], &sa, NULL);
        }
        installed = 1;
    }
    for (int i = 0; i < NPENDING; i++)
        if (!npending_set[i]) {
            snprintf(pending[i], sizeof pending[i], "%s", path);
            npending_set[i] = 1;
            return;
        }
}

static void pending_drop(const char *path)
{
    for (int i = 0; i < NPENDING; i++)
        if (npending_set[i] && !strcmp(pending[i], path))
            npending_set[i] = 0;
}

int cli_open_output(cli_opts *o)
{
    o->out_tmp[0] = '\0';
    if (!o->out_path) {
        o->out = stdout;
        static int buffered;
        if (!buffered && !isatty(fileno(stdout)))
            setvbuf(stdout, stdout_buffer, _IOFBF, sizeof stdout_buffer);
        buffered = 1;
        return -1;
    }
    /* a device or pipe (/dev/stdout, /dev/null) is written in place; a file (or the file a
       link points to) through a temporary file beside it */
    struct stat st;
    char real[4096];
    const char *target = o->out_path;
    if (stat(o->out_path, &st) == 0 && !S_ISREG(st.st_mode)) {
        o->out = fopen(o->out_path, "w");
        return o->out ? -1 : cli_fail("cannot write '%s': %s", o->out_path, strerror(errno));
    }
    /* through links (issue 29 item 14: a dangling link was replaced by a file, a loop too) */
    if (trike_file_target(o->out_path, real, sizeof real) != 0)
        return cli_fail("cannot write '%s': %s", o->out_path,
                        errno == ELOOP ? "a loop of symbolic links" : strerror(errno));
    target = real;
    unsigned mode;
    if (trike_file_replaceable(target, &o->out_copy, &mode) != 0)
        return cli_fail("cannot write '%s': it is read-only (mode %04o)", o->out_path, mode);
    const char *slash = strrchr(target, '/');
    int dlen = slash ? (int)(slash - target) + 1 : 0;
    const int len = snprintf(o->out_tmp, sizeof o->out_tmp, "%.*s.%s.XXXXXX", dlen, target, slash ? slash + 1 : target);
    if (len < 0 || (size_t)len >= sizeof o->out_tmp) { /* never a truncated name: it could be the target's */
        o->out_tmp[0] = '\0';
        return cli_fail("cannot write '%s': the path is too long", o->out_path);
    }
    int fd = trike_file_make_temp(o->out_tmp, 0); /* told to pending_add, signals held back */
    if (fd < 0) {
        const int e = errno;
        o->out_tmp[0] = '\0';
        return cli_fail("cannot write '%s': %s", o->out_path, strerror(e));
    }
    trike_file_take_attrs(fd, target); /* the old file's mode, owner and group */
    o->out = fdopen(fd, "w");
    if (!o->out) {
        close(fd);
        unlink(o->out_tmp);
        pending_drop(o->out_tmp);
        o->out_tmp[0] = '\0';
        return cli_fail("cannot write '%s': %s", o->out_path, strerror(errno));
    }
    snprintf(o->out_final, sizeof o->out_final, "%s", target);
    if ((o->out_buffer = malloc(OUT_BUFFER)))
        setvbuf(o->out, o->out_buffer, _IOFBF, OUT_BUFFER);
    return -1;
}

int cli_close_output(cli_opts *o, int code)
{
    if (!o->out)
        return code;
    /* err: errno of the first call that failed (0: a stream error without one) */
    int err = 0, bad = 0;
    errno = 0;
    if (fflush(o->out) != 0 || ferror(o->out)) {
        bad = 1;
        err = errno;
    }
    /* No fsync: the rename already leaves readers the old file or the whole new one, and a
     * failed command the old one; fsync would add the disk's write time (0.3 s per 100 MB
     * here) to guard only against the machine itself crashing (docs/cli.md, "-o"). */
    if (o->out != stdout && fclose(o->out) != 0 && !bad) {
        bad = 1;
        err = errno;
    }
    o->out = NULL;
    free(o->out_buffer);
    o->out_buffer = NULL;
    if (o->out_tmp[0]) {
        if (bad || code != EXIT_OK) {
            unlink(o->out_tmp);
        } else if (o->out_copy) { /* hard links: the content copied into the file, its inode kept */
            if (trike_file_copy_into(o->out_tmp, o->out_final) != 0) {
                err = errno; /* the result stays in the temporary file, which the message names */
                pending_drop(o->out_tmp);
                cli_fail("writing '%s' failed: %s; the result is kept in '%s'", o->out_path, strerror(err), o->out_tmp);
                o->out_tmp[0] = '\0';
                return code == EXIT_OK ? EXIT_NUMERIC : code;
            }
            unlink(o->out_tmp);
        } else if (rename(o->out_tmp, o->out_final) != 0) {
            bad = 1;
            err = errno;
            unlink(o->out_tmp);
        }
        pending_drop(o->out_tmp);
        o->out_tmp[0] = '\0';
    }
    if (bad && code == EXIT_OK) {
        cli_fail("writing '%s' failed%s%s", o->out_path ? o->out_path : "stdout", err ? ": " : "",
                 err ? strerror(err) : "");
        return EXIT_NUMERIC;
    }
    return code;
}

int cli_stdout_done(void)
{
    errno = 0;
    if (fflush(stdout) == 0 && !ferror(stdout))
        return EXIT_OK;
    const int err = errno;
    cli_fail("writing 'stdout' failed%s%s", err ? ": " : "", err ? strerror(err) : "");
    return EXIT_NUMERIC;
}

int cli_finish_output(cli_opts *o, int rc, const char *cmd)
{
    if (rc == TRIKE_OK || (rc == TRIKE_EIO && o->out && ferror(o->out)))
        return cli_close_output(o, EXIT_OK); /* a failed write: reported there, exit 3 */
    if (rc == TRIKE_EIO) { /* the output is fine: what failed is a writer's temporary file */
        const char *dir = getenv("TMPDIR");
        cli_fail("%s: cannot write or read a temporary file in %s (TMPDIR)", cmd, dir && dir[0] ? dir : "/tmp");
        return cli_close_output(o, EXIT_NUMERIC);
    }
    return cli_close_output(o, cli_fail("%s: %s", cmd, trike_strerror(rc)));
}

int cli_find_channel(const char *what, const char *s, const trike_names *names, int *idx)
{
    if (!s) {
        *idx = 0;
        return -1;
    }
    int k = trike_names_find(names, s);
    if (k >= 0) {
        *idx = k;
        return -1;
    }
    char *end;
    long v = strtol(s, &end, 10);
    if (*s && !*end && v >= 1 && v <= names->count) {
        *idx = (int)v - 1;
        return -1;
    }
    char list[1024] = "";
    for (int i = 0; i < names->count; i++) {
        strncat(list, i ? ", " : "", sizeof list - strlen(list) - 1);
        strncat(list, names->name[i], sizeof list - strlen(list) - 1);
    }
    const char *near = trike_closest(s, (const char *const *)names->name, names->count);
    if (near)
        return cli_fail("--%s '%s': no such %s: did you mean '%s'? (the model has %s; or give an index 1..%d)",
                        what, s, what, near, list, names->count);
    return cli_fail("--%s '%s': no such %s (the model has %s; or give an index 1..%d)", what, s, what, list,
                    names->count);
}

int cli_channel(const cli_opts *o, const trike_model *model, int *input, int *output)
{
    if (o->loop) { /* the loop's one channel (cli_loop_setup refused --input/--output) */
        *input = *output = 0;
        return -1;
    }
    int code = cli_find_channel("input", o->input, trike_model_inputs(model), input);
    if (code >= 0)
        return code;
    return cli_find_channel("output", o->output, trike_model_outputs(model), output);
}

int cli_system_at(const cli_opts *o, const trike_model *model, trike_eval **ev,
                  const trike_ss **sys, double *u)
{
    double *us = NULL;
    int nu = 0, code = cli_speeds(o, model, &us, &nu);
    if (code >= 0)
        return code;
    *u = us[0];
    free(us);
    if (nu > 1)
        return cli_fail("%s: give one speed (--speed U); a list is for trike margins and trike modes",
                        o->cmd);
    int rc = trike_eval_alloc(model, ev);
    if (rc != TRIKE_OK)
        return cli_fail("%s", trike_strerror(rc));
    trike_diag d = {0};
    rc = cli_eval(*ev, *u, sys, &d);
    return rc == TRIKE_OK ? -1 : cli_fail_diag(rc, &d);
}

int cli_parse_time_grid(const char *s, double *tend, int *nt)
{
    char *end;
    errno = 0;
    if (strtod(s, &end) != 0.0 || *end != ':')
        return -1;
    const double T = strtod(end + 1, &end);
    if (*end != ':' || !(T > 0.0) || !isfinite(T))
        return -1;
    const long n = strtol(end + 1, &end, 10);
    if (*end || errno || n < 2 || n > CLI_MAX_SAMPLES)
        return -1;
    *tend = T;
    *nt = (int)n;
    return 0;
}

void cli_provenance(const cli_opts *o, const trike_model *model, const double *u, int nu, int shard, int nshard,
                    trike_sweep_provenance *pv)
{
    memset(pv, 0, sizeof *pv);
    pv->present = 1;
    snprintf(pv->version, sizeof pv->version, "%s", TRIKE_VERSION_STRING);
    snprintf(pv->model, sizeof pv->model, "%s", trike_model_name(model));
    pv->model_hash = trike_model_hash(model);
    for (size_t k = 0; k < o->nov; k++) {
        const size_t at = strlen(pv->set);
        snprintf(pv->set + at, sizeof pv->set - at, "%s%s=%s", k ? "; " : "", o->ov[k].key, o->ov[k].value);
    }
    pv->grid_count = nu;
    pv->grid_first = u[0];
    pv->grid_last = u[nu - 1];
    pv->grid_hash = trike_sweep_grid_hash(u, nu);
    pv->shard = shard;
    pv->nshard = nshard;
}
