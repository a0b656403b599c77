"""Scenario (b) of issue 5 through fmpy: the instantaneous trip at 1.2 Ii (50 Hz from a current zero, 10 us
steps with the input derivative) opens the contacts with the DESIGN 5.1 timing, speed and stroke; the
events are logged in category logEvents."""
import math
import re

import pytest

from conftest import require


def logged_time(op, pattern):
    """Time (s) of the first logEvents message matching `pattern` ("t = ... s: ..."), or None."""
    for _, c, m in op.messages:
        if c == "logEvents" and re.search(pattern, m, re.IGNORECASE):
            return float(re.match(r"t = ([-+0-9.e]+) s", m).group(1))
    return None


def test_instantaneous_trip_opens_inside_the_design_ranges(openings):
    op = openings("flexible")
    rel, sep, full = op.trip_time, op.separation, op.full_open
    moving = logged_time(op, r"mechanism moving")
    print(f"\n1.2 Ii, 10 us steps ({op.label}): armature moving at {moving * 1e3:.3f} ms, "
          f"latch release at {rel * 1e3:.3f} ms (cause {op.trip_cause}), "
          f"contact separation +{(sep - rel) * 1e3:.3f} ms, full opening +{(full - rel) * 1e3:.3f} ms; "
          f"max contact speed {op.max_speed:.3f} m/s; opening {math.degrees(op.final_angle):.2f} deg, "
          f"gap {op.final_gap * 1e3:.3f} mm (angle spread over the last 2 ms {op.settled * 100:.3f} %)")
    assert op.trip_cause == 1
    # the armature starts on the first rise where |i| = sqrt(2) Ii (the chord over 10 us steps: within
    # a step); it then travels and lifts the latch. At 1.2 Ii its pull is only a little above the
    # preload: on the default mechanism it lifts the latch in the next half-wave, measured 10.9 ms later.
    # DESIGN gives no range for the armature's travel; one period (20 ms) is the bound asserted here
    assert abs(moving - math.asin(1 / 1.2) / (2 * math.pi * 50)) < 1e-5
    assert 0 < rel - moving < 20e-3
    assert 1e-3 <= sep - rel <= 3e-3
    assert 3e-3 <= full - rel <= 8e-3
    assert 2.0 <= op.max_speed <= 5.0
    # the stroke at full opening (the arm rebounds off its open stop afterwards: DESIGN's range is the
    # opening, not the rebound)
    angle, gap = op.y["contact.angle"], op.y["contact.gap"]
    print(f"  stroke {math.degrees(angle.max()):.2f} deg, gap {gap.max() * 1e3:.3f} mm; after full opening "
          f"the angle stays within {math.degrees(angle[op.t >= full].min()):.2f} deg"
          f"...{math.degrees(angle[op.t >= full].max()):.2f} deg")
    assert 30.0 <= math.degrees(angle.max()) <= 60.0
    assert 8e-3 <= gap.max() <= 20e-3
    # the contacts do not close again after the trip
    assert gap[op.t >= full].min() > 0.0


def test_closed_contacts_do_not_move_before_the_release(openings):
    op = openings("flexible")
    before = op.t < op.trip_time
    a, g, fk = (op.y[n][before] for n in ("contact.angle", "contact.gap", "contact.force"))
    print(f"\nbefore release ({before.sum()} points): |angle| <= {abs(a).max():.3e} rad, gap <= {g.max():.3e} m, "
          f"contact force {fk.min():.3f}...{fk.max():.3f} N")
    # touching throughout; the arm only follows the contact's compliance as the repulsion unloads it
    # (measured 2.7e-5 rad, about a micrometre at K): far below a visible motion (1e-3 rad = 0.06 deg)
    assert g.max() == 0.0 and abs(a).max() < 1e-3
    # DESIGN 5.1: pressed with F_K = 19 N; the repulsion up to 2.7 kA peak (F_ed about 5 N) unloads it
    assert 10.0 < fk.min() and fk.max() < 25.0


EVENTS = {
    "latch release": r"latch released.*magnetic",
    "contact separation": r"separat",
    "arc ignition": r"arc.*ignit|ignit.*arc",
    "arc extinction": r"extinguish|extinct",
    "open stop": r"open stop",
}


def test_the_opening_events_are_logged_once_each_in_log_events(openings):
    op = openings("flexible")
    ev = [(c, m) for _, c, m in op.messages if c == "logEvents"]
    print("\nlogEvents:\n  " + "\n  ".join(m for _, m in ev))
    for what, pattern in EVENTS.items():
        hits = [m for _, m in ev if re.search(pattern, m, re.IGNORECASE)]
        assert hits, f"no logEvents message for the {what} (pattern {pattern!r})"

    def at(what):
        m = next(m for _, m in ev if re.search(EVENTS[what], m, re.IGNORECASE))
        return float(m.split("t = ")[1].split(" s:")[0])

    # the arc ignites at the separation (until session 19 it was stamped at the start of the internal
    # piece that ends at the separation, 5.7 us early here)
    assert at("arc ignition") == pytest.approx(at("contact separation"), abs=1e-9)
    # the imposed sine goes on after the extinction at the 10 ms current zero: the open pole re-strikes
    # on every half-wave that follows; only the first is logged
    restrikes = [m for _, m in ev if re.search(r"re-?strike", m, re.IGNORECASE)]
    assert len(restrikes) == 1, restrikes
    # ... and there was more than one: the arc burns again after the 20 ms current zero too
    assert op.t[-1] > 20.1e-3 and op.arc[op.t > 20.1e-3].all()
    # after it went out at the 10 ms current zero (the step that holds the zero ends out)
    assert not op.arc[(op.t > 10e-3) & (op.t < 10e-3 + 5 * op.h)].all()


def test_rigid_variant_opens_inside_the_design_ranges_too(openings, vrs):
    require(vrs, "flexible")
    op = openings("rigid")
    rel = op.trip_time
    print(f"\n1.2 Ii rigid: separation +{(op.separation - rel) * 1e3:.3f} ms, full opening "
          f"+{(op.full_open - rel) * 1e3:.3f} ms, max speed {op.max_speed:.3f} m/s, "
          f"{math.degrees(op.final_angle):.2f} deg, gap {op.final_gap * 1e3:.3f} mm")
    assert 1e-3 <= op.separation - rel <= 3e-3
    assert 3e-3 <= op.full_open - rel <= 8e-3
    assert 2.0 <= op.max_speed <= 5.0
    assert 30.0 <= math.degrees(op.final_angle) <= 60.0
    assert 8e-3 <= op.final_gap <= 20e-3


OPEN_STOP_DEG = 40.0  # the open stop of fmu/resources/mccb.toml catches K at 40 deg


@pytest.mark.parametrize("variant", ["flexible", "rigid"])
def test_the_main_spring_holds_the_arm_on_its_open_stop(openings, vrs, variant):
    """After its rebound the arm comes back onto its open stop and stays there: the main spring is
    still in tension in the open position. Until session 14 the spring came down below its free length
    there, its linear law pushed the arm back, and the arm swung between about 34 and 40 deg to the
    end of the run (35.1 deg flexible, 36.4 deg rigid at the end of this run)."""
    if variant == "rigid":
        require(vrs, "flexible")
    op = openings(variant)
    a = [math.degrees(x) for x in op.y["contact.angle"]]
    last = op.t >= op.t[-1] - 2e-3
    tail = [x for x, w in zip(a, last) if w]
    rebound = min(x for x, t in zip(a, op.t) if t >= op.trip_time + 5.5e-3)
    rest = logged_time(op, r"at rest, open")
    print(f"\n1.2 Ii {variant}: rebound to {rebound:.2f} deg, last 2 ms of the run "
          f"({(op.t[-1] - op.trip_time) * 1e3:.1f} ms after the release) {min(tail):.3f}...{max(tail):.3f} deg; "
          f"at rest logged {'at +%.3f ms' % ((rest - op.trip_time) * 1e3) if rest else 'not'}")
    # the arm does rebound (the stop's restitution), so the test is not passed by an arm that never left
    assert rebound < OPEN_STOP_DEG - 2.0
    # on the stop: within 0.1 deg of it (the stop's compliance under the spring's hold is 0.02 deg)
    assert all(abs(x - OPEN_STOP_DEG) < 0.1 for x in tail), (min(tail), max(tail))


def test_instantaneous_trips_from_1_05_to_12_ii_run_through_flexible_and_rigid(package):
    """The open-loop trip at 1.05 .. 12 Ii (50 Hz from a current zero, 10 us steps, 10 ms past the
    release): every run gets through (no doStep discarded), the release comes sooner and the contact
    speed rises with the current. An engine change that rebuilt a slowly contracting Newton matrix at
    once (session 7, reverted) passed the 1.2 Ii scenarios but discarded the flexible runs at 2 and 5 Ii:
    a step to a located event no longer converged."""
    from flextrip_tools import scenarios
    require(package.vr, *scenarios.NEEDS_OPENING)
    multiples = (1.05, 1.2, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 12.0)
    for flexible in (True, False):
        releases, speeds = [], []
        for m in multiples:
            op = scenarios.instantaneous_opening(package, flexible, multiple=m, after_release=10e-3,
                                                 label=f"sweep-{m}")
            assert op.trip_cause == 1, f"{m} Ii: trip cause {op.trip_cause}"
            assert op.separation > op.trip_time, f"{m} Ii: no separation after the release"
            releases.append(op.trip_time)
            speeds.append(op.max_speed)
        print(f"\n{'flexible' if flexible else 'rigid'}: "
              + ", ".join(f"{m} Ii release {r * 1e3:.3f} ms, {v:.2f} m/s"
                          for m, r, v in zip(multiples, releases, speeds)))
        assert all(a > b for a, b in zip(releases, releases[1:])), releases
        assert all(a < b for a, b in zip(speeds, speeds[1:])), speeds


def test_the_1_2_ii_trip_runs_through_at_communication_steps_from_1_us_to_0_1_ms(package):
    """The flexible and the rigid 1.2 Ii trip at communication steps of 1, 3, 10, 30 and 100 us: every
    run gets through (no doStep discarded), and the latch release, the separation and the largest
    contact speed agree across the steps. The integrator's own steps do not depend on the communication
    step, but each doStep ends on a communication point and the input is the chord over the step, so the
    runs differ a little; the separation is seen at communication points (within one step h)."""
    from flextrip_tools import scenarios
    require(package.vr, *scenarios.NEEDS_OPENING)
    steps = (1e-6, 3e-6, 1e-5, 3e-5, 1e-4)
    for flexible in (True, False):
        runs = [scenarios.instantaneous_opening(package, flexible, h=h, after_release=6e-3,
                                                label=f"hsweep-{h:g}") for h in steps]
        print(f"\n{'flexible' if flexible else 'rigid'}: "
              + ", ".join(f"h {op.h * 1e6:g} us: release {op.trip_time * 1e3:.4f} ms, separation "
                          f"+{(op.separation - op.trip_time) * 1e3:.3f} ms, {op.max_speed:.4f} m/s"
                          for op in runs))
        ref = runs[0]
        for op in runs:
            assert op.trip_cause == 1, f"h {op.h:g} s: trip cause {op.trip_cause}"
            assert abs(op.trip_time - ref.trip_time) < 20e-6, (op.h, op.trip_time, ref.trip_time)
            assert abs((op.separation - op.trip_time) - (ref.separation - ref.trip_time)) <= op.h + 20e-6, \
                (op.h, op.separation, ref.separation)
            assert abs(op.max_speed / ref.max_speed - 1) < 0.02, (op.h, op.max_speed, ref.max_speed)


def test_the_spring_parameters_act_on_the_mechanism(package):
    """DESIGN 4.3: the springs of section 5.1 are parameters under dotted names. A stiffer main spring
    opens faster; a larger contact-spring preload presses the contacts harder (the closed contact
    force is the calculated parameter calibration.contact_force); the start values are the model
    file's, so setting them changes nothing."""
    from flextrip_tools import scenarios
    require(package.vr, "spring.main.stiffness", "spring.contact.preload", *scenarios.NEEDS_OPENING)
    start = {v.name: float(v.start) for v in package.md.modelVariables if v.name.startswith("spring.")}
    assert start == {"spring.main.stiffness": 14400.0, "spring.main.initial_tension": 0.0,
                     "spring.main.damping": 0.11, "spring.contact.stiffness": 0.5,
                     "spring.contact.preload": 0.31448}
    base = scenarios.instantaneous_opening(package, True, after_release=6e-3)
    same = scenarios.instantaneous_opening(package, True, after_release=6e-3, params=start)
    assert same.y["contact.angle"].tolist() == base.y["contact.angle"].tolist()
    stiff = scenarios.instantaneous_opening(package, True, after_release=6e-3,
                                            params={"spring.main.stiffness": 1.2 * 14400.0})
    print(f"\nmain spring 14.4 / 17.28 N/mm: separation +{(base.separation - base.trip_time) * 1e3:.3f} / "
          f"+{(stiff.separation - stiff.trip_time) * 1e3:.3f} ms, max contact speed {base.max_speed:.3f} / "
          f"{stiff.max_speed:.3f} m/s")
    assert stiff.max_speed > base.max_speed
    assert stiff.separation - stiff.trip_time < base.separation - base.trip_time
    fk = []
    for p in ({}, {"spring.contact.preload": 1.2 * 0.31448}):
        b = package.instance("fk", p)
        fk.append(b.get("calibration.contact_force")[0])
        b.close()
    print(f"closed contact force {fk[0]:.3f} N, with 1.2 x the contact-spring preload {fk[1]:.3f} N")
    # F_K r_K carries the preload change: 0.2 x 0.31448 N m over r_K = 18 mm is 3.49 N more
    assert fk[0] == pytest.approx(19.0, abs=0.01)
    assert fk[1] - fk[0] == pytest.approx(0.2 * 0.31448 / 0.018, rel=0.02)


def test_an_opening_without_a_release_has_no_instants(package):
    # 0.8 Ii for 20 ms: the latch holds, so every instant after the release is NaN (the maximum contact
    # speed raised numpy's "zero-size array" ValueError before: found by a parameter sweep whose
    # magnet did not trip)
    from flextrip_tools import scenarios
    op = scenarios.instantaneous_opening(package, multiple=0.8, t_max=0.02)
    assert math.isnan(op.trip_time)
    assert math.isnan(op.max_speed) and math.isnan(op.reached_open) and math.isnan(op.separation)
