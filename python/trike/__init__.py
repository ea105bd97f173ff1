"""trike: the linear dynamics of three-wheeled vehicles, from Python (docs/python.md).

The functions call libtrike's C API (the extension ``trike._trike``), not the command line:
each call builds what it needs, releases the GIL while it computes, and returns new numpy
arrays, so threads run in parallel and nothing points into a model that is gone.

    >>> import trike
    >>> m = trike.default_vehicle()
    >>> m.modes(8.33)["labels"][:2]
    ['yaw/sideslip', 'yaw/sideslip 2']

Errors in a model or a computation raise :class:`ModelError` (``.file``, ``.line``,
``.column``, ``.message``); bad arguments raise ``ValueError`` or ``TypeError``.
"""
import math
import os

import numpy as np

from . import _trike
from ._trike import ModelError

__all__ = ["ModelError", "Model", "load", "default_vehicle", "ThreeWheeler", "QuarterCar", "check"]


def _overrides(params):
    """{key: value} -> [(key, text)] as --set takes them; floats as their shortest round-trip
    decimal (repr), so that the model read is the one the CLI reads with the same --set"""
    if params is None:
        return []
    if not isinstance(params, dict):
        raise TypeError("set: a dict {key: value}")
    out = []
    for k, v in params.items():
        if not isinstance(k, str):
            raise TypeError("set: the keys are strings such as 'steering.trail'")
        if isinstance(v, bool) or not isinstance(v, (int, float, str)):
            raise TypeError(f"set: {k}: a number or a string")
        if isinstance(v, float) and not math.isfinite(v):
            raise ValueError(f"set: {k}: {v} is not finite")
        text = repr(v) if isinstance(v, float) else str(v)
        if "\0" in k or "\0" in text:
            raise ValueError(f"set: {k!r}: a NUL character")
        out.append((k, text))
    return out


def load(path_or_text, set=None):
    """A model from a file path or from YAML text (docs/file-format.md), with ``set``
    overrides ``{"steering.trail": 0.07, ...}`` applied as ``--set`` applies them."""
    if not isinstance(path_or_text, str):
        raise TypeError("load: a path or YAML text")
    ov = _overrides(set)
    if "\n" not in path_or_text and os.path.exists(path_or_text):
        return Model(_trike.load_file(path_or_text, ov), ("file", path_or_text), ov)
    if "\n" not in path_or_text and (path_or_text.endswith((".yaml", ".yml", ".json"))):
        e = ModelError(f"{path_or_text}: no such model file")
        e.file, e.line, e.column, e.message, e.status = path_or_text, 0, 0, "no such model file", 0
        raise e
    return Model(_trike.load_text(path_or_text, "<text>", ov), ("text", path_or_text), ov)


def default_vehicle(set=None):
    """The model compiled into trike: a loaded delta auto-rickshaw (docs/vehicles.md)."""
    ov = _overrides(set)
    return Model(_trike.default_vehicle(ov), ("default", None), ov)


def _from_params(kind, params):
    """a model of kind from nested dicts as the YAML has them (docs/file-format.md), read by
    the same reader as a file, so its checks and messages are the file's"""
    import json
    doc = {"format": "trike/1", "kind": kind}
    doc.update(params)
    text = json.dumps(doc, indent=1, allow_nan=False)
    return Model(_trike.load_text(text, f"<{kind}>", []), ("text", text), [])


def ThreeWheeler(**params):
    """A three_wheeler from its parameters, nested as in the YAML: ``mass=..., wheels=[{...}],
    steering={...}``. Errors name ``<three_wheeler>:LINE:COLUMN`` of the JSON the parameters
    make, and the key."""
    return _from_params("three_wheeler", params)


def QuarterCar(**params):
    """A quarter_car from ``sprung_mass``, ``unsprung_mass``, ``spring_stiffness``, ``damping``,
    ``tyre_stiffness`` (and optionally ``tyre_damping``, ``speed``, ``name``)."""
    return _from_params("quarter_car", params)


def check(baseline, set=None):
    """The rows of ``trike check BASELINE``: dicts of name, expected, actual, tolerance and
    status (ok, FAIL, MISSING, NEW)."""
    return _trike.check(baseline, _overrides(set))


class Model:
    """A built model. Channels are named or 0-based indices; speeds in m/s; frequencies in
    rad/s. Make one with :func:`load` or :func:`default_vehicle`."""

    def __init__(self, core, source, overrides):
        self._m = core
        self._source = source
        self._ov = list(overrides)
        info = core.info()
        self.name = info["name"]
        self.states = info["states"]
        self.inputs = info["inputs"]
        self.outputs = info["outputs"]
        self.coordinates = info["coords"]
        self.speed = info["speed"]
        self.params = info["params"]  # the parameters as trike info lists them, names with units
        self.overrides = dict(self._ov)

    def __repr__(self):
        return f"<trike.Model {self.name!r}: {len(self.states)} states, {len(self.inputs)} inputs, " \
               f"{len(self.outputs)} outputs>"

    def with_params(self, params):
        """A new model: this one read again with more overrides (the later win)."""
        ov = self._ov + _overrides(params)
        kind, src = self._source
        if kind == "file":
            core = _trike.load_file(src, ov)
        elif kind == "text":
            core = _trike.load_text(src, "<text>", ov)
        else:
            core = _trike.default_vehicle(ov)
        return Model(core, self._source, ov)

    # -- helpers ---------------------------------------------------------------------------
    @staticmethod
    def _finite(name, x, lo=None, strict=False):
        x = float(x)
        if not math.isfinite(x) or (lo is not None and (x <= lo if strict else x < lo)):
            raise ValueError(f"{name} {x}: a finite number {'>' if strict else '>='} {lo}" if lo is not None
                             else f"{name} {x}: a finite number")
        return x

    @staticmethod
    def _speeds(speeds):
        us = np.asarray(speeds, dtype=float)
        if us.ndim != 1 or us.size < 1 or not np.all(np.isfinite(us)):
            raise ValueError("speeds: a 1-D array of finite speeds")
        if np.any(np.diff(us) <= 0):
            raise ValueError("speeds must increase")
        return us

    def _u(self, u):
        if u is None:
            if self.speed is None:
                raise ValueError("give a speed u: the model has no nominal speed")
            return float(self.speed)
        u = float(u)
        if not math.isfinite(u):
            raise ValueError(f"speed {u} is not finite")
        return u

    def _channel(self, names, what, c):
        if isinstance(c, (int, np.integer)) and not isinstance(c, bool):
            if 0 <= c < len(names):
                return int(c)
            raise ValueError(f"{what} {c}: the model has {len(names)} {what}s (0..{len(names) - 1})")
        if isinstance(c, str) and c in names:
            return names.index(c)
        raise ValueError(f"{what} {c!r}: no such {what} (the model has {', '.join(names)})")

    # -- analyses --------------------------------------------------------------------------
    def ss(self, u=None):
        """(A, B, C, D) at speed u, float64 arrays; (A, B, C, D, E) where the model has E."""
        A, B, C, D, E = self._m.ss(self._u(u))
        return (A, B, C, D) if E is None else (A, B, C, D, E)

    def modes(self, u=None):
        """The modes at speed u: a dict of ``eigenvalues`` (Im >= 0, one per mode), ``wn_hz``,
        ``zeta``, ``cond`` (condition numbers), ``stability``, ``labels``, ``shapes`` (modes x
        coordinates). With an array of speeds, a list of such dicts."""
        if np.ndim(u) == 0:
            return self._m.modes([self._u(u)])[0]
        us = np.asarray(u, dtype=float)
        if not np.all(np.isfinite(us)):
            raise ValueError("speeds must be finite")
        return self._m.modes(us)

    def sweep(self, speeds, threads=0):
        """Modes over increasing speeds, tracked into branches: ``speeds`` (after refinement),
        ``eigenvalues`` (points x branches), ``labels`` (per branch) and ``critical_speeds``
        (dicts of branch, label, kind, speed, eigenvalue). threads=0: the machine's cores."""
        us = self._speeds(speeds)
        t = int(threads) if threads else (os.cpu_count() or 1)
        return self._m.sweep(us, max(1, min(t, 64)))

    def freqresp(self, input, output, w, u=None, rtol=1e-13):
        """H(j w) of one channel on w (rad/s): a complex array, as ``trike bode`` computes it."""
        return self.bode(input, output, w, u, rtol)["h"]

    def bode(self, input, output, w, u=None, rtol=1e-13):
        """Bode data: ``w``, ``h``, ``mag``, ``mag_db``, ``phase_deg`` (continuous), ``hits_pole``."""
        i = self._channel(self.inputs, "input", input)
        o = self._channel(self.outputs, "output", output)
        w = np.atleast_1d(np.asarray(w, dtype=float))
        if w.ndim != 1 or not np.all(np.isfinite(w)) or np.any(w < 0):
            raise ValueError("w: finite frequencies >= 0 (rad/s)")
        return self._m.freqresp(i, o, w, self._u(u), self._finite("rtol", rtol, 0.0))

    def tf(self, input, output, u=None):
        """The channel's transfer function: ``poles``, ``zeros``, ``gain``, ``dcgain``,
        ``relative_degree``, ``minimum_phase``, ``hidden_modes``, ``num``, ``den``."""
        return self._m.tf(self._channel(self.inputs, "input", input),
                          self._channel(self.outputs, "output", output), self._u(u))

    def margins(self, input, output, u=None):
        """Gain, phase and delay margins of the channel taken as a loop in negative feedback,
        headlines as MATLAB's ``margin`` picks them, every crossing listed."""
        return self._m.margins(self._channel(self.inputs, "input", input),
                               self._channel(self.outputs, "output", output), self._u(u))

    def step(self, input, u=None, t_end=0.0, nt=0):
        """The unit step response of every output: ``t``, ``y`` (nt x outputs), ``outputs`` and
        ``step_info`` per output (MATLAB's stepinfo; None where undefined, with the reason).
        t_end = nt = 0: the automatic time grid; t_end alone: that long at its step."""
        return self._m.step(self._channel(self.inputs, "input", input), self._u(u), float(t_end), int(nt))

    def limits(self, u=None, radius=0.0, mu=()):
        """Skid and tip-over limits (a three_wheeler), as ``trike limits``: at speed u (default
        the nominal one; 0: the static limits), on a radius (m, 0: none), with extra friction
        coefficients beside the four surfaces."""
        u = self._finite("speed", (self.speed or 0.0) if u is None else u, 0.0)
        mu = np.atleast_1d(np.asarray(mu, dtype=float))
        if mu.ndim != 1 or not np.all(np.isfinite(mu)) or np.any(mu <= 0):
            raise ValueError("mu: finite friction coefficients > 0")
        return self._m.limits(u, self._finite("radius", radius, 0.0), mu)

    def ride(self, road, u=None, t=None, h=1e-3):
        """A ride over a road spec as ``trike ride --road`` takes it (``"iso8608:C"``,
        ``"haversine:height=0.05,length=2,start=5"``, ``"file:PATH"``): the histories and the
        metrics. t: the duration in s (default 20 s), h the step."""
        u = self._u(u)
        t = 20.0 if t is None else self._finite("t", t, 0.0, strict=True)
        h = self._finite("h", h, 0.0, strict=True)
        n = round(t / h) + 1
        if n > 1e8:
            raise ValueError(f"ride: t / h = {t / h:g} steps, more than 1e8")
        return self._m.ride(str(road), u, h, int(n))

    def sensitivity(self, key, u=None):
        """d(eigenvalue)/d(key) of every mode at u (theory.md 3.6): (eigenvalues, derivatives).
        For a model read from a file or the default vehicle."""
        kind, src = self._source
        if kind == "text":
            raise ValueError("sensitivity: for a model read from a file or the default vehicle")
        return _trike.sensitivity(src if kind == "file" else None, self._ov, str(key), self._u(u))

    def vary(self, params, speeds, threads=0):
        """A parameter study as ``trike sweep --vary``: ``params`` maps one or two keys to their
        values ``(first, last, n)``; over the grid (the first key slowest), each point's
        ``values``, ``onset`` (the lowest speed with a mode unstable, None: stable),
        ``critical_speeds`` and ``unstable`` speed intervals. For a model read from a file or
        the default vehicle."""
        kind, src = self._source
        if kind == "text":
            raise ValueError("vary: for a model read from a file or the default vehicle")
        if not isinstance(params, dict) or not 1 <= len(params) <= 2:
            raise ValueError("vary: one or two keys {key: (first, last, n)}")
        axes = []
        for k, v in params.items():
            if not isinstance(v, (tuple, list)) or len(v) != 3:
                raise ValueError(f"vary: {k}: (first, last, n)")
            axes.append((str(k), self._finite(k, v[0]), self._finite(k, v[1]), int(v[2])))
        us = self._speeds(speeds)
        t = int(threads) if threads else (os.cpu_count() or 1)
        return _trike.vary(src if kind == "file" else None, self._ov, axes, us, max(1, min(t, 64)))

    def sim(self, input=0, u=None, t_end=0.0, nt=0, signal="impulse", freq=1.0, amplitude=1.0, x0=None):
        """A time response of every output, as ``trike sim --signal``: ``signal`` "impulse" (on
        ``input``), "sine" (``amplitude`` sin(2 pi ``freq`` t) on ``input``, below the grid's
        Nyquist frequency) or "initial" (from the state ``x0``, no input); "step" is
        :meth:`step`. ``t``, ``y`` (samples x outputs), ``outputs``. t_end = nt = 0: the
        automatic grid; t_end alone: that long at its step."""
        kinds = {"impulse": 1, "sine": 2, "initial": 4}
        if signal == "step":
            return self.step(input, u, t_end, nt)
        if signal not in kinds:
            raise ValueError(f"signal {signal!r}: step, impulse, sine or initial")
        i = 0 if signal == "initial" else self._channel(self.inputs, "input", input)
        if signal == "initial" and x0 is None:
            raise ValueError("signal 'initial' needs x0 (one value per state)")
        x = np.asarray(x0 if x0 is not None else [], dtype=float)
        return self._m.sim(i, self._u(u), float(t_end), int(nt), kinds[signal], float(freq), float(amplitude), x)
