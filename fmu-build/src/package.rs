//! The FMU archive: writing it (atomically) and extracting it.

use crate::error::{Context, Result};
use crate::platform::Platform;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, ZipArchive, ZipWriter};

/// The archive path of the model description.
pub const MODEL_DESCRIPTION: &str = "modelDescription.xml";
/// The archive path of the FMU's icon (FMI 2.0: a PNG at the root).
pub const ICON: &str = "model.png";
/// The archive path of the icon in an FMI 3.0 FMU (FMI 3.0, 2.5.1: `terminalsAndIcons/icon.png`).
pub const ICON_FMI3: &str = "terminalsAndIcons/icon.png";

/// The version of the standard an FMU follows: where its files go.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Standard {
    Fmi2,
    Fmi3,
}

impl Standard {
    /// The folder under `binaries/` of `platform`.
    pub fn folder(self, platform: &Platform) -> &'static str {
        match self {
            Standard::Fmi2 => platform.fmi2_folder,
            Standard::Fmi3 => platform.fmi3_folder,
        }
    }

    /// The archive path of the icon.
    pub fn icon(self) -> &'static str {
        match self {
            Standard::Fmi2 => ICON,
            Standard::Fmi3 => ICON_FMI3,
        }
    }
}
/// The archive path of the documentation's entry point (FMI 2.0: `documentation/index.html`).
pub const DOCUMENTATION: &str = "documentation/index.html";

/// The parts of an FMU besides the binary (the icon and the documentation are optional in FMI 2.0).
#[derive(Debug, Clone, Copy)]
pub struct Content<'a> {
    pub model_description: &'a [u8],
    pub icon: Option<&'a [u8]>,
    pub documentation: Option<&'a [u8]>,
    /// More files by archive path, written after the documentation (`documentation/...`) or
    /// after the binaries (anything else, e.g. `extra/...`), their folders with them.
    pub files: &'a [File<'a>],
}

/// One more file of the archive.
#[derive(Debug, Clone, Copy)]
pub struct File<'a> {
    pub path: &'a str,
    pub bytes: &'a [u8],
}

/// One platform's shared library.
#[derive(Debug, Clone, Copy)]
pub struct Binary<'a> {
    pub platform: &'a Platform,
    pub bytes: &'a [u8],
}

/// The archive path of the shared library for `model_identifier` on `platform` in an FMU of
/// `standard`.
pub fn binary_entry(standard: Standard, platform: &Platform, model_identifier: &str) -> String {
    let (folder, extension) = (standard.folder(platform), platform.library_extension);
    format!("binaries/{folder}/{model_identifier}.{extension}")
}

/// Writes the FMU of `standard` to `out` via a temporary file in the same directory, then
/// renames it into place.
pub fn write_fmu(
    out: &Path,
    standard: Standard,
    content: &Content,
    model_identifier: &str,
    binaries: &[Binary],
) -> Result<()> {
    let dir = match out.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir,
        _ => Path::new("."),
    };
    fs::create_dir_all(dir).context(format!("creating {}", dir.display()))?;
    let temp = temp_path(out);
    let written = fs::File::create(&temp)
        .context(format!("creating {}", temp.display()))
        .and_then(|file| {
            let file = write_archive(file, standard, content, model_identifier, binaries)
                .context(format!("writing {}", temp.display()))?;
            file.sync_all().context(format!("syncing {}", temp.display()))
        })
        .and_then(|()| fs::rename(&temp, out).context(format!("renaming to {}", out.display())));
    if written.is_err() {
        let _ = fs::remove_file(&temp);
    }
    written
}

/// Extracts every entry of the FMU at `fmu` into `dir` (entry paths are sanitised by `zip`).
pub fn extract(fmu: &Path, dir: &Path) -> Result<()> {
    let file = fs::File::open(fmu).context(format!("opening {}", fmu.display()))?;
    let mut archive = ZipArchive::new(file).context(format!("reading {}", fmu.display()))?;
    archive.extract(dir).context(format!("extracting {} into {}", fmu.display(), dir.display()))
}

fn temp_path(out: &Path) -> PathBuf {
    let name = out.file_name().map_or_else(Default::default, |n| n.to_string_lossy());
    out.with_file_name(format!(".{name}.{}.tmp", std::process::id()))
}

fn write_archive(
    file: fs::File,
    standard: Standard,
    content: &Content,
    model_identifier: &str,
    binaries: &[Binary],
) -> zip::result::ZipResult<fs::File> {
    let options = SimpleFileOptions::default().compression_method(CompressionMethod::Deflated);
    let executable = options.unix_permissions(0o755);
    let readable = options.unix_permissions(0o644);
    let mut zip = ZipWriter::new(file);
    zip.start_file(MODEL_DESCRIPTION, readable)?;
    zip.write_all(content.model_description)?;
    if let Some(icon) = content.icon {
        if standard == Standard::Fmi3 {
            zip.add_directory("terminalsAndIcons/", executable)?;
        }
        zip.start_file(standard.icon(), readable)?;
        zip.write_all(icon)?;
    }
    let mut folders: Vec<String> = Vec::new();
    let mut add_file =
        |zip: &mut ZipWriter<fs::File>, path: &str, bytes: &[u8]| -> zip::result::ZipResult<()> {
            // Each folder of the path once, before its first file.
            for (at, _) in path.match_indices('/') {
                let folder = &path[..=at];
                if !folders.iter().any(|f| f == folder) {
                    zip.add_directory(folder, executable)?;
                    folders.push(folder.to_owned());
                }
            }
            zip.start_file(path, readable)?;
            Ok(zip.write_all(bytes)?)
        };
    if let Some(documentation) = content.documentation {
        add_file(&mut zip, DOCUMENTATION, documentation)?;
    }
    let (documents, others): (Vec<&File>, Vec<&File>) =
        content.files.iter().partition(|f| f.path.starts_with("documentation/"));
    for file in documents {
        add_file(&mut zip, file.path, file.bytes)?;
    }
    zip.add_directory("binaries/", executable)?;
    for binary in binaries {
        zip.add_directory(format!("binaries/{}/", standard.folder(binary.platform)), executable)?;
        zip.start_file(binary_entry(standard, binary.platform, model_identifier), executable)?;
        zip.write_all(binary.bytes)?;
    }
    for file in others {
        add_file(&mut zip, file.path, file.bytes)?;
    }
    zip.finish()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Read;
    use tempfile::TempDir;

    const XML: &[u8] = b"<fmiModelDescription/>";
    const BINARY: &[u8] = b"\x7fELF not really a shared library";
    const DLL: &[u8] = b"MZ not really a DLL";
    const PNG: &[u8] = b"\x89PNG not really an image";
    const HTML: &[u8] = b"<!DOCTYPE html><title>M</title>";
    const CONTENT: Content =
        Content { model_description: XML, icon: Some(PNG), documentation: Some(HTML), files: &[] };

    fn package(dir: &TempDir) -> PathBuf {
        let out = dir.path().join("sub/dir/M.fmu");
        write_fmu(&out, Standard::Fmi2, &CONTENT, "M", &linux64()).unwrap();
        out
    }

    fn linux64() -> [Binary<'static>; 1] {
        [Binary { platform: crate::platform::host(), bytes: BINARY }]
    }

    #[test]
    fn archive_has_the_fmi_layout_deflated() {
        let dir = tempfile::tempdir().unwrap();
        let out = package(&dir);
        let mut archive = ZipArchive::new(fs::File::open(&out).unwrap()).unwrap();
        let names: Vec<_> = archive.file_names().collect();
        assert_eq!(
            names,
            [
                "modelDescription.xml",
                "model.png",
                "documentation/",
                "documentation/index.html",
                "binaries/",
                "binaries/linux64/",
                "binaries/linux64/M.so"
            ]
        );
        for (name, content) in [
            (MODEL_DESCRIPTION, XML),
            (ICON, PNG),
            (DOCUMENTATION, HTML),
            ("binaries/linux64/M.so", BINARY),
        ] {
            let mut entry = archive.by_name(name).unwrap();
            assert_eq!(entry.compression(), CompressionMethod::Deflated, "{name}");
            let mut bytes = Vec::new();
            entry.read_to_end(&mut bytes).unwrap();
            assert_eq!(bytes, content, "{name}");
        }
        assert!(archive.by_name("binaries/linux64/").unwrap().is_dir());
        // Only the FMU is left: the temporary file was renamed into place.
        let left: Vec<_> = fs::read_dir(out.parent().unwrap()).unwrap().collect();
        assert_eq!(left.len(), 1);
    }

    #[test]
    fn rewriting_replaces_the_fmu_and_extract_round_trips() {
        let dir = tempfile::tempdir().unwrap();
        fs::create_dir_all(dir.path().join("sub/dir")).unwrap();
        fs::write(dir.path().join("sub/dir/M.fmu"), b"stale").unwrap();
        let out = package(&dir);
        let unpacked = dir.path().join("unpacked");
        extract(&out, &unpacked).unwrap();
        assert_eq!(fs::read(unpacked.join(MODEL_DESCRIPTION)).unwrap(), XML);
        let entry = binary_entry(Standard::Fmi2, crate::platform::host(), "M");
        assert_eq!(fs::read(unpacked.join(entry)).unwrap(), BINARY);
        assert_eq!(fs::read(unpacked.join(ICON)).unwrap(), PNG);
        assert_eq!(fs::read(unpacked.join(DOCUMENTATION)).unwrap(), HTML);
    }

    #[test]
    fn icon_and_documentation_are_optional() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("M.fmu");
        let bare = Content { model_description: XML, icon: None, documentation: None, files: &[] };
        write_fmu(&out, Standard::Fmi2, &bare, "M", &linux64()).unwrap();
        let archive = ZipArchive::new(fs::File::open(&out).unwrap()).unwrap();
        let names: Vec<_> = archive.file_names().collect();
        assert_eq!(
            names,
            ["modelDescription.xml", "binaries/", "binaries/linux64/", "binaries/linux64/M.so"]
        );
    }

    #[test]
    fn more_files_go_with_their_folders_after_the_documentation_or_the_binaries() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("M.fmu");
        let files = [
            File { path: "extra/org.x/m.csv", bytes: b"1" },
            File { path: "documentation/licenses/license.txt", bytes: b"2" },
            File { path: "documentation/licenses/a-1/LICENSE", bytes: b"3" },
        ];
        let bare =
            Content { model_description: XML, icon: None, documentation: None, files: &files };
        write_fmu(&out, Standard::Fmi2, &bare, "M", &linux64()).unwrap();
        let mut archive = ZipArchive::new(fs::File::open(&out).unwrap()).unwrap();
        let names: Vec<_> = archive.file_names().collect();
        assert_eq!(
            names,
            [
                "modelDescription.xml",
                "documentation/",
                "documentation/licenses/",
                "documentation/licenses/license.txt",
                "documentation/licenses/a-1/",
                "documentation/licenses/a-1/LICENSE",
                "binaries/",
                "binaries/linux64/",
                "binaries/linux64/M.so",
                "extra/",
                "extra/org.x/",
                "extra/org.x/m.csv"
            ]
        );
        let mut bytes = Vec::new();
        archive.by_name("extra/org.x/m.csv").unwrap().read_to_end(&mut bytes).unwrap();
        assert_eq!(bytes, b"1");
    }

    #[test]
    fn each_platform_has_its_folder_and_its_library_name() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("M.fmu");
        let [linux, windows, _] = &crate::platform::PLATFORMS;
        let binaries =
            [Binary { platform: linux, bytes: BINARY }, Binary { platform: windows, bytes: DLL }];
        write_fmu(&out, Standard::Fmi2, &CONTENT, "M", &binaries).unwrap();
        let mut archive = ZipArchive::new(fs::File::open(&out).unwrap()).unwrap();
        let names: Vec<_> = archive.file_names().filter(|n| n.starts_with("binaries/")).collect();
        assert_eq!(
            names,
            [
                "binaries/",
                "binaries/linux64/",
                "binaries/linux64/M.so",
                "binaries/win64/",
                "binaries/win64/M.dll"
            ]
        );
        let mut bytes = Vec::new();
        archive.by_name("binaries/win64/M.dll").unwrap().read_to_end(&mut bytes).unwrap();
        assert_eq!(bytes, DLL);
    }

    #[test]
    fn an_fmi3_fmu_has_platform_tuples_and_its_icon_under_terminals_and_icons() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("M.fmu");
        // FMI 3.0 names the Linux folders by architecture: all three platforms fit one FMU.
        let binaries: Vec<Binary> = crate::platform::PLATFORMS
            .iter()
            .map(|platform| Binary { platform, bytes: BINARY })
            .collect();
        write_fmu(&out, Standard::Fmi3, &CONTENT, "M", &binaries).unwrap();
        let archive = ZipArchive::new(fs::File::open(&out).unwrap()).unwrap();
        let names: Vec<_> = archive.file_names().collect();
        assert_eq!(
            names,
            [
                "modelDescription.xml",
                "terminalsAndIcons/",
                "terminalsAndIcons/icon.png",
                "documentation/",
                "documentation/index.html",
                "binaries/",
                "binaries/x86_64-linux/",
                "binaries/x86_64-linux/M.so",
                "binaries/x86_64-windows/",
                "binaries/x86_64-windows/M.dll",
                "binaries/aarch64-linux/",
                "binaries/aarch64-linux/M.so"
            ]
        );
    }

    #[test]
    fn failed_write_leaves_no_temporary_file() {
        let dir = tempfile::tempdir().unwrap();
        // The target is an existing directory, so the final rename fails.
        let out = dir.path().join("M.fmu");
        fs::create_dir(&out).unwrap();
        fs::write(out.join("keep"), b"").unwrap();
        assert!(write_fmu(&out, Standard::Fmi2, &CONTENT, "M", &linux64()).is_err());
        let left: Vec<_> = fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(left.len(), 1);
    }
}
