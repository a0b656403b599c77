//! The engine API of the breaker coupling (issue 5, E3-E5) on `tests/models/bimetal_cantilever.toml`:
//! a uniform thermal curvature kappa bends the clamped bimetal to the static tip deflection
//! kappa L^2 / 2; a body-frame point load between FE nodes gives the Euler-Bernoulli deflection
//! P a^2 (3 L - a) / (6 E I) at the tip; the rigid build of a flexible entry has the same mass, centre
//! of mass and polar moment and its markers at the same material points; named springs take a new
//! preload.

mod common;

use flextrip::math::Vec2;
use flextrip::mbd::model_file::BuildOptions;
use flextrip::mbd::{ForceCallback, ForceElement, MbsProblem, System, static_equilibrium};

const L: f64 = 0.04;
const EI: f64 = 1.7e11 * 2.8125e-12;

/// A constant generalized force.
#[derive(Clone)]
struct Constant(Vec<f64>);

impl ForceCallback for Constant {
    fn add_forces(&mut self, _t: f64, _q: &[f64], _v: &[f64], f: &mut [f64]) {
        for (o, x) in f.iter_mut().zip(&self.0) {
            *o += x;
        }
    }
}

/// Static tip deflection (m, world y) of the bimetal under the constant generalized force `load`.
fn static_tip(mut sys: System, load: Vec<f64>) -> f64 {
    sys.add_callback(Box::new(Constant(load)));
    let topo = sys.initial_topology();
    let (mut q, v) = sys.initial_state();
    let rep = static_equilibrium(&mut sys, 0.0, &mut q, &topo, 1e-12, 50).unwrap();
    assert!(rep.iterations < 10, "{rep:?}");
    let tip = sys.marker_index("bimetal/tip").unwrap();
    sys.markers[tip].eval(&q, &v).r.y
}

#[test]
fn thermal_curvature_bends_the_clamped_bimetal_to_kappa_l2_over_2() {
    let model = common::model("bimetal_cantilever");
    let sys = model.build().unwrap();
    let b = sys.body_index("bimetal").unwrap();
    let kappa = 0.5; // 1/m
    let (q, _) = sys.initial_state();
    let mut f = vec![0.0; q.len()];
    sys.thermal_curvature_force(b, kappa, &q, &mut f).unwrap();
    // self-equilibrated: no resultant on the frame
    let d = sys.body_dof(b);
    assert!(
        f[d].abs() + f[d + 1].abs() + f[d + 2].abs() < 1e-12,
        "{f:?}"
    );
    let tip = static_tip(sys, f);
    let exact = kappa * L * L / 2.0;
    println!("tip {tip:.6e} m, kappa L^2/2 = {exact:.6e} m");
    // linear in the modes; the floating frame (the modes move the root, the fixed joint turns the
    // frame back) leaves a second-order difference of relative size ~(kappa L)^2 / 24 = 1.7e-5
    let second_order = (kappa * L).powi(2) / 12.0;
    assert!(
        (tip - exact).abs() < second_order * exact,
        "tip {tip} vs {exact}"
    );
    let tip_small = {
        let sys = model.build().unwrap();
        let mut f = vec![0.0; q.len()];
        sys.thermal_curvature_force(b, 1e-3, &q, &mut f).unwrap();
        static_tip(sys, f)
    };
    let exact_small = 1e-3 * L * L / 2.0;
    assert!(
        (tip_small - exact_small).abs() < 1e-8 * exact_small,
        "{tip_small} vs {exact_small}"
    );
}

#[test]
fn point_load_between_nodes_gives_the_beam_deflection_at_the_tip() {
    let model = common::model("bimetal_cantilever");
    let sys = model.build().unwrap();
    let b = sys.body_index("bimetal").unwrap();
    let (p, a) = (0.1, 0.027); // N, m (between FE nodes 5 and 6)
    let (q, _) = sys.initial_state();
    let mut f = vec![0.0; q.len()];
    let mut scratch = Vec::new();
    sys.add_body_point_load(
        b,
        Vec2::new(a, 0.0),
        Vec2::new(0.0, p),
        &q,
        &mut f,
        &mut scratch,
    )
    .unwrap();
    let tip = static_tip(sys, f);
    let exact = p * a * a * (3.0 * L - a) / (6.0 * EI);
    println!("tip {tip:.6e} m, P a^2 (3L - a) / (6 EI) = {exact:.6e} m");
    // 4 fixed-interface modes + the tip constraint modes: the interior load is represented to ~1e-3
    assert!((tip - exact).abs() < 5e-3 * exact, "tip {tip} vs {exact}");
}

#[test]
fn rigid_build_keeps_mass_properties_and_material_points() {
    let model = common::model("bimetal_cantilever");
    let flex = model.build().unwrap();
    let rigid = model
        .build_with(&BuildOptions {
            all_rigid: true,
            ..Default::default()
        })
        .unwrap();
    let kept = model
        .build_with(&BuildOptions {
            all_rigid: true,
            except: vec!["bimetal".into()],
            modes: Some(2),
        })
        .unwrap();
    let bf = flex.body_index("bimetal").unwrap();
    let br = rigid.body_index("bimetal").unwrap();
    assert!(flex.flex_part(bf).is_some() && rigid.flex_part(br).is_none());
    // 3 constraint modes of the tip node + the fixed-interface modes (4 in the file, 2 overridden)
    assert_eq!(flex.flex_part(bf).unwrap().reduced.mode_count(), 3 + 4);
    assert_eq!(kept.flex_part(bf).unwrap().reduced.mode_count(), 3 + 2);
    let inv = &flex.flex_part(bf).unwrap().reduced.invariants;
    let (m, c) = (rigid.bodies[br].mass, rigid.frame_offset(br));
    let j = rigid.bodies[br].inertia + m * c.norm_squared();
    println!(
        "mass {m:.6e} kg, c = {c:?} m, J_origin {j:.6e} vs {:.6e} kg m^2",
        inv.polar_moment
    );
    assert!((m - inv.mass).abs() < 1e-15);
    assert!((c * m - inv.first_moment).norm() < 1e-15);
    assert!((j - inv.polar_moment).abs() < 1e-12 * j);
    assert!((m - 8200.0 * 1.5e-5 * L).abs() < 1e-12);
    assert!((c - Vec2::new(L / 2.0, 0.0)).norm() < 1e-12);
    // the same material points in the world at the initial state, and the same frame
    let (qf, vf) = flex.initial_state();
    let (qr, vr) = rigid.initial_state();
    for name in ["bimetal/root", "bimetal/mid", "bimetal/tip", "lever/O"] {
        let pf = flex.markers[flex.marker_index(name).unwrap()]
            .eval(&qf, &vf)
            .r;
        let pr = rigid.markers[rigid.marker_index(name).unwrap()]
            .eval(&qr, &vr)
            .r;
        assert!((pf - pr).norm() < 1e-15, "{name}: {pf:?} vs {pr:?}");
    }
    let (of, af) = flex.body_frame(bf, &qf);
    let (or, ar) = rigid.body_frame(br, &qr);
    assert!((of - or).norm() < 1e-15 && (af - ar).abs() < 1e-15);
    // a point load on the rigid build: the resultant and its moment about the centre of mass
    let mut f = vec![0.0; qr.len()];
    let mut scratch = Vec::new();
    rigid
        .add_body_point_load(
            br,
            Vec2::new(L, 0.0),
            Vec2::new(0.0, 1.0),
            &qr,
            &mut f,
            &mut scratch,
        )
        .unwrap();
    let d = rigid.body_dof(br);
    assert_eq!((f[d], f[d + 1]), (0.0, 1.0));
    assert!((f[d + 2] - L / 2.0).abs() < 1e-15);
}

#[test]
fn named_spring_takes_a_new_preload_and_events_have_names() {
    let model = common::model("bimetal_cantilever");
    let mut sys = model.build().unwrap();
    let k = sys.force_index("lever_spring").unwrap();
    assert_eq!(sys.force_name(k), Some("lever_spring"));
    assert!(sys.force_index("nothing").is_none());
    sys.set_force_preload(k, 2.5e-3).unwrap();
    match &sys.forces[k] {
        ForceElement::RotationalSpring { preload, .. } => assert_eq!(*preload, 2.5e-3),
        other => panic!("{other:?}"),
    }
    assert!(sys.set_force_preload(k, f64::NAN).is_err());
    // duplicate force names are rejected with the field
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/models/bimetal_cantilever.toml"
    ))
    .unwrap();
    let dup = format!(
        "{text}\n[[forces]]\nname = \"lever_spring\"\ntype = \"torque\"\nbody = \"lever\"\nprofile = {{ type = \"constant\", value = 0.0 }}\n"
    );
    let e = flextrip::mbd::model_file::ModelFile::parse(&dup)
        .unwrap()
        .build()
        .err()
        .unwrap();
    assert!(e.to_string().contains("forces[1].name"), "{e}");
}
