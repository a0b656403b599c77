"""The issue-5 scenarios through fmpy, shared by the tests, the demo, the benchmarks and the documentation
plots (DESIGN 5.1, 5.6, 7.3):

- `instantaneous_opening`: 1.2 Ii at 50 Hz from a current zero, the current imposed (value + slope each
  step), from latch release through contact separation to full opening;
- `short_circuit`: 20 kA prospective at 400 V, 50 Hz, power factor 0.25, closing at a voltage zero, the
  R-L source integrated by the voltage-coupled master of `circuit.py`;
- `table1`: the paper's Table 1 quantities of the contact point K (mean and maximum) over one opening.

Times are s, angles rad, lengths m, forces N, torques N.m unless a name says otherwise."""
from __future__ import annotations

import math
import pathlib
import tomllib
from dataclasses import dataclass, field

import numpy as np

from .circuit import ShortCircuit, Source, run_voltage_coupled

# outputs recorded along an opening (DESIGN 4.3)
OPENING = (
    "current",
    "contact.angle",
    "contact.gap",
    "contact.displacement",
    "contact.velocity",
    "contact.acceleration",
    "contact.torque",
    "contact.force",
    "force.holm",
    "force.lorentz",
    "force.electrodynamic",
    "flex.tip_deflection",
    "voltage",
)
# outputs recorded along the short circuit besides current and voltage
SHORT_CIRCUIT = ("contact.angle", "contact.gap", "contact.force", "force.holm", "force.lorentz",
                 "force.electrodynamic")
# what the scenarios need from the FMU beyond the foundation outputs
NEEDS_OPENING = OPENING + ("arc.active", "flexible")
NEEDS_SHORT_CIRCUIT = SHORT_CIRCUIT + ("arc.active", "arc.energy", "arc.duration", "i2t")

FULL_OPEN_BAND = 0.02  # "full opening": the angle first within 2 % of its final value (brief, DESIGN 5.1)


def flexible_arm(pkg) -> bool:
    """Whether the packaged mechanism model (resources/mccb.toml) has the moving contact arm as a flexible
    body (`arm` among its [[flex_bodies]]); with a rigid arm `flexible` can only change other bodies."""
    path = pathlib.Path(pkg.unzipdir) / "resources" / "mccb.toml"
    model = tomllib.loads(path.read_text()) if path.exists() else {}
    return any(b.get("name") == "arm" for b in model.get("flex_bodies", []))


def ii_rms(b) -> float:
    """The instantaneous setting Ii of instance `b` as an rms current, A."""
    return b.get("rated_current")[0] * b.get("setting.instantaneous")[0]


def sine_step(b, amp: float, h: float, f: float = 50.0) -> None:
    """One communication step of amp sin(2 pi f t) from b.t: the value at the step start and the chord's
    slope over the step (the input derivative)."""
    w = 2 * math.pi * f
    i0, i1 = amp * math.sin(w * b.t), amp * math.sin(w * (b.t + h))
    b.step(i0, h, (i1 - i0) / h)


@dataclass
class Opening:
    """One recorded opening: `t` (s, communication points) and `y[name]` (the outputs of OPENING present in
    the FMU) as arrays, and the instants found on them (NaN when not reached)."""

    label: str
    h: float
    t: np.ndarray
    y: dict
    trip_time: float
    trip_cause: int
    separation: float = math.nan  # first point after release with contact.force = 0 or contact.gap > 0
    full_open: float = math.nan  # first point with contact.angle within 2 % of its final value
    final_angle: float = math.nan  # rad, at the end of the run
    final_gap: float = math.nan  # m, at the end of the run
    messages: list = field(default_factory=list)
    arc: np.ndarray | None = None  # arc.active per point, when the FMU has it

    def after_release(self) -> np.ndarray:
        return self.t >= self.trip_time

    @property
    def max_speed(self) -> float:
        """Largest |contact.velocity| from latch release to the end of the run, m/s; NaN before a release
        (like the other instants: a run without one has no points after it)."""
        w = self.after_release()
        if not w.any():
            return math.nan
        return float(np.max(np.abs(self.y["contact.velocity"][w])))

    @property
    def reached_open(self) -> float:
        """First point after release at which the contact angle reaches 99 % of its largest value of
        the run (the arm's first arrival at its open stop, or at its turning point if it never gets
        there), s; NaN before a release."""
        w = self.after_release()
        if not w.any():
            return math.nan
        a = self.y["contact.angle"]
        top = float(np.max(a[w]))
        if top <= 0.0:
            return math.nan
        return float(self.t[np.argmax(w & (a >= 0.99 * top))])

    @property
    def settled(self) -> float:
        """Spread of the angle over the last 2 ms of the run relative to its final value (how final the
        final value is)."""
        last = self.t >= self.t[-1] - 2e-3
        a = self.y["contact.angle"][last]
        return float((a.max() - a.min()) / abs(self.final_angle)) if self.final_angle else math.nan


def find_instants(op: Opening) -> Opening:
    y, t = op.y, op.t
    after = t >= op.trip_time
    apart = after & ((y["contact.force"] <= 0.0) | (y["contact.gap"] > 0.0))
    if apart.any():
        op.separation = float(t[np.argmax(apart)])
    op.final_angle = float(y["contact.angle"][-1])
    op.final_gap = float(y["contact.gap"][-1])
    near = after & (np.abs(y["contact.angle"] - op.final_angle) <= FULL_OPEN_BAND * abs(op.final_angle))
    if near.any() and op.final_angle > 0:
        op.full_open = float(t[np.argmax(near)])
    return op


def instantaneous_opening(pkg, flexible: bool | None = None, multiple: float = 1.2, h: float = 1e-5,
                          after_release: float = 15e-3, t_max: float = 0.2, params: dict | None = None,
                          log: bool = False, label: str | None = None) -> Opening:
    """`multiple` x Ii at 50 Hz from a current zero at steps h until `after_release` s past the latch
    release (or t_max). `flexible` None keeps the FMU's default."""
    p = dict(params or {})
    if flexible is not None:
        p["flexible"] = flexible
    label = label or ("default" if flexible is None else "flexible" if flexible else "rigid")
    b = pkg.instance(f"opening-{label}", p, log=log)
    amp = math.sqrt(2) * multiple * ii_rms(b)
    names = [n for n in OPENING if pkg.has(n)]
    rows, ts, arc = [], [], []
    has_arc = pkg.has("arc.active")
    end = t_max
    while b.t < end - 1e-9 * h:
        sine_step(b, amp, h)
        ts.append(b.t)
        rows.append(b.get(*names))
        if has_arc:
            arc.append(b.get_bool("arc.active"))
        if end == t_max and b.tripped():
            end = min(t_max, b.trip_time() + after_release)
    arr = np.array(rows)
    op = Opening(label=label, h=h, t=np.array(ts), y={n: arr[:, k] for k, n in enumerate(names)},
                 trip_time=b.trip_time() if b.tripped() else math.nan,
                 trip_cause=b.get_int("trip.cause"), messages=list(b.messages),
                 arc=np.array(arc) if has_arc else None)
    b.close()
    if pkg.has("contact.angle", "contact.gap", "contact.force") and not math.isnan(op.trip_time):
        find_instants(op)
    return op


def _record(b, names, has_arc, rows, ts, arc) -> None:
    ts.append(b.t)
    rows.append(b.get(*names))
    if has_arc:
        arc.append(b.get_bool("arc.active"))


def thermal_opening(pkg, flexible: bool | None = None, multiple: float = 3.0, coarse: float = 0.01,
                    h: float = 1e-5, before: float = 0.05, after_release: float = 15e-3,
                    t_max: float = 7200.0, params: dict | None = None, label: str | None = None) -> Opening:
    """A thermal trip at `multiple` x Ir DC from cold, recorded at steps h around the release: a first
    instance at `coarse` steps finds the trip time, a second one runs to `before` s ahead of it at the
    coarse steps and on at h until `after_release` s past its own release (the mechanism opens inside
    one coarse step, so the first run cannot show it)."""
    p = dict(params or {})
    if flexible is not None:
        p["flexible"] = flexible
    label = label or ("default" if flexible is None else "flexible" if flexible else "rigid")
    b = pkg.instance(f"thermal-{label}", p)
    ir = b.get("rated_current")[0] * b.get("setting.thermal")[0]
    while b.t < t_max and not b.tripped():
        b.step(multiple * ir, coarse)
    if not b.tripped():
        b.close()
        raise RuntimeError(f"{multiple} x Ir did not trip within {t_max} s")
    t_first = b.trip_time()
    b.close()
    b = pkg.instance(f"thermal-{label}", p)
    names = [n for n in OPENING if pkg.has(n)]
    has_arc = pkg.has("arc.active")
    rows, ts, arc = [], [], []
    while b.t < t_first - before - 0.5 * coarse:
        b.step(multiple * ir, min(coarse, t_first - before - b.t))
        if b.tripped():
            b.close()
            raise RuntimeError(f"the second run tripped at {b.t} s, before the window at {t_first - before} s")
    end = t_max
    while b.t < end - 1e-9 * h:
        b.step(multiple * ir, h, 0.0)
        _record(b, names, has_arc, rows, ts, arc)
        if end == t_max and b.tripped():
            end = b.trip_time() + after_release
    arr = np.array(rows)
    op = Opening(label=label, h=h, t=np.array(ts), y={n: arr[:, k] for k, n in enumerate(names)},
                 trip_time=b.trip_time(), trip_cause=b.get_int("trip.cause"),
                 arc=np.array(arc) if has_arc else None)
    b.close()
    if pkg.has("contact.angle", "contact.gap", "contact.force"):
        find_instants(op)
    return op


# the paper's Table 1: (output, label, unit, scale from SI to the printed unit)
TABLE1 = (
    ("contact.displacement", "displacement S_K", "mm", 1e3),
    ("contact.velocity", "velocity v_K", "m/s", 1.0),
    ("contact.acceleration", "acceleration a_K", "m/s2", 1.0),
    ("force.electrodynamic", "repulsion F_ed", "N", 1.0),
    ("contact.torque", "torque M_K", "N.m", 1.0),
)


def table1(op: Opening) -> dict:
    """{output: (mean |x|, max |x|)} in SI over the window from latch release to the end of the run
    (time-uniform samples, so the sample mean is the time mean)."""
    w = op.after_release()
    return {n: (float(np.mean(np.abs(op.y[n][w]))), float(np.max(np.abs(op.y[n][w]))))
            for n, *_ in TABLE1}


def format_table1(rigid: Opening, flexible: Opening) -> str:
    tr, tf = table1(rigid), table1(flexible)
    win = (rigid.t[-1] - rigid.trip_time) * 1e3
    lines = [f"Contact point K, latch release + {win:.1f} ms (paper Table 1 quantities, |x|):",
             f"  {'quantity':<22}{'':>6} {'rigid':>12} {'flexible':>12} {'flex/rigid':>11}"]
    for n, lab, unit, sc in TABLE1:
        for k, what in enumerate(("mean", "max")):
            r, f = tr[n][k] * sc, tf[n][k] * sc
            ratio = f / r if r else math.nan
            lines.append(f"  {lab + ' (' + unit + ')':<22}{what:>6} {r:12.5g} {f:12.5g} {ratio:11.4f}")
    return "\n".join(lines)


def path_resistance(b) -> float:
    """The ohmic resistance in series with the arc, Ohm: the current path and the bimetal at their node
    temperatures, R20 (1 + alpha (T - 293.15 K)) (the FMU's pole law, src/breaker/pole.rs; the arcing
    pole's `voltage` is i times this plus the arc voltage)."""
    r20p, r20b, alpha = b.get("path.resistance", "bimetal.resistance", "resistance.tempco")
    tc, tb = b.get("temperature.conductor", "temperature.bimetal")
    return (r20p * max(1 + alpha * (tc - 293.15), 0.05) + r20b * max(1 + alpha * (tb - 293.15), 0.05))


def short_circuit(pkg, h: float = 1e-5, flexible: bool | None = None, src: Source | None = None,
                  t_end: float = 0.03, after_interruption: float | None = 2e-3, record=SHORT_CIRCUIT,
                  timing: bool = False, log: bool = False, progress=None):
    """Scenario (c): returns (the master's ShortCircuit record, the FMU's final outputs as a dict, the
    Breaker's doStep times). Stops `after_interruption` s after the final interruption."""
    src = src or Source()
    p = {} if flexible is None else {"flexible": flexible}
    b = pkg.instance("short-circuit", p, log=log, timing=timing)
    res: ShortCircuit = run_voltage_coupled(b, src, t_end, h, record=[n for n in record if pkg.has(n)],
                                            after_interruption=after_interruption, r_series=path_resistance,
                                            progress=progress)
    fin = dict(zip(("arc.energy", "arc.duration", "i2t", "trip.time"),
                   b.get("arc.energy", "arc.duration", "i2t", "trip.time")))
    fin["trip.cause"] = b.get_int("trip.cause")
    fin["arc.active"] = b.get_bool("arc.active")
    fin["messages"] = list(b.messages)
    times = list(b.dostep_times)
    b.close()
    return res, fin, times


def describe_opening(op: Opening) -> str:
    rel = op.trip_time
    return (f"{op.label:>8}: latch release {rel * 1e3:7.3f} ms (cause {op.trip_cause}), separation "
            f"+{(op.separation - rel) * 1e3:.3f} ms, full opening +{(op.full_open - rel) * 1e3:.3f} ms, "
            f"max contact speed {op.max_speed:.3f} m/s, {math.degrees(op.final_angle):.2f} deg, "
            f"gap {op.final_gap * 1e3:.2f} mm")


def describe_short_circuit(res: ShortCircuit, fin: dict) -> str:
    pk = max(abs(x) for x in res.prospective)
    return (f"peak {res.peak / 1e3:.2f} kA ({res.peak / pk:.3f} x the {pk / 1e3:.2f} kA prospective), "
            f"I2t {fin['i2t'] / 1e3:.1f} kA2s, latch release {res.trip_time * 1e3:.3f} ms, arcing "
            f"{res.arcing_time * 1e3:.3f} ms, break time {res.break_time * 1e3:.3f} ms, peak arc voltage "
            f"{res.u_arc_peak:.1f} V, arc energy {fin['arc.energy'] / 1e3:.3f} kJ "
            f"(master's integral {res.energy_master / 1e3:.3f} kJ; with the path drop {res.energy_pole / 1e3:.3f} kJ)")


def issue5_runs(pkg, progress=None):
    """Scenarios (b) flexible and rigid and (c), as used by the demo and the documentation plots; None
    when the FMU lacks a variable they need (the name is in the returned message instead)."""
    missing = pkg.missing(*NEEDS_OPENING, *NEEDS_SHORT_CIRCUIT)
    if missing:
        return None, f"the FMU has no variable '{missing[0]}': the mechanism is not coupled into it"
    say = progress or (lambda _: None)
    say("instantaneous trip 1.2 Ii, flexible mechanism, 10 us steps")
    flex = instantaneous_opening(pkg, flexible=True)
    say("instantaneous trip 1.2 Ii, rigid mechanism, 10 us steps")
    rigid = instantaneous_opening(pkg, flexible=False)
    say("20 kA prospective short circuit, voltage-coupled master, 10 us steps")
    sc, fin, _ = short_circuit(pkg, h=1e-5)
    return (rigid, flex, sc, fin), ""
