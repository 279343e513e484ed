//! The platforms an FMU can carry a binary for, and how each one's library is built.
//!
//! One table row per platform; the FMI 3.0 folder of each is data already, for the FMI 3.0 FMU.

use crate::error::{Error, Result};
use std::path::Path;

/// How a platform's library is compiled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Toolchain {
    /// The cargo that runs fmu-build, for the machine it runs on.
    Host,
    /// Debian's Rust (rustc-web) with the C linker of the target and the target's std: Debian's
    /// package (`libstd-rust-web-dev:<arch>`) where it has one, else rebuilt from rust-web-src
    /// with `-Zbuild-std` (Windows: Debian packages a Windows std only for rustc 1.63).
    Debian { linker: &'static str, std: Std },
    /// Debian's Rust with std rebuilt, linked by Zig through cargo-zigbuild, the linked library
    /// then edited into the shipped one (darwin.rs: macOS).
    Zig,
}

/// Where a cross build's std comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Std {
    /// Debian's package for the target's architecture (multiarch), named here.
    Package(&'static str),
    /// Rebuilt with the library from rust-web-src.
    Rebuilt,
}

/// A platform of the FMI standard's `binaries/` folder.
#[derive(Debug, PartialEq, Eq)]
pub struct Platform {
    /// The name on the command line: FMI 3.0's platform tuple (`<arch>-<os>`).
    pub name: &'static str,
    /// Further names accepted on the command line.
    pub aliases: &'static [&'static str],
    /// The folder under `binaries/` in an FMI 2.0 FMU. FMI 2.0 names only `win32`, `win64`,
    /// `linux32`, `linux64`, `darwin32` and `darwin64` (section 2.3), by word size and not by
    /// architecture; fmpy 0.3.32 and FMI Library load (and fmpy compiles into) `linux64` on 64-bit
    /// ARM Linux too, so that is the folder an FMI 2.0 importer on aarch64 opens.
    pub fmi2_folder: &'static str,
    /// The folder under `binaries/` in an FMI 3.0 FMU (FMI 3.0, 2.5.1.4: the platform tuple).
    pub fmi3_folder: &'static str,
    /// The Rust target triple.
    pub rust_target: &'static str,
    /// The file name of a library called `name`, as the target's linker writes it.
    pub library_prefix: &'static str,
    pub library_extension: &'static str,
    pub toolchain: Toolchain,
}

/// Every platform fmu-build can build besides the darwin ones (`crate::darwin::PLATFORMS`; all
/// of them: [`all`]). The first is the machine fmu-build runs on.
pub const PLATFORMS: [Platform; 3] = [
    Platform {
        name: "x86_64-linux",
        aliases: &["linux64", "host"],
        fmi2_folder: "linux64",
        fmi3_folder: "x86_64-linux",
        rust_target: "x86_64-unknown-linux-gnu",
        library_prefix: "lib",
        library_extension: "so",
        toolchain: Toolchain::Host,
    },
    Platform {
        name: "x86_64-windows",
        aliases: &["win64"],
        fmi2_folder: "win64",
        fmi3_folder: "x86_64-windows",
        rust_target: "x86_64-pc-windows-gnu",
        library_prefix: "",
        library_extension: "dll",
        toolchain: Toolchain::Debian { linker: "x86_64-w64-mingw32-gcc-posix", std: Std::Rebuilt },
    },
    Platform {
        name: "aarch64-linux",
        aliases: &["aarch64"],
        fmi2_folder: "linux64",
        fmi3_folder: "aarch64-linux",
        rust_target: "aarch64-unknown-linux-gnu",
        library_prefix: "lib",
        library_extension: "so",
        toolchain: Toolchain::Debian {
            linker: "aarch64-linux-gnu-gcc",
            std: Std::Package("libstd-rust-web-dev:arm64"),
        },
    },
];

/// Every platform fmu-build can build, in the order of `all`.
pub fn all() -> impl Iterator<Item = &'static Platform> {
    PLATFORMS.iter().chain(&crate::darwin::PLATFORMS)
}

/// The platform fmu-build runs on (fmu-build compiles for x86_64 Linux only, see main.rs).
pub fn host() -> &'static Platform {
    &PLATFORMS[0]
}

/// The script of the project that installs the cross toolchains (with apt).
pub const INSTALL_SCRIPT: &str = ".ci/cross-toolchains.sh";

/// Debian's Rust, the std source it rebuilds for a target and where its std packages go.
pub(crate) const DEBIAN_RUSTC: &str = "/usr/bin/rustc";
pub(crate) const DEBIAN_CARGO: &str = "/usr/bin/cargo";
pub(crate) const DEBIAN_STD_SOURCE: &str = "/usr/lib/rustlib/src/rust/library/std/Cargo.toml";
const DEBIAN_RUSTLIB: &str = "/usr/lib/rustlib";

impl Platform {
    /// The file name of the library `crate_name` on this platform.
    pub fn library_file(&self, crate_name: &str) -> String {
        format!("{}{crate_name}.{}", self.library_prefix, self.library_extension)
    }

    /// Checks that this platform's toolchain is installed; the error says what to install.
    pub fn check_toolchain(&self, on_path: impl Fn(&str) -> bool) -> Result<()> {
        let (linker, std) = match self.toolchain {
            Toolchain::Host => return Ok(()),
            Toolchain::Zig => return crate::darwin::check_toolchain(self, on_path),
            Toolchain::Debian { linker, std } => (linker, std),
        };
        let std = match std {
            Std::Rebuilt => (Path::new(DEBIAN_STD_SOURCE).is_file(), "rust-web-src"),
            Std::Package(package) => {
                let dir = Path::new(DEBIAN_RUSTLIB).join(self.rust_target).join("lib");
                (dir.is_dir(), package)
            }
        };
        let missing: Vec<&str> = [
            (Path::new(DEBIAN_RUSTC).is_file(), "rustc-web"),
            (Path::new(DEBIAN_CARGO).is_file(), "cargo-web"),
            std,
            (on_path(linker), self.linker_package()),
        ]
        .into_iter()
        .filter_map(|(found, package)| (!found).then_some(package))
        .collect();
        if missing.is_empty() {
            return Ok(());
        }
        Err(Error::new(format!(
            "the {} binary needs Debian's Rust 1.96 with a std for {} and the linker {linker}, \
             which are not installed: run `{INSTALL_SCRIPT}` (as root, or it uses sudo), or \
             `apt-get install {}`",
            self.name,
            self.rust_target,
            missing.join(" ")
        )))
    }

    /// The Debian package of this platform's linker.
    fn linker_package(&self) -> &'static str {
        match self.rust_target {
            "x86_64-pc-windows-gnu" => "gcc-mingw-w64-x86-64-posix",
            "aarch64-unknown-linux-gnu" => "gcc-aarch64-linux-gnu",
            _ => "a C compiler for the target",
        }
    }

    /// The command line and environment of cargo for this platform, besides `build --release`.
    pub fn cargo(&self) -> CargoInvocation {
        match self.toolchain {
            Toolchain::Host => CargoInvocation {
                program: std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into()),
                args: vec![],
                env: vec![],
            },
            Toolchain::Debian { linker, std } => {
                let linker_var = format!(
                    "CARGO_TARGET_{}_LINKER",
                    self.rust_target.to_uppercase().replace('-', "_")
                );
                let mut args = vec!["--target".to_string(), self.rust_target.into()];
                let mut env = vec![
                    ("RUSTC".to_string(), DEBIAN_RUSTC.to_string()),
                    (linker_var, linker.into()),
                ];
                if std == Std::Rebuilt {
                    args.push("-Zbuild-std=std,panic_unwind".into());
                    // -Zbuild-std is unstable; Debian's stable Rust allows it with this.
                    env.push(("RUSTC_BOOTSTRAP".into(), "1".into()));
                }
                CargoInvocation { program: DEBIAN_CARGO.into(), args, env }
            }
            Toolchain::Zig => crate::darwin::cargo(self),
        }
    }
}

/// What to run for one platform's `cargo build`.
#[derive(Debug)]
pub struct CargoInvocation {
    pub program: std::ffi::OsString,
    /// Arguments after `cargo build --release ...`.
    pub args: Vec<String>,
    pub env: Vec<(String, String)>,
}

/// Parses `--platforms`: `host`, `all`, or names (or aliases) separated by commas. `all` is every
/// platform, `darwin64` both darwin ones. Two platforms may share an FMI 2.0 folder (x86_64-linux and aarch64-linux:
/// `linux64`); [`fmi2_platforms`] says which of them the FMI 2.0 FMU carries.
pub fn parse_list(list: &str) -> Result<Vec<&'static Platform>> {
    let mut chosen: Vec<&'static Platform> = Vec::new();
    for name in list.split(',').map(str::trim) {
        let platforms: Vec<&'static Platform> = if name == "all" {
            all().collect()
        } else if name == "darwin64" {
            crate::darwin::PLATFORMS.iter().collect()
        } else {
            let platform = all()
                .find(|p| p.name == name || p.aliases.contains(&name))
                .ok_or_else(|| Error::new(unknown(name)))?;
            vec![platform]
        };
        for platform in platforms {
            if !chosen.contains(&platform) {
                chosen.push(platform);
            }
        }
    }
    Ok(chosen)
}

/// The platforms of `chosen` whose library goes into the FMI 2.0 FMU: the first one for each
/// FMI 2.0 folder (fmu-build puts the host's first). FMI 2.0 names Linux folders by word size
/// only, and importers on x86_64 and aarch64 both open `linux64`, so one FMI 2.0 FMU cannot
/// carry both Linux libraries; the FMI 3.0 FMU (platform tuples) carries every one of `chosen`.
/// The darwin libraries all go into `darwin64`'s one universal file (`crate::darwin::universal`).
pub fn fmi2_platforms<'a>(chosen: &[&'a Platform]) -> Vec<&'a Platform> {
    let mut kept: Vec<&'a Platform> = Vec::new();
    for platform in chosen {
        let universal = crate::darwin::is_darwin(platform);
        if universal || !kept.iter().any(|k| k.fmi2_folder == platform.fmi2_folder) {
            kept.push(platform);
        }
    }
    kept
}

/// The message for a platform not in the table.
fn unknown(name: &str) -> String {
    format!("unknown platform {name:?}; known: {}, all, darwin64 (both darwin ones)", names())
}

/// The platform names, with their aliases and folders, for help and error messages.
pub fn names() -> String {
    let rows: Vec<String> = all()
        .map(|p| {
            format!(
                "{} ({}; FMI 2.0 binaries/{}, FMI 3.0 binaries/{})",
                p.name,
                p.aliases.join(", "),
                p.fmi2_folder,
                p.fmi3_folder
            )
        })
        .collect();
    rows.join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names_of(list: &str) -> Vec<&'static str> {
        parse_list(list).unwrap().iter().map(|p| p.name).collect()
    }

    #[test]
    fn parses_names_aliases_and_all() {
        assert_eq!(names_of("host"), ["x86_64-linux"]);
        assert_eq!(names_of("linux64,win64"), ["x86_64-linux", "x86_64-windows"]);
        assert_eq!(names_of("x86_64-windows, linux64, win64"), ["x86_64-windows", "x86_64-linux"]);
        let all =
            ["x86_64-linux", "x86_64-windows", "aarch64-linux", "aarch64-darwin", "x86_64-darwin"];
        assert_eq!(names_of("all"), all);
        assert_eq!(names_of("darwin64"), ["aarch64-darwin", "x86_64-darwin"]);
        assert_eq!(names_of("x86_64-macos,aarch64-darwin"), ["x86_64-darwin", "aarch64-darwin"]);
        assert_eq!(names_of("all,aarch64-linux,win64"), names_of("all"));
        assert_eq!(names_of("aarch64"), ["aarch64-linux"]);
    }

    #[test]
    fn the_fmi2_fmu_carries_the_first_library_of_each_folder() {
        let fmi2 = |list: &str| -> Vec<&str> {
            fmi2_platforms(&parse_list(list).unwrap()).iter().map(|p| p.name).collect()
        };
        // Both darwin libraries: darwin64 holds one universal file of the two.
        let fmi2_all = ["x86_64-linux", "x86_64-windows", "aarch64-darwin", "x86_64-darwin"];
        assert_eq!(fmi2("all"), fmi2_all);
        assert_eq!(fmi2("linux64,aarch64"), ["x86_64-linux"]);
        assert_eq!(fmi2("aarch64,win64"), ["aarch64-linux", "x86_64-windows"]);
    }

    #[test]
    fn refuses_unknown_names() {
        let error = parse_list("darwin32").unwrap_err().to_string();
        assert!(error.contains("unknown platform \"darwin32\""), "{error}");
        assert!(error.contains("aarch64-darwin"), "{error}");
        assert!(parse_list("win32").is_err());
    }

    #[test]
    fn library_files_and_cross_cargo_settings() {
        let [linux, windows, arm] = &PLATFORMS;
        assert_eq!(linux.library_file("m"), "libm.so");
        assert_eq!(windows.library_file("m"), "m.dll");
        assert_eq!(arm.library_file("m"), "libm.so");
        let cargo = arm.cargo();
        assert_eq!(cargo.program, "/usr/bin/cargo");
        assert!(cargo.args.contains(&"aarch64-unknown-linux-gnu".to_string()));
        let linker = (
            "CARGO_TARGET_AARCH64_UNKNOWN_LINUX_GNU_LINKER".into(),
            "aarch64-linux-gnu-gcc".into(),
        );
        assert!(cargo.env.contains(&linker), "{:?}", cargo.env);
        assert!(!cargo.args.iter().any(|a| a.starts_with("-Zbuild-std")), "Debian's arm64 std");
        assert!(windows.cargo().args.contains(&"-Zbuild-std=std,panic_unwind".to_string()));
        assert!(linux.cargo().args.is_empty());
    }

    #[test]
    fn a_missing_toolchain_says_what_to_install() {
        let error = PLATFORMS[1].check_toolchain(|_| false).unwrap_err().to_string();
        assert!(error.contains(INSTALL_SCRIPT), "{error}");
        assert!(error.contains("gcc-mingw-w64-x86-64-posix"), "{error}");
        assert!(host().check_toolchain(|_| false).is_ok());
    }
}
