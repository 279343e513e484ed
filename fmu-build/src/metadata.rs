//! What fmu-build knows of a model package, all from `cargo metadata` (part of cargo): which
//! package to build, its library's name, its directory (assets), the features and the variant
//! variable it declares under `[package.metadata.fmu-build]`, and the crates linked into its
//! library (for the licenses, [`crate::licenses`]).

use crate::error::{Context, Error, Result};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

/// How the package to build is named on the command line.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum Selection {
    /// The workspace's root package (the one of the root `Cargo.toml`).
    #[default]
    Root,
    /// `--package NAME`.
    Name(String),
    /// `--manifest-path PATH`: the package of that `Cargo.toml`.
    Manifest(PathBuf),
    /// `--ALIAS`: resolved against the workspace's aliases.
    Alias(String),
}

/// A model package: a workspace member with a `cdylib` library.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Package {
    pub id: String,
    pub name: String,
    pub version: String,
    /// The library target's name (the file stem of the built shared library).
    pub lib_name: String,
    /// The directory of its `Cargo.toml`: where its static assets are (`fmu/`).
    pub dir: PathBuf,
    /// `features` of `[package.metadata.fmu-build]`: enabled for the FMU binary.
    pub features: Vec<String>,
    /// `variant-env` of `[package.metadata.fmu-build]`: the environment variable through which
    /// the build script reads `--n-masses N`; `None`: the package has no variants.
    pub variant_env: Option<String>,
}

/// The workspace's members (`cargo metadata --no-deps`: no dependency is resolved or fetched).
pub fn workspace(root: &Path) -> Result<Value> {
    read(root, &["--no-deps".to_owned()])
}

/// The workspace resolved for the Rust target `target` with `package`'s declared features.
pub fn resolved(root: &Path, target: &str, package: &Package) -> Result<Value> {
    let mut args = vec!["--filter-platform".to_owned(), target.to_owned()];
    if !package.features.is_empty() {
        let qualified: Vec<String> =
            package.features.iter().map(|f| format!("{}/{f}", package.name)).collect();
        args.extend(["--features".to_owned(), qualified.join(",")]);
    }
    read(root, &args)
}

/// The JSON of `cargo metadata --format-version 1 ARGS` in `root`.
fn read(root: &Path, args: &[String]) -> Result<Value> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let output = Command::new(cargo)
        .args(["metadata", "--format-version", "1"])
        .args(args)
        .current_dir(root)
        .stderr(std::process::Stdio::inherit())
        .output()
        .context("cannot start `cargo metadata`")?;
    if !output.status.success() {
        return Err(Error::new(format!("`cargo metadata` failed ({})", output.status)));
    }
    serde_json::from_slice(&output.stdout).context("the JSON of `cargo metadata`")
}

fn text<'a>(value: &'a Value, key: &str) -> Result<&'a str> {
    value[key].as_str().ok_or_else(|| Error::new(format!("cargo metadata: no string {key:?}")))
}

/// The package chosen by `selection` among the workspace members of `metadata`.
pub fn select(metadata: &Value, selection: &Selection) -> Result<Package> {
    let members: Vec<&str> = metadata["workspace_members"]
        .as_array()
        .map(|a| a.iter().filter_map(Value::as_str).collect())
        .unwrap_or_default();
    let packages = metadata["packages"].as_array().map(Vec::as_slice).unwrap_or_default();
    let is_member = |p: &&Value| p["id"].as_str().is_some_and(|id| members.contains(&id));
    let mut members = packages.iter().filter(is_member);
    let found = match selection {
        Selection::Root => {
            let root = Path::new(text(metadata, "workspace_root")?).join("Cargo.toml");
            let found = members.find(|p| p["manifest_path"].as_str().map(Path::new) == Some(&root));
            if found.is_none() {
                return Err(Error::new(
                    "the workspace has no root package: choose one with --package NAME",
                ));
            }
            found
        }
        Selection::Name(name) => members.find(|p| p["name"].as_str() == Some(name)),
        Selection::Alias(alias) => {
            let name =
                metadata["metadata"]["fmu-build"]["aliases"][alias].as_str().ok_or_else(|| {
                    Error::new(format!(
                        "unknown argument \"--{alias}\" (not an alias of \
                         [workspace.metadata.fmu-build.aliases] either)"
                    ))
                })?;
            return select(metadata, &Selection::Name(name.to_owned()));
        }
        Selection::Manifest(path) => {
            let wanted = std::fs::canonicalize(path).context(path.display())?;
            members.find(|p| {
                p["manifest_path"]
                    .as_str()
                    .and_then(|m| std::fs::canonicalize(m).ok())
                    .is_some_and(|m| m == wanted)
            })
        }
    };
    let package =
        found.ok_or_else(|| Error::new(format!("no workspace member matches {selection:?}")))?;
    package_of(package)
}

fn package_of(package: &Value) -> Result<Package> {
    let name = text(package, "name")?.to_owned();
    let lib =
        package["targets"].as_array().into_iter().flatten().find(|t| {
            t["kind"].as_array().is_some_and(|kinds| kinds.iter().any(|k| k == "cdylib"))
        });
    let lib = lib.ok_or_else(|| {
        Error::new(format!("package {name} has no cdylib library: it cannot be an FMU"))
    })?;
    let manifest = PathBuf::from(text(package, "manifest_path")?);
    let settings = &package["metadata"]["fmu-build"];
    let features = settings["features"]
        .as_array()
        .map(|a| a.iter().filter_map(Value::as_str).map(str::to_owned).collect())
        .unwrap_or_default();
    Ok(Package {
        id: text(package, "id")?.to_owned(),
        version: text(package, "version")?.to_owned(),
        lib_name: text(lib, "name")?.replace('-', "_"),
        dir: manifest.parent().map(Path::to_path_buf).unwrap_or_default(),
        features,
        variant_env: settings["variant-env"].as_str().map(str::to_owned),
        name,
    })
}

/// One crate linked into a library: its identity, its declared license and its directory.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
pub struct Crate {
    pub name: String,
    pub version: String,
    /// The `license` field (an SPDX expression), if the crate declares one.
    pub license: Option<String>,
    /// The `license-file` field, relative to `dir`.
    pub license_file: Option<String>,
    pub dir: PathBuf,
    /// Whether it is a member of the workspace (its license files may be at the root).
    pub member: bool,
}

/// The package `id` and every crate its library links: the closure over normal dependencies
/// (not dev or build dependencies, whose code is not in the binary) of the resolve in
/// `metadata`, which `cargo metadata --filter-platform` restricted to one target. Sorted.
pub fn linked_crates(metadata: &Value, id: &str) -> Result<Vec<Crate>> {
    let nodes = metadata["resolve"]["nodes"]
        .as_array()
        .ok_or_else(|| Error::new("cargo metadata has no resolve"))?;
    let node = |id: &str| nodes.iter().find(|n| n["id"].as_str() == Some(id));
    let mut seen = vec![id.to_owned()];
    let mut queue = vec![id.to_owned()];
    while let Some(current) = queue.pop() {
        let node =
            node(&current).ok_or_else(|| Error::new(format!("{current} is not in the resolve")))?;
        for dep in node["deps"].as_array().into_iter().flatten() {
            let normal = dep["dep_kinds"]
                .as_array()
                .is_some_and(|kinds| kinds.iter().any(|k| k["kind"].is_null()));
            let dep_id = text(dep, "pkg")?;
            if normal && !seen.iter().any(|s| s == dep_id) {
                seen.push(dep_id.to_owned());
                queue.push(dep_id.to_owned());
            }
        }
    }
    let members: Vec<&str> = metadata["workspace_members"]
        .as_array()
        .map(|a| a.iter().filter_map(Value::as_str).collect())
        .unwrap_or_default();
    let packages = metadata["packages"].as_array().map(Vec::as_slice).unwrap_or_default();
    let mut crates = seen
        .iter()
        .map(|id| {
            let p = packages
                .iter()
                .find(|p| p["id"].as_str() == Some(id))
                .ok_or_else(|| Error::new(format!("{id} is not among the packages")))?;
            let manifest = PathBuf::from(text(p, "manifest_path")?);
            Ok(Crate {
                name: text(p, "name")?.to_owned(),
                version: text(p, "version")?.to_owned(),
                license: p["license"].as_str().map(str::to_owned),
                license_file: p["license_file"].as_str().map(str::to_owned),
                dir: manifest.parent().map(Path::to_path_buf).unwrap_or_default(),
                member: members.contains(&id.as_str()),
            })
        })
        .collect::<Result<Vec<_>>>()?;
    crates.sort();
    Ok(crates)
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    /// A workspace of a model `m` (on `a`, with the dev-dependency `d` and the build dependency
    /// `b`), a second member `n` without a library, and the alias `x` for `m`.
    fn workspace() -> Value {
        let package = |name: &str, kinds: &[&str], license: Value| {
            json!({
                "id": format!("{name}-id"), "name": name, "version": "1.0.0", "license": license,
                "license_file": null, "manifest_path": format!("/w/{name}/Cargo.toml"),
                "targets": [{"name": name, "kind": kinds}],
                "metadata": if name == "m" {
                    json!({"fmu-build": {"features": ["export"], "variant-env": "M_N"}})
                } else { Value::Null },
            })
        };
        let edge = |pkg: &str, kind: Value| json!({"pkg": format!("{pkg}-id"), "dep_kinds": [{"kind": kind}]});
        json!({
            "workspace_root": "/w/m",
            "workspace_members": ["m-id", "n-id"],
            "packages": [
                package("m", &["cdylib", "rlib"], json!("MIT OR Apache-2.0")),
                package("n", &["bin"], json!("MIT")),
                package("a", &["lib"], json!("Zlib")),
                package("d", &["lib"], json!("GPL-3.0-only")),
                package("b", &["lib"], json!("GPL-3.0-only")),
            ],
            "resolve": {
                "root": "m-id",
                "nodes": [
                    {"id": "m-id", "deps": [edge("a", Value::Null), edge("d", json!("dev")), edge("b", json!("build"))]},
                    {"id": "a-id", "deps": []},
                    {"id": "d-id", "deps": []},
                    {"id": "b-id", "deps": []},
                    {"id": "n-id", "deps": []},
                ],
            },
            "metadata": {"fmu-build": {"aliases": {"x": "m"}}},
        })
    }

    #[test]
    fn selects_the_root_a_name_or_an_alias_with_the_declared_settings() {
        let w = workspace();
        let m = select(&w, &Selection::Root).unwrap();
        assert_eq!((m.name.as_str(), m.lib_name.as_str()), ("m", "m"));
        assert_eq!(m.dir, PathBuf::from("/w/m"));
        assert_eq!(m.features, ["export"]);
        assert_eq!(m.variant_env.as_deref(), Some("M_N"));
        assert_eq!(select(&w, &Selection::Alias("x".into())).unwrap(), m);
        assert_eq!(select(&w, &Selection::Name("m".into())).unwrap(), m);
        let error = select(&w, &Selection::Name("n".into())).unwrap_err().to_string();
        assert!(error.contains("no cdylib"), "{error}");
        assert!(select(&w, &Selection::Name("a".into())).is_err(), "not a workspace member");
        assert!(select(&w, &Selection::Alias("y".into())).is_err());
    }

    #[test]
    fn the_linked_crates_are_the_normal_dependencies_only() {
        let crates = linked_crates(&workspace(), "m-id").unwrap();
        let names: Vec<_> = crates.iter().map(|c| (c.name.as_str(), c.member)).collect();
        assert_eq!(names, [("a", false), ("m", true)]);
        assert_eq!(crates[0].license.as_deref(), Some("Zlib"));
    }
}
