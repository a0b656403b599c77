"""Scenario (d) of issue 5 through fmpy: the same trip (scenario (b), 1.2 Ii at 10 us steps) with the
flexible and the rigid mechanism, two instances (`flexible` true/false), compared on the paper's Table 1
quantities of the contact point K. Flexibility must not make the opening faster (DESIGN 5.7: the paper
finds it slower, 2.59 against 2.97 m/s), and it has to come out of the physics."""
import numpy as np
import pytest

from conftest import require
from flextrip_tools import scenarios


def test_flexible_mechanism_is_not_faster_than_the_rigid_one(openings, vrs, package):
    require(vrs, "flexible", "flex.tip_deflection")
    rigid, flex = openings("rigid"), openings("flexible")
    if not scenarios.flexible_arm(package):
        print("\nnote: the packaged model's contact arm is rigid (only the bimetal is flexible)")
    print("\n" + scenarios.format_table1(rigid, flex))
    ratio = flex.max_speed / rigid.max_speed
    print(f"max contact speed flexible / rigid = {flex.max_speed:.4f} / {rigid.max_speed:.4f} m/s = {ratio:.4f} "
          f"(paper Table 1: 2.59 / 2.97 = {2.59 / 2.97:.4f}); full opening after release: rigid "
          f"{(rigid.full_open - rigid.trip_time) * 1e3:.3f} ms, flexible {(flex.full_open - flex.trip_time) * 1e3:.3f} ms")
    # "not faster" within 0.5 %: the speed of K on the flexible arm carries its elastic vibration.
    # Measured 0.9989 with the arc latch face (1.0040 with the straight face, whose cam made the
    # magnetic path an escape from a near-equilibrium); the paper's 0.87 is not reproduced (README,
    # Known limits)
    assert ratio <= 1.005
    # nor earlier: contact separation and the arrival at the open stop at most two 10 us steps before
    # the rigid mechanism's (measured: separation 1.121 against 1.131 ms, open stop 4.731 against
    # 4.721 ms after the release)
    h = rigid.h
    sep_r, sep_f = rigid.separation - rigid.trip_time, flex.separation - flex.trip_time
    open_r, open_f = rigid.reached_open - rigid.trip_time, flex.reached_open - flex.trip_time
    print(f"separation after release: rigid {sep_r * 1e3:.3f} ms, flexible {sep_f * 1e3:.3f} ms; open stop "
          f"reached: rigid {open_r * 1e3:.3f} ms, flexible {open_f * 1e3:.3f} ms")
    assert sep_f >= sep_r - 2 * h
    assert open_f >= open_r - 2 * h
    # the same trip: the release is magnetic in both and at the same instant (the mechanism does not
    # act back on the armature before the latch lets go)
    assert rigid.trip_cause == flex.trip_cause == 1
    assert abs(rigid.trip_time - flex.trip_time) <= rigid.h


def test_tip_deflection_is_zero_rigid_and_non_zero_flexible(openings, vrs, package):
    require(vrs, "flexible", "flex.tip_deflection")
    rigid, flex = openings("rigid"), openings("flexible")
    dr = np.abs(rigid.y["flex.tip_deflection"])
    df = np.abs(flex.y["flex.tip_deflection"])
    w = flex.after_release()
    print(f"\nflex.tip_deflection: rigid max {dr.max():.3e} m; flexible max {df.max() * 1e6:.3f} um "
          f"(after the release {df[w].max() * 1e6:.3f} um, closed before it {df[~w].max() * 1e6:.3f} um)")
    assert np.all(dr == 0.0)
    if not scenarios.flexible_arm(package):
        pytest.xfail("the packaged mechanism model has no flexible body `arm` (the interim model of the "
                     "coupling): the contact arm cannot bend")
    # the arm bends under the opening accelerations: a deflection well above round-off (1 nm)
    assert df[w].max() > 1e-9


def test_thermal_opening_flexible_and_rigid_agree(package, vrs):
    """On the thermal path, as on the magnetic one of the test above, the released cradle turns onto
    its trip stop and drives the toggle through its dead centre: the opening is a driven motion, and
    the beams' flexibility must neither speed it up nor change it by more than a few steps
    (`scripts/flex_sensitivity.py` shows both paths per body)."""
    require(vrs, "flexible", "contact.angle", "contact.gap", "contact.force")
    rigid = scenarios.thermal_opening(package, False)
    flex = scenarios.thermal_opening(package, True)
    h = rigid.h
    for op in (rigid, flex):
        print(f"\n3 Ir thermal, {op.label}: release {op.trip_time:.6f} s (cause {op.trip_cause}), separation "
              f"+{(op.separation - op.trip_time) * 1e3:.3f} ms, open stop reached "
              f"+{(op.reached_open - op.trip_time) * 1e3:.3f} ms, max contact speed {op.max_speed:.3f} m/s")
    assert rigid.trip_cause == flex.trip_cause == 2
    sep_r, sep_f = rigid.separation - rigid.trip_time, flex.separation - flex.trip_time
    open_r, open_f = rigid.reached_open - rigid.trip_time, flex.reached_open - flex.trip_time
    # not faster: at most two steps earlier (the instants are found on the 10 us grid)
    assert sep_f >= sep_r - 2 * h
    assert open_f >= open_r - 2 * h
    # and not a different opening: within 5 % of the rigid times
    assert abs(sep_f - sep_r) <= 0.05 * sep_r
    assert abs(open_f - open_r) <= 0.05 * open_r
    assert flex.max_speed <= 1.02 * rigid.max_speed


def test_model_file_variant_switches_only_the_named_bodies(fmu_path, package):
    from flextrip_tools.variants import discard, flexible_bodies, only_flexible

    all_flex = flexible_bodies(package)
    print(f"\nflexible bodies of the packaged model file: {', '.join(all_flex)}")
    assert "arm" in all_flex and "bimetal" in all_flex
    pkg = only_flexible(fmu_path, {"arm"})
    try:
        assert flexible_bodies(pkg) == ["arm", "bimetal"]
        # the variant instantiates like the original (its model file is read at instantiation)
        b = pkg.instance("variant")
        assert b.get("contact.force")[0] > 0.0
        b.close()
    finally:
        discard(pkg)
    with pytest.raises(ValueError, match="no flexible body no_such_body"):
        only_flexible(fmu_path, {"no_such_body"})


@pytest.mark.parametrize("flexible, bodies", [(True, 6), (False, 1)])
def test_initialization_logs_the_retained_modes_and_which_the_steps_do_not_resolve(make_slave, vrs,
                                                                                  flexible, bodies):
    """DESIGN 5.2: a mode the integrator's step cannot resolve is a deliberate choice, logged. With
    `flexible = false` only the bimetal is a flexible body."""
    s = make_slave()
    f = s.fmu
    f.setupExperiment(startTime=0.0)
    f.setBoolean([vrs["flexible"]], [flexible])
    f.setInteger([vrs["flex.modes"]], [2])
    f.enterInitializationMode()
    f.exitInitializationMode()
    model = [m for _, c, m in s.messages if c == "logModel"]
    # the modes, then the operation check of the instantaneous release
    assert len(model) == 2 and "instantaneous release checked" in model[1], s.messages
    msg = model[0]
    print("\n" + msg)
    listed = msg.split("kHz: ", 1)[1].split(". ", 1)[0].split("; ")
    assert len(listed) == bodies
    freqs = {part.split()[0]: [float(x.rstrip("*")) for x in part.split()[1:]] for part in listed}
    # two fixed-interface modes per beam; the bimetal's tip is a second boundary node, whose three
    # static constraint modes add to its count
    for name, hz in freqs.items():
        assert len(hz) == (5 if name == "bimetal" else 2), (name, hz)
        assert hz == sorted(hz) and hz[0] > 1.0
    marked = sum(x.endswith("*") for part in listed for x in part.split()[1:])
    above = sum(x > 100.0 for hz in freqs.values() for x in hz)
    total = sum(map(len, freqs.values()))
    assert marked == above
    assert (f"{marked} of the {total} modes (*) lie above 100 kHz" if marked else f"all {total} modes lie below 100 kHz") in msg
