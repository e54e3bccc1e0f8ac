//! `fmuResourceLocation` (2_1, fmi2Instantiate): an RFC 3986 URI of the
//! unzipped `resources` folder. The forms real masters send on Linux:
//! `file:///abs/path`, `file:/abs/path`, `file://localhost/abs/path`, with
//! percent-escapes (`%20`), with or without a trailing slash. Other schemes
//! (http, ftp: optional in the standard) and other hosts are refused; NULL
//! is handled by the caller (the FMUs need no resources).

use std::path::PathBuf;

/// The local directory a `file:` URI names, or why it names none.
pub fn resource_dir(uri: &str) -> Result<PathBuf, String> {
    let rest = uri
        .strip_prefix("file:")
        .or_else(|| uri.strip_prefix("FILE:"))
        .ok_or_else(|| format!("resource location {uri:?} is not a file: URI"))?;
    let path = if let Some(after) = rest.strip_prefix("//") {
        // Authority form: file://host/path; only an empty host or localhost.
        let slash = after.find('/').unwrap_or(after.len());
        let host = &after[..slash];
        if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
            return Err(format!(
                "resource location {uri:?} names a remote host {host:?}"
            ));
        }
        &after[slash..]
    } else {
        rest
    };
    if !path.starts_with('/') {
        return Err(format!("resource location {uri:?} is not an absolute path"));
    }
    let decoded = percent_decode(path)
        .ok_or_else(|| format!("resource location {uri:?} has a bad %-escape"))?;
    let trimmed = if decoded.len() > 1 {
        decoded.trim_end_matches('/')
    } else {
        &decoded
    };
    Ok(PathBuf::from(if trimmed.is_empty() {
        "/"
    } else {
        trimmed
    }))
}

fn percent_decode(s: &str) -> Option<String> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = s.get(i + 1..i + 3)?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forms_masters_send() {
        let want = PathBuf::from("/tmp/My FMU/resources");
        for uri in [
            "file:///tmp/My%20FMU/resources",
            "file:///tmp/My%20FMU/resources/",
            "file:/tmp/My%20FMU/resources",
            "file:/tmp/My FMU/resources/",
            "file://localhost/tmp/My%20FMU/resources",
            "file://LOCALHOST/tmp/My%20FMU/resources//",
        ] {
            assert_eq!(resource_dir(uri).unwrap(), want, "{uri}");
        }
        assert_eq!(resource_dir("file:///").unwrap(), PathBuf::from("/"));
        assert_eq!(
            resource_dir("file:///t/%C3%A9%25").unwrap(),
            PathBuf::from("/t/\u{e9}%")
        );
    }

    #[test]
    fn refusals() {
        for uri in [
            "http://host/x",
            "/tmp/plain/path",
            "file://server/share/x",
            "file:relative/x",
            "file:///bad%zzescape",
            "file:///bad%2",
            "file:///bad%ff",
            "",
        ] {
            assert!(resource_dir(uri).is_err(), "{uri}");
        }
    }
}
