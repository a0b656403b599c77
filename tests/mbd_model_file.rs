//! Model files (issue 4): errors name the field and the reason (also in `[[flex_bodies]]`), and `flextrip simulate` runs a model
//! file standalone and writes the requested outputs as CSV.

mod common;

use flextrip::mbd::MbdError;
use flextrip::mbd::model_file::ModelFile;

fn field_of(text: &str) -> (String, String) {
    let model = ModelFile::parse(text).and_then(|m| m.build().map(|_| m));
    match model {
        Err(MbdError::Model { field, reason }) => (field, reason),
        Err(e) => panic!("unexpected error {e}"),
        Ok(_) => panic!("accepted an invalid model"),
    }
}

#[test]
fn model_errors_name_the_field_and_the_reason() {
    let base = "[[bodies]]\nname = \"a\"\nmass = 1.0\ninertia = 1.0\nposition = [0.0, 0.0]\n";
    let (f, r) = field_of(&format!(
        "{base}[[joints]]\nname = \"j\"\ntype = \"revolute\"\ni = \"ground/O\"\nj = \"a/P\"\n"
    ));
    assert_eq!(f, "joints[0].i");
    assert!(r.contains("unknown marker `ground/O`"), "{r}");
    let (f, r) = field_of(&base.replace("mass = 1.0", "mass = -1.0"));
    assert_eq!(f, "bodies[0].mass");
    assert!(r.contains("positive"), "{r}");
    let (f, r) = field_of(&format!("{base}colour = \"red\"\n"));
    assert!(f.starts_with("<file>"), "{f}");
    assert!(r.contains("colour"), "{r}");
    let (_, r) = field_of(&format!(
        "{base}[[joints]]\nname = \"j\"\ntype = \"hinge\"\ni = \"a/P\"\nj = \"a/P\"\n"
    ));
    assert!(r.contains("hinge"), "{r}");
    let flex = "[[flex_bodies]]\nname = \"f\"\nnodes = [[0.0, 0.0], [1.0, 0.0]]\nsubdivide = 4\n\
                sections = [{ E = 2e11, rho = 7850.0, A = 1e-4, I = 1e-9 }]\nboundary_nodes = [0, 1]\n";
    let (f, r) = field_of(&format!("{flex}markers = {{ A = 9 }}\n"));
    assert_eq!(f, "flex_bodies[0].markers.A");
    assert!(r.contains("out of range"), "{r}");
    let (f, r) = field_of(&format!("{flex}colour = \"red\"\n"));
    assert_eq!(f, "flex_bodies[0].colour");
    assert!(r.contains("unknown field"), "{r}");
    let (f, r) = field_of(&format!("{flex}{}", base.replace("\"a\"", "\"f\"")));
    assert_eq!(f, "flex_bodies[0].name");
    assert!(r.contains("duplicate"), "{r}");
    let ok = format!("{flex}markers = {{ A = 0, B = 4 }}\n");
    let sys = ModelFile::parse(&ok).unwrap().build().unwrap();
    assert_eq!(sys.body_dof(0), 0);
    assert_eq!(
        sys.q0.len(),
        3 + sys.flex_part(0).unwrap().reduced.mode_count()
    );
}

#[test]
fn flextrip_simulate_writes_the_outputs_as_csv() {
    let out = std::env::temp_dir().join(format!("flextrip_mbd_{}.csv", std::process::id()));
    let model = format!(
        "{}/tests/models/slider_crank.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_flextrip"))
        .args([
            "simulate",
            &model,
            "--t-end",
            "0.01",
            "--out",
            out.to_str().unwrap(),
        ])
        .status()
        .unwrap();
    assert!(status.success());
    let csv = std::fs::read_to_string(&out).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "t,slider.x,slider.x_dot,rod.theta,motor_torque"
    );
    let last: Vec<f64> = lines
        .last()
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    // closed form at t = 0.01 s (see tests/mbd_slider_crank.rs)
    let (r, l, th) = (0.15_f64, 0.30_f64, 1.5_f64);
    let x = r * th.cos() + (l * l - r * r * th.sin().powi(2)).sqrt();
    assert!((last[0] - 0.01).abs() < 1e-15 && (last[1] - x).abs() < 1e-10);
    std::fs::remove_file(&out).ok();
    let bad = std::process::Command::new(env!("CARGO_BIN_EXE_flextrip"))
        .args(["simulate", &model])
        .output()
        .unwrap();
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("missing --t-end"));
}
