//! The committed `modelDescription/modelDescription.xml` must be what the variable table generates.
//! Regenerate with `cargo run --bin flextrip -- describe --xml > modelDescription/modelDescription.xml`.

#[test]
fn committed_model_description_is_fresh() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/modelDescription/modelDescription.xml"
    );
    let committed =
        std::fs::read_to_string(path).expect("modelDescription/modelDescription.xml exists");
    let generated = flextrip::fmi2::description::model_description_xml();
    assert!(
        committed == generated,
        "modelDescription.xml is stale: regenerate it with \
         `cargo run --bin flextrip -- describe --xml > modelDescription/modelDescription.xml`"
    );
}

#[test]
fn guid_is_a_fingerprint_of_the_description() {
    let g = flextrip::fmi2::description::guid();
    assert_eq!(g.len(), 38);
    assert!(
        flextrip::fmi2::description::model_description_xml().contains(&format!("guid=\"{g}\""))
    );
}
