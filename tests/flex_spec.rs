//! The `[[flex_bodies]]` model-file tables, the modes report and the `flextrip modes` command
//! (issue 3, deliverable 6).

mod common;

use common::*;
use flextrip::flex::{
    CraigBampton, FlexBodySpec, FlexError, ModeSelection, Superelement, dofs_of_nodes,
    modes_report, parse_flex_bodies, read_flex_bodies,
};
use std::path::{Path, PathBuf};
use std::process::Command;

fn data() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/flex_model.toml")
}

#[test]
fn model_file_bodies_are_read_and_other_tables_ignored() {
    let specs = read_flex_bodies(&data()).unwrap();
    assert_eq!(specs.len(), 2);
    assert_eq!(specs[0].name, "cantilever");
    assert_eq!(
        specs[1].mode_selection().unwrap(),
        ModeSelection::CutoffHz(20000.0)
    );
    let arm = specs[0].build(Path::new(".")).unwrap();
    assert_eq!(arm.mode_count(), 3 + 4);
    assert!(rel(arm.omegas[0], bending_omega(CLAMPED_FREE[0])) < 1e-5);
    assert_eq!(arm.damping_ratios, vec![0.02; 7]);
    let link = specs[1].build(Path::new(".")).unwrap();
    assert_eq!(link.geometric.as_ref().unwrap().node_forces.len(), 1);
    // TOML round trip of the spec type.
    let text = toml::to_string(&Wrapper {
        flex_bodies: specs.clone(),
    })
    .unwrap();
    assert_eq!(parse_flex_bodies(&text, "round trip").unwrap(), specs);
}

#[derive(serde::Serialize)]
struct Wrapper {
    flex_bodies: Vec<FlexBodySpec>,
}

#[test]
fn cutoff_keeps_exactly_the_fixed_interface_modes_below_it() {
    let specs = read_flex_bodies(&data()).unwrap();
    let mut spec = specs[0].clone();
    let fe = spec.beam_model().unwrap();
    let cb = CraigBampton::reduce(
        &fe.stiffness(),
        &fe.mass(),
        &dofs_of_nodes(&[0]),
        &dofs_of_nodes(&[20]),
        ModeSelection::Count(10),
    )
    .unwrap();
    let hz: Vec<f64> = cb
        .fixed_interface_omegas
        .iter()
        .map(|w| w / (2.0 * std::f64::consts::PI))
        .collect();
    spec.modes = None;
    spec.cutoff_hz = Some(0.5 * (hz[4] + hz[5]));
    assert_eq!(spec.build(Path::new(".")).unwrap().mode_count(), 3 + 5);
}

#[test]
fn bad_specs_are_errors_naming_the_body() {
    let mut spec = read_flex_bodies(&data()).unwrap()[0].clone();
    spec.cutoff_hz = Some(100.0);
    assert!(
        matches!(spec.build(Path::new(".")), Err(FlexError::InvalidSpec { body, .. }) if body == "cantilever")
    );
    spec.cutoff_hz = None;
    spec.boundary_nodes = vec![5];
    assert!(matches!(
        spec.build(Path::new(".")),
        Err(FlexError::InvalidSpec { .. })
    ));
    spec.boundary_nodes = vec![];
    let mut free = spec.clone();
    free.clamped_nodes.clear();
    assert!(
        matches!(free.build(Path::new(".")), Err(FlexError::InvalidSpec { reason, .. }) if reason.contains("boundary"))
    );
    spec.sections[0].area = -1.0;
    assert!(
        matches!(spec.build(Path::new(".")), Err(FlexError::InvalidSpec { body, .. }) if body == "cantilever")
    );
    let mut se = spec.clone();
    se.superelement = Some(flextrip::flex::SuperelementSpec {
        mass: "m.mtx".into(),
        stiffness: "k.mtx".into(),
        skew_mass: None,
        nodes: vec![[0.0, 0.0]],
    });
    assert!(matches!(
        se.build(Path::new(".")),
        Err(FlexError::InvalidSpec { .. })
    ));
    let bad = parse_flex_bodies(
        "[[flex_bodies]]\nname = \"x\"\nmodes = \"four\"\n",
        "bad.toml",
    );
    assert!(
        matches!(bad, Err(FlexError::Parse { line: 3, .. })),
        "{bad:?}"
    );
}

#[test]
fn modes_report_lists_retained_beside_full_fe_frequencies() {
    let report = modes_report(&data()).unwrap();
    println!("{report}");
    assert!(report.contains("body 'cantilever' (clamped): 7 retained modes"));
    assert!(report.contains("body 'link' (floating, rigid-body modes removed)"));
    // First cantilever frequency, 3.5160 sqrt(EI / rho A L^4) / 2 pi = 8.3552 Hz, to 4 decimals.
    let f1 = bending_omega(CLAMPED_FREE[0]) / (2.0 * std::f64::consts::PI);
    assert!(report.contains(&format!("{f1:.4}")), "{f1}");
}

#[test]
fn superelement_body_in_a_model_file_is_reported() {
    let dir =
        PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("se_model_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (fe, cb) = free_free_cb(4);
    Superelement::from_craig_bampton(&cb, None, vec![fe.nodes[0], fe.nodes[20]])
        .write(&dir.join("m.mtx"), &dir.join("k.mtx"), None)
        .unwrap();
    let model = dir.join("model.toml");
    std::fs::write(
        &model,
        "[[flex_bodies]]\nname = \"ext\"\nclamped_nodes = [0]\n\
         superelement = { mass = \"m.mtx\", stiffness = \"k.mtx\", nodes = [[0.0, 0.0], [1.0, 0.0]] }\n",
    )
    .unwrap();
    let report = modes_report(&model).unwrap();
    assert!(
        report.contains("body 'ext' (clamped): 7 retained modes"),
        "{report}"
    );
    let f1 = bending_omega(CLAMPED_FREE[0]) / (2.0 * std::f64::consts::PI);
    assert!(report.contains(&format!("{f1:.4}")));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn cli_modes_command_prints_report_and_rejects_bad_usage() {
    let exe = env!("CARGO_BIN_EXE_flextrip");
    let ok = Command::new(exe).arg("modes").arg(data()).output().unwrap();
    assert!(ok.status.success());
    assert!(String::from_utf8_lossy(&ok.stdout).contains("body 'link'"));
    let usage = Command::new(exe).output().unwrap();
    assert_eq!(usage.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&usage.stderr).contains("flextrip modes MODEL"));
    let missing = Command::new(exe)
        .args(["modes", "/nonexistent/model.toml"])
        .output()
        .unwrap();
    assert_eq!(missing.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&missing.stderr).contains("/nonexistent/model.toml"));
}
