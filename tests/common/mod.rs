//! Shared helpers of the multibody tests: model-file loading.
#![allow(dead_code)]

use flextrip::mbd::model_file::ModelFile;

/// Load `tests/models/NAME.toml`.
pub fn model(name: &str) -> ModelFile {
    let path = format!("{}/tests/models/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    ModelFile::load(&path).unwrap_or_else(|e| panic!("{e}"))
}
