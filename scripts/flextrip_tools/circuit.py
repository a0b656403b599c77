"""A small co-simulation master: a sinusoidal source with series R-L (the short-circuit test circuit of
IEC 60947-2) in series with the FlexTrip pole.

    L di/dt = u_s(t) - R i - u_pole,     u_s(t) = sqrt(2) U sin(w t + alpha)

Two couplings of the pole, both integrating the R-L equation exactly over each communication step for
the sinusoidal source (closed form), so the master adds no error of its own beyond the coupling lag of
one step. The current at the start of the step and its slope over the step go to the FMU (value +
first-order input derivative).

`run`: the pole is coupled implicitly through its `resistance` output (u_pole = R_pole i over the step,
the equivalent resistance the FMU reports for this purpose). Right for the closed pole; it cannot follow
an arc, whose voltage does not scale with the current.

`run_voltage_coupled`: the pole voltage `voltage` is fed back each step. While the FMU reports
`arc.active` the arc voltage magnitude |u| is held over the step and acts against the current, u_pole =
sign(i) |u| (an arc's voltage follows the sign of its current); a current zero inside the step is found
exactly on the closed form and the communication step is cut there (variable step size), so that the
FMU sees the zero at the step end and decides extinction or re-ignition itself. When the arc burns but
the current sits at zero with |u_s| below the held arc voltage, the current stays zero over the step (the
arc voltage blocks both directions). Without an arc (closed pole, or open and extinguished, where the FMU
reports a very large `resistance`) the coupling is the implicit resistive one of `run`."""
from __future__ import annotations

import math
from dataclasses import dataclass, field


@dataclass
class Source:
    """Test circuit from the prospective current: `u_rms` V, `i_prospective` A rms, power factor `pf`,
    frequency `f` Hz, closing angle `alpha` rad (0 = closing at a voltage zero)."""

    u_rms: float = 400.0
    i_prospective: float = 20e3
    pf: float = 0.25
    f: float = 50.0
    alpha: float = 0.0

    @property
    def z(self) -> float:
        return self.u_rms / self.i_prospective

    @property
    def r(self) -> float:
        return self.z * self.pf

    @property
    def l(self) -> float:
        return self.z * math.sqrt(1 - self.pf**2) / (2 * math.pi * self.f)

    def prospective(self, t: float) -> float:
        """The analytic prospective current (pole a short), A."""
        w = 2 * math.pi * self.f
        phi = math.atan2(w * self.l, self.r)
        amp = math.sqrt(2) * self.u_rms / self.z
        return amp * (math.sin(w * t + self.alpha - phi) - math.sin(self.alpha - phi) * math.exp(-t * self.r / self.l))


def rl_step(src: Source, r_total: float, i0: float, t0: float, h: float) -> float:
    """Exact solution of L di/dt = u_s(t) - r_total i over [t0, t0 + h] from i0."""
    w = 2 * math.pi * src.f
    L = src.l
    z = math.hypot(r_total, w * L)
    phi = math.atan2(w * L, r_total)
    amp = math.sqrt(2) * src.u_rms / z

    def particular(t):
        return amp * math.sin(w * t + src.alpha - phi)

    decay = math.exp(-h * r_total / L)
    return particular(t0 + h) + (i0 - particular(t0)) * decay


def rl_step_held(src: Source, u_pole: float, i0: float, t0: float, h: float) -> float:
    """Exact solution of L di/dt = u_s(t) - R i - u_pole over [t0, t0 + h] from i0, with the pole voltage
    u_pole (V) constant over the step and R the source resistance."""
    w = 2 * math.pi * src.f
    L, R = src.l, src.r
    z = math.hypot(R, w * L)
    phi = math.atan2(w * L, R)
    amp = math.sqrt(2) * src.u_rms / z

    def particular(t):
        return amp * math.sin(w * t + src.alpha - phi) - u_pole / R

    return particular(t0 + h) + (i0 - particular(t0)) * math.exp(-h * R / L)


def source_voltage(src: Source, t: float) -> float:
    """u_s(t), V."""
    return math.sqrt(2) * src.u_rms * math.sin(2 * math.pi * src.f * t + src.alpha)


def first_zero(fun, h: float, sign: float, samples: int = 16) -> float | None:
    """First tau in (0, h] where sign * fun(tau) <= 0 (fun(0) has the sign `sign`), to machine precision
    by bisection on the first bracketing sub-interval; None if there is none at the samples."""
    lo = 0.0
    for k in range(1, samples + 1):
        hi = h * k / samples
        if sign * fun(hi) <= 0.0:
            for _ in range(200):
                mid = 0.5 * (lo + hi)
                if mid <= lo or mid >= hi:
                    break
                if sign * fun(mid) <= 0.0:
                    hi = mid
                else:
                    lo = mid
            return hi
        lo = hi
    return None


@dataclass
class Result:
    t: list = field(default_factory=list)
    current: list = field(default_factory=list)
    voltage: list = field(default_factory=list)
    extra: dict = field(default_factory=dict)


def run(breaker, src: Source, t_end: float, h: float, record=("force.electromagnet",), progress=None,
        until=None) -> Result:
    """Runs the circuit with `breaker` (a flextrip_tools.instance.Breaker) for t_end s at steps h, or
    until `until(breaker)` is true after a step."""
    res = Result(extra={k: [] for k in record})
    i = 0.0
    t = 0.0
    n = round(t_end / h)
    for k in range(n):
        r_pole = breaker.get("resistance")[0]
        i1 = rl_step(src, src.r + r_pole, i, t, h)
        breaker.step(i, h, (i1 - i) / h)
        t += h
        i = i1
        vals = breaker.get("voltage", *record)
        res.t.append(t)
        res.current.append(i)
        res.voltage.append(vals[0])
        for name, v in zip(record, vals[1:]):
            res.extra[name].append(v)
        if progress and k % max(1, n // 10) == 0:
            progress(k, n)
        if until is not None and until(breaker):
            break
    return res


@dataclass
class ShortCircuit(Result):
    """`run_voltage_coupled`'s record: per communication point t (s), current (A), pole voltage (V),
    arc.active, prospective current (A), and the derived quantities (NaN/None where not reached)."""

    arc: list = field(default_factory=list)
    prospective: list = field(default_factory=list)
    trip_time: float = math.nan  # latch release, s (FMU's trip.time)
    ignition: float = math.nan  # arc ignition, s: middle of the step where arc.active turned true
    interruption: float = math.nan  # final interruption: the current zero after which the arc is out, s
    energy_master: float = 0.0  # the master's own trapezoidal integral of the arc's u i while arcing, J
    energy_pole: float = 0.0  # the same for the whole pole voltage (arc + ohmic drop of the path), J
    i2t_master: float = 0.0  # the master's own trapezoidal integral of i^2, A^2 s
    arc_time_master: float = 0.0  # the master's own sum of the time with arc.active, s (trapezoidal)
    u_arc_peak: float = 0.0  # largest |voltage| while arcing, V
    reclosures: int = 0  # times the arc went out without a current zero (the contacts touched again)
    restarts: int = 0  # steps that began with the arc burning at a zero current (re-ignition checks)

    @property
    def peak(self) -> float:
        return max((abs(x) for x in self.current), default=0.0)

    @property
    def arcing_time(self) -> float:
        """From the first arc ignition to the final extinction, s (bounces of the contacts included)."""
        return self.interruption - self.ignition

    @property
    def break_time(self) -> float:
        """From fault inception (t = 0, the closing) to the final interruption, s."""
        return self.interruption


def run_voltage_coupled(breaker, src: Source, t_end: float, h: float, record=(), after_interruption=None,
                        r_series=None, progress=None) -> ShortCircuit:
    """Runs the circuit with `breaker` (a flextrip_tools.instance.Breaker) from t = 0 for t_end s at steps
    h, the pole voltage fed back (see the module doc); stops `after_interruption` s after the final
    interruption when given. `record` names further Real outputs kept per step in `extra`.

    `r_series(breaker)`, when given, is the ohmic resistance (Ohm) in series with the arc in the pole
    voltage (the current path); the arc's own energy `energy_master` then leaves out its i^2 R."""
    res = ShortCircuit(extra={k: [] for k in record})
    i, t = 0.0, 0.0
    u, r_pole = breaker.get("voltage", "resistance")
    arcing = breaker.get_bool("arc.active")
    u_held = abs(u)
    r_ohm = 0.0
    k = 0
    n_est = max(1, round(t_end / h))
    stop_at = t_end
    while t < stop_at - 1e-12 * h:
        hs = min(h, stop_at - t)
        if arcing:
            if i != 0.0:
                u_held = abs(u)  # sign(i) |u| at the step start; 0 only when i = 0 (then keep the last)
                s = math.copysign(1.0, i)
            else:
                res.restarts += 1
                us = source_voltage(src, t)
                s = math.copysign(1.0, us) if abs(us) > u_held else 0.0
            if s == 0.0:
                i1 = 0.0  # the arc voltage blocks: no current over the step
            else:
                def cur(tau, s=s, i0=i, t0=t):
                    return rl_step_held(src, s * u_held, i0, t0, tau)

                tz = first_zero(cur, hs, s)
                if tz is None:
                    i1 = cur(hs)
                else:
                    # the step ends at the current zero (not shorter than 1e-6 h: a zero right at the
                    # start is a zero at the start)
                    hs, i1 = max(tz, 1e-6 * h), 0.0
            at_zero = i1 == 0.0
        else:
            i1 = rl_step(src, src.r + r_pole, i, t, hs)
            at_zero = False
        p_start = u * i if arcing else 0.0
        q_start = (u - i * r_ohm) * i if arcing else 0.0
        breaker.step(i, hs, (i1 - i) / hs)
        i2_start = i * i
        t += hs
        i = i1
        vals = breaker.get("voltage", "resistance", *record)
        u, r_pole = vals[0], vals[1]
        was_arcing, arcing = arcing, breaker.get_bool("arc.active")
        if arcing:
            r_ohm = r_series(breaker) if r_series else 0.0
        if arcing or was_arcing:
            res.energy_pole += hs * (p_start + (u * i if arcing else 0.0)) / 2
            res.energy_master += hs * (q_start + ((u - i * r_ohm) * i if arcing else 0.0)) / 2
        res.i2t_master += hs * (i2_start + i * i) / 2
        res.arc_time_master += hs * (was_arcing + arcing) / 2
        if arcing:
            res.u_arc_peak = max(res.u_arc_peak, abs(u))
            if math.isnan(res.ignition) and not was_arcing:
                res.ignition = t - hs / 2
        if was_arcing and not arcing and at_zero:
            res.interruption = t
            if after_interruption is not None:
                stop_at = min(t_end, t + after_interruption)
        elif was_arcing and not arcing:
            res.reclosures += 1  # out without a current zero: the contacts touched again
        elif arcing and not was_arcing:
            res.interruption = math.nan  # a re-ignition: the earlier interruption was not final
            stop_at = t_end
        if math.isnan(res.trip_time) and breaker.tripped():
            res.trip_time = breaker.trip_time()
        res.t.append(t)
        res.current.append(i)
        res.voltage.append(u)
        res.arc.append(arcing)
        res.prospective.append(src.prospective(t))
        for name, v in zip(record, vals[2:]):
            res.extra[name].append(v)
        k += 1
        if progress and k % max(1, n_est // 10) == 0:
            progress(k, n_est)
    return res
