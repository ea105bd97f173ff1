/* trike/io.h - result writers (text tables, CSV, Markdown, JSON) and argument parsers
 *
 * Writers never compute: they format results made by the analysis modules. JSON is emitted
 * through libfyaml with the stable keys of DESIGN.md; complex numbers are [re, im]; values
 * that are not finite are written as JSON null (or the strings "inf"/"-inf" where a key
 * documents it), never as NaN.
 */
#ifndef TRIKE_IO_H
#define TRIKE_IO_H

#include <stdio.h>
#include "trike/status.h"
#include "trike/modal.h"
#include "trike/model.h"
#include "trike/vehicle.h"
#include "trike/tf.h"
#include "trike/margin.h"

#include "trike/export.h"

#ifdef __cplusplus
extern "C" {
#endif
TRIKE_API_BEGIN

typedef enum trike_format {
    TRIKE_FORMAT_TABLE = 0, /* aligned columns for people */
    TRIKE_FORMAT_CSV = 1,   /* RFC 4180 */
    TRIKE_FORMAT_MD = 2,    /* GitHub-flavoured Markdown table */
    TRIKE_FORMAT_JSON = 3
} trike_format;

/* Parses "table", "csv", "md" (or "markdown"), "json"; TRIKE_EINVAL otherwise. */
int trike_format_parse(const char *s, trike_format *fmt);

/* A table of text cells: columns with a header each, rows added one at a time. */
typedef struct trike_table trike_table;
int trike_table_alloc(trike_table **t, int ncols, const char *const *headers);
void trike_table_free(trike_table *t);
/* Appends a row of ncols cells (copied). TRIKE_ENOMEM. */
int trike_table_add_row(trike_table *t, const char *const *cells);
/* Marks column j as numeric (right-aligned in text tables). */
void trike_table_set_numeric(trike_table *t, int j);
/* Text tables wider than TRIKE_TABLE_WIDTH columns: a trailer column leaves the row and is
 * written under it as "header: text" (indented under the third column), and wrap columns are
 * broken at spaces, '+' and ',' over continuation lines, so that the lines fit; CSV and
 * Markdown are unchanged. */
#define TRIKE_TABLE_WIDTH 120
void trike_table_set_wrap(trike_table *t, int j);
void trike_table_set_trailer(trike_table *t, int j);
/* Writes the table as text, CSV or Markdown (TRIKE_EINVAL for JSON). TRIKE_EIO. */
int trike_table_write(const trike_table *t, trike_format fmt, FILE *fp);

/* Writes nrep mode reports. Text/CSV/Markdown: one row per mode with speed, eigenvalue,
 * wn, wd, zeta, time constant, condition number, label and dominant coordinates. JSON: the
 * object {"speed", "modes": [...]} of DESIGN.md for one report, an array of them for more.
 * With sensitivities: a column per key (CSV: d_KEY_re, d_KEY_im), JSON "sensitivity":
 * {"KEY": [re, im]} in each mode. */
int trike_io_write_modes(const trike_modes_report *rep, int nrep, trike_format fmt, FILE *fp);

/* The same written as the reports are computed (the modes over 10^5 speeds): begin with the
 * number of reports to come (JSON: an object for one, an array for more), add each in order
 * (the first fixes the sensitivity columns), end. CSV and JSON are written by each add and
 * hold nothing; text and Markdown tables are laid out after the last row and hold the rows
 * until end. A status from add or end (TRIKE_EIO for a failed write) ends the output; free
 * the writer with trike_io_write_modes_free after a failed add (end frees it always). */
typedef struct trike_io_modes_writer trike_io_modes_writer;
int trike_io_write_modes_begin(trike_io_modes_writer **w, int nrep, trike_format fmt, FILE *fp);
int trike_io_write_modes_add(trike_io_modes_writer *w, const trike_modes_report *rep);
int trike_io_write_modes_end(trike_io_modes_writer *w);
void trike_io_write_modes_free(trike_io_modes_writer *w);

/* Writes what `trike info` shows: kind, name, source, nominal speed, dimensions, the names
 * of states/inputs/outputs/coordinates and the matrices with their speed dependence. */
int trike_io_write_info(const trike_model *model, trike_format fmt, FILE *fp);

/* trike export (lib/io/export.c): the system at speed u with the names of its states, inputs
 * and outputs, every number in its shortest exact form. JSON {"model", "speed", "states",
 * "inputs", "outputs", "A", "B", "C", "D"[, "E"]}; a MATLAB/Octave script defining A..D and
 * sys = ss(A, B, C, D, 'StateName', ...) (dss with E); CSV rows matrix,row,column,row_name,
 * column_name,value (1-based). */
typedef enum trike_export_format { TRIKE_EXPORT_JSON, TRIKE_EXPORT_M, TRIKE_EXPORT_CSV } trike_export_format;
int trike_io_write_export(const trike_ss *sys, double u, const char *model_name, trike_export_format fmt, FILE *fp);

/* The candidate closest to a mistyped word ("trial" -> "trail"), or NULL when none is within
 * 1 edit (words up to 4 letters), 2 (up to 8) or 3 (longer); n < 0: cand is NULL-terminated. */
const char *trike_closest(const char *word, const char *const *cand, int n);

/* Two-column numeric CSV (lib/io/csv.c): the rows of path as x[i], y[i] (allocated; the
 * caller frees both), strict: a row is two finite numbers separated by ',' or ';' and nothing
 * else; blank lines and '#' comments are skipped; the first other line may be a header when
 * its first field is not a number. TRIKE_EIO (cannot open or read), TRIKE_EINVAL (msg:
 * "file:line:column: what"), TRIKE_ENOMEM. */
#define TRIKE_CSV_MAX_LINE 4096
int trike_csv_read_pairs(const char *path, double **x, double **y, int *n, char *msg, size_t size);

/* trike sim: one row per time with the selected outputs (text/CSV/Markdown); JSON
 * {"t": [...], "outputs": {"name": [...]}}. y is nt rows of p; sel/nsel pick the outputs. */
#define TRIKE_SIM_MAX_OUTPUTS 256 /* nsel at most this (TRIKE_EINVAL beyond) */
int trike_io_write_sim(const double *t, int nt, const double *y, int p, const int *sel, int nsel,
                       const trike_names *names, trike_format fmt, FILE *fp);
/* The same with the step figures of each selected output (si: nsel entries, or NULL): a table
 * of them before the samples (text, Markdown), "step_info": {OUTPUT: {"final_value", "peak",
 * "peak_time", "overshoot_pct", "undershoot_pct", "rise_time", "settling_time"}} in JSON (null
 * where undefined); CSV keeps to the samples. */
struct trike_step_info;
int trike_io_write_sim_step(const double *t, int nt, const double *y, int p, const int *sel, int nsel,
                            const trike_names *names, const struct trike_step_info *si, trike_format fmt,
                            FILE *fp);

/* The same written as the samples are produced, for responses longer than memory: src(ctx,
 * k0, nk, t, y) puts samples k0 .. k0 + nk - 1 (nk <= TRIKE_SIM_STREAM_BLOCK) into t[0..nk)
 * and y (nk rows of p). The writer asks for k0 = 0, TRIKE_SIM_STREAM_BLOCK, ... in order, and
 * starts again at k0 = 0 for a second pass where the layout needs one (the column widths of
 * text and Markdown; JSON's columns, one group of them per pass when nt (nsel + 1) exceeds
 * TRIKE_SIM_STREAM_BUDGET numbers), so src must give the same samples again. CSV is one pass.
 * Memory: a block of samples (and JSON's column group), whatever nt is. A status other than
 * TRIKE_OK from src stops the writer and is returned; a write error stops it with TRIKE_EIO. */
#define TRIKE_SIM_STREAM_BLOCK 4096    /* a multiple of trike_sim_advance's 256 */
#define TRIKE_SIM_STREAM_BUDGET 4194304 /* numbers JSON holds at a time (32 MB) */
typedef int (*trike_sim_source)(void *ctx, int k0, int nk, double *t, double *y);
int trike_io_write_sim_stream(trike_sim_source src, void *ctx, int nt, int p, const int *sel, int nsel,
                              const trike_names *names, const struct trike_step_info *si, trike_format fmt,
                              FILE *fp);

struct trike_ride;
/* trike ride: the metrics (text/Markdown: a table; CSV: one row per time with road, body,
 * body_acc, body_acc_weighted, travel and tyre force; JSON: metrics and series, docs/cli.md). */
int trike_io_write_ride(const struct trike_ride *r, double speed, trike_format fmt, FILE *fp);
/* The same from a stream (trike_ride_stream_open) and its metrics (trike_ride_stream_metrics):
 * the histories are produced again as they are written, in blocks (JSON: a pass per group of
 * its columns that fits TRIKE_SIM_STREAM_BUDGET numbers). */
struct trike_ride_stream;
int trike_io_write_ride_stream(struct trike_ride_stream *rs, const struct trike_ride *metrics, double speed,
                               trike_format fmt, FILE *fp);

struct trike_sweep;
/* trike sweep: text/Markdown: the critical-speed table; CSV: one row per speed and branch
 * (speed, branch, label, re, im); JSON: {"speeds", "branches": [{"label", "eigenvalues"}],
 * "critical_speeds": [{"branch", "label", "kind", "speed", "eigenvalue"}]}. */
int trike_io_write_sweep(const struct trike_sweep *sw, trike_format fmt, FILE *fp);
/* The same with d(critical speed)/d(parameter) for nk keys (dudp[i * nk + k] for critical
 * speed i, NaN where undefined: shown "-" / null): a column per key in tables, "sensitivity":
 * {"KEY": value} in each JSON critical speed. TRIKE_EINVAL for CSV (which has no critical
 * speeds). */
int trike_io_write_sweep_sens(const struct trike_sweep *sw, int nk, const char *const *keys, const double *dudp,
                              trike_format fmt, FILE *fp);
/* Reads a sweep written by trike_io_write_sweep as JSON (a shard's output). TRIKE_EIO,
 * TRIKE_EPARSE, TRIKE_EMODEL with diag naming file:line:column. */
int trike_io_read_sweep(const char *path, struct trike_sweep *out, trike_diag *diag);
/* The same, spooled (trike_sweep_opts.spool): trike's own layout is read in one pass with a
 * buffer of 1 MB, so that memory does not grow with the file (other layouts are read whole,
 * into memory, by the general reader). */
int trike_io_read_sweep_spooled(const char *path, struct trike_sweep *out, trike_diag *diag);

struct trike_vary;
/* Writes a parameter map (trike/vary.h). Table/Markdown/CSV: one row per point and critical speed (parameter and
 * value columns per axis, then speed, mode and what happens); JSON: {"axes": [{"key",
 * "values"}], "speeds": [min, max], "points": [{"values": [...], "onset" (null: stable over the
 * speeds), "unstable": [[from, to], ...], "critical_speeds": [{"branch", "label", "kind",
 * "speed", "eigenvalue"}]}]}; a point without critical speeds has one table row saying
 * whether it is stable or unstable over the speeds.
 * TRIKE_EIO on a write error. */
int trike_io_write_vary(const struct trike_vary *v, trike_format fmt, FILE *fp);
/* Reads a study's JSON (trike_io_write_vary's, a whole study or a shard) back: the same
 * numbers, bit for bit. TRIKE_EIO, TRIKE_EPARSE, TRIKE_EMODEL (diag names the place),
 * TRIKE_ENOMEM. */
int trike_io_read_vary(const char *path, struct trike_vary *out, trike_diag *diag);

struct trike_boundary;
/* Writes a stability boundary (trike/design.h). Table/Markdown: a head (the window, the folds,
 * meetings and crossings with their parameter, speed and mode) and one row per curve point
 * (curve, mode, parameter, speed or second parameter, end); CSV: the rows; JSON: {"model",
 * "params": [{"key", "unit", "range"}], "speeds", "curves": [{"mode", "oscillatory", "ends",
 * "points": [[p, u], ...]}], "folds": [[p, u], ...], "fold_info": [{"kind", "curve", "mode"}],
 * "crossings": [{"point", "curves"}], "eigendecompositions"} (docs/cli.md#boundary). */
int trike_io_write_boundary(const struct trike_boundary *b, trike_format fmt, FILE *fp);

struct trike_tune;
/* Writes design tolerances (trike/design.h): per parameter its nominal value and the lowest and
 * highest values meeting the requirement, what limits each and where; JSON {"intervals": {KEY:
 * [lo, hi]} (null: unbounded), "details", "extreme": {"key", "value", "speed", "mode",
 * "sensitivities"}} (docs/cli.md#tune). */
int trike_io_write_tune(const struct trike_tune *t, trike_format fmt, FILE *fp);

struct trike_limits;
/* trike limits: per surface the skid threshold, the tip-over threshold, which comes first and
 * (with a radius) at what speed; understeer gradient, characteristic or critical speed, yaw
 * gains. JSON keys in docs/cli.md. */
int trike_io_write_limits(const struct trike_limits *lim, trike_format fmt, FILE *fp);

/* What a channel result is about, for the writers. */
typedef struct trike_channel_info {
    double speed;             /* m/s */
    const char *input_name;
    const char *output_name;
    const char *model_name;   /* for plot titles; NULL or "": none */
    const char *input_unit, *output_unit; /* for plot labels (trike_model_unit); NULL or "": none */
    const char *loop_law;     /* a loop broken at one point: its law ("T_steer = -300 steer"),
                                 shown in titles and headers; NULL or "": not a loop */
} trike_channel_info;

/* trike tf: gain, poles, zeros (with wn/zeta), relative degree, minimum phase, integrators,
 * DC gain, num and den. JSON keys of DESIGN.md plus input, output, speed, relative_degree,
 * minimum_phase, integrators, coefficients_reliable. */
int trike_io_write_tf(const trike_tf *tf, const trike_channel_info *ch, trike_format fmt, FILE *fp);

/* trike bode: one row per frequency: f (Hz), w (rad/s), re, im, |H|, dB, phase (deg). */
int trike_io_write_bode(const trike_bode *b, const trike_channel_info *ch, trike_format fmt, FILE *fp);
/* nb responses of one channel (b[r] at ch[r].speed), as trike bode --speed U1,U2,...: JSON a
 * list of the single-speed objects in order (one: the object itself); CSV one table with a
 * first column speed_m_s (one response: none, as trike_io_write_bode); text and Markdown a table
 * per speed. */
int trike_io_write_bodes(const trike_bode *b, const trike_channel_info *ch, int nb, trike_format fmt,
                         FILE *fp);
/* The same, with the responses produced a block at a time as they are written, so that the
 * memory is a block's whatever the speeds x frequencies: fill(ctx, r, k0, k1, blk) puts
 * response r's points k0..k1-1 of the grid into blk (trike_bode_compute_range). A block is
 * blk->cap points rounded down to whole TRIKE_BODE_BLOCKs, or the whole grid where blk holds
 * it. The responses are asked for in order and each response's blocks in order, once per
 * pass: once for CSV, twice for text and Markdown (the widths first), five times for JSON
 * (its arrays are columns), once in all when blk holds the grid. A fill that fails stops the
 * writing with its status (a response's first block is asked for before any of it is
 * written). */
typedef struct trike_bode_source {
    int nb, nw;                     /* responses, and grid points of each */
    const double *w;                /* the grid, rad/s (nw) */
    const trike_channel_info *ch;   /* nb */
    trike_bode *blk;                /* cap >= min(nw, TRIKE_BODE_BLOCK) */
    int (*fill)(void *ctx, int r, int k0, int k1, trike_bode *blk);
    void *ctx;
} trike_bode_source;
int trike_io_write_bode_source(const trike_bode_source *src, trike_format fmt, FILE *fp);

/* trike margins at one speed (n = 1: summary and every crossing) or a table across speeds
 * (n > 1: one row per speed). JSON: the object of DESIGN.md, or an array of them. */
int trike_io_write_margins(const trike_margins *mg, const trike_channel_info *ch, int n,
                           trike_format fmt, FILE *fp);

/* ---- replacing a file (lib/io/file.c), as `install -C` and `sed -i` users expect -------- */

/* The file path names for writing, through its symbolic links, dangling ones included (the
 * file they point to is made there), into out. 0, or -1 with errno: ELOOP for a loop of links
 * (40), ENAMETOOLONG. */
int trike_file_target(const char *path, char *out, size_t cap);
/* Whether the regular file target (through its links: trike_file_target) may be replaced: 0,
 * with *copy set when it has other hard links (then the new content is copied into it, its
 * inode kept) and *mode its mode; -1 with errno EACCES for a read-only file (no write bit, or
 * none for this user), which is not replaced behind its mode's back. A target not there: 0. */
int trike_file_replaceable(const char *target, int *copy, unsigned *mode);
/* Gives the new file fd the mode of target (or 0666 less the umask when there is none), and
 * its owner and group where this user may set them (root; a group the user is in). */
void trike_file_take_attrs(int fd, const char *target);
/* The bytes of file from written over file to in place (its inode, links, owner kept), the
 * room reserved first. 0, or -1 with errno. */
int trike_file_copy_into(const char *from, const char *to);
/* mkstemps(tmpl, suffix_len), with SIGINT, SIGTERM and SIGHUP held back until the hook's
 * made(path) has been told of it. The fd, or -1 with errno. */
int trike_file_make_temp(char *tmpl, int suffix_len);
/* tells the hook's gone(path) that a temporary file was renamed or removed */
void trike_file_temp_gone(const char *path);
/* A program that removes its temporary files when a signal ends it (trike's CLI) is told of
 * every one the library makes beside a target (the plot writers') and of its end. Set once,
 * before any file is written; NULL: none. */
void trike_file_set_temp_hook(void (*made)(const char *path), void (*gone)(const char *path));

TRIKE_API_END
#ifdef __cplusplus
}
#endif
#endif
