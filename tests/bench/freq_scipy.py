"""scipy side of tests/bench/run: scipy.signal.freqresp of the systems written by bench_freq
(/usr/bin/python3, Debian's python3-scipy), timed in Python, and its accuracy at the
reference points. Prints one line per n."""
import sys, time
import numpy as np
import scipy.signal as sig

def main(d, reps):
    for n in (4, 20, 50, 200):
        with open(f"{d}/sys_n{n}.txt") as f:
            n_, nw = map(int, f.readline().split())
            A = np.array([list(map(float, f.readline().split())) for _ in range(n)])
            B = np.array(list(map(float, f.readline().split()))).reshape(n, 1)
            C = np.array(list(map(float, f.readline().split()))).reshape(1, n)
            w = np.array(list(map(float, f.readline().split())))
        ref = np.loadtxt(f"{d}/ref_n{n}.txt")
        sysl = sig.StateSpace(A, B, C, np.zeros((1, 1)))
        ts = []
        for _ in range(reps):
            t0 = time.perf_counter()
            _, H = sig.freqresp(sysl, w)
            ts.append((time.perf_counter() - t0) / nw * 1e6)
        href = ref[:, 1] + 1j * ref[:, 2]
        idx = ref[:, 0].astype(int) - 1
        err = np.max(np.abs(H[idx] - href) / np.abs(href))
        print(f"{n:<5d} {'scipy freqresp':<26s} {np.median(ts):12.3f} {'-':>12s} {err:14.3g}")

main(sys.argv[1], int(sys.argv[2]) if len(sys.argv) > 2 else 5)
