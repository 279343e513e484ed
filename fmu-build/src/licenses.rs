//! `documentation/licenses/` of every FMU (FMI 3.0, 2.5.1: entry point `license.spdx` or
//! `license.txt`), covering the model's own code and every crate linked into its binaries: the
//! closure of the library's normal dependencies that `cargo metadata` resolves for each
//! platform of the FMU ([`crate::metadata::linked_crates`]), each with its declared SPDX
//! expression and the license files of its source (its own, or the workspace root's for a
//! workspace member that has none), and Rust's standard library with the notice its toolchain
//! ships (the Rust project's `COPYRIGHT-library.html` for rustup's toolchain, Debian's
//! `copyright` for Debian's). A crate without a license or without a license text stops the
//! packaging.

use crate::error::{Context, Error, Result};
use crate::metadata::{self, Crate, Package};
use crate::platform::{Platform, Toolchain};
use std::fmt::Write;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The folder in the FMU.
pub const FOLDER: &str = "documentation/licenses";

/// File names that hold license texts or notices (compared in upper case, by prefix).
const LICENSE_FILES: [&str; 6] =
    ["LICENSE", "LICENCE", "COPYING", "UNLICENSE", "NOTICE", "COPYRIGHT"];

/// The Rust standard library's notice of one toolchain.
#[derive(Debug, Clone, PartialEq, Eq)]
struct StdNotice {
    /// The folder under `documentation/licenses/`.
    folder: &'static str,
    toolchain: String,
    file: PathBuf,
}

/// The files of `documentation/licenses/` for `package` built for `platforms`.
pub fn files(
    root: &Path,
    package: &Package,
    platforms: &[&Platform],
) -> Result<Vec<(String, Vec<u8>)>> {
    let mut crates: Vec<Crate> = Vec::new();
    let mut workspace_root = PathBuf::from(root);
    for platform in platforms {
        let metadata = metadata::resolved(root, platform.rust_target, package)?;
        if let Some(dir) = metadata["workspace_root"].as_str() {
            workspace_root = PathBuf::from(dir);
        }
        for linked in metadata::linked_crates(&metadata, &package.id)? {
            if !crates.contains(&linked) {
                crates.push(linked);
            }
        }
    }
    crates.sort();
    let mut notices: Vec<StdNotice> = Vec::new();
    for platform in platforms {
        let notice = std_notice(platform)?;
        if !notices.contains(&notice) {
            notices.push(notice);
        }
    }
    let mut files = Vec::new();
    let mut expressions: Vec<String> = Vec::new();
    let mut text = format!(
        "Licenses of the FMU of the package {} {}: its own code and every crate linked into its \
         binaries ({}), the normal dependencies of its library as `cargo metadata` resolves them \
         for each platform, and Rust's standard library. license.spdx is the SPDX expression of \
         the whole; each entry below names its expression and its license texts in this folder.\n",
        package.name,
        package.version,
        platforms.iter().map(|p| p.name).collect::<Vec<_>>().join(", ")
    );
    for krate in &crates {
        let expression = krate
            .license
            .clone()
            .unwrap_or_else(|| format!("LicenseRef-{}-{}", krate.name, krate.version));
        let texts = license_texts(krate, &workspace_root)?;
        let folder = format!("{}-{}", krate.name, krate.version);
        let mut names = Vec::new();
        for path in texts {
            let name =
                path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
            let bytes = fs::read(&path).context(format!("reading {}", path.display()))?;
            names.push(format!("{folder}/{name}"));
            files.push((format!("{FOLDER}/{folder}/{name}"), bytes));
        }
        let _ = write!(
            text,
            "\n{} {}\n  license: {expression}\n  texts: {}\n",
            krate.name,
            krate.version,
            names.join(" ")
        );
        if !expressions.contains(&expression) {
            expressions.push(expression);
        }
    }
    for notice in &notices {
        let name =
            notice.file.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let bytes = fs::read(&notice.file).context(format!("reading {}", notice.file.display()))?;
        for expression in notice_expressions(&String::from_utf8_lossy(&bytes)) {
            if !expressions.contains(&expression) {
                expressions.push(expression);
            }
        }
        let _ = write!(
            text,
            "\nRust standard library ({})\n  license: the notice of the toolchain for std and the \
             crates it links on any target (Apache-2.0 OR MIT except where it says otherwise; license.spdx \
             has every expression it names)\n  texts: {}/{name}\n",
            notice.toolchain, notice.folder
        );
        files.push((format!("{FOLDER}/{}/{name}", notice.folder), bytes));
    }
    files.insert(0, (format!("{FOLDER}/license.txt"), text.into_bytes()));
    files.insert(
        0,
        (format!("{FOLDER}/license.spdx"), format!("{}\n", and(&expressions)).into_bytes()),
    );
    Ok(files)
}

/// The conjunction of `expressions`, each in parentheses where it has an operator.
fn and(expressions: &[String]) -> String {
    if let [one] = expressions {
        return one.clone();
    }
    let wrapped: Vec<String> = expressions
        .iter()
        .map(|e| if e.contains(' ') { format!("({e})") } else { e.clone() })
        .collect();
    wrapped.join(" AND ")
}

/// The license files of `krate`: its `license-file` and the files of its directory named like
/// a license; for a workspace member without any, the workspace root's.
fn license_texts(krate: &Crate, workspace_root: &Path) -> Result<Vec<PathBuf>> {
    let mut found: Vec<PathBuf> = krate.license_file.iter().map(|f| krate.dir.join(f)).collect();
    found.extend(license_files_in(&krate.dir)?);
    if found.is_empty() && krate.member {
        found = license_files_in(workspace_root)?;
    }
    found.sort();
    found.dedup();
    if found.is_empty() || (krate.license.is_none() && krate.license_file.is_none()) {
        return Err(Error::new(format!(
            "crate {} {} is linked into the FMU but {} (in {}): the FMU could not carry its \
             license",
            krate.name,
            krate.version,
            if found.is_empty() { "has no license file" } else { "declares no license" },
            krate.dir.display()
        )));
    }
    Ok(found)
}

fn license_files_in(dir: &Path) -> Result<Vec<PathBuf>> {
    let mut found = Vec::new();
    for entry in fs::read_dir(dir).context(format!("listing {}", dir.display()))? {
        let path = entry.context(format!("listing {}", dir.display()))?.path();
        let name = path.file_name().map(|n| n.to_string_lossy().to_uppercase()).unwrap_or_default();
        if path.is_file() && LICENSE_FILES.iter().any(|prefix| name.starts_with(prefix)) {
            found.push(path);
        }
    }
    Ok(found)
}

/// The standard library's notice of `platform`'s toolchain.
fn std_notice(platform: &Platform) -> Result<StdNotice> {
    match platform.toolchain {
        Toolchain::Host => {
            let rustc = std::env::var_os("RUSTC").unwrap_or_else(|| "rustc".into());
            let run = |arg: &str| -> Result<String> {
                let output = Command::new(&rustc).arg(arg).output().context("running rustc")?;
                Ok(String::from_utf8_lossy(&output.stdout).trim().to_owned())
            };
            let sysroot = PathBuf::from(run("--print=sysroot")?);
            let file = sysroot.join("share/doc/rust/COPYRIGHT-library.html");
            if !file.is_file() {
                return Err(Error::new(format!(
                    "{} is missing: the toolchain's notice of the standard library, which the \
                     FMU's licenses include",
                    file.display()
                )));
            }
            Ok(StdNotice { folder: "rust-std", toolchain: run("--version")?, file })
        }
        // macOS (Zig) links Debian's Rust with its std rebuilt from source, as Windows does.
        Toolchain::Debian { .. } | Toolchain::Zig => {
            let docs = Path::new("/usr/share/doc");
            let mut found: Vec<PathBuf> = fs::read_dir(docs)
                .context("listing /usr/share/doc")?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| {
                    p.file_name()
                        .is_some_and(|n| n.to_string_lossy().starts_with("libstd-rust-web-"))
                        && p.join("copyright").is_file()
                })
                .map(|p| p.join("copyright"))
                .collect();
            found.sort();
            let file = found.pop().ok_or_else(|| {
                Error::new(
                    "no /usr/share/doc/libstd-rust-web-*/copyright: Debian's notice of its std",
                )
            })?;
            let toolchain = file
                .parent()
                .and_then(Path::file_name)
                .map(|n| format!("Debian {}", n.to_string_lossy()))
                .unwrap_or_default();
            Ok(StdNotice { folder: "rust-std-debian", toolchain, file })
        }
    }
}

/// The distinct SPDX expressions of the `License:` lines of the Rust project's notice (HTML,
/// tags removed); none for other formats.
fn notice_expressions(notice: &str) -> Vec<String> {
    if !notice.contains("<html") {
        return Vec::new();
    }
    let mut plain = String::with_capacity(notice.len());
    let mut in_tag = false;
    for c in notice.chars() {
        match c {
            '<' => in_tag = true,
            '>' => in_tag = false,
            c if !in_tag => plain.push(c),
            _ => {}
        }
    }
    let mut expressions: Vec<String> = Vec::new();
    for line in plain.lines() {
        if let Some(expression) = line.trim().strip_prefix("License: ") {
            // The notice keeps some crates' pre-SPDX `MIT/Apache-2.0`.
            let expression = expression.trim().replace('/', " OR ");
            if !expression.is_empty() && !expressions.contains(&expression) {
                expressions.push(expression);
            }
        }
    }
    expressions
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn expressions_are_joined_with_their_operators_kept_together() {
        let e = |s: &[&str]| s.iter().map(|x| x.to_string()).collect::<Vec<_>>();
        assert_eq!(and(&e(&["MIT OR Apache-2.0"])), "MIT OR Apache-2.0");
        assert_eq!(and(&e(&["MIT OR Apache-2.0", "Zlib"])), "(MIT OR Apache-2.0) AND Zlib");
    }

    #[test]
    fn the_notice_of_the_standard_library_gives_its_expressions() {
        let html = "<html><body><p>\n    License: Apache-2.0 OR MIT\n</p><div>License: \
                    Unicode-3.0</div>\n<p>License: Apache-2.0 OR MIT</p>\nLicense: MIT/Zlib\n\
                    </body></html>";
        assert_eq!(notice_expressions(html), ["Apache-2.0 OR MIT", "Unicode-3.0", "MIT OR Zlib"]);
        assert!(notice_expressions("License: MIT or Apache-2.0").is_empty(), "not the HTML notice");
    }

    #[test]
    fn a_linked_crate_without_a_license_text_stops_the_packaging() {
        let dir = tempfile::tempdir().unwrap();
        let krate = Crate {
            name: "a".into(),
            version: "1.0.0".into(),
            license: Some("MIT".into()),
            license_file: None,
            dir: dir.path().to_path_buf(),
            member: false,
        };
        let error = license_texts(&krate, dir.path()).unwrap_err().to_string();
        assert!(error.contains("crate a 1.0.0 is linked into the FMU but has no license file"));
        fs::write(dir.path().join("LICENSE-MIT"), "MIT text").unwrap();
        fs::write(dir.path().join("README.md"), "").unwrap();
        assert_eq!(license_texts(&krate, dir.path()).unwrap(), [dir.path().join("LICENSE-MIT")]);
        let undeclared = Crate { license: None, ..krate };
        let error = license_texts(&undeclared, dir.path()).unwrap_err().to_string();
        assert!(error.contains("declares no license"), "{error}");
    }

    #[test]
    fn a_workspace_member_falls_back_to_the_root_license_files() {
        let (root, member) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
        fs::write(root.path().join("LICENSE-APACHE"), "Apache text").unwrap();
        let krate = Crate {
            name: "m".into(),
            version: "0.1.0".into(),
            license: Some("MIT OR Apache-2.0".into()),
            license_file: None,
            dir: member.path().to_path_buf(),
            member: true,
        };
        assert_eq!(
            license_texts(&krate, root.path()).unwrap(),
            [root.path().join("LICENSE-APACHE")]
        );
    }
}
