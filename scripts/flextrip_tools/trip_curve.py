"""The time-current characteristic: trip time from cold against multiples of Ir, DC (heats like the same
rms), through fmpy."""
from __future__ import annotations

import math


def trip_time(pkg, multiple: float, params: dict | None = None, t_max: float = 7200.0) -> float:
    """Trip time (s) at `multiple` x Ir DC from cold; NaN if no trip within t_max."""
    p = dict(params or {})
    b = pkg.instance(f"curve{multiple}", p)
    ir = b.get("rated_current")[0] * b.get("setting.thermal")[0]
    h = 0.5 if multiple > 2 else 2.0
    while b.t < t_max and not b.tripped():
        b.step(multiple * ir, h)
    t = b.trip_time() if b.tripped() else math.nan
    b.close()
    return t


def curve(pkg, multiples, params=None, progress=None):
    out = []
    for x in multiples:
        if progress:
            progress(f"{x} Ir")
        out.append((x, trip_time(pkg, x, params)))
    return out
