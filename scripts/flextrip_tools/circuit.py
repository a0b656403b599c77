"""A small co-simulation master: a sinusoidal source with series R-L (the short-circuit test circuit of
IEC 60947-2) in series with the FlexTrip pole.

    L di/dt = u_s(t) - R i - u_pole,     u_s(t) = sqrt(2) U sin(w t + alpha)

The pole is coupled implicitly through its `resistance` output (u_pole = R_pole i over the step, the
equivalent resistance the FMU reports for this purpose), and the R-L equation is integrated exactly
over each communication step for the sinusoidal source (matrix-free closed form), so the master adds no
error of its own beyond the coupling lag of one step. The current at the start of the step and its slope
over the step go to the FMU (value + first-order input derivative)."""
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


@dataclass
class Result:
    t: list = field(default_factory=list)
    current: list = field(default_factory=list)
    voltage: list = field(default_factory=list)
    extra: dict = field(default_factory=dict)


def run(breaker, src: Source, t_end: float, h: float, record=("force.electromagnet",), progress=None) -> Result:
    """Runs the circuit with `breaker` (a flextrip_tools.instance.Breaker) for t_end s at steps h."""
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
    return res
