//! The `flextrip` command-line tool.
//!
//! `flextrip simulate MODEL.toml --t-end T --out FILE.csv` integrates a multibody model file.

use std::process::ExitCode;

const USAGE: &str = "usage: flextrip simulate MODEL.toml --t-end SECONDS --out FILE.csv";

fn simulate(args: &[String]) -> Result<(), String> {
    let mut model = None;
    let mut t_end = None;
    let mut out = None;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--t-end" => {
                let v = it.next().ok_or("--t-end needs a value")?;
                t_end = Some(
                    v.parse::<f64>()
                        .map_err(|_| format!("--t-end: `{v}` is not a number"))?,
                );
            }
            "--out" => out = Some(it.next().ok_or("--out needs a file name")?.clone()),
            s if s.starts_with("--") => return Err(format!("unknown option `{s}`")),
            s if model.is_none() => model = Some(s.to_string()),
            s => return Err(format!("unexpected argument `{s}`")),
        }
    }
    let model = model.ok_or("missing MODEL")?;
    let t_end = t_end.ok_or("missing --t-end")?;
    let out = out.ok_or("missing --out")?;
    flextrip::mbd::run_model_file(&model, t_end, &out)
        .map(|_| ())
        .map_err(|e| e.to_string())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("simulate") => simulate(&args[1..]),
        _ => Err("unknown or missing command".to_string()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("flextrip: {e}\n{USAGE}");
            ExitCode::from(2)
        }
    }
}
