//! Runs a packaged FMU through its C API, as a co-simulation master does.

use crate::error::{Context, Error, Result};
use crate::fmi2::{self, Api, CallbackFunctions, CallbackLogger, Component, Status};
use crate::model::{Experiment, ModelDescription, Output};
use crate::package;
use std::borrow::Cow;
use std::ffi::{c_char, CStr, CString};
use std::fmt::{Display, Write as _};
use std::io::Write as _;
use std::os::unix::ffi::OsStrExt;
use std::path::Path;
use std::time::{Duration, Instant};

/// The most intervals between the rows of the recorded result ([`Report::rows`]): every k-th
/// communication point is kept, the smallest k that stays within it (a 10 s experiment of 1 ms
/// steps: every 10th, 1,001 rows).
pub const MAX_INTERVALS: usize = 1000;

/// Log categories switched off after instantiating with logging on, where declared: they log
/// every call, which would flood stderr and slow the loop down.
const VERBOSE_LOG_CATEGORIES: [&str; 1] = ["logCalls"];

/// What one run over the DefaultExperiment produced.
pub struct Report {
    pub experiment: Experiment,
    pub steps: usize,
    /// Time spent in the fmi2DoStep/fmi2GetReal loop.
    pub wall_time: Duration,
    /// The Real outputs, in the order of the model description.
    pub outputs: Vec<Output>,
    /// Per output, initial values included, over every communication point.
    pub ranges: Vec<Range>,
    /// Rows are kept at every `every`-th communication point and at the stop time.
    pub every: usize,
    /// The time and the outputs at the start and every `every`-th communication point.
    pub rows: Vec<(f64, Vec<f64>)>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    pub time: f64,
    pub value: f64,
}

/// The smallest and the largest sample of one output.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    pub min: Sample,
    pub max: Sample,
}

impl Range {
    const EMPTY: Self = Self {
        min: Sample { time: f64::NAN, value: f64::INFINITY },
        max: Sample { time: f64::NAN, value: f64::NEG_INFINITY },
    };

    fn include(&mut self, sample: Sample) {
        if sample.value < self.min.value {
            self.min = sample;
        }
        if sample.value > self.max.value {
            self.max = sample;
        }
    }
}

/// Extracts the FMU at `fmu` into a temp dir and simulates its DefaultExperiment from there.
pub fn run(fmu: &Path) -> Result<Report> {
    let dir = tempfile::Builder::new()
        .prefix("fmu-build-run")
        .tempdir()
        .context("creating a temp dir to extract the FMU into")?;
    package::extract(fmu, dir.path())?;
    let xml_path = dir.path().join(package::MODEL_DESCRIPTION);
    let xml =
        std::fs::read_to_string(&xml_path).context(format!("reading {}", xml_path.display()))?;
    let model = ModelDescription::parse(&xml).context("the FMU's modelDescription.xml")?;
    let binary = dir.path().join(package::binary_entry(
        package::Standard::Fmi2,
        crate::platform::host(),
        &model.model_identifier,
    ));
    let library = fmi2::open(&binary)?;
    // SAFETY: the binary is an FMI 2.0 one, as its model description says; `api` is declared
    // after `library`, so it goes out of scope before the library is closed.
    let api = unsafe { Api::load(&library)? };
    check_platform(&api)?;
    let resources = file_uri(&dir.path().join("resources"));
    simulate(&api, &model, &resources)
}

fn simulate(api: &Api, model: &ModelDescription, resource_uri: &str) -> Result<Report> {
    let outputs = model.outputs();
    let value_references: Vec<_> = outputs.iter().map(|o| o.value_reference).collect();
    let names: Vec<&str> = outputs.iter().map(|o| o.name.as_str()).collect();
    let experiment = model.experiment;
    let mut instance = Instance::new(api, &model.model_identifier, &model.guid, resource_uri)?;
    let verbose: Vec<&str> = model
        .log_categories
        .iter()
        .map(String::as_str)
        .filter(|c| VERBOSE_LOG_CATEGORIES.contains(c))
        .collect();
    if !verbose.is_empty() {
        instance.set_debug_logging(false, &verbose)?;
    }
    instance.setup_experiment(&experiment)?;
    instance.call("fmi2EnterInitializationMode", api.enter_initialization_mode)?;
    instance.call("fmi2ExitInitializationMode", api.exit_initialization_mode)?;

    let mut ranges = vec![Range::EMPTY; outputs.len()];
    let mut values = vec![0.0; outputs.len()];
    instance.get_real(&value_references, &mut values)?;
    record(&mut ranges, &names, experiment.start, &values)?;
    let steps = step_count(&experiment);
    let every = steps.div_ceil(MAX_INTERVALS).max(1);
    let mut rows = Vec::with_capacity(steps / every + 2);
    rows.push((experiment.start, values.clone()));
    let began = Instant::now();
    for i in 0..steps {
        let (time, next) = (
            communication_point(&experiment, steps, i),
            communication_point(&experiment, steps, i + 1),
        );
        instance.do_step(time, next - time)?;
        instance.get_real(&value_references, &mut values)?;
        record(&mut ranges, &names, next, &values)?;
        if (i + 1) % every == 0 || i + 1 == steps {
            rows.push((next, values.clone()));
        }
    }
    let wall_time = began.elapsed();
    instance.call("fmi2Terminate", api.terminate)?;
    drop(instance); // fmi2FreeInstance
    Ok(Report { experiment, steps, wall_time, outputs, ranges, every, rows })
}

/// Adds the outputs at `time` to their ranges; a non-finite output is an error.
fn record(ranges: &mut [Range], names: &[&str], time: f64, outputs: &[f64]) -> Result<()> {
    for ((range, name), &value) in ranges.iter_mut().zip(names).zip(outputs) {
        if !value.is_finite() {
            return Err(Error::new(format!("{name} is {value} at t = {time} s")));
        }
        range.include(Sample { time, value });
    }
    Ok(())
}

/// The number of steps of `experiment.step` that reach its stop time (the last may be shorter).
fn step_count(experiment: &Experiment) -> usize {
    let exact = (experiment.stop - experiment.start) / experiment.step;
    let nearest = exact.round();
    let steps =
        if (exact - nearest).abs() <= 1e-9 * nearest.max(1.0) { nearest } else { exact.ceil() };
    steps.max(1.0) as usize
}

/// The `i`th of `steps + 1` communication points, computed from the start to avoid drift.
fn communication_point(experiment: &Experiment, steps: usize, i: usize) -> f64 {
    if i >= steps {
        experiment.stop
    } else {
        (experiment.start + i as f64 * experiment.step).min(experiment.stop)
    }
}

/// A `file://` URI for an absolute path, percent-encoding all but unreserved characters and '/'.
fn file_uri(path: &Path) -> String {
    let mut uri = String::from("file://");
    for &byte in path.as_os_str().as_bytes() {
        if byte.is_ascii_alphanumeric() || b"/-._~".contains(&byte) {
            uri.push(char::from(byte));
        } else {
            let _ = write!(uri, "%{byte:02X}");
        }
    }
    uri
}

fn check_platform(api: &Api) -> Result<()> {
    for (name, function, expected) in [
        ("fmi2GetTypesPlatform", api.get_types_platform, "default"),
        ("fmi2GetVersion", api.get_version, "2.0"),
    ] {
        // SAFETY: both functions take no arguments and return a static string or NULL.
        let found = unsafe { c_text(function()) };
        if found != expected {
            return Err(Error::new(format!("{name} returned {found:?}, not {expected:?}")));
        }
    }
    Ok(())
}

/// An instantiated FMU; frees the component on drop unless the FMU reported fmi2Fatal.
struct Instance<'a> {
    api: &'a Api,
    component: Component,
    fatal: bool,
    // Kept alive for as long as the component: the FMU may keep pointers to them.
    _callbacks: Box<CallbackFunctions>,
    _strings: [CString; 3],
}

impl<'a> Instance<'a> {
    fn new(api: &'a Api, name: &str, guid: &str, resource_uri: &str) -> Result<Self> {
        let strings = [name, guid, resource_uri].map(CString::new);
        let [Ok(name), Ok(guid), Ok(resource_uri)] = strings else {
            return Err(Error::new("instance name, GUID or resource URI contains a NUL byte"));
        };
        let callbacks = Box::new(CallbackFunctions {
            logger: logger(),
            allocate_memory: libc::calloc,
            free_memory: libc::free,
            step_finished: None,
            component_environment: std::ptr::null_mut(),
        });
        // SAFETY: the arguments follow fmi2Instantiate's contract; the strings and callbacks live
        // in the returned Instance, so they outlive the component.
        let component = unsafe {
            (api.instantiate)(
                name.as_ptr(),
                fmi2::CO_SIMULATION,
                guid.as_ptr(),
                resource_uri.as_ptr(),
                &*callbacks,
                fmi2::FALSE,
                fmi2::TRUE,
            )
        };
        if component.is_null() {
            return Err(Error::new("fmi2Instantiate returned NULL"));
        }
        Ok(Self {
            api,
            component,
            fatal: false,
            _callbacks: callbacks,
            _strings: [name, guid, resource_uri],
        })
    }

    fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<()> {
        let names = categories
            .iter()
            .map(|c| CString::new(*c).context("log category"))
            .collect::<Result<Vec<_>>>()?;
        let pointers: Vec<*const c_char> = names.iter().map(|c| c.as_ptr()).collect();
        let on = if on { fmi2::TRUE } else { fmi2::FALSE };
        // SAFETY: `component` is live; `pointers` holds `len` valid C strings, all alive (in
        // `names`) for the call.
        let status = unsafe {
            (self.api.set_debug_logging)(self.component, on, pointers.len(), pointers.as_ptr())
        };
        self.check(status, format_args!("fmi2SetDebugLogging({categories:?})"))
    }

    fn setup_experiment(&mut self, e: &Experiment) -> Result<()> {
        let on = fmi2::TRUE;
        // SAFETY: `component` is live (freed only on drop); all arguments are plain values.
        let status = unsafe {
            (self.api.setup_experiment)(self.component, on, e.tolerance, e.start, on, e.stop)
        };
        self.check(status, "fmi2SetupExperiment")
    }

    /// Calls one of the functions that take only the component.
    fn call(
        &mut self,
        name: &str,
        function: unsafe extern "C" fn(Component) -> Status,
    ) -> Result<()> {
        // SAFETY: `function` was resolved from the FMU's library, which outlives `self`, and
        // `component` is live.
        let status = unsafe { function(self.component) };
        self.check(status, name)
    }

    fn do_step(&mut self, time: f64, step: f64) -> Result<()> {
        // SAFETY: `component` is live; all arguments are plain values.
        let status = unsafe { (self.api.do_step)(self.component, time, step, fmi2::TRUE) };
        self.check(status, format_args!("fmi2DoStep(t = {time} s, h = {step} s)"))
    }

    fn get_real(&mut self, vrs: &[fmi2::ValueReference], values: &mut [f64]) -> Result<()> {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: `component` is live and both arrays hold `vrs.len()` elements.
        let status = unsafe {
            (self.api.get_real)(self.component, vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
        };
        self.check(status, "fmi2GetReal")
    }

    fn check(&mut self, status: Status, call: impl Display) -> Result<()> {
        if status == fmi2::OK {
            return Ok(());
        }
        self.fatal |= status == fmi2::FATAL;
        let name = fmi2::status_name(status);
        Err(Error::new(format!("{call} returned {name} ({status})")))
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        // After fmi2Fatal no FMI function may be called, fmi2FreeInstance included.
        if !self.fatal {
            // SAFETY: `component` came from fmi2Instantiate and is freed exactly once.
            unsafe { (self.api.free_instance)(self.component) };
        }
    }
}

/// `fmi2CallbackLogger` without its variadic tail: prints the message to stderr.
///
/// The FMU passes a fully formatted message with '%' escaped as "%%", so the variadic arguments
/// are never needed; the escapes are undone here.
extern "C" fn log_message(
    _environment: fmi2::ComponentEnvironment,
    instance: *const c_char,
    status: Status,
    category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: the FMU passes NULL or NUL-terminated strings that are valid during the call.
    let [instance, category, message] = [instance, category, message].map(|s| unsafe { c_text(s) });
    let line = log_line(&instance, status, &category, &message);
    // Never panic across the FFI boundary: a failed write to stderr is dropped.
    let _ = writeln!(std::io::stderr(), "{line}");
}

/// One logger message as printed, with the FMU's "%%" escapes undone.
fn log_line(instance: &str, status: Status, category: &str, message: &str) -> String {
    let status = fmi2::status_name(status);
    let message = message.replace("%%", "%");
    format!("[{status}] {instance} [{category}] {message}")
}

/// [`log_message`] as the variadic `fmi2CallbackLogger` the FMU expects.
fn logger() -> CallbackLogger {
    type Fixed = extern "C" fn(
        fmi2::ComponentEnvironment,
        *const c_char,
        Status,
        *const c_char,
        *const c_char,
    );
    // SAFETY: on x86_64 SysV (the only target this tool builds for) a variadic function receives
    // its fixed arguments in the same registers as a non-variadic one with those parameters; the
    // caller only additionally sets %al, which the callee may ignore. The tail is never read.
    unsafe { std::mem::transmute::<Fixed, CallbackLogger>(log_message) }
}

/// The text of a C string, or "" for NULL.
///
/// # Safety
/// `s` must be NULL or point to a NUL-terminated string that stays valid for the result's use.
unsafe fn c_text<'s>(s: *const c_char) -> Cow<'s, str> {
    if s.is_null() {
        Cow::Borrowed("")
    } else {
        // SAFETY: non-NULL and NUL-terminated, per the caller.
        unsafe { CStr::from_ptr(s) }.to_string_lossy()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn experiment(start: f64, stop: f64, step: f64) -> Experiment {
        Experiment { start, stop, tolerance: 1e-4, step }
    }

    #[test]
    fn steps_cover_the_experiment_without_drift() {
        let e = experiment(0.0, 10.0, 1e-3);
        let steps = step_count(&e);
        assert_eq!(steps, 10_000);
        assert_eq!(communication_point(&e, steps, 0), 0.0);
        assert_eq!(communication_point(&e, steps, 7_777), 7_777.0 * 1e-3);
        assert_eq!(communication_point(&e, steps, steps), 10.0);
        // Each step size is the exact difference, so t + h lands on the next point.
        for i in 0..steps {
            let (t, next) =
                (communication_point(&e, steps, i), communication_point(&e, steps, i + 1));
            assert_eq!(t + (next - t), next, "step {i}");
        }
    }

    #[test]
    fn a_partial_last_step_reaches_the_stop_time() {
        let e = experiment(1.0, 2.05, 0.1);
        let steps = step_count(&e);
        assert_eq!(steps, 11);
        assert_eq!(communication_point(&e, steps, 10), 2.0);
        assert_eq!(communication_point(&e, steps, 11), 2.05);
    }

    #[test]
    fn ranges_keep_the_extreme_samples_and_reject_non_finite_outputs() {
        let mut ranges = [Range::EMPTY; 3];
        let names = ["y", "F_1", "z"];
        record(&mut ranges, &names, 0.0, &[0.0, 5.0, 1.0]).unwrap();
        record(&mut ranges, &names, 1.0, &[-1.0, 7.0, 1.0]).unwrap();
        record(&mut ranges, &names, 2.0, &[2.0, 6.0, 1.0]).unwrap();
        let sample = |time, value| Sample { time, value };
        assert_eq!((ranges[0].min, ranges[0].max), (sample(1.0, -1.0), sample(2.0, 2.0)));
        assert_eq!(ranges[1].max, sample(1.0, 7.0));
        assert_eq!(ranges[2].max, sample(0.0, 1.0), "the first of equal peaks");
        let error = record(&mut ranges, &names, 3.0, &[0.0, f64::NAN, 0.0]).unwrap_err();
        assert_eq!(error.to_string(), "F_1 is NaN at t = 3 s");
    }

    #[test]
    fn file_uri_percent_encodes() {
        let uri = file_uri(Path::new("/tmp/a b/100%/résumé/resources"));
        assert_eq!(uri, "file:///tmp/a%20b/100%25/r%C3%A9sum%C3%A9/resources");
    }

    #[test]
    fn log_lines_undo_percent_escapes() {
        let line = log_line("m", 3, "logStatusError", "y = 100%% off");
        assert_eq!(line, "[fmi2Error] m [logStatusError] y = 100% off");
    }

    #[test]
    fn logger_reads_the_fixed_arguments_through_the_variadic_type() {
        let logger = logger();
        // SAFETY: valid NUL-terminated strings; the call only prints to stderr.
        unsafe {
            logger(
                std::ptr::null_mut(),
                c"test".as_ptr(),
                fmi2::OK,
                c"logEvents".as_ptr(),
                c"100%% through the variadic pointer".as_ptr(),
                1.5f64,
            )
        };
    }
}
