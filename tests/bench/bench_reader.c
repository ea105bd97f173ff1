/* The model reader on large matrices in every layout a YAML writer produces (issue 28 item 3):
 * for n = N and 2N states, the time to read the model (median of REPEATS, in a child process
 * whose peak memory is measured) against a strtod loop over the same text's numbers, and how
 * time and memory scale when the entries grow 4 times.
 *   bench_reader DIR [N (1000)] [REPEATS (3)]
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include "bench.h"
#include "trike/trike.h"

static const char *const layouts[] = {"flow rows on one line", "block rows of flow rows", "block rows at the key's column",
                                      "block in block", "flow, a comment per row"};

/* entry (i, j): 6 to 17 significant digits, some with exponents */
static void entry(int i, int j, char *buf)
{
    const double v = i == j ? -10.0 - i : ((i * 7919 + j * 104729) % 20011 - 10005) / 1237.0;
    snprintf(buf, 40, (i + j) % 3 ? "%.6g" : "%.17g", v);
}

static void write_model(const char *path, int n, int layout)
{
    FILE *f = fopen(path, "w");
    fprintf(f, "format: trike/1\nkind: state_space\nname: big\nA:%s", layout == 0 || layout == 4 ? " [" : "\n");
    char tok[40];
    for (int i = 0; i < n; i++) {
        if (layout == 0) fputs(i ? ", [" : "[", f);
        else if (layout == 1) fputs("  - [", f);
        else if (layout == 2) fputs("- [", f);
        else if (layout == 3) fputs("  - - ", f);
        else fputs("\n  [", f);
        for (int j = 0; j < n; j++) {
            entry(i, j, tok);
            fprintf(f, "%s%s", j ? (layout == 3 ? "\n    - " : ", ") : "", tok);
        }
        fputs(layout == 0 ? "]" : layout == 3 ? "\n" : layout == 4 ? "],  # row" : "]\n", f);
    }
    fputs(layout == 0 ? "]\n" : layout == 4 ? "\n  ]\n" : "", f);
    fputs("B: [", f);
    for (int i = 0; i < n; i++)
        fprintf(f, "%s[1]", i ? ", " : "");
    fputs("]\n", f);
    fclose(f);
}

/* the read, in a child: its wall time and peak resident memory (KiB) */
static double read_child(const char *path, long *kb)
{
    const double t0 = now();
    pid_t pid = fork();
    if (pid == 0) {
        trike_model *m;
        trike_diag d;
        _exit(trike_model_read_file(path, NULL, 0, &m, &d) == TRIKE_OK ? 0 : 1);
    }
    int st;
    struct rusage ru;
    wait4(pid, &st, 0, &ru);
    *kb = ru.ru_maxrss;
    return WIFEXITED(st) && WEXITSTATUS(st) == 0 ? now() - t0 : -1.0;
}

static double strtod_loop(const char *path, size_t *size)
{
    FILE *f = fopen(path, "rb");
    fseek(f, 0, SEEK_END);
    const long n = ftell(f);
    rewind(f);
    char *t = malloc((size_t)n + 1);
    if (fread(t, 1, (size_t)n, f) != (size_t)n) n == 0 ? (void)0 : (void)0;
    t[n] = '\0';
    fclose(f);
    *size = (size_t)n;
    const double t0 = now();
    double sum = 0;
    for (char *p = t; *p;) {
        if ((*p >= '0' && *p <= '9') || *p == '-' || *p == '.') {
            char *e;
            sum += strtod(p, &e);
            p = e > p ? e : p + 1;
        } else {
            p++;
        }
    }
    const double dt = now() - t0;
    free(t);
    return sum == 12345.678 ? -dt : dt; /* keep the loop */
}

int main(int argc, char **argv)
{
    if (argc < 2)
        return 2;
    const int n0 = argc > 2 ? atoi(argv[2]) : 1000, reps = argc > 3 ? atoi(argv[3]) : 3;
    printf("layout                              states  MB     read [s]  strtod loop [s]  ratio  peak MB  beyond the file [B/entry]\n");
    for (int l = 0; l < 5; l++) {
        double tr[2] = {0, 0};
        long mem[2] = {0, 0};
        size_t bytes[2];
        for (int s = 0; s < 2; s++) {
            const int n = s ? 2 * n0 : n0;
            char path[4096];
            snprintf(path, sizeof path, "%s/layout%d-%d.yaml", argv[1], l, n);
            write_model(path, n, l);
            double t[16], ts[16];
            long kb = 0;
            for (int r = 0; r < reps && r < 16; r++) {
                t[r] = read_child(path, &kb);
                ts[r] = strtod_loop(path, &bytes[s]);
                mem[s] = kb > mem[s] ? kb : mem[s];
            }
            sort_times(t, reps);
            sort_times(ts, reps);
            tr[s] = t[reps / 2];
            const double entries = (double)n * n + n;
            printf("%-34s  %6d  %5.1f  %8.3f  %15.3f  %5.2fx  %7.1f  %6.1f\n", layouts[l], n, bytes[s] / 1e6, tr[s],
                   ts[reps / 2], tr[s] / ts[reps / 2], mem[s] / 1024.0, (mem[s] * 1024.0 - (double)bytes[s]) / entries);
            unlink(path);
        }
        printf("%-34s  entries x4: time x%.2f, memory x%.2f\n", "", tr[1] / tr[0], (double)mem[1] / mem[0]);
    }
    return 0;
}
