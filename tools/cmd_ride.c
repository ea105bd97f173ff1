/* trike ride: the ride over a road profile, with ISO 2631-1 metrics (docs/cli.md#ride). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"

static const char usage[] =
    "usage: trike ride [MODEL.yaml] --road SPEC [--speed U] [--t T | 0:T:N] [--plot FILE.svg|png]\n"
    "                  [--format table|csv|md|json] [-o FILE] [--set KEY=VALUE]\n"
    "SPEC: haversine:height=H,length=L|duration=D,start=X|start_time=T  double-haversine:...,gap=G\n"
    "      sine:amplitude=A,wavelength=L   iso8608:C[,seed=N][,length=L][,single=1]\n"
    "      file:PATH (distance,height)\n"
    "Peak body displacement over road amplitude, settling time, peak and RMS body acceleration,\n"
    "ISO 2631-1 Wk-weighted RMS and VDV with the comfort category, suspension travel and tyre\n"
    "load. Default time: the bump plus 5 s (20 s on other roads, at most a file profile's length),\n"
    "1 ms steps (shorter where the road needs them: 8 over a bump or a wavelength).\n";

int cmd_ride(int argc, char **argv)
{
    const char *spec = NULL, *tgrid = NULL;
    char *args[256];
    int k = 1;
    args[0] = argv[0];
    for (int i = 1; i < argc; i++) {
        if (k >= 255)
            return cli_fail("%s: too many arguments (at most 254)", argv[0]);
        if (!strcmp(argv[i], "--road") && i + 1 < argc)
            spec = argv[++i];
        else if (!strcmp(argv[i], "--t") && i + 1 < argc)
            tgrid = argv[++i];
        else
            args[k++] = argv[i];
    }
    args[k] = NULL;
    cli_opts o = {0};
    int code = cli_parse(k, args, &o, CLI_SPEED | CLI_PLOT, usage);
    if (code >= 0)
        return code;
    if (!spec)
        return cli_fail("ride: give --road (see trike ride --help)");
    trike_model *model = NULL;
    if ((code = cli_load_model(&o, &model)) >= 0)
        return code;
    double *us = NULL, u;
    int nu = 0;
    trike_road road = {0};
    trike_ride ride = {0};
    trike_ride_stream *rs = NULL;
    if ((code = cli_speeds(&o, model, &us, &nu)) >= 0)
        goto done;
    if (nu > 1) {
        code = cli_fail("ride: give one speed (--speed U), got %d", nu);
        goto done;
    }
    u = us[0];
    if (!(u > 0.0)) {
        code = cli_fail("ride: the speed must be > 0 (--speed)");
        goto done;
    }
    char msg[512];
    int rc = trike_road_parse(spec, u, &road, msg, sizeof msg);
    if (rc != TRIKE_OK) {
        code = cli_fail("%s", msg);
        goto done;
    }
    /* the default grid: what the road allows, not a refusal of a grid the user never chose
       (a profile shorter than 20 s of road, a short bump, a fast random road) */
    double T = 20.0, h = fmin(1e-3, trike_ride_max_step(&road, u));
    if (road.kind == TRIKE_ROAD_HAVERSINE)
        T = (road.start[road.nbumps - 1] + road.length[road.nbumps - 1] + 3.0) / u + 5.0;
    if (!tgrid)
        T = fmin(T, trike_road_end(&road) / u);
    int nt = 0;
    if (tgrid && strchr(tgrid, ':')) {
        if (cli_parse_time_grid(tgrid, &T, &nt) < 0) {
            code = cli_fail("--t '%s': expected T (s) or 0:T:N (N from 2 to %d samples)", tgrid, CLI_MAX_SAMPLES);
            goto done;
        }
        h = T / (nt - 1);
    } else {
        char *end;
        if (tgrid && (T = strtod(tgrid, &end), *end || !(T > 0) || !isfinite(T))) {
            code = cli_fail("--t '%s': expected T (s) or 0:T:N", tgrid);
            goto done;
        }
        if (!(ceil(T / h) + 1.0 <= CLI_MAX_SAMPLES)) {
            code = cli_fail("ride: %g s in steps of %g s is more than %d samples; give --t 0:T:N", T, h, CLI_MAX_SAMPLES);
            goto done;
        }
        nt = (int)(ceil(T / h) + 1.0);
        while (nt > 2 && u * h * (nt - 1) > trike_road_end(&road) * (1.0 + 1e-9))
            nt--; /* the last step inside the profile */
    }
    if (o.plot && nt > 2000001) { /* a plot holds every sample */
        code = cli_fail("ride: --plot draws at most 2000001 samples, got %d", nt);
        goto done;
    }
    trike_diag d = {0};
    /* a plot draws every sample and holds the histories; otherwise they are produced again
     * as they are written, and the run needs the memory of a block */
    rc = o.plot ? trike_ride_run(model, u, &road, h, nt, &ride, &d) : trike_ride_stream_open(model, u, &road, h, nt, &rs, &d);
    if (rc == TRIKE_OK && rs)
        rc = trike_ride_stream_metrics(rs, &ride);
    if (rc != TRIKE_OK) {
        code = d.message[0] ? cli_fail_diag(rc, &d) : cli_fail("ride: %s", trike_strerror(rc));
        goto done;
    }
    /* a wheel that leaves the ground: the numbers after it are the linear model's, not the
     * vehicle's (a 5071 N dynamic load against 2.3 kN static went without a word: issue 25) */
    for (int q = 0; !o.quiet && q < ride.ntravel; q++)
        if (!isnan(ride.lift_time[q]))
            fprintf(stderr,
                    "trike: warning: ride: the %s%s leaves the ground at t = %.4g s (its load falls by more "
                    "than its static %.4g N); the linear model does not hold after that\n",
                    ride.travel_name[q], strcmp(ride.travel_name[q], "wheel") ? " wheel" : "", ride.lift_time[q],
                    ride.static_tyre[q]);
    if (ride.start_rest && !o.quiet)
        fprintf(stderr, "trike: warning: ride: the model has no steady state under a constant road: it starts "
                        "from rest, and a road not at zero at t = 0 is a step\n");
    if (o.plot) {
        double *y = malloc((size_t)nt * 3 * sizeof *y);
        trike_names nm;
        if (!y || trike_names_alloc(&nm, 3, "") != TRIKE_OK) {
            free(y);
            code = cli_fail("out of memory");
            goto done;
        }
        trike_names_set(&nm, 0, "road [m]");
        trike_names_set(&nm, 1, "body [m]");
        trike_names_set(&nm, 2, "body acceleration [m/s^2]");
        for (int i = 0; i < nt; i++) {
            y[3 * i] = ride.road[i];
            y[3 * i + 1] = ride.body[i];
            y[3 * i + 2] = ride.acc[i];
        }
        int sel[3] = {0, 1, 2};
        char title[200];
        const char *mn = trike_model_name(model);
        snprintf(title, sizeof title, "%s%s%s at %g km/h", mn, mn[0] ? ": " : "", spec, u * 3.6);
        rc = trike_plot_time(ride.t, nt, y, 3, sel, 3, &nm, title, o.plot, &d);
        free(y);
        trike_names_free(&nm);
        if (rc != TRIKE_OK) {
            code = cli_fail_plot(rc, &d);
            goto done;
        }
    }
    if ((code = cli_open_output(&o)) < 0) {
        rc = rs ? trike_io_write_ride_stream(rs, &ride, u, o.fmt, o.out) : trike_io_write_ride(&ride, u, o.fmt, o.out);
        code = cli_finish_output(&o, rc, "ride");
    }
done:
    trike_ride_stream_free(rs);
    trike_ride_free(&ride);
    trike_road_free(&road);
    free(us);
    trike_model_free(model);
    return code;
}
