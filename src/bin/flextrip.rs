//! The `flextrip` command-line tool.
fn main() {}
