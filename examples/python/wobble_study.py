#!/usr/bin/python3
"""The default auto-rickshaw's wobble from Python (docs/python.md): sweep it, plot its damping
ratio against speed (matplotlib, when installed), and find the least steering damping that
keeps the wobble's damping ratio at 0.05 or more from 1 to 20 m/s (scipy.optimize when
installed, bisection otherwise); then the same for the vehicle with a flexible fork, whose
wobble is unstable at low speed (examples/auto-rickshaw-flexible.yaml).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/wobble_study.py [PLOT.png]
"""
import os
import sys

import numpy as np

import trike

SPEEDS = np.linspace(1.0, 20.0, 96)
ZETA_MIN = 0.05


def wobble_zeta(model):
    """the least damping ratio of the wobble over SPEEDS, from the modes at each speed (each
    labelled by where its kinetic energy sits, the same label at every speed)"""
    worst = np.inf
    for r in model.modes(SPEEDS):
        z = [z for z, lab in zip(r["zeta"], r["labels"]) if lab == "wobble"]
        worst = min(worst, min(z)) if z else worst
    return worst


def study(base, plot=None):
    sw = base.sweep(SPEEDS)
    wob = [b for b, lab in enumerate(sw["labels"]) if lab == "wobble"]
    print(f"{base.name}: {len(sw['speeds'])} speeds after refinement, wobble branch {wob}")
    for c in sw["critical_speeds"]:
        print(f"  {c['speed']:.6f} m/s  {c['label']}: {c['kind']}")
    z0 = wobble_zeta(base)
    print(f"least wobble damping ratio over 1..20 m/s: {z0:.4f} (steering.damping as in the model)")

    def margin(c):  # > 0: the requirement holds with steering damping c (N m s/rad)
        return wobble_zeta(base.with_params({"steering.damping": float(c)})) - ZETA_MIN

    lo, hi = 0.0, 50.0
    if margin(lo) >= 0:
        print("the requirement holds without steering damping")
        best = 0.0
    else:
        try:
            from scipy.optimize import brentq
            best = brentq(margin, lo, hi, xtol=1e-6)
        except ImportError:  # bisection to the same tolerance
            while hi - lo > 1e-6:
                mid = 0.5 * (lo + hi)
                lo, hi = (mid, hi) if margin(mid) < 0 else (lo, mid)
            best = hi
        print(f"least steering damping for zeta >= {ZETA_MIN} from 1 to 20 m/s: {best:.6f} N m s/rad")

    if plot:
        try:
            import matplotlib
            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
        except ImportError:
            print("matplotlib not installed: no plot")
            return
        fig, ax = plt.subplots()
        for b in wob:
            e = sw["eigenvalues"][:, b]
            osc = e.imag > 0
            ax.plot(sw["speeds"][osc], -e.real[osc] / np.abs(e[osc]), label="wobble")
        ax.axhline(ZETA_MIN, color="grey", ls="--", label=f"zeta = {ZETA_MIN}")
        ax.set_xlabel("speed [m/s]")
        ax.set_ylabel("damping ratio [-]")
        ax.legend()
        fig.savefig(plot)
        print(f"plot: {plot}")


def main():
    study(trike.default_vehicle(), sys.argv[1] if len(sys.argv) > 1 else None)
    here = os.path.dirname(os.path.abspath(__file__))
    print()
    study(trike.load(os.path.join(here, "..", "auto-rickshaw-flexible.yaml")))


if __name__ == "__main__":
    main()
