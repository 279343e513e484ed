//! Builds the FibrePendulum library, packages it as an FMI 2.0 FMU for Model Exchange and
//! Co-Simulation (with an icon and HTML documentation generated from the model description) and
//! runs the packaged binary over the model's DefaultExperiment, as a master would. With
//! `--controller` it packages the closed-loop example's PD controller (`examples/pd_controller`)
//! instead. `--platforms` adds binaries for other platforms, cross-compiled (platform.rs).

// The host platform is x86_64 Linux (platform.rs), and the logger relies on the x86_64 SysV
// calling convention (see runner.rs).
#[cfg(not(all(target_os = "linux", target_arch = "x86_64")))]
compile_error!("fmu-build runs on x86_64 Linux only (it cross-compiles the other platforms)");

mod cargo_build;
mod darwin;
mod documentation;
mod error;
mod fmi2;
mod fmi3;
mod icon;
mod model;
mod package;
mod platform;
mod png;
mod runner;

use cargo_build::Binary;
use error::{Context, Error, Result};
use model::ModelDescription;
use package::Standard;
use platform::Platform;
use std::ffi::OsString;
use std::path::PathBuf;
use std::process::ExitCode;

const USAGE: &str = "\
Usage: cargo run --release -p fmu-build -- [--out PATH] [--n-masses N] [--no-run] [--controller]
                                           [--platforms LIST]

Builds the fibre-pendulum library in release mode, packages it with the modelDescription.xml its
build script generated (from modelDescription/modelDescription.xml), the icon model.png and
documentation/index.html (both generated from that model description) as an FMI 2.0 FMU for Model
Exchange and Co-Simulation, and beside it <name>-fmi3.fmu, the FMI 3.0 FMU of the same libraries
with the FMI 3.0 description the build script derived (not for --n-masses variants: its n_masses
is set in Configuration Mode), then loads the packaged FMI 2.0 binary and simulates the
DefaultExperiment.

Options:
  --out PATH    where to write the FMU (default: <target dir>/fmu/<modelIdentifier>.fmu; the
                FMI 3.0 one goes beside it as <stem>-fmi3.fmu)
  --n-masses N  a variant with N point masses per fibre by default (0: massless fibres): its own
                GUID, 8 N + 2 continuous states and 2 N + 2 event indicators; built in
                <target dir>/variants/n_masses-N (default: the source's n_masses)
  --no-run      package only; do not load and simulate the FMU
  --controller  package the closed-loop example's PD controller (the package pd-controller in
                examples/pd_controller, with its modelDescription.xml) as PdController.fmu
                instead; packages only
  --platforms LIST
                the binaries to pack: `host` (default: x86_64 Linux, built with this cargo),
                `all` (x86_64-linux, x86_64-windows, aarch64-linux, aarch64-darwin,
                x86_64-darwin) or platform names separated by commas (`darwin64`: both darwin
                ones). The foreign ones are cross-compiled with Debian's Rust and linkers (macOS:
                Zig), which .ci/cross-toolchains.sh installs. The FMI 3.0 FMU carries every one;
                FMI 2.0's binaries/darwin64 one universal library of both darwin ones;
                aarch64-linux shares FMI 2.0's binaries/linux64 with x86_64-linux, so the FMI 2.0
                FMU carries the first of the two (x86_64-linux if chosen), and
                `--platforms aarch64-linux --out PATH` builds the aarch64 FMI 2.0 FMU. The FMU is
                run only if it has the host's binary.
  --help        print this help";

#[derive(Debug, PartialEq)]
struct Options {
    out: Option<PathBuf>,
    n_masses: Option<usize>,
    no_run: bool,
    controller: bool,
    /// The platforms to build, the host's (if chosen) first.
    platforms: Vec<&'static Platform>,
}

impl Default for Options {
    fn default() -> Self {
        let platforms = vec![platform::host()];
        Self { out: None, n_masses: None, no_run: false, controller: false, platforms }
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
            Some("--controller") => options.controller = true,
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
    let binary = match (options.controller, options.n_masses) {
        (true, Some(_)) => {
            return Err(Error::new("--n-masses is for the pendulum, not --controller"))
        }
        (true, None) => Binary::Controller,
        (false, n_masses) => Binary::Pendulum { n_masses },
    };
    let mut xml_path = PathBuf::new();
    let mut xml = String::new();
    let mut fmi3_xml: Option<String> = None;
    let mut libraries = Vec::new();
    for platform in &options.platforms {
        let built = cargo_build::build_library(&root, &target_dir, binary, platform)?;
        let path = built.model_description;
        let text = std::fs::read_to_string(&path).context(format!("reading {}", path.display()))?;
        let text3 = match &built.fmi3_model_description {
            Some(p) => {
                Some(std::fs::read_to_string(p).context(format!("reading {}", p.display()))?)
            }
            None => None,
        };
        if xml_path.as_os_str().is_empty() {
            (xml_path, xml, fmi3_xml) = (path, text, text3);
        } else if text != xml || text3 != fmi3_xml {
            return Err(Error::new(format!(
                "{} differs from {}: the {} build generated another model description (FMI 2.0 \
                 or 3.0) than the {} build from the same sources",
                path.display(),
                xml_path.display(),
                platform.name,
                options.platforms[0].name
            )));
        }
        let bytes = std::fs::read(&built.library)
            .context(format!("reading {}", built.library.display()))?;
        libraries.push((*platform, bytes));
    }
    let model = ModelDescription::parse(&xml).context(xml_path.display())?;
    for (platform, bytes) in libraries.iter_mut().filter(|(p, _)| darwin::is_darwin(p)) {
        *bytes = darwin::finish(bytes, &model.model_identifier).context(platform.name)?;
    }
    // The pendulum's icon and documentation are drawn from its geometry and equations; the
    // controller's model description says all there is to say about it.
    let extras = match binary {
        Binary::Pendulum { .. } => {
            let description =
                documentation::Description::parse(&xml).context(xml_path.display())?;
            let geometry = description.geometry().context(format!("drawing {}", package::ICON))?;
            let icon = icon::render(&geometry);
            let html = description.html(&icon);
            Some((icon, html))
        }
        Binary::Controller => None,
    };
    let content = package::Content {
        model_description: xml.as_bytes(),
        icon: extras.as_ref().map(|(icon, _)| icon.as_slice()),
        documentation: extras.as_ref().map(|(_, html)| html.as_bytes()),
    };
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
    package::write_fmu(&fmu, Standard::Fmi2, &content, &model.model_identifier, &fmi2_binaries)?;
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
            let extras = (content.icon, content.documentation);
            fmi3::write_fmu(&fmu3, xml3, &model.model_identifier, extras, &binaries)?;
            let size = std::fs::metadata(&fmu3).context(fmu3.display())?.len();
            println!("FMI 3.0 FMU:      {} ({size} bytes)", fmu3.display());
        }
        (Some(_), Some(_)) => println!(
            "FMI 3.0 FMU:      not built for a variant (its n_masses is set in Configuration Mode)"
        ),
        (None, _) => {}
    }
    if options.no_run || binary == Binary::Controller {
        return Ok(());
    }
    if !options.platforms.contains(&platform::host()) {
        println!(
            "not run:          the FMU has no binary for this machine ({})",
            platform::host().name
        );
        return Ok(());
    }

    let report = runner::run(&fmu).context(format!("running {}", fmu.display()))?;
    print_summary(&report);
    Ok(())
}

fn print_summary(report: &runner::Report) {
    let e = &report.experiment;
    println!(
        "experiment:       start {} s, stop {} s, tolerance {:e}, step {:e} s",
        e.start, e.stop, e.tolerance, e.step
    );
    println!("steps:            {}", report.steps);
    let [phi, f_v1, f_v2] = report.ranges;
    println!(
        "phi:              min {:.4} deg (t = {:.3} s), max {:.4} deg (t = {:.3} s)",
        phi.min.value.to_degrees(),
        phi.min.time,
        phi.max.value.to_degrees(),
        phi.max.time
    );
    for (name, force) in [("F_v1", f_v1), ("F_v2", f_v2)] {
        let peak = force.max;
        println!("peak {name}:        {:.3} N (t = {:.3} s)", peak.value, peak.time);
    }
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
        assert!(options.no_run && !options.controller);
        assert!(parse(&["--controller"]).unwrap().unwrap().controller);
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
        assert!(parse(&["--frobnicate"]).is_err());
        assert!(parse(&["--n-masses", "51"]).is_err());
        assert!(parse(&["--n-masses", "-1"]).is_err());
        assert!(parse(&["--platforms"]).is_err());
        // A variant has no FMI 3.0 FMU to carry the second Linux library.
        assert!(parse(&["--n-masses", "2", "--platforms", "all"]).is_err());
        assert!(parse(&["--n-masses", "2", "--platforms", "aarch64"]).is_ok());
    }
}
