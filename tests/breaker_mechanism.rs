//! The default 160 A MCCB trip mechanism of `fmu/resources/mccb.toml` (issue 5, DESIGN 5.1), with
//! flexible bodies and with every mechanism part rigid (`all_rigid`, the bimetal kept flexible): the
//! file's closed state is a static equilibrium (F_K = 19 N, nothing moves before the trip); a step
//! force on the armature (3x its return-spring preload at the pole, from t = 1 ms) pulls it onto the
//! core, the armature turns the trip bar, the trip bar the latch, the cradle tip leaves the latch face;
//! then contact separation, full opening at the open stop, tip speed, opening angle and gap inside the
//! DESIGN 5.1 ranges, the flexible variant not faster than the rigid one, and the arm stays open over
//! 30 ms (no re-closing) and ends on its open stop, the main spring still in tension and never shorter
//! than its free length. Also measured: the unlatching force and latch travel, the trip-bar breakaway
//! force at the bimetal contact point and the bimetal-tip travel from first touch to release.
//! Print the table with `cargo test --release --test breaker_mechanism -- --nocapture`.

use flextrip::math::Vec2;
use flextrip::mbd::model_file::{BuildOptions, ModelFile};
use flextrip::mbd::{
    EventSource, ForceElement, Integrator, MbsProblem, Profile, Stop, System, static_equilibrium,
};
use std::time::Instant;

const T_TRIP: f64 = 1e-3;
const T_END: f64 = 31e-3;
const DT: f64 = 2e-6;

fn model() -> ModelFile {
    ModelFile::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/fmu/resources/mccb.toml"
    ))
    .unwrap()
}

fn rigid() -> BuildOptions {
    BuildOptions {
        all_rigid: true,
        except: vec!["bimetal".into()],
        modes: None,
    }
}

/// Settle `sys` at its initial topology; returns the relative force residual.
fn settle(sys: &mut System) -> f64 {
    let topo = sys.initial_topology();
    let (mut q, _) = sys.initial_state();
    let rep = static_equilibrium(sys, 0.0, &mut q, &topo, 1e-10, 50).unwrap();
    sys.q0 = q;
    rep.residual
}

fn relative_angle(sys: &System, q: &[f64], v: &[f64], i: &str, j: &str) -> f64 {
    let mi = &sys.markers[sys.marker_index(i).unwrap()];
    let mj = &sys.markers[sys.marker_index(j).unwrap()];
    mj.eval(q, v).phi - mi.eval(q, v).phi
}

#[derive(Debug, Default)]
struct Trip {
    settle_residual: f64,
    f_k: f64,
    f_latch: f64,
    drift: f64,
    t_release: f64,
    sep: f64,
    open: f64,
    v_tip: f64,
    v_frame: f64,
    v_mean: f64,
    th_sep: f64,
    angle: f64,
    gap: f64,
    min_gap_after: f64,
    min_angle_after: f64,
    final_angle: f64,
    spring_min: f64,
    spring_free: f64,
    spring_final_tension: f64,
    reclosed: bool,
    f_unlatch: f64,
    f_unlatch_peak: f64,
    latch_travel: f64,
    bimetal_travel: f64,
    wall_per_ms: f64,
    latch_max: f64,
    steps: u64,
    rejected: u64,
    residual: f64,
}

/// The trip: 3x the armature return-spring preload torque as a pull at the pole, from T_TRIP, and
/// ended at `until` (s) if given.
fn add_trip_pull(sys: &mut System, until: Option<f64>) {
    let k_spring = sys.force_index("armature_spring").unwrap();
    let ForceElement::RotationalSpring { preload, .. } = sys.forces[k_spring] else {
        panic!("armature_spring is a rotational spring")
    };
    let pole = sys.marker_index("armature/pole").unwrap();
    let pivot = sys.marker_index("ground/P").unwrap();
    let (q0, v0) = sys.initial_state();
    let r_pole = (sys.markers[pole].eval(&q0, &v0).r - sys.markers[pivot].point).norm();
    let pull = 3.0 * preload / r_pole;
    let (mut t, mut value) = (vec![0.0, T_TRIP, T_TRIP + 1e-5], vec![0.0, 0.0, pull]);
    if let Some(end) = until {
        t.extend([end, end + 1e-5]);
        value.extend([pull, 0.0]);
    }
    sys.add_named_force(
        "trip_pull",
        ForceElement::PointForce {
            marker: pole,
            direction: Vec2::new(0.0, -1.0),
            body_frame: false,
            profile: Profile::Table { t, value },
        },
    );
}

fn trip(opts: &BuildOptions) -> Trip {
    let model = model();
    let mut sys = model.build_with(opts).unwrap();
    let mut out = Trip {
        settle_residual: settle(&mut sys),
        min_gap_after: f64::INFINITY,
        min_angle_after: f64::INFINITY,
        spring_min: f64::INFINITY,
        ..Default::default()
    };
    add_trip_pull(&mut sys, None);
    let c_k = sys.contact_index("contact_K").unwrap();
    let c_latch = sys.contact_index("latch_face").unwrap();
    let c_bar = sys.contact_index("bar_latch").unwrap();
    // the open stop is a compliant contact (the moulded rib with its damping pad)
    let open_stop = sys.contact_index("open_stop").unwrap();
    let k_mark = sys.marker_index("arm/K").unwrap();
    let ForceElement::Spring {
        mi: spring_i,
        mj: spring_j,
        k: spring_k,
        free_length,
        preload: spring_preload,
        ..
    } = sys.forces[sys.force_index("main_spring").unwrap()]
    else {
        panic!("main_spring is a translational spring")
    };
    out.spring_free = free_length;
    let spring_length = |sys: &System, q: &[f64], v: &[f64]| {
        (sys.markers[spring_j].eval(q, v).r - sys.markers[spring_i].eval(q, v).r).norm()
    };
    let bim_mark = sys.marker_index("trip_bar/bimetal").unwrap();
    let mut integ = Integrator::new(&mut sys, model.settings.clone()).unwrap();
    let st0 = integ.state().clone();
    out.f_k = sys.contact_force(c_k, &st0.q, &st0.v, &st0.topology);
    out.f_latch = sys.contact_force(c_latch, &st0.q, &st0.v, &st0.topology);
    let th0 = relative_angle(&sys, &st0.q, &st0.v, "ground/R", "arm/hub");
    let s0 = sys.contacts[c_latch].state(&sys.markers, &st0.q, &st0.v).s;
    let bim0 = sys.markers[bim_mark].eval(&st0.q, &st0.v).r;
    let arm_dof = sys.body_dof(sys.body_index("arm").unwrap());
    let latch_dof = sys.body_dof(sys.body_index("latch").unwrap());
    let r_k = (sys.markers[k_mark].eval(&st0.q, &st0.v).r
        - sys.markers[sys.marker_index("ground/R").unwrap()].point)
        .norm();
    let (mut t_release, mut t_sep, mut t_open) = (None, None, None);
    let mut wall = None;
    let n = (T_END / DT).round() as usize;
    for k in 1..=n {
        let target = k as f64 * DT;
        loop {
            let stop = integ.advance_to(&mut sys, target).unwrap();
            let st = integ.state();
            let th = relative_angle(&sys, &st.q, &st.v, "ground/R", "arm/hub") - th0;
            out.latch_max = out.latch_max.max(st.q[latch_dof + 2]);
            out.spring_min = out.spring_min.min(spring_length(&sys, &st.q, &st.v));
            if t_release.is_none() {
                out.drift = out.drift.max(if st.t < T_TRIP { th.abs() } else { 0.0 });
                let fb = sys.contact_force(c_bar, &st.q, &st.v, &st.topology);
                out.f_unlatch_peak = out.f_unlatch_peak.max(fb);
            }
            if t_open.is_none() {
                let v = sys.markers[k_mark].eval(&st.q, &st.v).rdot.norm();
                out.v_tip = out.v_tip.max(v);
                out.v_frame = out.v_frame.max(st.v[arm_dof + 2].abs() * r_k);
            } else {
                let gap = sys.contacts[c_k]
                    .state(&sys.markers, &st.q, &st.v)
                    .gap
                    .value;
                out.min_gap_after = out.min_gap_after.min(gap);
                out.min_angle_after = out.min_angle_after.min(th);
            }
            if let Stop::Event { t, index } = stop {
                match sys.event_sources()[index] {
                    EventSource::FaceEnd(c)
                    | EventSource::FaceStart(c)
                    | EventSource::ContactGap(c)
                        if c == c_latch && t_release.is_none() && t > T_TRIP =>
                    {
                        t_release = Some(t);
                        wall = Some(Instant::now());
                        out.latch_travel =
                            (sys.contacts[c_latch].state(&sys.markers, &st.q, &st.v).s - s0).abs();
                        out.bimetal_travel =
                            (sys.markers[bim_mark].eval(&st.q, &st.v).r - bim0).norm();
                    }
                    EventSource::ContactGap(c) if c == c_k && t_release.is_some() => {
                        if t_sep.is_none() {
                            t_sep = Some(t);
                            out.th_sep = th;
                        } else if t_open.is_some() {
                            out.reclosed = true;
                        }
                    }
                    EventSource::ContactGap(c) if c == open_stop && t_open.is_none() => {
                        t_open = Some(t);
                        out.angle = th;
                        if let Some(ts) = t_sep {
                            out.v_mean = r_k * (th - out.th_sep) / (t - ts);
                        }
                        out.gap = sys.contacts[c_k]
                            .state(&sys.markers, &st.q, &st.v)
                            .gap
                            .value;
                        if let (Some(w), Some(tr)) = (wall, t_release) {
                            out.wall_per_ms = w.elapsed().as_secs_f64() / ((t - tr) * 1e3);
                        }
                    }
                    _ => {}
                }
            }
            if let Stop::Reached { .. } = stop {
                break;
            }
        }
    }
    out.f_unlatch = quasi_static_unlatching_force(&sys, &st0, out.f_latch, out.latch_travel);
    let st = integ.state();
    out.final_angle = relative_angle(&sys, &st.q, &st.v, "ground/R", "arm/hub") - th0;
    out.spring_final_tension =
        spring_k * (spring_length(&sys, &st.q, &st.v) - free_length) + spring_preload;
    out.t_release = t_release.expect("latch release");
    out.sep = t_sep.expect("contact separation") - out.t_release;
    out.open = t_open.expect("full opening") - out.t_release;
    out.steps = st.stats.steps;
    out.rejected = st.stats.rejected_steps;
    out.residual = st.stats.max_constraint_residual;
    out
}

/// Quasi-static force at the trip-bar contact on the latch lift point that turns the latch against
/// the Coulomb friction of the latch face (mu F_latch at T, lever |H T| about the pivot: the normal
/// force itself passes through H) and its return spring (torque at the release angle), N: the
/// DESIGN 5.1 unlatching force. The dynamic peak of the trip simulation is an impact force.
fn quasi_static_unlatching_force(
    sys: &System,
    st: &flextrip::mbd::State,
    f_latch: f64,
    travel: f64,
) -> f64 {
    let p = |n: &str| {
        sys.markers[sys.marker_index(n).unwrap()]
            .eval(&st.q, &st.v)
            .r
    };
    let (h, t, lift) = (p("latch/H"), p("cradle/T"), p("latch/lift"));
    let mu = sys.contacts[sys.contact_index("latch_face").unwrap()].friction;
    let ForceElement::RotationalSpring { k, preload, .. } =
        sys.forces[sys.force_index("latch_spring").unwrap()]
    else {
        panic!("latch_spring is a rotational spring")
    };
    let (r_face, r_lift) = ((t - h).norm(), (lift - h).norm());
    let turn = travel / r_face; // latch rotation at release, rad
    (mu * f_latch * r_face + preload + k * turn) / r_lift
}

/// Force at the bimetal contact point (along -x, the bimetal's push) that lifts the trip bar off its
/// rest stop, N: the rest-stop reaction is linear in the push; two static equilibria.
fn breakaway_force() -> f64 {
    let reaction = |push: f64| {
        let mut sys = model().build_with(&rigid()).unwrap();
        let m = sys.marker_index("trip_bar/bimetal").unwrap();
        sys.add_force(ForceElement::PointForce {
            marker: m,
            direction: Vec2::new(-1.0, 0.0),
            body_frame: false,
            profile: Profile::Constant { value: push },
        });
        let topo = sys.initial_topology();
        let (mut q, _) = sys.initial_state();
        let rep = static_equilibrium(&mut sys, 0.0, &mut q, &topo, 1e-10, 50).unwrap();
        let c = sys.constraint_index("trip_bar_rest").unwrap();
        rep.lambda[sys.constraint_row(c)]
    };
    let (l0, l1) = (reaction(0.0), reaction(0.1));
    0.1 * l0 / (l0 - l1)
}

#[test]
fn the_files_rtol_and_rho_inf_equal_the_start_values_of_the_fmi_parameters_that_replace_them() {
    // the FMU sets both from `solver.rtol` and `solver.rho_inf`; the model file's comment says the
    // two are kept equal, so that an engine run of the file integrates as the FMU does by default
    let (m, p) = (model(), flextrip::breaker::Params::default());
    assert_eq!(m.settings.rtol, p.solver_rtol);
    assert_eq!(m.settings.rho_inf, p.solver_rho_inf);
}

#[test]
fn the_files_springs_equal_the_start_values_of_the_spring_parameters_that_replace_them() {
    use flextrip::mbd::model_file::ForceSpec;
    let (m, p) = (model(), flextrip::breaker::Params::default().springs);
    let named = |name: &str| m.forces.iter().find(|f| f.name() == Some(name));
    let Some(ForceSpec::Spring {
        stiffness: k,
        damping: c,
        preload: f0,
        ..
    }) = named("main_spring")
    else {
        panic!("no spring `main_spring` in the model file");
    };
    assert_eq!(
        (*k, *f0, *c),
        (p.main_stiffness, p.main_initial_tension, p.main_damping)
    );
    let Some(ForceSpec::RotationalSpring {
        stiffness: kr,
        preload: m0,
        ..
    }) = named("contact_spring")
    else {
        panic!("no rotational spring `contact_spring` in the model file");
    };
    assert_eq!((*kr, *m0), (p.contact_stiffness, p.contact_preload));
}

#[test]
fn the_files_mode_counts_equal_the_start_value_of_flex_modes_that_replaces_them() {
    // the FMU gives every flexible beam `flex.modes` fixed-interface modes; the file says the same
    // count, so that this file's engine runs (the tests here, `flextrip simulate`) are the FMU's model
    let (m, p) = (model(), flextrip::breaker::Params::default());
    assert_eq!(m.flex_bodies.len(), 6);
    for b in &m.flex_bodies {
        assert_eq!(b.spec.modes, Some(p.flex_modes as usize), "{}", b.spec.name);
        assert!(b.spec.cutoff_hz.is_none() && b.spec.superelement.is_none());
    }
}

#[test]
fn mccb_trip_mechanism_opens_inside_the_design_ranges_flexible_and_rigid() {
    let flex = trip(&BuildOptions::default());
    let rig = trip(&rigid());
    let f_break = breakaway_force();
    println!("{:<44} {:>12} {:>12}", "", "flexible", "rigid");
    let row = |name: &str, a: f64, b: f64, scale: f64, prec: usize| {
        println!("{name:<44} {:>12.prec$} {:>12.prec$}", a * scale, b * scale);
    };
    println!(
        "{:<44} {:>12.2e} {:>12.2e}",
        "settle residual (relative)", flex.settle_residual, rig.settle_residual
    );
    row("closed F_K, N", flex.f_k, rig.f_k, 1.0, 4);
    row(
        "closed latch face force, N",
        flex.f_latch,
        rig.f_latch,
        1.0,
        3,
    );
    row(
        "arm drift before the trip, rad",
        flex.drift,
        rig.drift,
        1.0,
        3,
    );
    row(
        "largest latch lift, deg",
        flex.latch_max,
        rig.latch_max,
        180.0 / std::f64::consts::PI,
        2,
    );
    row(
        "latch release after the pull, ms",
        flex.t_release - T_TRIP,
        rig.t_release - T_TRIP,
        1e3,
        4,
    );
    row(
        "contact separation after release, ms",
        flex.sep,
        rig.sep,
        1e3,
        4,
    );
    row(
        "full opening after release, ms",
        flex.open,
        rig.open,
        1e3,
        4,
    );
    row("peak tip speed |v_K|, m/s", flex.v_tip, rig.v_tip, 1.0, 3);
    row(
        "peak arm-frame speed |theta_dot| r_K, m/s",
        flex.v_frame,
        rig.v_frame,
        1.0,
        3,
    );
    row(
        "mean tip speed separation..open, m/s",
        flex.v_mean,
        rig.v_mean,
        1.0,
        3,
    );
    row(
        "opening angle, deg",
        flex.angle.to_degrees(),
        rig.angle.to_degrees(),
        1.0,
        2,
    );
    row("gap at full opening, mm", flex.gap, rig.gap, 1e3, 3);
    row(
        "min gap after full opening (30 ms), mm",
        flex.min_gap_after,
        rig.min_gap_after,
        1e3,
        3,
    );
    row(
        "min angle after full opening, deg",
        flex.min_angle_after.to_degrees(),
        rig.min_angle_after.to_degrees(),
        1.0,
        2,
    );
    row(
        "angle at the end (30 ms after the pull), deg",
        flex.final_angle.to_degrees(),
        rig.final_angle.to_degrees(),
        1.0,
        2,
    );
    row(
        "shortest main spring - its free length, mm",
        flex.spring_min - flex.spring_free,
        rig.spring_min - rig.spring_free,
        1e3,
        3,
    );
    row(
        "main-spring tension at the end, N",
        flex.spring_final_tension,
        rig.spring_final_tension,
        1.0,
        2,
    );
    row(
        "unlatching force (quasi-static), N",
        flex.f_unlatch,
        rig.f_unlatch,
        1.0,
        3,
    );
    row(
        "peak trip-bar force on the latch (impact), N",
        flex.f_unlatch_peak,
        rig.f_unlatch_peak,
        1.0,
        3,
    );
    row(
        "latch travel to release, mm",
        flex.latch_travel,
        rig.latch_travel,
        1e3,
        3,
    );
    row(
        "bimetal-contact travel to release, mm",
        flex.bimetal_travel,
        rig.bimetal_travel,
        1e3,
        3,
    );
    row(
        "wall time per simulated ms (release..open), s",
        flex.wall_per_ms,
        rig.wall_per_ms,
        1.0,
        4,
    );
    row("steps", flex.steps as f64, rig.steps as f64, 1.0, 0);
    row(
        "rejected steps",
        flex.rejected as f64,
        rig.rejected as f64,
        1.0,
        0,
    );
    println!(
        "{:<44} {:>12.2e} {:>12.2e}",
        "scaled constraint residual", flex.residual, rig.residual
    );
    println!("trip-bar breakaway force at the bimetal contact point: {f_break:.4} N");
    for (name, r) in [("flexible", &flex), ("rigid", &rig)] {
        assert!(
            r.settle_residual <= 1e-10,
            "{name}: settle {}",
            r.settle_residual
        );
        assert!((r.f_k - 19.0).abs() <= 0.5, "{name}: F_K {}", r.f_k);
        assert!(r.f_latch > 0.0, "{name}: the latch face carries the cradle");
        assert!(
            r.drift < 1e-6,
            "{name}: arm moved {} rad before the trip",
            r.drift
        );
        assert!(
            r.t_release > T_TRIP && r.t_release - T_TRIP < 5e-3,
            "{name}: release {}",
            r.t_release
        );
        assert!(
            (1e-3..=3e-3).contains(&r.sep),
            "{name}: separation {}",
            r.sep
        );
        assert!(
            (3e-3..=8e-3).contains(&r.open),
            "{name}: full opening {}",
            r.open
        );
        assert!(
            (2.0..=5.0).contains(&r.v_tip),
            "{name}: tip speed {}",
            r.v_tip
        );
        let deg = r.angle.to_degrees();
        assert!((30.0..=60.0).contains(&deg), "{name}: opening angle {deg}");
        assert!((8e-3..=20e-3).contains(&r.gap), "{name}: gap {}", r.gap);
        // the arm rebounds from the open stop but never comes back near the fixed contact
        assert!(
            !r.reclosed && r.min_gap_after > 2e-3,
            "{name}: re-closing, min gap {}",
            r.min_gap_after
        );
        // the main spring, an extension spring, never gets shorter than its free length (below it the
        // engine's linear law would describe a spring that cannot exist), and in the open position it
        // still pulls: it holds the arm on its open stop, where the arm ends after its rebound (until
        // session 14 the spring came down 2.1 mm below its free length at the open stop, pushed the
        // arm back and left it swinging between about 34 and 40 deg)
        assert!(
            r.spring_min > r.spring_free,
            "{name}: the main spring got {} mm shorter than its free length",
            (r.spring_free - r.spring_min) * 1e3
        );
        assert!(
            r.spring_final_tension > 1.0,
            "{name}: main-spring tension in the open position {} N",
            r.spring_final_tension
        );
        assert!(
            (r.final_angle - r.angle).abs() < 0.2f64.to_radians(),
            "{name}: the arm ends at {} deg, not on its open stop ({} deg)",
            r.final_angle.to_degrees(),
            r.angle.to_degrees()
        );
        assert!(
            (1.0..=5.0).contains(&r.f_unlatch),
            "{name}: unlatching force {}",
            r.f_unlatch
        );
        assert!(
            (0.5e-3..=2e-3).contains(&r.latch_travel),
            "{name}: latch travel {}",
            r.latch_travel
        );
        assert!(r.residual < 1e-8, "{name}: residual {}", r.residual);
        // the latch's lift stop catches it at 12 deg (without it the blow through the trip bar flung
        // the latch on: 19 deg here, 160 deg in the breaker at 1.2 Ii)
        assert!(
            r.latch_max.to_degrees() < 13.0,
            "{name}: latch lift {} deg",
            r.latch_max.to_degrees()
        );
    }
    assert!(f_break > 0.1 && f_break < 5.0, "breakaway {f_break}");
    // paper Table 1: flexibility lowers the opening speed; it must come out of the physics. Compared
    // is the mean tip speed over the opening (separation to open stop); the peaks of |v_K| and of the
    // arm frame's speed of the flexible arm carry its elastic vibration and the velocity jumps of the
    // repeated pick-up impacts at the arm stop, and are only reported (they exceed the rigid ones)
    assert!(
        flex.v_mean <= rig.v_mean,
        "flexible mean {} faster than rigid {}",
        flex.v_mean,
        rig.v_mean
    );
}

/// After the trip the returning latch comes to rest on the side of the cradle tip: the pull of the
/// armature ends 5 ms after it began, armature, trip bar and latch return, and the cradle stands on its
/// trip stop with T 2.1 mm inside the latch face's circle. The latch stops with its flank
/// (`latch_flank`) on T, short of its rest stop, and the face contact, which T entered from its end
/// deeper than the edge, stays blocked (carries nothing). Without the flank the latch passed through T
/// onto its rest stop; without the face's memory of T behind it the face read the 2.1 mm as a Hertz
/// force of about 1e6 N.
///
/// At tolerances a hundred times tighter than the file's: the latch hops on the flank (steel on
/// steel, restitution 0.3) from about 15 ms on, and how fast the hops die out is not resolved at the
/// file's tolerances. Measured in session 33 (flank force sampled every 50 us, flexible): at 1e-2 of
/// them the latch is at rest on the flank from 26.5 ms on, with or without the integrator's restarts
/// after smooth events (and at 1e-3 with them); at the file's tolerances it still hopped at 31 to 45
/// ms, depending on those restarts and on the output points, so a check at 31 ms there tested the
/// chance of the hops.
#[test]
fn after_the_trip_the_latch_rests_with_its_flank_on_the_cradle_tip() {
    for opts in [BuildOptions::default(), rigid()] {
        let model = model();
        let mut sys = model.build_with(&opts).unwrap();
        settle(&mut sys);
        add_trip_pull(&mut sys, Some(6e-3));
        let c_face = sys.contact_index("latch_face").unwrap();
        let c_flank = sys.contact_index("latch_flank").unwrap();
        let latch_dof = sys.body_dof(sys.body_index("latch").unwrap());
        let mut set = model.settings.clone();
        set.rtol *= 1e-2;
        set.atol_q *= 1e-2;
        set.atol_v *= 1e-2;
        let mut integ = Integrator::new(&mut sys, set).unwrap();
        let latch0 = integ.state().q[latch_dof + 2];
        while let Stop::Event { .. } = integ.advance_to(&mut sys, T_END).unwrap() {}
        let st = integ.state();
        let lift = (st.q[latch_dof + 2] - latch0).to_degrees();
        let flank = sys.contact_force(c_flank, &st.q, &st.v, &st.topology);
        let depth = -sys.contacts[c_face]
            .state(&sys.markers, &st.q, &st.v)
            .gap
            .value;
        println!(
            "{}: latch {lift:.2} deg off its rest at {:.0} ms, flank force {flank:.3} N, T {:.3} mm \
             inside the face's circle, face blocked {}, {} steps, {} events",
            if opts.all_rigid { "rigid" } else { "flexible" },
            T_END * 1e3,
            depth * 1e3,
            st.topology.is_blocked(c_face),
            st.stats.steps,
            st.stats.events
        );
        // the latch needs 4.6 deg of lift to release; on the flank it stays short of its rest stop
        assert!(lift > 3.0 && lift < 6.0, "latch lift {lift} deg");
        assert!(flank > 0.05 && flank < 1.0, "flank force {flank} N");
        assert!(depth > 2e-3, "T {depth} m inside the face's circle");
        assert!(st.topology.is_blocked(c_face));
        assert_eq!(sys.contact_force(c_face, &st.q, &st.v, &st.topology), 0.0);
    }
}
