//! Builds a model package's library and packages it as an FMI 2.0 FMU for Model Exchange and
//! Co-Simulation and, where the package describes one, as an FMI 3.0 FMU beside it, with the
//! package's assets (model descriptions, icon, documentation prose: assets.rs), an HTML page
//! generated from the model description, the licenses of everything in the binary and, from a
//! run of the packaged binary over the DefaultExperiment as a master runs it, the FMU's
//! reference result (fmi-ls-ref). `--platforms` adds binaries for other platforms,
//! cross-compiled (platform.rs).

// The host platform is x86_64 Linux (platform.rs), and the logger relies on the x86_64 SysV
// calling convention (see runner.rs).
#[cfg(not(all(target_os = "linux", target_arch = "x86_64")))]
compile_error!("fmu-build runs on x86_64 Linux only (it cross-compiles the other platforms)");

mod assets;
mod cargo_build;
mod darwin;
mod documentation;
mod error;
mod fmi2;
mod fmi3;
mod licenses;
mod metadata;
mod model;
mod package;
mod platform;
mod reference;
mod runner;

use error::{Context, Error, Result};
use metadata::Selection;
use model::ModelDescription;
use package::Standard;
use platform::Platform;
use std::ffi::OsString;
use std::path::PathBuf;
use std::process::ExitCode;

const USAGE: &str = "\
Usage: cargo run --release -p fmu-build -- [--package NAME | --manifest-path PATH | --ALIAS]
                                           [--out PATH] [--n-masses N] [--no-run]
                                           [--platforms LIST]

Builds the library of a model package of this workspace in release mode and packages it as an
FMI 2.0 FMU for Model Exchange and Co-Simulation with its modelDescription.xml, and beside it
<name>-fmi3.fmu, the FMI 3.0 FMU of the same libraries, where the package has an FMI 3.0
description (not for --n-masses variants: its n_masses is set in Configuration Mode). Each FMU
carries the package's icon and documentation/index.html (generated from the model description
and the package's prose), documentation/licenses/ (every crate linked into the binary and Rust's
std, from `cargo metadata`) and extra/org.fmi-standard.fmi-ls-ref/ (the manifest and
<modelIdentifier>_out.csv, the DefaultExperiment's result of the packaged FMI 2.0 binary, run
through its C API as a master runs it). fmu-build/README.md says where a package keeps its files.

Options:
  --package NAME  the workspace member to package (default: the root package)
  --manifest-path PATH
                  the package of that Cargo.toml
  --ALIAS         a package by an alias of [workspace.metadata.fmu-build.aliases] in the
                  workspace's Cargo.toml
  --out PATH      where to write the FMU (default: <target dir>/fmu/<modelIdentifier>.fmu; the
                  FMI 3.0 one goes beside it as <stem>-fmi3.fmu)
  --n-masses N    a variant (an FMI 2.0 FMU with its own model description) of a package that
                  names variant-env in [package.metadata.fmu-build]: its build script reads N
                  from that variable; built in <target dir>/variants/n_masses-N
  --no-run        package only: no run, hence no reference result (extra/) in the FMUs
  --platforms LIST
                  the binaries to pack: `host` (default: x86_64 Linux, built with this cargo),
                  `all` (x86_64-linux, x86_64-windows, aarch64-linux, aarch64-darwin,
                  x86_64-darwin) or platform names separated by commas (`darwin64`: both darwin
                  ones). The foreign ones are cross-compiled with Debian's Rust and linkers
                  (macOS: Zig), which .ci/cross-toolchains.sh installs. The FMI 3.0 FMU carries
                  every one; FMI 2.0's binaries/darwin64 one universal library of both darwin
                  ones; aarch64-linux shares FMI 2.0's binaries/linux64 with x86_64-linux, so the
                  FMI 2.0 FMU carries the first of the two (x86_64-linux if chosen), and
                  `--platforms aarch64-linux --out PATH` builds the aarch64 FMI 2.0 FMU. The FMU
                  is run (and gets its reference result) only if it has the host's binary.
  --help          print this help";

#[derive(Debug, PartialEq)]
struct Options {
    out: Option<PathBuf>,
    n_masses: Option<usize>,
    no_run: bool,
    package: Selection,
    /// The platforms to build, the host's (if chosen) first.
    platforms: Vec<&'static Platform>,
}

impl Default for Options {
    fn default() -> Self {
        let platforms = vec![platform::host()];
        Self { out: None, n_masses: None, no_run: false, package: Selection::Root, platforms }
    }
}

/// Parses the arguments; `None` means help was asked for.
fn parse_args(args: impl IntoIterator<Item = OsString>) -> Result<Option<Options>> {
    let mut options = Options::default();
    let mut args = args.into_iter();
    while let Some(arg) = args.next() {
        match arg.to_str() {
            Some("--help" | "-h") => return Ok(None),
            Some("--no-run") => options.no_run = true,
            Some("--package") => {
                let name = args.next().ok_or_else(|| Error::new("--package needs a name"))?;
                let name = name.into_string().map_err(|_| Error::new("--package: not UTF-8"))?;
                options.package = Selection::Name(name);
            }
            Some("--manifest-path") => {
                let path = args.next().ok_or_else(|| Error::new("--manifest-path needs a path"))?;
                options.package = Selection::Manifest(path.into());
            }
            Some("--out") => {
                let path = args.next().ok_or_else(|| Error::new("--out needs a path"))?;
                options.out = Some(path.into());
            }
            Some("--platforms") => {
                let list = args.next().ok_or_else(|| Error::new("--platforms needs a list"))?;
                let list = list.to_str().ok_or_else(|| Error::new("--platforms: not UTF-8"))?;
                let mut platforms = platform::parse_list(list)?;
                // The host's build also writes the model description the others must match.
                platforms.sort_by_key(|p| *p != platform::host());
                options.platforms = platforms;
            }
            Some("--n-masses") => {
                let n = args.next().ok_or_else(|| Error::new("--n-masses needs a number"))?;
                let n = n.to_str().and_then(|n| n.parse().ok()).filter(|n| *n <= 50);
                let n = n.ok_or_else(|| Error::new("--n-masses needs an integer in 0..=50"))?;
                options.n_masses = Some(n);
            }
            // An alias, checked against the workspace's when the package is chosen.
            Some(alias) if alias.len() > 2 && alias.starts_with("--") && !alias.contains('=') => {
                options.package = Selection::Alias(alias[2..].to_owned());
            }
            _ => return Err(Error::new(format!("unknown argument {arg:?}"))),
        }
    }
    let fmi2 = platform::fmi2_platforms(&options.platforms);
    if options.n_masses.is_some() && fmi2.len() < options.platforms.len() {
        return Err(Error::new(
            "--n-masses builds an FMI 2.0 FMU only, which has one binaries/linux64 folder: build \
             the x86_64-linux and the aarch64-linux variant with --out paths of their own",
        ));
    }
    Ok(Some(options))
}

fn main() -> ExitCode {
    let options = match parse_args(std::env::args_os().skip(1)) {
        Ok(Some(options)) => options,
        Ok(None) => {
            println!("{USAGE}");
            return ExitCode::SUCCESS;
        }
        Err(error) => {
            eprintln!("error: {error}\n\n{USAGE}");
            return ExitCode::from(2);
        }
    };
    match run(&options) {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error}");
            ExitCode::FAILURE
        }
    }
}

fn run(options: &Options) -> Result<()> {
    let root = cargo_build::workspace_root();
    let target_dir = cargo_build::target_dir(&root)?;
    let package = metadata::select(&metadata::workspace(&root)?, &options.package)?;
    if options.n_masses.is_some() && package.variant_env.is_none() {
        return Err(Error::new(format!(
            "--n-masses: the package {} has no variants (no variant-env in its \
             [package.metadata.fmu-build])",
            package.name
        )));
    }
    let mut first: Option<(assets::Assets, String, Option<String>)> = None;
    let mut libraries = Vec::new();
    for platform in &options.platforms {
        let built =
            cargo_build::build_library(&root, &target_dir, &package, options.n_masses, platform)?;
        let found = assets::find(&package.dir, built.out_dir.as_deref())?;
        let read =
            |p: &PathBuf| std::fs::read_to_string(p).context(format!("reading {}", p.display()));
        let text = read(&found.model_description)?;
        let text3 = found.fmi3_model_description.as_ref().map(read).transpose()?;
        match &first {
            None => first = Some((found, text, text3)),
            Some((assets, xml, xml3)) if text != *xml || text3 != *xml3 => {
                return Err(Error::new(format!(
                    "{} differs from {}: the {} build generated another model description (FMI \
                     2.0 or 3.0) than the {} build from the same sources",
                    found.model_description.display(),
                    assets.model_description.display(),
                    platform.name,
                    options.platforms[0].name
                )));
            }
            Some(_) => {}
        }
        let bytes = std::fs::read(&built.library)
            .context(format!("reading {}", built.library.display()))?;
        libraries.push((*platform, bytes));
    }
    let (found, xml, fmi3_xml) = first.ok_or_else(|| Error::new("no platform to build"))?;
    let xml_path = &found.model_description;
    let model = ModelDescription::parse(&xml).context(xml_path.display())?;
    for (platform, bytes) in libraries.iter_mut().filter(|(p, _)| darwin::is_darwin(p)) {
        *bytes = darwin::finish(bytes, &model.model_identifier).context(platform.name)?;
    }
    let icon = assets::read(found.icon.as_ref())?;
    // Each FMU's page from its own model description (FMI 2.0, FMI 3.0).
    let prose = match &found.prose {
        Some((model_html, citation_html)) => Some((
            assets::read(Some(model_html))?.unwrap_or_default(),
            assets::read(citation_html.as_ref())?.unwrap_or_default(),
        )),
        None => None,
    };
    let page = |xml: &str, path: &dyn std::fmt::Display| -> Result<Option<String>> {
        let Some((model_html, citation_html)) = &prose else { return Ok(None) };
        let description = documentation::Description::parse(xml).context(path)?;
        let prose = documentation::Prose {
            model: &String::from_utf8_lossy(model_html),
            citation: &String::from_utf8_lossy(citation_html),
        };
        Ok(Some(description.html(icon.as_deref(), prose)))
    };
    let documentation = page(&xml, &xml_path.display())?;
    let platforms: Vec<&Platform> = options.platforms.to_vec();
    let mut files = licenses::files(&root, &package, &platforms)?;
    let fmu = match &options.out {
        Some(out) => out.clone(),
        None => target_dir.join("fmu").join(format!("{}.fmu", model.model_identifier)),
    };
    let binaries: Vec<package::Binary> =
        libraries.iter().map(|(platform, bytes)| package::Binary { platform, bytes }).collect();
    // FMI 2.0 has one folder for both 64-bit Linux libraries: it gets the first chosen.
    let fmi2 = platform::fmi2_platforms(&options.platforms);
    let fmi2_binaries: Vec<package::Binary> =
        binaries.iter().filter(|b| fmi2.contains(&b.platform)).copied().collect();
    let universal = darwin::universal(&fmi2_binaries)?;
    let fmi2_binaries = darwin::merged(&fmi2_binaries, universal.as_deref());
    let write_fmi2 = |files: &[(String, Vec<u8>)]| {
        let files: Vec<package::File> =
            files.iter().map(|(path, bytes)| package::File { path, bytes }).collect();
        let content = package::Content {
            model_description: xml.as_bytes(),
            icon: icon.as_deref(),
            documentation: documentation.as_ref().map(String::as_bytes),
            files: &files,
        };
        package::write_fmu(&fmu, Standard::Fmi2, &content, &model.model_identifier, &fmi2_binaries)
    };
    write_fmi2(&files)?;
    // The reference result is the packaged FMU's own run: packaged first, run, packaged again
    // with the result (the same bytes otherwise).
    let host = options.platforms.contains(&platform::host());
    let report = if options.no_run || !host {
        None
    } else {
        let report = runner::run(&fmu).context(format!("running {}", fmu.display()))?;
        files.extend(reference::files(&model.model_identifier, &report));
        write_fmi2(&files)?;
        Some(report)
    };
    let size = std::fs::metadata(&fmu).context(fmu.display())?.len();
    println!("FMU:              {} ({size} bytes)", fmu.display());
    let folders: Vec<String> =
        fmi2.iter().map(|p| format!("{} ({})", p.fmi2_folder, p.name)).collect();
    println!("binaries:         {}", folders.join(", "));
    for platform in options.platforms.iter().filter(|&&p| !fmi2.contains(&p)) {
        println!(
            "FMI 3.0 only:     {} (FMI 2.0's binaries/{} holds another; --platforms {} --out \
             PATH builds its FMI 2.0 FMU)",
            platform.name, platform.fmi2_folder, platform.name
        );
    }
    // The FMI 3.0 FMU runs any n_masses (a structural parameter): built with the default
    // library only, not for the FMI 2.0 variants of --n-masses.
    match (&fmi3_xml, options.n_masses) {
        (Some(xml3), None) => {
            let fmu3 = fmi3::path_beside(&fmu);
            let files: Vec<package::File> =
                files.iter().map(|(path, bytes)| package::File { path, bytes }).collect();
            let documentation = page(xml3, &"the FMI 3.0 model description")?;
            let extras = (icon.as_deref(), documentation.as_ref().map(String::as_bytes));
            fmi3::write_fmu(&fmu3, xml3, &model.model_identifier, extras, &files, &binaries)?;
            let size = std::fs::metadata(&fmu3).context(fmu3.display())?.len();
            println!("FMI 3.0 FMU:      {} ({size} bytes)", fmu3.display());
        }
        (Some(_), Some(_)) => println!(
            "FMI 3.0 FMU:      not built for a variant (its n_masses is set in Configuration Mode)"
        ),
        (None, _) => {}
    }
    println!("licenses:         {}/license.spdx, license.txt", licenses::FOLDER);
    match report {
        Some(report) => print_summary(&report),
        None if options.no_run => {
            println!("not run:          --no-run (so no reference result in {})", reference::FOLDER)
        }
        None => println!(
            "not run:          the FMU has no binary for this machine ({}), so no reference \
             result in {}",
            platform::host().name,
            reference::FOLDER
        ),
    }
    Ok(())
}

fn print_summary(report: &runner::Report) {
    let e = &report.experiment;
    println!(
        "experiment:       start {} s, stop {} s, tolerance {:e}, step {:e} s",
        e.start, e.stop, e.tolerance, e.step
    );
    println!("steps:            {}", report.steps);
    // The first outputs of the model description, as a glance at the run.
    for (output, range) in report.outputs.iter().zip(&report.ranges).take(4) {
        println!(
            "{:<17} min {:.6e} (t = {:.3} s), max {:.6e} (t = {:.3} s)",
            format!("{}:", output.name),
            range.min.value,
            range.min.time,
            range.max.value,
            range.max.time
        );
    }
    println!(
        "reference:        {} rows of time and {} outputs, every {} steps ({})",
        report.rows.len(),
        report.outputs.len(),
        report.every,
        reference::FOLDER
    );
    let wall = report.wall_time.as_secs_f64();
    println!("wall time:        {wall:.3} s (simulation loop)");
    println!("real-time factor: {:.1} (simulated time / wall time)", (e.stop - e.start) / wall);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(args: &[&str]) -> Result<Option<Options>> {
        parse_args(args.iter().map(OsString::from))
    }

    #[test]
    fn parses_the_flags() {
        assert_eq!(parse(&[]).unwrap(), Some(Options::default()));
        let options = parse(&["--no-run", "--out", "x/y.fmu", "--n-masses", "0"]).unwrap().unwrap();
        assert_eq!(options.out, Some(PathBuf::from("x/y.fmu")));
        assert_eq!(options.n_masses, Some(0));
        assert!(options.no_run);
        assert_eq!(options.package, Selection::Root);
        let package = |args: &[&str]| parse(args).unwrap().unwrap().package;
        assert_eq!(package(&["--package", "m"]), Selection::Name("m".into()));
        assert_eq!(
            package(&["--manifest-path", "a/Cargo.toml"]),
            Selection::Manifest("a/Cargo.toml".into())
        );
        assert_eq!(package(&["--x"]), Selection::Alias("x".into()));
        let names = |args: &[&str]| -> Vec<&str> {
            parse(args).unwrap().unwrap().platforms.iter().map(|p| p.name).collect()
        };
        assert_eq!(names(&[]), ["x86_64-linux"]);
        assert_eq!(names(&["--platforms", "win64,linux64"]), ["x86_64-linux", "x86_64-windows"]);
        assert_eq!(names(&["--platforms", "aarch64"]), ["aarch64-linux"]);
        // The host's first (the FMI 2.0 FMU's linux64 gets it), the others in the order given.
        let all =
            ["x86_64-linux", "aarch64-linux", "x86_64-windows", "aarch64-darwin", "x86_64-darwin"];
        assert_eq!(names(&["--platforms", "aarch64,all"]), all);
        assert_eq!(parse(&["--out", "a", "--help"]).unwrap(), None);
    }

    #[test]
    fn rejects_bad_arguments() {
        assert!(parse(&["--out"]).is_err());
        assert!(parse(&["--package"]).is_err());
        assert!(parse(&["frobnicate"]).is_err());
        assert!(parse(&["--a=b"]).is_err());
        assert!(parse(&["--n-masses", "51"]).is_err());
        assert!(parse(&["--n-masses", "-1"]).is_err());
        assert!(parse(&["--platforms"]).is_err());
        // A variant has no FMI 3.0 FMU to carry the second Linux library.
        assert!(parse(&["--n-masses", "2", "--platforms", "all"]).is_err());
        assert!(parse(&["--n-masses", "2", "--platforms", "aarch64"]).is_ok());
    }
}
