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
