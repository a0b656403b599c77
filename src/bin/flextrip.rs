//! The `flextrip` command-line tool.
//!
//! ```text
//! flextrip package [--lib PATH] [--out PATH] [--plots DIR]
//!                                              build fmu/FlexTrip.fmu from the release library (with
//!                                              the figures listed in DIR/plots.json in documentation/)
//! flextrip describe [--xml]                    print the variable table (or modelDescription.xml)
//! flextrip modes MODEL                         Craig-Bampton frequencies of each flexible body beside
//!                                              the full-FE ones
//! flextrip simulate MODEL --t-end T --out CSV  run a multibody model file standalone
//! flextrip settle MODEL [--out FILE]           write the static equilibrium of the initial state
//!                                              back into the model file (or into FILE)
//! ```

use flextrip::breaker::variables::{VARIABLES, Value};
use flextrip::fmi2::description::model_description_xml;
use flextrip::fmi2::package::{PackageInput, write_fmu};
use std::path::PathBuf;
use std::process::ExitCode;

const USAGE: &str = "usage:
  flextrip package [--lib target/release/libflextrip.so] [--out fmu/FlexTrip.fmu] [--plots DIR]
  flextrip describe [--xml]
  flextrip modes MODEL
  flextrip simulate MODEL.toml --t-end SECONDS --out FILE.csv
  flextrip settle MODEL.toml [--out FILE.toml]";

fn option(args: &[String], name: &str, default: &str) -> Result<PathBuf, String> {
    match args.iter().position(|a| a == name) {
        None => Ok(PathBuf::from(default)),
        Some(k) => args
            .get(k + 1)
            .map(PathBuf::from)
            .ok_or_else(|| format!("{name} needs a value")),
    }
}

fn package(args: &[String]) -> Result<(), String> {
    for a in args.iter().filter(|a| a.starts_with("--")) {
        if a != "--lib" && a != "--out" && a != "--plots" {
            return Err(format!("unknown option {a}"));
        }
    }
    let input = PackageInput {
        library: option(args, "--lib", "target/release/libflextrip.so")?,
        resources: PathBuf::from("fmu/resources"),
        documentation: PathBuf::from("fmu/documentation"),
        plots: match args.iter().position(|a| a == "--plots") {
            None => None,
            Some(_) => Some(option(args, "--plots", "")?),
        },
    };
    let out = option(args, "--out", "fmu/FlexTrip.fmu")?;
    write_fmu(&input, &out)?;
    println!("wrote {}", out.display());
    Ok(())
}

fn describe(args: &[String]) -> Result<(), String> {
    match args {
        [] => {
            println!(
                "{:<40} {:>5} {:<8} {:<20} {:<6} {:>12}  meaning",
                "name", "vr", "type", "causality", "unit", "start"
            );
            for v in VARIABLES {
                let start = match v.start() {
                    Some(Value::Real(x)) => format!("{x:e}"),
                    Some(other) => format!("{other:?}"),
                    None => String::new(),
                };
                println!(
                    "{:<40} {:>5} {:<8} {:<20} {:<6} {:>12}  {}",
                    v.name,
                    v.vr,
                    format!("{:?}", v.ty),
                    format!("{:?}/{:?}", v.causality, v.variability),
                    v.unit.unwrap_or("-"),
                    start,
                    v.description
                );
            }
            Ok(())
        }
        [x] if x == "--xml" => {
            print!("{}", model_description_xml());
            Ok(())
        }
        _ => Err(format!("describe: unexpected arguments {args:?}")),
    }
}

fn modes(args: &[String]) -> Result<(), String> {
    match args {
        [model] => {
            let report = flextrip::flex::modes_report(std::path::Path::new(model))
                .map_err(|e| format!("modes: {e}"))?;
            print!("{report}");
            Ok(())
        }
        _ => Err(format!("modes: expected one model file\n{USAGE}")),
    }
}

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

fn settle(args: &[String]) -> Result<(), String> {
    let (model, out) = match args {
        [m] => (m.clone(), m.clone()),
        [m, o, f] if o == "--out" => (m.clone(), f.clone()),
        _ => return Err(format!("expected MODEL [--out FILE]\n{USAGE}")),
    };
    let text = std::fs::read_to_string(&model).map_err(|e| format!("{model}: {e}"))?;
    let base = std::path::Path::new(&model).parent().map(PathBuf::from);
    let (new, report) = flextrip::mbd::settle_text(&text, base).map_err(|e| e.to_string())?;
    std::fs::write(&out, new).map_err(|e| format!("{out}: {e}"))?;
    println!(
        "settled in {} Newton iterations: force residual {:.3e} N (N m), constraint residual {:.3e}; wrote {out}",
        report.iterations, report.residual, report.constraint_residual
    );
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("package") => package(&args[1..]),
        Some("describe") => describe(&args[1..]),
        Some("modes") => modes(&args[1..]),
        Some("simulate") => simulate(&args[1..]).map_err(|e| format!("simulate: {e}")),
        Some("settle") => settle(&args[1..]).map_err(|e| format!("settle: {e}")),
        Some("-h" | "--help") => {
            println!("{USAGE}");
            Ok(())
        }
        _ => {
            eprintln!("flextrip: unknown or missing command\n{USAGE}");
            return ExitCode::from(2);
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("flextrip: {e}");
            ExitCode::FAILURE
        }
    }
}
