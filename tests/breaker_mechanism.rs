//! The first rigid MCCB trip mechanism (`tests/models/mechanism_v1.toml`, issue 5, DESIGN 5.1), rigid bodies:
//! static closed state (contact force 19 N, nothing moves before the trip), latch release by the trip
//! switch at 1 ms, then contact separation, full opening at the open stop, contact tip speed, opening
//! angle and contact gap inside the DESIGN 5.1 ranges.

use flextrip::mbd::EventSource;
use flextrip::mbd::model_file::ModelFile;
use flextrip::mbd::{Integrator, Stop};

const T_END: f64 = 10e-3;
const DT: f64 = 2e-6;

#[test]
fn mccb_trip_mechanism_opens_inside_the_design_ranges() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/models/mechanism_v1.toml"
    );
    let model = ModelFile::load(path).unwrap();
    let mut sys = model.build().unwrap();
    let arm = sys.body_index("arm").unwrap();
    let th = sys.body_dof(arm) + 2;
    let k_mark = sys.marker_index("arm/K").unwrap();
    let r_mark = sys.marker_index("ground/R").unwrap();
    let ck = sys
        .contacts
        .iter()
        .position(|c| c.name == "contact_K")
        .unwrap();
    let cl = sys
        .contacts
        .iter()
        .position(|c| c.name == "latch_face")
        .unwrap();
    let trip = sys.switches.iter().position(|s| s.name == "trip").unwrap();
    let open_stop = sys.constraint_index("open_stop").unwrap();
    let hold = sys.constraint_index("latch_hold").unwrap();
    let mut integ = Integrator::new(&mut sys, model.settings.clone()).unwrap();

    // closed state: static contact force from the Hertz indentation at K
    let force = |sys: &flextrip::mbd::System, st: &flextrip::mbd::State, c: usize| {
        let ct = &sys.contacts[c];
        let delta = -ct.state(&sys.markers, &st.q, &st.v).gap.value;
        if delta > 0.0 {
            ct.stiffness * delta.powf(ct.exponent)
        } else {
            0.0
        }
    };
    let st0 = integ.state().clone();
    let fk0 = force(&sys, &st0, ck);
    let fl0 = force(&sys, &st0, cl);
    let th0 = st0.q[th];
    let r_k = (sys.markers[k_mark].eval(&st0.q, &st0.v).r
        - sys.markers[r_mark].eval(&st0.q, &st0.v).r)
        .norm();

    let (mut t_trip, mut t_release, mut t_sep, mut t_open) = (None, None, None, None);
    let (mut angle_open, mut gap_open) = (f64::NAN, f64::NAN);
    let mut max_drift: f64 = 0.0;
    let mut v_tip: f64 = 0.0;
    let mut hold_active_after_trip = true;
    let n = (T_END / DT).round() as usize;
    for k in 1..=n {
        let target = k as f64 * DT;
        loop {
            let stop = integ.advance_to(&mut sys, target).unwrap();
            let st = integ.state();
            if t_open.is_none() {
                let ms = sys.markers[k_mark].eval(&st.q, &st.v);
                v_tip = v_tip.max(ms.rdot.norm());
            }
            if t_release.is_none() {
                max_drift = max_drift.max((st.q[th] - th0).abs());
            }
            match stop {
                Stop::Event { t, index } => match sys.event_sources()[index] {
                    EventSource::Switch(w) if w == trip => {
                        t_trip = Some(t);
                        hold_active_after_trip = st.topology.active[hold];
                    }
                    EventSource::ContactGap(c) | EventSource::FaceEnd(c)
                        if c == cl && t_release.is_none() && t_trip.is_some() =>
                    {
                        t_release = Some(t)
                    }
                    EventSource::ContactGap(c)
                        if c == ck && t_sep.is_none() && t_release.is_some() =>
                    {
                        t_sep = Some(t)
                    }
                    EventSource::Stop(s)
                        if sys.stops[s].constraint == open_stop && t_open.is_none() =>
                    {
                        t_open = Some(t);
                        angle_open = st.q[th] - th0;
                        gap_open = sys.contacts[ck].state(&sys.markers, &st.q, &st.v).gap.value;
                    }
                    _ => {}
                },
                Stop::Reached { .. } => break,
            }
        }
    }
    let st = integ.state();
    let residual = st.stats.max_constraint_residual;
    let (t_trip, t_release) = (t_trip.unwrap(), t_release.unwrap());
    let (t_sep, t_open) = (t_sep.unwrap(), t_open.unwrap());
    println!(
        "closed: F_K = {fk0:.3} N, latch face force = {fl0:.3} N, arm drift before release = {max_drift:.3e} rad\n\
         trip switch at {:.6} ms, latch release at {:.6} ms\n\
         contact separation {:.4} ms after release, full opening {:.4} ms after release\n\
         peak tip speed {v_tip:.3} m/s (K at {:.1} mm from R), opening angle {:.2} deg, gap {:.3} mm\n\
         scaled constraint residual {residual:.2e}, steps {}, rejected {}",
        t_trip * 1e3,
        t_release * 1e3,
        (t_sep - t_release) * 1e3,
        (t_open - t_release) * 1e3,
        r_k * 1e3,
        angle_open.to_degrees(),
        gap_open * 1e3,
        st.stats.steps,
        st.stats.rejected_steps,
    );
    assert!((fk0 - 19.0).abs() < 0.15 * 19.0, "F_K {fk0}");
    assert!(fl0 > 0.0, "latch face carries the cradle");
    assert!(
        max_drift < 1e-6,
        "arm moved {max_drift} rad before the release"
    );
    assert!((t_trip - 1e-3).abs() < 1e-7, "trip switch at {t_trip}");
    assert!(!hold_active_after_trip, "the trip switch frees the latch");
    assert!(t_release > t_trip && t_release - t_trip < 0.5e-3);
    let sep = t_sep - t_release;
    let open = t_open - t_release;
    assert!((1e-3..=3e-3).contains(&sep), "separation {sep}");
    assert!((3e-3..=8e-3).contains(&open), "full opening {open}");
    assert!((2.0..=5.0).contains(&v_tip), "tip speed {v_tip}");
    let deg = angle_open.to_degrees();
    assert!((30.0..=60.0).contains(&deg), "opening angle {deg}");
    assert!((8e-3..=20e-3).contains(&gap_open), "gap {gap_open}");
    assert!(residual < 1e-10, "residual {residual}");
}
