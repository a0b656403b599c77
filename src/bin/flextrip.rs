//! The `flextrip` command-line tool.
//!
//! `flextrip modes MODEL`: Craig-Bampton frequencies of each flexible body of a model file beside the
//! full-FE ones.

use std::path::Path;
use std::process::ExitCode;

const USAGE: &str = "usage: flextrip modes MODEL";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.as_slice() {
        [cmd, model] if cmd == "modes" => match flextrip::flex::modes_report(Path::new(model)) {
            Ok(report) => {
                print!("{report}");
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("flextrip modes: {e}");
                ExitCode::FAILURE
            }
        },
        _ => {
            eprintln!("{USAGE}");
            ExitCode::from(2)
        }
    }
}
