//! Writes `FlexTrip.fmu`: the shared library, the model description, `resources/` and
//! `documentation/`. Entries are sorted and carry a fixed timestamp, so two builds of the same
//! sources give byte-identical archives.

use super::description::model_description_xml;
use super::documentation::index_html;
use std::io::Write;
use std::path::{Path, PathBuf};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

/// What goes into the archive.
#[derive(Clone, Debug)]
pub struct PackageInput {
    /// The built shared library (target/release/libflextrip.so).
    pub library: PathBuf,
    /// Directory whose files become `resources/` (fmu/resources).
    pub resources: PathBuf,
    /// Directory whose files are added to `documentation/` beside the generated index.html.
    pub documentation: PathBuf,
    /// Optional directory of figures with a `plots.json` list `[{"file": "x.png", "caption": "..."}]`:
    /// the figures go into `documentation/` and index.html shows them with their captions.
    pub plots: Option<PathBuf>,
}

#[derive(serde::Deserialize)]
struct Plot {
    file: String,
    caption: String,
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The figures of `dir` (per its plots.json) as archive entries and the HTML that shows them.
/// Archive entries: (name in the archive, bytes).
type Entries = Vec<(String, Vec<u8>)>;

fn plots(dir: &Path) -> Result<(Entries, String), String> {
    let list = dir.join("plots.json");
    let text = std::fs::read_to_string(&list).map_err(io(&list))?;
    let plots: Vec<Plot> =
        serde_json::from_str(&text).map_err(|e| format!("{}: {e}", list.display()))?;
    let mut entries = Vec::new();
    let mut html = String::from("<h2>Results</h2>\n");
    for p in &plots {
        let ok = !p.file.is_empty()
            && p.file
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || "._-".contains(c))
            && !p.file.starts_with('.');
        if !ok {
            return Err(format!(
                "{}: figure file name '{}' must be a plain file name",
                list.display(),
                p.file
            ));
        }
        let path = dir.join(&p.file);
        entries.push((
            format!("documentation/{}", p.file),
            std::fs::read(&path).map_err(io(&path))?,
        ));
        html.push_str(&format!(
            "<figure><img src=\"{0}\" alt=\"{1}\" style=\"max-width:100%\"><figcaption>{1}</figcaption></figure>\n",
            esc(&p.file),
            esc(&p.caption)
        ));
    }
    Ok((entries, html))
}

fn files_under(dir: &Path, prefix: &str, out: &mut Vec<(String, PathBuf)>) -> std::io::Result<()> {
    if !dir.exists() {
        return Ok(());
    }
    for entry in std::fs::read_dir(dir)? {
        let entry = entry?;
        if entry.file_name().to_string_lossy().starts_with('.') {
            continue;
        }
        let name = format!("{prefix}{}", entry.file_name().to_string_lossy());
        if entry.file_type()?.is_dir() {
            files_under(&entry.path(), &format!("{name}/"), out)?;
        } else {
            out.push((name, entry.path()));
        }
    }
    Ok(())
}

fn io(what: &Path) -> impl Fn(std::io::Error) -> String + '_ {
    move |e| format!("{}: {e}", what.display())
}

/// Writes the archive to `out`.
///
/// # Errors
/// I/O errors, with the path, as a message.
pub fn write_fmu(input: &PackageInput, out: &Path) -> Result<(), String> {
    let (figures, extra) = match &input.plots {
        Some(dir) => plots(dir)?,
        None => (Vec::new(), String::new()),
    };
    let mut entries: Vec<(String, Vec<u8>)> = vec![
        (
            "modelDescription.xml".into(),
            model_description_xml().into_bytes(),
        ),
        (
            "binaries/linux64/FlexTrip.so".into(),
            std::fs::read(&input.library).map_err(io(&input.library))?,
        ),
        (
            "documentation/index.html".into(),
            index_html(&extra).into_bytes(),
        ),
    ];
    entries.extend(figures);
    let mut files = Vec::new();
    files_under(&input.resources, "resources/", &mut files).map_err(io(&input.resources))?;
    files_under(&input.documentation, "documentation/", &mut files)
        .map_err(io(&input.documentation))?;
    for (name, path) in files {
        if entries.iter().any(|(n, _)| *n == name) {
            continue;
        }
        entries.push((name, std::fs::read(&path).map_err(io(&path))?));
    }
    entries.sort_by(|a, b| a.0.cmp(&b.0));
    if let Some(parent) = out.parent() {
        std::fs::create_dir_all(parent).map_err(io(parent))?;
    }
    let file = std::fs::File::create(out).map_err(io(out))?;
    let mut zip = ZipWriter::new(file);
    let opts = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .last_modified_time(DateTime::default())
        .unix_permissions(0o644);
    for (name, data) in &entries {
        zip.start_file(name.as_str(), opts)
            .map_err(|e| format!("{name}: {e}"))?;
        zip.write_all(data).map_err(io(out))?;
    }
    zip.finish()
        .map_err(|e| format!("{}: {e}", out.display()))?;
    Ok(())
}
