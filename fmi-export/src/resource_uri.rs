//! The resource location a master passes to `fmi2Instantiate` (a `file` URI, RFC 8089) as a path
//! of the machine the library runs on. Independent of FMI: no FMI type is used here.
//!
//! Masters write the URI in several forms: `file:///C:/dir` and `file:/C:/dir` on Windows
//! (fmpy, Dymola), `file:///tmp/dir` and `file:/tmp/dir` on Linux, `file://localhost/...`, UNC
//! shares as `file://server/share/dir`, with percent-encoded bytes (`%20`, UTF-8 sequences) and
//! often a trailing slash; some pass NULL or "" when the FMU has no resources.

use std::path::PathBuf;

/// How a path is spelt on the platform.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// `/dir/sub`; a URI host other than `localhost` cannot be opened.
    Posix,
    /// `C:\dir\sub`, or `\\server\share\dir` for a URI with a host.
    Windows,
}

impl Style {
    /// The style of the platform this library is compiled for.
    pub const NATIVE: Style = if cfg!(windows) { Style::Windows } else { Style::Posix };
}

/// The folder that `uri` names on this platform; `Ok(None)` for NULL or "" (no location given).
pub fn resource_dir(uri: Option<&str>) -> Result<Option<PathBuf>, String> {
    match uri {
        None | Some("") => Ok(None),
        Some(uri) => to_path(uri, Style::NATIVE).map(|p| Some(PathBuf::from(p))),
    }
}

/// The path that the `file` URI `uri` names, spelt in `style`, without a trailing separator.
pub fn to_path(uri: &str, style: Style) -> Result<String, String> {
    let rest = strip_prefix_ignore_case(uri, "file:")
        .ok_or_else(|| format!("\"{uri}\" is not a file: URI (RFC 8089)"))?;
    // file://host/path, file:///path (empty host) or file:/path (no authority).
    let (host, path) = match rest.strip_prefix("//") {
        Some(authority_and_path) => match authority_and_path.find('/') {
            Some(i) => authority_and_path.split_at(i),
            None => (authority_and_path, ""),
        },
        None => ("", rest),
    };
    if !path.starts_with('/') {
        return Err(format!("\"{uri}\" has no absolute path"));
    }
    let path = percent_decode(path).map_err(|e| format!("\"{uri}\": {e}"))?;
    let host = if host.eq_ignore_ascii_case("localhost") { "" } else { host };
    let mut path = match style {
        Style::Posix if !host.is_empty() => {
            return Err(format!(
                "\"{uri}\" names a folder on the host {host:?}, which only a \
                                Windows (UNC) path can reach; unpack the FMU locally"
            ));
        }
        Style::Posix => path,
        Style::Windows if !host.is_empty() => format!(r"\\{host}{}", path.replace('/', r"\")),
        // /C:/dir -> C:\dir
        Style::Windows => {
            let drive = path
                .as_bytes()
                .get(1..3)
                .is_some_and(|d| d[0].is_ascii_alphabetic() && d[1] == b':');
            let path = if drive { &path[1..] } else { &path };
            path.replace('/', r"\")
        }
    };
    let separator = if style == Style::Windows { '\\' } else { '/' };
    while path.ends_with(separator) && !is_root(&path, style) {
        path.pop();
    }
    Ok(path)
}

/// `/`, or a drive's root `C:\`: a trailing separator that must stay.
fn is_root(path: &str, style: Style) -> bool {
    match style {
        Style::Posix => path == "/",
        Style::Windows => path.len() == 3 && path.as_bytes()[1] == b':',
    }
}

fn strip_prefix_ignore_case<'a>(s: &'a str, prefix: &str) -> Option<&'a str> {
    let head = s.get(..prefix.len())?;
    head.eq_ignore_ascii_case(prefix).then(|| &s[prefix.len()..])
}

/// Decodes `%XX` escapes; the bytes must then be UTF-8.
fn percent_decode(s: &str) -> Result<String, String> {
    let mut bytes = Vec::with_capacity(s.len());
    let mut rest = s.as_bytes();
    while let Some((&byte, tail)) = rest.split_first() {
        if byte == b'%' {
            let hex = tail.get(..2).and_then(|h| std::str::from_utf8(h).ok());
            let value = hex.and_then(|h| u8::from_str_radix(h, 16).ok());
            let value = value.ok_or("a '%' is not followed by two hexadecimal digits")?;
            bytes.push(value);
            rest = &tail[2..];
        } else {
            bytes.push(byte);
            rest = tail;
        }
    }
    String::from_utf8(bytes).map_err(|_| "the percent-encoded bytes are not UTF-8".into())
}

#[cfg(test)]
mod tests {
    use super::*;
    use Style::{Posix, Windows};

    fn path(uri: &str, style: Style) -> String {
        to_path(uri, style).unwrap_or_else(|e| panic!("{uri}: {e}"))
    }

    #[test]
    fn windows_drive_forms() {
        assert_eq!(path("file:///C:/dir", Windows), r"C:\dir");
        assert_eq!(path("file:/C:/dir", Windows), r"C:\dir");
        assert_eq!(path("file://localhost/C:/dir/sub", Windows), r"C:\dir\sub");
        assert_eq!(path("FILE:///d:/Temp/fmu/resources", Windows), r"d:\Temp\fmu\resources");
    }

    #[test]
    fn posix_forms() {
        assert_eq!(path("file:///tmp/fmu/resources", Posix), "/tmp/fmu/resources");
        assert_eq!(path("file:/tmp/fmu/resources", Posix), "/tmp/fmu/resources");
        assert_eq!(path("file://localhost/tmp/x", Posix), "/tmp/x");
    }

    #[test]
    fn percent_encoding_is_decoded() {
        assert_eq!(
            path("file:///tmp/a%20b/100%25/r%C3%A9sum%C3%A9", Posix),
            "/tmp/a b/100%/résumé"
        );
        assert_eq!(path("file:///C:/Program%20Files/M", Windows), r"C:\Program Files\M");
        // Lower-case hex digits, and characters a master left unencoded.
        assert_eq!(path("file:///tmp/%c3%a9 x", Posix), "/tmp/é x");
        assert!(to_path("file:///tmp/%G1", Posix).unwrap_err().contains("hexadecimal"));
        assert!(to_path("file:///tmp/%2", Posix).is_err());
        assert!(to_path("file:///tmp/%FF", Posix).unwrap_err().contains("UTF-8"));
    }

    #[test]
    fn unc_shares() {
        assert_eq!(path("file://server/share/dir", Windows), r"\\server\share\dir");
        assert_eq!(path("file://server/share/a%20b/", Windows), r"\\server\share\a b");
        let error = to_path("file://server/share/dir", Posix).unwrap_err();
        assert!(error.contains("\"server\""), "{error}");
    }

    #[test]
    fn trailing_separators_go_but_roots_stay() {
        assert_eq!(path("file:///C:/dir/", Windows), r"C:\dir");
        assert_eq!(path("file:///tmp/dir//", Posix), "/tmp/dir");
        assert_eq!(path("file:///", Posix), "/");
        assert_eq!(path("file:///C:/", Windows), r"C:\");
    }

    #[test]
    fn null_and_empty_mean_no_location_and_other_schemes_are_refused() {
        assert_eq!(resource_dir(None), Ok(None));
        assert_eq!(resource_dir(Some("")), Ok(None));
        let native = if cfg!(windows) { r"C:\r" } else { "/C:/r" };
        assert_eq!(resource_dir(Some("file:///C:/r/")), Ok(Some(PathBuf::from(native))));
        assert!(to_path("http://example.org/r", Posix).unwrap_err().contains("not a file: URI"));
        assert!(to_path("C:/dir", Windows).is_err());
        assert!(to_path("file:relative/dir", Posix).unwrap_err().contains("absolute"));
        assert!(to_path("file://server", Windows).is_err());
    }
}
