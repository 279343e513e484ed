//! Builds the FMU's shared library with cargo.

use crate::error::{Context, Error, Result};
use crate::platform::{Platform, Toolchain};
use std::env;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The package of the pendulum FMU, whose build script generates its model description.
const PACKAGE: &str = "fibre-pendulum";

/// A shared library to package as an FMU.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Binary {
    /// FibrePendulum: the package's library; `n_masses` selects a variant (`None`: the source's
    /// default), whose model description its build script generates (`build.rs`).
    Pendulum { n_masses: Option<usize> },
    /// PdController: the package `pd-controller` in `examples/pd_controller` (the closed-loop
    /// example) with its feature `export`, and the model description next to its source.
    Controller,
}

impl Binary {
    /// What follows `cargo build --release`.
    fn target_args(self) -> &'static [&'static str] {
        match self {
            Binary::Pendulum { .. } => &["-p", PACKAGE, "--lib"],
            Binary::Controller => &["-p", "pd-controller", "--features", "export", "--lib"],
        }
    }

    /// The built library for `platform`, relative to the `release` directory of its build.
    fn output(self, platform: &Platform) -> String {
        match self {
            Binary::Pendulum { .. } => platform.library_file("fibre_pendulum"),
            Binary::Controller => platform.library_file("pd_controller"),
        }
    }
}

/// The workspace root: the parent of this crate's manifest directory.
pub fn workspace_root() -> PathBuf {
    let manifest_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    manifest_dir.parent().unwrap_or(manifest_dir).to_path_buf()
}

/// `CARGO_TARGET_DIR` (made absolute against the current directory, as cargo reads it) if set,
/// else `<root>/target`.
pub fn target_dir(root: &Path) -> Result<PathBuf> {
    match env::var_os("CARGO_TARGET_DIR") {
        Some(dir) if !dir.is_empty() => std::path::absolute(&dir).context("CARGO_TARGET_DIR"),
        _ => Ok(root.join("target")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_build_script_out_dir_in_cargo_messages() {
        let messages = concat!(
            r#"{"reason":"compiler-artifact","package_id":"registry+x#libc@0.2.1"}"#,
            "\n",
            r#"{"reason":"build-script-executed","package_id":"path+file:///w#fibre-pendulum@0.1.0","#,
            r#""linked_libs":[],"out_dir":"/t/release/build/fibre-pendulum-1/out \"q\""}"#,
            "\n"
        );
        let dir = build_script_out_dir(messages).unwrap();
        assert_eq!(dir, PathBuf::from("/t/release/build/fibre-pendulum-1/out \"q\""));
        assert_eq!(build_script_out_dir("{}"), None);
    }

    #[test]
    fn variants_and_foreign_platforms_build_in_their_own_target_directory() {
        let [host, windows, _] = &crate::platform::PLATFORMS;
        let t = Path::new("/t");
        assert_eq!(build_dir(t, None, host), PathBuf::from("/t"));
        assert_eq!(build_dir(t, Some(0), host), PathBuf::from("/t/variants/n_masses-0"));
        assert_eq!(build_dir(t, Some(0), windows), PathBuf::from("/t/variants/n_masses-0/cross"));
        let built = release_dir(t, windows);
        assert_eq!(built, PathBuf::from("/t/x86_64-pc-windows-gnu/release"));
        assert_eq!(built.join(Binary::Controller.output(windows)), built.join("pd_controller.dll"));
        assert_eq!(release_dir(t, host), PathBuf::from("/t/release"));
    }
}

/// The library's build script reads the number of point masses of a variant from this variable.
const N_MASSES_ENV: &str = "FIBRE_PENDULUM_N_MASSES";

/// What one build of the library produced: the shared library and the model description that
/// its build script generated with it (`build.rs`), from the same step.
#[derive(Debug)]
pub struct Built {
    pub library: PathBuf,
    pub model_description: PathBuf,
}

/// The target directory of a build: `target_dir` for the default, `target_dir/variants/
/// n_masses-N` for a variant, so that variants and the default do not rebuild each other; in its
/// `cross` subdirectory for a foreign platform (another cargo, whose builds would replace the
/// host's).
pub fn build_dir(target_dir: &Path, n_masses: Option<usize>, platform: &Platform) -> PathBuf {
    let dir = match n_masses {
        None => target_dir.to_path_buf(),
        Some(n) => target_dir.join("variants").join(format!("n_masses-{n}")),
    };
    match platform.toolchain {
        Toolchain::Host => dir,
        Toolchain::Debian { .. } => dir.join("cross"),
    }
}

/// Where cargo puts a release build in the target directory `dir`: with `--target` (foreign
/// platforms), in a folder named after the target.
fn release_dir(dir: &Path, platform: &Platform) -> PathBuf {
    match platform.toolchain {
        Toolchain::Host => dir.join("release"),
        Toolchain::Debian { .. } => dir.join(platform.rust_target).join("release"),
    }
}

/// Runs `cargo build --release` of `binary`'s package (with `FIBRE_PENDULUM_N_MASSES`
/// for a pendulum variant) on `platform` and returns the built shared library and its model
/// description.
pub fn build_library(
    root: &Path,
    target_dir: &Path,
    binary: Binary,
    platform: &Platform,
) -> Result<Built> {
    platform.check_toolchain(on_path)?;
    let cargo = platform.cargo();
    let mut args: Vec<&str> =
        vec!["build", "--release", "--message-format=json-render-diagnostics"];
    args.extend(binary.target_args());
    args.extend(cargo.args.iter().map(String::as_str));
    let command = format!("{} {}", cargo.program.to_string_lossy(), args.join(" "));
    let n_masses = match binary {
        Binary::Pendulum { n_masses } => n_masses,
        Binary::Controller => None,
    };
    let dir = build_dir(target_dir, n_masses, platform);
    let mut cmd = Command::new(&cargo.program);
    cmd.args(args).current_dir(root).env("CARGO_TARGET_DIR", &dir).envs(cargo.env);
    match n_masses {
        Some(n) => cmd.env(N_MASSES_ENV, n.to_string()),
        None => cmd.env_remove(N_MASSES_ENV),
    };
    let output = cmd
        .stderr(std::process::Stdio::inherit())
        .output()
        .context(format!("cannot start `{command}`"))?;
    if !output.status.success() {
        return Err(Error::new(format!("`{command}` failed ({})", output.status)));
    }
    let model_description = match binary {
        Binary::Pendulum { .. } => {
            let messages = String::from_utf8_lossy(&output.stdout);
            let out_dir = build_script_out_dir(&messages).ok_or_else(|| {
                Error::new(format!("`{command}` reported no build-script output of {PACKAGE}"))
            })?;
            out_dir.join("modelDescription.xml")
        }
        Binary::Controller => root.join("examples/pd_controller/modelDescription.xml"),
    };
    let library = release_dir(&dir, platform).join(binary.output(platform));
    for file in [&library, &model_description] {
        if !file.is_file() {
            return Err(Error::new(format!(
                "`{command}` succeeded but left no {}",
                file.display()
            )));
        }
    }
    Ok(Built { library, model_description })
}

/// The `out_dir` of the library's build script, from cargo's JSON messages (one per line).
fn build_script_out_dir(messages: &str) -> Option<PathBuf> {
    let line = messages.lines().rev().find(|l| {
        l.contains(r#""reason":"build-script-executed""#)
            && l.contains(&format!("{PACKAGE}@"))
            && l.contains(r#""out_dir":""#)
    })?;
    let start = line.find(r#""out_dir":""#)? + r#""out_dir":""#.len();
    json_string(&line[start..]).map(PathBuf::from)
}

/// The JSON string starting at `s` (after its opening quote), unescaped.
fn json_string(s: &str) -> Option<String> {
    let mut out = String::new();
    let mut chars = s.chars();
    loop {
        match chars.next()? {
            '"' => return Some(out),
            '\\' => match chars.next()? {
                c @ ('"' | '\\' | '/') => out.push(c),
                'n' => out.push('\n'),
                't' => out.push('\t'),
                _ => return None, // \u escapes do not occur in the paths cargo writes here
            },
            c => out.push(c),
        }
    }
}

/// Whether `program` is an executable file in a directory of `PATH`.
fn on_path(program: &str) -> bool {
    use std::os::unix::fs::PermissionsExt;
    env::var_os("PATH").is_some_and(|path| {
        env::split_paths(&path).any(|dir| {
            std::fs::metadata(dir.join(program))
                .is_ok_and(|m| m.is_file() && m.permissions().mode() & 0o111 != 0)
        })
    })
}
