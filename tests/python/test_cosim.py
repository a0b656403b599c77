"""Simulation through fmpy: current tables, FMU state save/restore and serialization, several
instances, reset, directional derivatives, input derivatives."""
import math

import numpy as np
import pytest
from fmpy import simulate_fmu

from conftest import initialized

IN = 160.0


def table(t, i):
    return np.array(list(zip(t, i)), dtype=[("time", np.float64), ("current", np.float64)])


def test_simulate_fmu_with_a_dc_table_trips_thermally(fmu_path):
    t = np.array([0.0, 400.0])
    r = simulate_fmu(fmu_path, stop_time=400.0, output_interval=1.0, input=table(t, [3 * IN, 3 * IN]),
                     output=["trip.tripped", "trip.time", "trip.cause", "temperature.bimetal", "voltage",
                             "contact.gap", "arc.active"])
    assert r["trip.tripped"][-1]
    assert r["trip.cause"][-1] == 2
    print(f"3 Ir DC through simulate_fmu: trip at {r['trip.time'][-1]:.2f} s")
    assert 25.0 < r["trip.time"][-1] < 110.0
    # before the trip: voltage = i R, R of the order of a mOhm
    k = int(np.searchsorted(r["time"], r["trip.time"][-1])) - 1
    assert 0.3 < r["voltage"][k] < 1.5
    # after it the contacts are apart; the table keeps forcing 480 A DC, so the arc cannot go out at a
    # current zero and its voltage stands across the pole
    assert r["contact.gap"][-1] > 5e-3 and r["arc.active"][-1]
    print(f"after the trip: gap {r['contact.gap'][-1] * 1e3:.2f} mm, arc voltage {r['voltage'][-1]:.1f} V")
    assert 150.0 < r["voltage"][-1] < 700.0
    # heating while closed (after the trip the contact resistance no longer heats: the arc's energy goes
    # into the chute, not the thermal network)
    assert np.all(np.diff(r["temperature.bimetal"][: k + 1]) >= -1e-9)


def test_simulate_fmu_with_a_50_hz_table_heats_like_its_rms_dc(fmu_path):
    # 1.5 In rms for 60 s: AC sampled finely (the FMU interpolates the table linearly) against DC
    t = np.arange(0.0, 60.0 + 1e-9, 1e-4)
    ac = math.sqrt(2) * 1.5 * IN * np.sin(2 * math.pi * 50 * t)
    r_ac = simulate_fmu(fmu_path, stop_time=60.0, output_interval=1e-4, input=table(t, ac),
                        output=["temperature.bimetal", "i2t", "force.electromagnet"])
    r_dc = simulate_fmu(fmu_path, stop_time=60.0, output_interval=1e-2, input=table([0.0, 60.0], [1.5 * IN] * 2),
                        output=["temperature.bimetal", "i2t"])
    rise_ac = r_ac["temperature.bimetal"][-1] - 313.15
    rise_dc = r_dc["temperature.bimetal"][-1] - 313.15
    print(f"bimetal rise after 60 s: AC {rise_ac:.4f} K, DC {rise_dc:.4f} K; i2t AC {r_ac['i2t'][-1]:.1f}, DC {r_dc['i2t'][-1]:.1f}")
    assert abs(r_ac["i2t"][-1] - r_dc["i2t"][-1]) < 1e-3 * r_dc["i2t"][-1]
    assert abs(rise_ac - rise_dc) < 1e-3 * rise_dc
    # the armature pull follows i^2: it beats at 100 Hz
    f = r_ac["force.electromagnet"]
    assert f.max() > 0 and f.min() < 1e-3 * f.max()


def run_steps(f, vrs, t0, n, h, current):
    out = []
    t = t0
    for _ in range(n):
        f.setReal([vrs["current"]], [current])
        f.doStep(t, h)
        t += h
        out.append(f.getReal([vrs["temperature.bimetal"], vrs["i2t"], vrs["force.bimetal"], vrs["trip.time"]]))
    return t, out


def test_state_restore_and_deserialize_continue_bit_identically(make_slave, vrs):
    f = initialized(make_slave(), vrs)
    t, _ = run_steps(f, vrs, 0.0, 30, 1.0, 4 * IN)
    state = f.getFMUstate()
    raw = f.serializeFMUstate(state)
    _, ref = run_steps(f, vrs, t, 60, 1.0, 4 * IN)
    f.setFMUstate(state)
    _, again = run_steps(f, vrs, t, 60, 1.0, 4 * IN)
    assert again == ref
    restored = f.deSerializeFMUstate(raw)
    f.setFMUstate(restored)
    _, third = run_steps(f, vrs, t, 60, 1.0, 4 * IN)
    assert third == ref
    # the trip happened in this window, so the trip time went through the round trip too
    assert ref[-1][3] > 0
    f.freeFMUstate(state)
    f.freeFMUstate(restored)


def test_serialized_state_moves_to_another_instance(make_slave, vrs):
    a = initialized(make_slave("a"), vrs, {"setting.thermal": 0.8})
    t, _ = run_steps(a, vrs, 0.0, 20, 1.0, 2 * IN)
    raw = a.serializeFMUstate(a.getFMUstate())
    b = initialized(make_slave("b"), vrs)
    b.setFMUstate(b.deSerializeFMUstate(raw))
    assert b.getReal([vrs["setting.thermal"]]) == [0.8]
    _, ra = run_steps(a, vrs, t, 20, 1.0, 2 * IN)
    _, rb = run_steps(b, vrs, t, 20, 1.0, 2 * IN)
    assert ra == rb


def test_two_instances_with_different_settings_in_one_process(make_slave, vrs):
    a = initialized(make_slave("a"), vrs, {"setting.thermal": 1.0})
    b = initialized(make_slave("b"), vrs, {"setting.thermal": 0.7})
    trip = {}
    for name, f in (("a", a), ("b", b)):
        t = 0.0
        while t < 600.0 and not f.getBoolean([vrs["trip.tripped"]])[0]:
            f.setReal([vrs["current"]], [3 * 160.0])
            f.doStep(t, 1.0)
            t += 1.0
        trip[name] = f.getReal([vrs["trip.time"]])[0]
    print("3 In with Ir = In and Ir = 0.7 In:", trip)
    # 3 In is 4.3 x Ir for the lower setting: it trips much sooner
    assert 0 < trip["b"] < trip["a"]
    gap = [f.getReal([vrs["calibration.tripbar_gap"]])[0] for f in (a, b)]
    assert gap[1] < gap[0]


def test_reset_and_rerun_gives_the_same_result(make_slave, vrs):
    s = make_slave()
    f = initialized(s, vrs)
    _, first = run_steps(f, vrs, 0.0, 100, 1.0, 3 * IN)
    f.reset()
    f = initialized(s, vrs)
    _, second = run_steps(f, vrs, 0.0, 100, 1.0, 3 * IN)
    assert first == second


def test_directional_derivative_of_voltage_is_about_the_pole_resistance(make_slave, vrs):
    f = initialized(make_slave(), vrs)
    f.setReal([vrs["current"]], [800.0])
    f.doStep(0.0, 1.0)
    dv, dr = f.getDirectionalDerivative([vrs["voltage"], vrs["resistance"]], [vrs["current"]], [1.0])
    r = f.getReal([vrs["resistance"]])[0]
    # R, plus the constriction's rise as the electrodynamic force lowers the contact force
    print(f"dv/di {dv * 1e3:.6f} mOhm, R {r * 1e3:.6f} mOhm, dR/di {dr:.3e} Ohm/A")
    assert r < dv < 1.05 * r and 0.0 < dr < 1e-3 * r / 800.0 * 100
    # against finite differences of the outputs themselves
    v0, r0 = f.getReal([vrs["voltage"], vrs["resistance"]])
    f.setReal([vrs["current"]], [801.0])
    v1, r1 = f.getReal([vrs["voltage"], vrs["resistance"]])
    assert abs((v1 - v0) - dv) < 1e-3 * dv
    assert abs((r1 - r0) - dr) < 1e-2 * abs(dr)


def test_input_derivative_is_used_inside_the_step(make_slave, vrs):
    # a ramp 0 -> 2000 A over 1 ms given as value + derivative: i2t = a^2 h^3 / 3
    f = initialized(make_slave(), vrs)
    f.setReal([vrs["current"]], [0.0])
    f.setRealInputDerivatives([vrs["current"]], [1], [2e6])
    f.doStep(0.0, 1e-3)
    i2t = f.getReal([vrs["i2t"]])[0]
    assert i2t == pytest.approx(2e6**2 * 1e-9 / 3, rel=1e-12)
    assert f.getReal([vrs["current"]])[0] == pytest.approx(2000.0)


def test_input_derivative_set_during_initialization_is_used_in_the_first_step(make_slave, vrs):
    # the same ramp, its value and slope set in initialization mode (the model is built at
    # fmi2ExitInitializationMode: both inputs must survive the build)
    f = make_slave().fmu
    f.setupExperiment(startTime=0.0)
    f.enterInitializationMode()
    f.setReal([vrs["current"]], [0.0])
    f.setRealInputDerivatives([vrs["current"]], [1], [2e6])
    f.exitInitializationMode()
    f.doStep(0.0, 1e-3)
    assert f.getReal([vrs["i2t"]])[0] == pytest.approx(2e6**2 * 1e-9 / 3, rel=1e-12)


def test_variable_communication_steps_land_on_the_requested_times(make_slave, vrs):
    f = initialized(make_slave(), vrs, stop=10.0)
    t = 0.0
    for h in [1e-6, 0.5, 1e-3, 2.0, 7.0]:
        f.setReal([vrs["current"]], [500.0])
        f.doStep(t, h)
        t += h
    assert f.getRealStatus(2) == pytest.approx(t, abs=0)  # fmi2LastSuccessfulTime


def test_two_instances_stepped_from_two_threads_match_sequential_runs(make_slave, vrs):
    import threading

    def run(f, out):
        _, out[:] = run_steps(f, vrs, 0.0, 2000, 0.05, 5 * IN)

    seq = []
    run(initialized(make_slave("seq"), vrs), seq)
    a, b = initialized(make_slave("ta"), vrs), initialized(make_slave("tb"), vrs)
    ra, rb = [], []
    threads = [threading.Thread(target=run, args=(a, ra)), threading.Thread(target=run, args=(b, rb))]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert ra == seq and rb == seq
