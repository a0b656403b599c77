"""Scenario (e) of issue 5 through fmpy: the FMU state saved in the middle of an opening (contacts apart,
not yet fully open, the arc burning) with fmi2GetFMUstate and with fmi2SerializeFMUstate; continuing from
the restored state gives outputs bit-identical to an uninterrupted run (DESIGN 4.1, 7.4)."""
import math

import numpy as np

from conftest import require
from flextrip_tools import scenarios

H = 1e-5


def run(b, amp, n):
    """n sine steps of scenario (b); the bits of every output after each."""
    out = []
    for _ in range(n):
        scenarios.sine_step(b, amp, H)
        out.append(b.output_bits())
    return out


def first_difference(pkg, ref, got):
    names = {"Real": [], "Integer": [], "Boolean": []}
    for n, kind in pkg.outputs():
        names["Real" if kind == "Real" else "Boolean" if kind == "Boolean" else "Integer"].append(n)
    for k, (a, b) in enumerate(zip(ref, got)):
        for part, kind in enumerate(("Real", "Integer", "Boolean")):
            for j, (x, y) in enumerate(zip(a[part], b[part])):
                if x != y:
                    return f"step {k}: {names[kind][j]} {x!r} != {y!r}"
    return None if len(ref) == len(got) else f"lengths {len(ref)} != {len(got)}"


def test_state_saved_mid_opening_continues_bit_identically(package, openings):
    require(package.vr, *scenarios.NEEDS_OPENING)
    op = openings("flexible")
    assert not math.isnan(op.separation) and not math.isnan(op.full_open)
    t_mid = 0.5 * (op.separation + op.full_open)
    k_save = int(np.argmin(np.abs(op.t - t_mid))) + 1  # steps before the save
    n_after = int(round((op.full_open - op.t[k_save - 1]) / H)) + 100  # the rest of the opening + 1 ms

    def fresh(name):
        b = package.instance(name, {"flexible": True})
        return b, math.sqrt(2) * 1.2 * scenarios.ii_rms(b)

    ref_b, amp = fresh("uninterrupted")
    run(ref_b, amp, k_save)
    ref = run(ref_b, amp, n_after)
    ref_b.close()

    b, _ = fresh("saved")
    run(b, amp, k_save)
    t_save = b.t
    gap, angle = b.get("contact.gap", "contact.angle")
    arcing = b.get_bool("arc.active")
    state = b.f.getFMUstate()
    raw = b.f.serializeFMUstate(state)
    print(f"\nstate saved at {t_save * 1e3:.3f} ms (separation {op.separation * 1e3:.3f} ms, full opening "
          f"{op.full_open * 1e3:.3f} ms): gap {gap * 1e3:.3f} mm, angle {math.degrees(angle):.2f} deg "
          f"of {math.degrees(op.final_angle):.2f}, arc {'burning' if arcing else 'out'}; "
          f"{len(raw)} serialized bytes; comparing {n_after} steps x {len(package.outputs())} outputs")
    assert gap > 0.0 and angle < (1 - scenarios.FULL_OPEN_BAND) * op.final_angle

    cont = run(b, amp, n_after)
    assert first_difference(package, ref, cont) is None, "taking the state changed the run"

    def resumed(inst, st, how):
        inst.f.setFMUstate(st)
        inst.t = t_save
        diff = first_difference(package, ref, run(inst, amp, n_after))
        assert diff is None, f"after {how}: {diff}"
        inst.f.freeFMUstate(st)
        inst.close()

    resumed(b, state, "fmi2SetFMUstate")
    d, _ = fresh("deserialized")
    resumed(d, d.f.deSerializeFMUstate(raw), "fmi2DeSerializeFMUstate into a fresh instance")
