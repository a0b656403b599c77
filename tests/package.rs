//! Packaging is deterministic and lays out the archive the FMI standard expects.

use flextrip::fmi2::package::{PackageInput, write_fmu};
use std::path::PathBuf;

#[test]
fn two_builds_give_identical_archives_with_the_standard_layout() {
    let dir = std::env::temp_dir().join(format!("flextrip-package-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("res")).unwrap();
    std::fs::write(dir.join("lib.so"), b"not really a library").unwrap();
    std::fs::write(dir.join("res/model.toml"), b"# model").unwrap();
    std::fs::write(dir.join("res/.hidden"), b"x").unwrap();
    let input = PackageInput {
        library: dir.join("lib.so"),
        resources: dir.join("res"),
        documentation: PathBuf::from("/nonexistent"),
        plots: None,
    };
    write_fmu(&input, &dir.join("a.fmu")).unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1100));
    write_fmu(&input, &dir.join("b.fmu")).unwrap();
    let a = std::fs::read(dir.join("a.fmu")).unwrap();
    assert_eq!(a, std::fs::read(dir.join("b.fmu")).unwrap());
    let text = String::from_utf8_lossy(&a);
    for name in [
        "binaries/linux64/FlexTrip.so",
        "modelDescription.xml",
        "documentation/index.html",
        "resources/model.toml",
    ] {
        assert!(text.contains(name), "{name} missing");
    }
    assert!(!text.contains(".hidden"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn plots_go_into_the_documentation_and_bad_names_are_refused() {
    let dir = std::env::temp_dir().join(format!("flextrip-plots-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("plots")).unwrap();
    std::fs::write(dir.join("lib.so"), b"lib").unwrap();
    std::fs::write(dir.join("plots/angle.png"), b"png bytes").unwrap();
    std::fs::write(
        dir.join("plots/plots.json"),
        r#"[{"file": "angle.png", "caption": "Contact angle <deg>"}]"#,
    )
    .unwrap();
    let mut input = PackageInput {
        library: dir.join("lib.so"),
        resources: PathBuf::from("/nonexistent"),
        documentation: PathBuf::from("/nonexistent"),
        plots: Some(dir.join("plots")),
    };
    write_fmu(&input, &dir.join("a.fmu")).unwrap();
    let a = std::fs::read(dir.join("a.fmu")).unwrap();
    let text = String::from_utf8_lossy(&a);
    assert!(text.contains("documentation/angle.png"));
    std::fs::write(
        dir.join("plots/plots.json"),
        r#"[{"file": "../secret", "caption": "x"}]"#,
    )
    .unwrap();
    let err = write_fmu(&input, &dir.join("b.fmu")).unwrap_err();
    assert!(err.contains("plain file name"), "{err}");
    input.plots = Some(dir.join("missing"));
    assert!(write_fmu(&input, &dir.join("c.fmu")).is_err());
    std::fs::remove_dir_all(&dir).unwrap();
}
