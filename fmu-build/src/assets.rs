//! Where a model package keeps what its FMU carries besides the binary. Generated files (by its
//! build script, in `$OUT_DIR`) come before static ones (in the package's directory):
//!
//! | file | generated | static |
//! |---|---|---|
//! | FMI 2.0 model description | `$OUT_DIR/modelDescription.xml` | `modelDescription.xml` |
//! | FMI 3.0 model description (optional) | `$OUT_DIR/fmi3/modelDescription.xml` | `fmi3/modelDescription.xml` |
//! | icon (optional, PNG) | `$OUT_DIR/fmu/icon.png` | `fmu/icon.png` |
//! | documentation prose (optional) | | `fmu/model.html`, `fmu/citation.html` |
//!
//! `documentation/index.html` is written when the package has `fmu/model.html`, for each FMU
//! from its own model description ([`crate::documentation`]).

use crate::error::{Context, Error, Result};
use std::path::{Path, PathBuf};

/// The files found for one build of a package.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Assets {
    pub model_description: PathBuf,
    pub fmi3_model_description: Option<PathBuf>,
    pub icon: Option<PathBuf>,
    /// `fmu/model.html` and `fmu/citation.html` (the latter may be missing).
    pub prose: Option<(PathBuf, Option<PathBuf>)>,
}

/// The first of `names` that is a file, under `out_dir` first, then under `dir`.
fn first(dir: &Path, out_dir: Option<&Path>, name: &str) -> Option<PathBuf> {
    out_dir.into_iter().chain([dir]).map(|d| d.join(name)).find(|p| p.is_file())
}

/// The assets of the package in `dir` whose build script wrote to `out_dir`.
pub fn find(dir: &Path, out_dir: Option<&Path>) -> Result<Assets> {
    let model_description = first(dir, out_dir, "modelDescription.xml").ok_or_else(|| {
        Error::new(format!(
            "no modelDescription.xml in {} or in its build script's output {}",
            dir.display(),
            out_dir.map_or_else(|| "(none)".into(), |d| d.display().to_string())
        ))
    })?;
    let model = dir.join("fmu/model.html");
    let prose = model.is_file().then(|| {
        let citation = dir.join("fmu/citation.html");
        (model, citation.is_file().then_some(citation))
    });
    Ok(Assets {
        model_description,
        fmi3_model_description: first(dir, out_dir, "fmi3/modelDescription.xml"),
        icon: first(dir, out_dir, "fmu/icon.png"),
        prose,
    })
}

/// The contents of `path`, or of nothing.
pub fn read(path: Option<&PathBuf>) -> Result<Option<Vec<u8>>> {
    path.map(|p| std::fs::read(p).context(format!("reading {}", p.display()))).transpose()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::fs;

    #[test]
    fn generated_files_come_before_static_ones() {
        let (dir, out) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
        let (dir, out) = (dir.path(), out.path());
        assert!(find(dir, Some(out)).unwrap_err().to_string().contains("no modelDescription.xml"));
        fs::write(dir.join("modelDescription.xml"), "static").unwrap();
        fs::create_dir_all(dir.join("fmu")).unwrap();
        fs::write(dir.join("fmu/icon.png"), "static icon").unwrap();
        let bare = find(dir, None).unwrap();
        assert_eq!(bare.model_description, dir.join("modelDescription.xml"));
        assert_eq!(bare.icon, Some(dir.join("fmu/icon.png")));
        assert_eq!((bare.fmi3_model_description, bare.prose), (None, None));
        fs::create_dir_all(out.join("fmi3")).unwrap();
        fs::create_dir_all(out.join("fmu")).unwrap();
        for name in ["modelDescription.xml", "fmi3/modelDescription.xml", "fmu/icon.png"] {
            fs::write(out.join(name), "generated").unwrap();
        }
        fs::write(dir.join("fmu/model.html"), "<section/>").unwrap();
        let generated = find(dir, Some(out)).unwrap();
        assert_eq!(generated.model_description, out.join("modelDescription.xml"));
        assert_eq!(generated.fmi3_model_description, Some(out.join("fmi3/modelDescription.xml")));
        assert_eq!(generated.icon, Some(out.join("fmu/icon.png")));
        assert_eq!(generated.prose, Some((dir.join("fmu/model.html"), None)));
    }
}
