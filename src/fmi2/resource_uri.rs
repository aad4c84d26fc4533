//! `fmuResourceLocation` and file-URI parameters as directory paths (FMI 2.0 section 2.1.5).
#![forbid(unsafe_code)]

use super::FmiError;
use std::path::PathBuf;

/// Turn `fmuResourceLocation` (a file URI, FMI 2.0 section 2.1.5) into a directory path.
/// Accepts `file:///abs`, `file://localhost/abs`, `file:/abs` and, leniently, a plain path.
pub fn resource_dir(location: &str) -> Result<PathBuf, FmiError> {
    let rest = if let Some(r) = location.strip_prefix("file://") {
        let r = r.strip_prefix("localhost").unwrap_or(r);
        if !r.starts_with('/') {
            return Err(FmiError::ResourceUri {
                location: location.to_string(),
                supported: "local file URIs",
            });
        }
        r
    } else if let Some(r) = location.strip_prefix("file:") {
        r
    } else if location.contains("://") {
        return Err(FmiError::ResourceUri {
            location: location.to_string(),
            supported: "file URIs",
        });
    } else {
        location
    };
    Ok(PathBuf::from(percent_decode(rest)?))
}

fn percent_decode(s: &str) -> Result<String, FmiError> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = s
                .get(i + 1..i + 3)
                .and_then(|h| u8::from_str_radix(h, 16).ok())
                .ok_or_else(|| FmiError::PercentEscape(s.to_string()))?;
            out.push(hex);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|_| FmiError::NotUtf8(s.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resource_uris() {
        assert_eq!(
            resource_dir("file:///tmp/a%20b/resources").unwrap(),
            PathBuf::from("/tmp/a b/resources")
        );
        assert_eq!(
            resource_dir("file://localhost/x").unwrap(),
            PathBuf::from("/x")
        );
        assert_eq!(resource_dir("file:/x/y").unwrap(), PathBuf::from("/x/y"));
        assert!(resource_dir("http://host/x").is_err());
        assert!(resource_dir("file://host/x").is_err());
        assert!(resource_dir("file:///x%zz").is_err());
    }
}
