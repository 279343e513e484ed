//! Builds the FMU's shared library with cargo.

use crate::error::{Context, Error, Result};
use std::env;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The package that holds the FMU's code, and its library name.
const PACKAGE: &str = "fibre-pendulum";
const LIB_NAME: &str = "fibre_pendulum";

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

/// Runs `cargo build --release -p fibre-pendulum --lib` and returns the built shared library.
pub fn build_library(root: &Path, target_dir: &Path) -> Result<PathBuf> {
    let cargo = env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let args = ["build", "--release", "-p", PACKAGE, "--lib"];
    let command = format!("{} {}", cargo.to_string_lossy(), args.join(" "));
    let status = Command::new(&cargo)
        .args(args)
        .current_dir(root)
        .env("CARGO_TARGET_DIR", target_dir)
        .status()
        .context(format!("cannot start `{command}`"))?;
    if !status.success() {
        return Err(Error::new(format!("`{command}` failed ({status})")));
    }
    let library = target_dir.join("release").join(format!("lib{LIB_NAME}.so"));
    if !library.is_file() {
        return Err(Error::new(format!("`{command}` succeeded but left no {}", library.display())));
    }
    Ok(library)
}
