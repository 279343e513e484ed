//! Builds the FMU's shared library with cargo.

use crate::error::{Context, Error, Result};
use crate::platform::{Platform, Toolchain};
use std::env;
use std::path::{Path, PathBuf};
use std::process::Command;

use crate::metadata::Package;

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
            r#"{"reason":"build-script-executed","package_id":"path+file:///w#m-o@0.1.0","#,
            r#""linked_libs":[],"out_dir":"/t/release/build/m-o-1/out \"q\""}"#,
            "\n"
        );
        let id = "path+file:///w#m-o@0.1.0";
        let dir = build_script_out_dir(messages, id).unwrap();
        assert_eq!(dir, PathBuf::from("/t/release/build/m-o-1/out \"q\""));
        assert_eq!(build_script_out_dir(messages, "path+file:///w#m@0.1.0"), None);
        assert_eq!(build_script_out_dir("{}", id), None);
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
        assert_eq!(built.join(windows.library_file("m")), built.join("m.dll"));
        assert_eq!(release_dir(t, host), PathBuf::from("/t/release"));
    }
}

/// What one build of the library produced: the shared library, and the directory its build
/// script wrote to (where generated model descriptions and assets are), from the same step.
#[derive(Debug)]
pub struct Built {
    pub library: PathBuf,
    /// `$OUT_DIR` of the package's build script, if it has one.
    pub out_dir: Option<PathBuf>,
}

/// The target directory of a build: `target_dir` for the default, `target_dir/variants/
/// n_masses-N` for a variant (`--n-masses N`), so that variants and the default do not rebuild each other; in its
/// `cross` subdirectory for a foreign platform (another cargo, whose builds would replace the
/// host's).
pub fn build_dir(target_dir: &Path, n_masses: Option<usize>, platform: &Platform) -> PathBuf {
    let dir = match n_masses {
        None => target_dir.to_path_buf(),
        Some(n) => target_dir.join("variants").join(format!("n_masses-{n}")),
    };
    match platform.toolchain {
        Toolchain::Host => dir,
        Toolchain::Debian { .. } | Toolchain::Zig => dir.join("cross"),
    }
}

/// Where cargo puts a release build in the target directory `dir`: with `--target` (foreign
/// platforms), in a folder named after the target.
fn release_dir(dir: &Path, platform: &Platform) -> PathBuf {
    match platform.toolchain {
        Toolchain::Host => dir.join("release"),
        Toolchain::Debian { .. } | Toolchain::Zig => dir.join(platform.rust_target).join("release"),
    }
}

/// Runs `cargo build --release` of `package`'s library with its declared features (and with
/// `variant` in its variant variable) on `platform`, and returns the built shared library and
/// its build script's output directory.
pub fn build_library(
    root: &Path,
    target_dir: &Path,
    package: &Package,
    variant: Option<usize>,
    platform: &Platform,
) -> Result<Built> {
    platform.check_toolchain(on_path)?;
    let cargo = platform.cargo();
    let features = package.features.join(",");
    let mut args: Vec<&str> =
        vec!["build", "--release", "--message-format=json-render-diagnostics"];
    args.extend(["-p", &package.name, "--lib"]);
    if !features.is_empty() {
        args.extend(["--features", &features]);
    }
    args.extend(cargo.args.iter().map(String::as_str));
    let command = format!("{} {}", cargo.program.to_string_lossy(), args.join(" "));
    let dir = build_dir(target_dir, variant, platform);
    let mut cmd = Command::new(&cargo.program);
    cmd.args(args).current_dir(root).env("CARGO_TARGET_DIR", &dir).envs(cargo.env);
    if let Some(env) = &package.variant_env {
        match variant {
            Some(n) => cmd.env(env, n.to_string()),
            None => cmd.env_remove(env),
        };
    }
    let output = cmd
        .stderr(std::process::Stdio::inherit())
        .output()
        .context(format!("cannot start `{command}`"))?;
    if !output.status.success() {
        return Err(Error::new(format!("`{command}` failed ({})", output.status)));
    }
    let out_dir = build_script_out_dir(&String::from_utf8_lossy(&output.stdout), &package.id);
    let library = release_dir(&dir, platform).join(platform.library_file(&package.lib_name));
    if !library.is_file() {
        return Err(Error::new(format!("`{command}` succeeded but left no {}", library.display())));
    }
    Ok(Built { library, out_dir })
}

/// The `out_dir` of the build script of the package `id`, from cargo's JSON messages (one per
/// line).
fn build_script_out_dir(messages: &str, id: &str) -> Option<PathBuf> {
    messages.lines().rev().find_map(|line| {
        let message: serde_json::Value = serde_json::from_str(line).ok()?;
        let executed = message["reason"] == "build-script-executed" && message["package_id"] == id;
        executed.then(|| message["out_dir"].as_str().map(PathBuf::from)).flatten()
    })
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
