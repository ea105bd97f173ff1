#!/usr/bin/python3
"""Reference for trike boundary on the benchmark bicycle (tests/test_design.c).

The benchmark bicycle of Meijaard et al. (2007), M q'' + v C1 q' + (g K0 + v^2 K2) q = 0 with
g K0 as in tests/data/bicycle-benchmark.yaml, with the entry K2[1][2] (trike's key K.2.1.2, the
v^2 roll-steer stiffness) varied over [55, 110]. At each of the 11 values
p_j = 55 + (j / 10) * 55 (the same floating-point formula as trike's seed grid):
  - the weave speed (a complex pair's real part crossing zero) and the capsize speed (a real
    eigenvalue crossing zero) in [0.5, 12] m/s, by bisection to 1e-15 relative on numpy/LAPACK
    eigenvalues of the first-order form, each bracket found on a 2000-speed scan;
  - the Bogdanov-Takens point where the weave and capsize speeds meet (a double zero
    eigenvalue): Newton's method on the characteristic polynomial's two lowest coefficients
    c0 = det A = 0 and c1 = 0 in (p, v), with a numerical Jacobian.
Run: /usr/bin/python3 bicycle_boundary.py > ../bicycle-boundary.json
"""
import json
import numpy as np

M = np.array([[80.81722, 2.31941332208709], [2.31941332208709, 0.29784188199686]])
C1 = np.array([[0.0, 33.86641391492494], [-0.85035641456978, 1.68540397397560]])
gK0 = np.array([[-794.1195, -25.501260323012443], [-25.501260323012443, -7.8803228177904258]])
K2 = np.array([[0.0, 76.59734589573222], [0.0, 2.65431523794604]])


def A(v, p):
    k2 = K2.copy()
    k2[0, 1] = p
    Mi = np.linalg.inv(M)
    return np.block([[np.zeros((2, 2)), np.eye(2)], [-Mi @ (gK0 + v * v * k2), -Mi @ (v * C1)]])


def weave(v, p):
    ev = np.linalg.eigvals(A(v, p))
    osc = [e.real for e in ev if abs(e.imag) > 1e-9]
    return max(osc) if osc else None


def capsize(v, p):
    ev = np.linalg.eigvals(A(v, p))
    real = [e.real for e in ev if abs(e.imag) <= 1e-9]
    # the real eigenvalue nearest zero
    return min(real, key=abs) if real else None


def roots(f, p, lo=0.5, hi=12.0, n=2000):
    out = []
    vs = np.linspace(lo, hi, n)
    prev = None
    for a, b in zip(vs[:-1], vs[1:]):
        fa, fb = f(a, p), f(b, p)
        if fa is None or fb is None or (fa > 0) == (fb > 0):
            continue
        for _ in range(200):
            m = 0.5 * (a + b)
            fm = f(m, p)
            if fm is None:
                break
            if (fm > 0) == (fa > 0):
                a, fa = m, fm
            else:
                b = m
            if b - a <= 1e-15 * b:
                break
        r = 0.5 * (a + b)
        if abs(f(r, p)) < 1e-9:  # a zero, not a jump where the eigenvalue nearest zero changes
            out.append(r)
    return out


def bt():
    def c01(x):
        c = np.poly(A(x[1], x[0]))  # [1, c3, c2, c1, c0]
        return np.array([c[4], c[3]])
    x = np.array([60.0, 3.1])
    for _ in range(50):
        f = c01(x)
        J = np.zeros((2, 2))
        for k in range(2):
            h = 1e-6 * max(abs(x[k]), 1.0)
            e = np.zeros(2)
            e[k] = h
            J[:, k] = (c01(x + e) - c01(x - e)) / (2 * h)
        dx = np.linalg.solve(J, -f)
        x = x + dx
        if np.max(np.abs(dx / x)) < 1e-15:
            break
    return x


rows = []
for j in range(11):
    p = 55.0 + (j / 10.0) * 55.0
    rows.append({"p": p, "weave": roots(weave, p), "capsize": roots(capsize, p)})
b = bt()
print(json.dumps({"key": "K.2.1.2", "p_range": [55.0, 110.0], "speeds": [0.5, 12.0],
                  "points": rows, "bogdanov_takens": [b[0], b[1]],
                  "source": "tests/data/generate/bicycle_boundary.py (numpy " + np.__version__ + ")"}, indent=1))
