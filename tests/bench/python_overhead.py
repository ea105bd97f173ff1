#!/usr/bin/python3
"""The Python package's call overhead (docs/performance.md): model.modes(u) on the default
vehicle against the same C call (trike_model_modes_at, timed inside the extension as the
raw _trike call with its conversions), and a sweep from Python against the CLI's whole command.
Medians of several runs. PYTHONPATH=build/python /usr/bin/python3 tests/bench/python_overhead.py TRIKE"""
import statistics
import subprocess
import sys
import time

import numpy as np

import trike

cli = sys.argv[1] if len(sys.argv) > 1 else "build/tools/trike"
m = trike.default_vehicle()
core = m._m


def median_us(f, n=2000, reps=7):
    out = []
    for _ in range(reps):
        t0 = time.perf_counter()
        for _ in range(n):
            f()
        out.append((time.perf_counter() - t0) / n * 1e6)
    return statistics.median(out)


u = [8.33]
t_py = median_us(lambda: m.modes(8.33))
t_core = median_us(lambda: core.modes(u))
# the C work alone: many speeds in one call, per speed (conversions amortised the same way)
many = np.full(2000, 8.33)
t_c = median_us(lambda: core.modes(many), n=1, reps=7) / len(many)
print(f"model.modes(u): median {t_py:.1f} us; the extension call {t_core:.1f} us; the C work per speed "
      f"{t_c:.1f} us; overhead {t_py - t_c:.1f} us ({t_py / t_c:.2f}x the C call)")
speeds = np.linspace(1, 20, 20000)
ts = []
for _ in range(5):
    t0 = time.perf_counter()
    m.sweep(speeds, threads=2)
    ts.append(time.perf_counter() - t0)
tc = []
for _ in range(5):
    t0 = time.perf_counter()
    subprocess.run([cli, "sweep", "--speeds", "1:20:20000", "--threads", "2", "-f", "json", "-o", "/dev/null"],
                   check=True)
    tc.append(time.perf_counter() - t0)
print(f"sweep of 20000 speeds on 2 threads: Python median {statistics.median(ts) * 1e3:.1f} ms, "
      f"CLI (whole command, JSON to /dev/null) {statistics.median(tc) * 1e3:.1f} ms")
