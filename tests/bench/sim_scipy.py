"""scipy side of tests/bench/run: scipy.signal.lsim of the system written by bench_sim with
the same input over N steps of 1 ms, timed in Python."""
import sys, time
import numpy as np
import scipy.signal as sig

def mat(f):
    r, c = map(int, f.readline().split())
    return np.array([list(map(float, f.readline().split())) for _ in range(r)]).reshape(r, c)

d, N = sys.argv[1], int(sys.argv[2])
with open(f"{d}/sim_sys.txt") as f:
    A, B, C, D = (mat(f) for _ in range(4))
k = np.arange(N)[:, None]
U = 0.01 * np.sin(0.013 * k + np.arange(B.shape[1])[None, :]) + 0.003 * np.sin(0.17 * k)
t = np.arange(N) * 1e-3
t0 = time.perf_counter()
_, y, _ = sig.lsim(sig.StateSpace(A, B, C, D), U, t, interp=False)
dt = (time.perf_counter() - t0) / N * 1e6
print(f"scipy lsim: {N} steps: {dt:.4f} us/step [y {y[-1, 0]:.6g}]")
