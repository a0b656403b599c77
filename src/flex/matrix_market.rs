//! Reading and writing dense real matrices in the NIST Matrix Market exchange format (the format
//! commercial FE codes export reduced matrices in): `coordinate` and `array` layouts, `real`,
//! `double` or `integer` fields, `general`, `symmetric` or `skew-symmetric` storage. Values are
//! written with 17 significant digits so a round trip is exact.

use super::FlexError;
use crate::math::DMat;
use std::fmt::Write as _;
use std::path::Path;

/// Storage symmetry of a written matrix.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Symmetry {
    /// Every non-zero entry is written.
    General,
    /// Only the lower triangle is written; the reader mirrors it.
    Symmetric,
}

/// Formats `m` as a Matrix Market `coordinate real` text.
#[must_use]
pub fn format_matrix_market(m: &DMat, symmetry: Symmetry) -> String {
    let mut entries = Vec::new();
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            let keep = symmetry == Symmetry::General || i >= j;
            if keep && m[(i, j)] != 0.0 {
                entries.push((i, j, m[(i, j)]));
            }
        }
    }
    let kind = match symmetry {
        Symmetry::General => "general",
        Symmetry::Symmetric => "symmetric",
    };
    let mut s = format!("%%MatrixMarket matrix coordinate real {kind}\n% written by flextrip\n");
    let _ = writeln!(s, "{} {} {}", m.nrows(), m.ncols(), entries.len());
    for (i, j, v) in entries {
        let _ = writeln!(s, "{} {} {v:.16e}", i + 1, j + 1);
    }
    s
}

/// Writes `m` to `path` in Matrix Market format.
///
/// # Errors
/// [`FlexError::Io`] when the file cannot be written.
pub fn write_matrix_market(path: &Path, m: &DMat, symmetry: Symmetry) -> Result<(), FlexError> {
    std::fs::write(path, format_matrix_market(m, symmetry)).map_err(|e| FlexError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })
}

/// Reads a Matrix Market file into a dense matrix.
///
/// # Errors
/// [`FlexError::Io`] when the file cannot be read, [`FlexError::Parse`] for malformed content.
pub fn read_matrix_market(path: &Path) -> Result<DMat, FlexError> {
    let text = std::fs::read_to_string(path).map_err(|e| FlexError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    parse_matrix_market(&text, &path.display().to_string())
}

/// Parses Matrix Market text; `label` names the source in errors.
///
/// # Errors
/// [`FlexError::Parse`] with the line number for malformed content.
pub fn parse_matrix_market(text: &str, label: &str) -> Result<DMat, FlexError> {
    let err = |line: usize, message: String| FlexError::Parse {
        path: label.to_string(),
        line,
        message,
    };
    let mut lines = text.lines().enumerate();
    let (_, header) = lines.next().ok_or_else(|| err(1, "empty file".into()))?;
    let h: Vec<String> = header
        .split_whitespace()
        .map(|w| w.to_ascii_lowercase())
        .collect();
    if h.len() != 5 || h[0] != "%%matrixmarket" || h[1] != "matrix" {
        return Err(err(
            1,
            format!("not a Matrix Market matrix header: '{header}'"),
        ));
    }
    let coordinate = match h[2].as_str() {
        "coordinate" => true,
        "array" => false,
        f => return Err(err(1, format!("unsupported format '{f}'"))),
    };
    if !matches!(h[3].as_str(), "real" | "double" | "integer") {
        return Err(err(1, format!("unsupported field '{}'", h[3])));
    }
    let mirror = match h[4].as_str() {
        "general" => 0.0,
        "symmetric" => 1.0,
        "skew-symmetric" => -1.0,
        s => return Err(err(1, format!("unsupported symmetry '{s}'"))),
    };
    let mut data = lines.filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('%'));
    let (sl, size) = data
        .next()
        .ok_or_else(|| err(0, "missing size line".into()))?;
    let nums = |l: usize, s: &str| -> Result<Vec<f64>, FlexError> {
        s.split_whitespace()
            .map(|w| {
                w.parse::<f64>()
                    .map_err(|_| err(l + 1, format!("bad number '{w}'")))
            })
            .collect()
    };
    let dims = nums(sl, size)?;
    let want = if coordinate { 3 } else { 2 };
    if dims.len() != want || dims.iter().any(|d| *d < 0.0 || d.fract() != 0.0) {
        return Err(err(sl + 1, format!("bad size line '{size}'")));
    }
    let (nr, nc) = (dims[0] as usize, dims[1] as usize);
    let mut m = DMat::zeros(nr, nc);
    let mut count = 0usize;
    let mut put = |i: usize, j: usize, v: f64| {
        m[(i, j)] = v;
        if mirror != 0.0 && i != j {
            m[(j, i)] = mirror * v;
        }
    };
    if coordinate {
        let nnz = dims[2] as usize;
        for (l, line) in data {
            let e = nums(l, line)?;
            let ok = e.len() == 3 && e[0] >= 1.0 && e[1] >= 1.0;
            let (i, j) = (
                e.first().copied().unwrap_or(0.0),
                e.get(1).copied().unwrap_or(0.0),
            );
            if !ok || i as usize > nr || j as usize > nc || i.fract() != 0.0 || j.fract() != 0.0 {
                return Err(err(l + 1, format!("bad entry '{line}'")));
            }
            put(i as usize - 1, j as usize - 1, e[2]);
            count += 1;
        }
        if count != nnz {
            return Err(err(0, format!("{count} entries, header says {nnz}")));
        }
    } else {
        // Column-major; symmetric storage lists the lower triangle only.
        let mut cells = Vec::new();
        for j in 0..nc {
            let start = if mirror == 0.0 {
                0
            } else {
                j + usize::from(mirror < 0.0)
            };
            cells.extend((start..nr).map(|i| (i, j)));
        }
        let mut it = cells.into_iter();
        for (l, line) in data {
            for v in nums(l, line)? {
                let (i, j) = it
                    .next()
                    .ok_or_else(|| err(l + 1, "too many values".into()))?;
                put(i, j, v);
            }
        }
        if it.next().is_some() {
            return Err(err(0, "too few values".into()));
        }
    }
    Ok(m)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn array_symmetric_and_coordinate_general_parse() {
        let a = parse_matrix_market(
            "%%MatrixMarket matrix array real symmetric\n% c\n2 2\n1.0\n2.0\n3.0\n",
            "a",
        )
        .unwrap();
        assert_eq!(
            (a[(0, 0)], a[(1, 0)], a[(0, 1)], a[(1, 1)]),
            (1.0, 2.0, 2.0, 3.0)
        );
        let b = parse_matrix_market(
            "%%MatrixMarket matrix coordinate real general\n2 3 2\n1 3 -4.5\n2 1 7\n",
            "b",
        )
        .unwrap();
        assert_eq!((b[(0, 2)], b[(1, 0)], b[(1, 1)]), (-4.5, 7.0, 0.0));
        let bad = parse_matrix_market(
            "%%MatrixMarket matrix coordinate real general\n2 2 1\n3 1 1\n",
            "c",
        );
        assert!(matches!(bad, Err(FlexError::Parse { line: 3, .. })));
    }
}
