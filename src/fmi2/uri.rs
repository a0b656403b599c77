//! `fmuResourceLocation` is a URI (FMI 2.0 section 2.1.5): accept `file:///`, `file:/`,
//! `file://localhost/` and percent-encoding; give the local path.

use std::path::PathBuf;

/// The local directory of a `file` URI, or why it is not one.
///
/// # Errors
/// A message naming the URI when it is not a local `file` URI or its percent-encoding is malformed.
pub fn resource_dir(uri: &str) -> Result<PathBuf, String> {
    let rest = uri
        .strip_prefix("file://localhost/")
        .map(|r| format!("/{r}"))
        .or_else(|| uri.strip_prefix("file:///").map(|r| format!("/{r}")))
        .or_else(|| {
            uri.strip_prefix("file:/")
                .filter(|r| !r.starts_with('/'))
                .map(|r| format!("/{r}"))
        })
        .ok_or_else(|| format!("fmuResourceLocation '{uri}' is not a local file URI"))?;
    let bytes = rest.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut k = 0;
    while k < bytes.len() {
        if bytes[k] == b'%' {
            let hex = bytes
                .get(k + 1..k + 3)
                .and_then(|h| std::str::from_utf8(h).ok())
                .and_then(|h| u8::from_str_radix(h, 16).ok())
                .ok_or_else(|| {
                    format!("fmuResourceLocation '{uri}': malformed percent-encoding")
                })?;
            out.push(hex);
            k += 3;
        } else {
            out.push(bytes[k]);
            k += 1;
        }
    }
    String::from_utf8(out)
        .map(PathBuf::from)
        .map_err(|_| format!("fmuResourceLocation '{uri}': not UTF-8 after decoding"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_usual_spellings_give_the_same_path() {
        for u in [
            "file:///tmp/a%20b/res",
            "file:/tmp/a%20b/res",
            "file://localhost/tmp/a%20b/res",
        ] {
            assert_eq!(
                resource_dir(u).unwrap(),
                PathBuf::from("/tmp/a b/res"),
                "{u}"
            );
        }
        assert!(resource_dir("http://x/y").is_err());
        assert!(resource_dir("file://host/y").is_err());
        assert!(resource_dir("file:///a%2").is_err());
        assert!(resource_dir("file:///a%zz").is_err());
    }
}
