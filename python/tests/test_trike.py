"""The trike Python package against the CLI's JSON on the same model (the same values, bit
for bit: both call the same C code, and the JSON's numbers read back exactly), against the
bicycle benchmark's published weave and capsize speeds, and on bad input (exceptions, never a
crash). Run by ctest (test `python`), which sets PYTHONPATH, TRIKE_CLI and TRIKE_SOURCE."""
import json
import os
import subprocess
import threading

import numpy as np
import pytest

import trike

CLI = os.environ.get("TRIKE_CLI", "trike")
SRC = os.environ.get("TRIKE_SOURCE", os.path.join(os.path.dirname(__file__), "..", ".."))
DATA = os.path.join(SRC, "tests", "data")
BICYCLE = os.path.join(DATA, "bicycle-benchmark.yaml")


def cli_json(*args):
    out = subprocess.run([CLI, *args, "-f", "json", "-q"], check=True, capture_output=True, text=True,
                         stdin=subprocess.DEVNULL).stdout
    return json.loads(out)


def test_model_names():
    m = trike.default_vehicle()
    info = cli_json("info")
    assert m.states == info["states"] and m.inputs == info["inputs"] and m.outputs == info["outputs"]
    assert m.speed == info["speed"]
    assert m.params == info["parameters"] and m.params["mass [kg]"] == 610


def test_modes_equal_cli():
    m = trike.default_vehicle()
    for u in (2.0, 8.33, 15.5):
        ref = cli_json("modes", "--speed", repr(u))
        got = m.modes(u)
        assert len(got["eigenvalues"]) == len(ref["modes"])
        for k, r in enumerate(ref["modes"]):
            assert got["eigenvalues"][k].real == r["eigenvalue"][0]
            assert got["eigenvalues"][k].imag == r["eigenvalue"][1]
            assert got["wn_hz"][k] == r["wn_hz"] and got["zeta"][k] == r["zeta"]
            assert got["labels"][k] == r["label"]
    # vectorised: one dict per speed, the same as one at a time
    many = m.modes([2.0, 8.33])
    assert np.array_equal(many[1]["eigenvalues"], m.modes(8.33)["eigenvalues"])


def test_ss_equal_cli_export():
    m = trike.default_vehicle()
    A, B, C, D = m.ss(8.33)
    ref = cli_json("export", "--speed", "8.33")
    assert np.array_equal(A, np.array(ref["A"])) and np.array_equal(B, np.array(ref["B"]))
    assert np.array_equal(C, np.array(ref["C"])) and np.array_equal(D, np.array(ref["D"]))


def test_sweep_equal_cli():
    m = trike.default_vehicle()
    speeds = np.linspace(1.0, 20.0, 39)
    ref = cli_json("sweep", "--speeds", "1:20:39")
    got = m.sweep(speeds, threads=2)
    rc = ref["critical_speeds"]
    assert len(got["critical_speeds"]) == len(rc)
    for g, r in zip(got["critical_speeds"], rc):
        assert g["speed"] == r["speed"] and g["label"] == r["label"]


def test_bicycle_weave_and_capsize():
    """Meijaard et al. 2007, Proc. R. Soc. A 463, Table 2 (tests/data/meijaard-2007.json)"""
    ref = json.load(open(os.path.join(DATA, "meijaard-2007.json")))
    m = trike.load(BICYCLE)
    s = m.sweep(np.linspace(0.5, 10.0, 96))
    weave = [c["speed"] for c in s["critical_speeds"] if c["kind"] == "stabilising"]
    capsize = [c["speed"] for c in s["critical_speeds"] if c["kind"] == "destabilising"]
    assert abs(weave[0] - ref["weave_speed"]) <= 1e-12 * ref["weave_speed"]
    assert abs(capsize[-1] - ref["capsize_speed"]) <= 1e-12 * ref["capsize_speed"]


def test_golden_loop_against_closed_form_and_matlab():
    """L = 25 / (s^3 + 10 s^2 + 10 s + 10) (tests/data/loop-golden.yaml): H(jw) against the
    closed form to a few eps, the margins against MATLAB's documentation (margins-golden.json,
    its 4-5 digits)"""
    m = trike.load(os.path.join(DATA, "loop-golden.yaml"))
    w = np.logspace(-2, 2, 81)
    s = 1j * w
    exact = 25.0 / (s ** 3 + 10 * s ** 2 + 10 * s + 10)
    h = m.freqresp(0, 0, w, u=0.0)
    assert np.max(np.abs(h - exact) / np.abs(exact)) <= 1e-14
    g = json.load(open(os.path.join(DATA, "margins-golden.json")))["cases"][0]
    mg = m.margins(0, 0, u=0.0)
    assert abs(mg["gm"] - g["gm"]) <= 5e-5 * g["gm"] and abs(mg["pm_deg"] - g["pm_deg"]) <= 5e-5 * g["pm_deg"]
    assert abs(mg["w_gc"] - g["w_gc"]) <= 5e-5 * g["w_gc"] and mg["stable"] == g["stable"]


def test_freqresp_equal_cli():
    m = trike.default_vehicle()
    ref = cli_json("bode", "--input", "T_steer", "--output", "yaw_rate", "--freq", "0.1:100:50")
    w = np.array(ref["w_rad_s"])
    h = m.freqresp("T_steer", "yaw_rate", w)
    assert np.array_equal(h.real, np.array(ref["re"])) and np.array_equal(h.imag, np.array(ref["im"]))
    b = m.bode(0, 1, w)
    assert np.array_equal(b["phase_deg"], np.array(ref["phase_deg"]))


def test_tf_and_margins_equal_cli():
    m = trike.default_vehicle()
    ref = cli_json("margins", "--input", "road_front", "--output", "body_acc")
    got = m.margins("road_front", "body_acc")
    assert got["pm_deg"] == ref["pm_deg"] and got["w_gc"] == ref["w_gc"]
    assert len(got["crossings"]) == len(ref["crossings"])
    t = cli_json("tf", "--input", "T_steer", "--output", "yaw_rate")
    g = m.tf("T_steer", "yaw_rate")
    assert g["gain"] == t["gain"] and g["dcgain"] == t["dcgain"] and g["relative_degree"] == t["relative_degree"]
    assert [complex(*p) for p in t["poles"]] == list(g["poles"])


def test_step_equal_cli():
    m = trike.default_vehicle()
    ref = cli_json("sim", "--input", "T_steer", "--t", "0:2:201")
    got = m.step("T_steer", t_end=2.0, nt=201)
    for q, name in enumerate(got["outputs"]):
        assert np.array_equal(got["y"][:, q], np.array(ref["outputs"][name]))
        for k, v in got["step_info"][name].items():
            assert v == ref["step_info"][name][k]


def test_unstable_step_has_no_figures():
    m = trike.load(BICYCLE)
    info = m.step("T_steer", u=2.0, t_end=5.0, nt=11)["step_info"]["roll"]
    assert info["overshoot_pct"] is None and info["final_value"] is None
    assert info["reason"].startswith("unstable")


def test_with_params_equals_set():
    m = trike.default_vehicle().with_params({"steering.trail": 0.07})
    ref = cli_json("modes", "--set", "steering.trail=0.07")
    assert [e.real for e in m.modes()["eigenvalues"]] == [r["eigenvalue"][0] for r in ref["modes"]]


@pytest.mark.parametrize("name,where", [
    ("syntax.yaml", (5, 1)), ("unknown-key.yaml", (5, 1)), ("nan.yaml", (4, 17)),
    ("singular-mass.yaml", (3, 1)), ("directive-after-cr.yaml", (3, 13))])
def test_bad_files_raise(name, where):
    """the reliability suite's bad files: the place the CLI names (a singular mass matrix when
    the model is evaluated, the others when it is read)"""
    with pytest.raises(trike.ModelError) as e:
        trike.load(os.path.join(DATA, "bad", name)).modes(5.0)
    assert (e.value.line, e.value.column) == where and e.value.file.endswith(name)


def test_bad_arguments():
    m = trike.default_vehicle()
    with pytest.raises(ValueError):
        m.tf("nope", "yaw_rate")
    with pytest.raises(ValueError):
        m.modes(float("nan"))
    with pytest.raises(ValueError):
        m.sweep([3.0, 2.0, 1.0])
    with pytest.raises(TypeError):
        trike.default_vehicle(set={"steering.trail": [1]})
    with pytest.raises(trike.ModelError) as e:
        trike.default_vehicle(set={"mass": -1})
    assert "mass must be > 0" in e.value.message
    with pytest.raises(trike.ModelError):
        trike.load("/nonexistent/model.yaml")


def test_threads_in_parallel():
    """two sweeps at once (the GIL released), each equal to the same sweep alone"""
    m = trike.default_vehicle()
    speeds = np.linspace(1.0, 20.0, 400)
    alone = m.sweep(speeds, threads=1)
    out = [None, None]

    def run(i):
        out[i] = m.sweep(speeds, threads=1)

    ts = [threading.Thread(target=run, args=(i,)) for i in range(2)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    for r in out:
        assert np.array_equal(r["eigenvalues"], alone["eigenvalues"])


def test_limits_ride_sensitivity_equal_cli():
    m = trike.default_vehicle()
    ref = cli_json("limits", "--radius", "20")
    got = m.limits(radius=20.0)
    assert got["tip_ay"] == ref["tip_ay"] and got["understeer"] == ref["understeer_gradient"]
    assert got["characteristic_speed"] == ref["characteristic_speed"]
    r = m.ride("iso8608:C", u=40 / 3.6, t=2.0)
    rr = cli_json("ride", "--road", "iso8608:C", "--speed", "40km/h", "--t", "2")
    assert r["peak_acc"] == rr["peak_acc"] and r["vdv"] == rr["vdv"] and r["start"] == rr["start"]
    assert np.array_equal(r["body_acc"], np.array(rr["body_acc"]))
    eig, s = m.sensitivity("steering.trail", 8.33)
    ref = cli_json("modes", "--sensitivity", "steering.trail")
    for k, mo in enumerate(ref["modes"]):
        d = mo["sensitivity"]["steering.trail"]
        assert s[k] == complex(d[0], d[1])


def test_typed_constructors_and_check():
    qc = trike.QuarterCar(sprung_mass=250, unsprung_mass=35, spring_stiffness=16000, damping=1000,
                          tyre_stiffness=160000, speed=10)
    # the same parameters in a file: the same modes, bit for bit
    text = ("format: trike/1\nkind: quarter_car\nspeed: 10\nsprung_mass: 250\nunsprung_mass: 35\n"
            "spring_stiffness: 16000\ndamping: 1000\ntyre_stiffness: 160000\n")
    assert np.array_equal(qc.modes()["eigenvalues"], trike.load(text).modes()["eigenvalues"])
    assert len(qc.modes()["eigenvalues"]) == 2
    with pytest.raises(trike.ModelError) as e:
        trike.QuarterCar(sprung_mass=-1, unsprung_mass=35, spring_stiffness=16000, damping=1000, tyre_stiffness=1)
    assert "sprung_mass" in e.value.message
    rows = trike.check(os.path.join(DATA, "check", "golden-car.yaml"))
    assert rows and all(r["status"] == "ok" for r in rows)


def test_example_wobble_study():
    """examples/python/wobble_study.py: the damping it finds for the flexible fork meets
    zeta >= 0.05 and a little less does not"""
    ex = os.path.join(SRC, "examples", "python", "wobble_study.py")
    out = subprocess.run(["/usr/bin/python3", ex], check=True, capture_output=True, text=True,
                         env=dict(os.environ)).stdout
    line = [l for l in out.splitlines() if l.startswith("least steering damping")][-1]
    c = float(line.split(":")[1].split()[0])
    flex = trike.load(os.path.join(SRC, "examples", "auto-rickshaw-flexible.yaml"))
    speeds = np.linspace(1.0, 20.0, 96)

    def worst(cc):
        m = flex.with_params({"steering.damping": cc})
        return min(min(z for z, l in zip(r["zeta"], r["labels"]) if l == "wobble") for r in m.modes(speeds))

    assert worst(c) >= 0.05 - 1e-6 and worst(c - 1e-3) < 0.05


def test_vary_equal_cli():
    m = trike.default_vehicle()
    pts = m.vary({"steering.trail": (0.03, 0.1, 4)}, np.linspace(1, 20, 20), threads=2)
    ref = cli_json("sweep", "--speeds", "1:20:20", "--vary", "steering.trail=0.03:0.1:4")
    assert len(pts) == len(ref["points"])
    for p, r in zip(pts, ref["points"]):
        assert list(p["values"]) == r["values"]
        assert [c["speed"] for c in p["critical_speeds"]] == [c["speed"] for c in r["critical_speeds"]]


def test_every_bad_file_raises_not_crashes():
    """the reliability suite's bad model files: an exception, never a crash (ASan builds run
    this too)"""
    bad = os.path.join(DATA, "bad")
    n = 0
    for name in sorted(os.listdir(bad)):
        if not name.endswith((".yaml", ".yml")):
            continue
        try:
            trike.load(os.path.join(bad, name)).modes(5.0)
        except (trike.ModelError, ValueError):
            n += 1
    assert n >= 10


def test_sim_equal_cli():
    m = trike.default_vehicle()
    for sig, spec, kw in (("impulse", "impulse", {}), ("sine", "sine:freq=2,amp=1.5", {"freq": 2.0, "amplitude": 1.5})):
        ref = cli_json("sim", "--input", "T_steer", "--signal", spec, "--t", "0:2:201")
        got = m.sim("T_steer", t_end=2.0, nt=201, signal=sig, **kw)
        for q, name in enumerate(got["outputs"]):
            assert np.array_equal(got["y"][:, q], np.array(ref["outputs"][name])), (sig, name)
    x0 = np.zeros(len(m.states))
    x0[m.states.index("roll")] = 0.01
    ref = cli_json("sim", "--signal", "initial", "--x0", ",".join(repr(v) for v in x0), "--t", "0:1:101")
    got = m.sim(t_end=1.0, nt=101, signal="initial", x0=x0)
    assert np.array_equal(got["y"][:, m.outputs.index("roll")], np.array(ref["outputs"]["roll"]))
    with pytest.raises(ValueError):
        m.sim("T_steer", t_end=1.0, nt=11, signal="sine", freq=100.0)


def test_review_findings():
    """what a review found (issue 26): errors that leaked references, strings cut inside a
    character, t_end ignored, bad arguments raising other types"""
    import sys
    m = trike.default_vehicle()
    z0 = sys.getrefcount(0)
    for _ in range(200):
        with pytest.raises(trike.ModelError):
            m.modes(0.0)  # the default vehicle needs u > 0
    assert sys.getrefcount(0) - z0 < 10
    with pytest.raises(trike.ModelError):
        trike.load("format: trike/1\nkind: quarter_car\na" + "\u00e9" * 100 + ": 1\n")
    assert m.step(0, t_end=5.0)["t"][-1] == 5.0
    with pytest.raises(ValueError):
        m.step(0, t_end=-5.0, nt=100)
    for bad in (lambda: m.limits(-5), lambda: m.limits(5, float("nan")), lambda: m.limits(5, 20, mu=[-1]),
                lambda: m.vary({"steering.trail": (0.03, 0.1, 4)}, [3, 2, 1]), lambda: m.ride("iso8608:C", h=0),
                lambda: m.vary({"steering.trail": (0.03, 0.1)}, [1, 2]),
                lambda: trike.default_vehicle(set={"steering.trail": "0.1\0"}),
                lambda: m.sim(signal="initial", x0=[float("nan")] * len(m.states)),
                lambda: m.freqresp(0, 0, [1.0], rtol=-1)):
        with pytest.raises(ValueError):
            bad()
    with pytest.raises(trike.ModelError) as e:
        trike.load("/nope.yaml")
    assert e.value.file == "/nope.yaml"
