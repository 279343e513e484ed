//! A hostile master's values, through the C ABI: NULL arrays, unknown value
//! references, variables that cannot be set, non-finite, denormal, huge and
//! physically invalid values for every input and parameter of the model
//! description, bad experiments and bad step arguments. A rejected call
//! returns fmi2Error with one message that names the variable (or argument)
//! and what is allowed, and the previous values stay in force (read back).
//! A value that is accepted either works or ends the step in fmi2Discard:
//! never NaN outputs with fmi2OK.

#[macro_use]
mod abuse_support;
mod common;

use abuse_support::*;
use common::{pendulum, Fmu, Slave, DISCARD, ERROR, OK};
use fibre_pendulum::fmi2::exports::*;
use fibre_pendulum::fmi2::state_machine::ModelState;
use fibre_pendulum::model_description::{Causality, Kind, Variability, Variable, VARIABLES};
use std::ptr::{null, null_mut};
use std::time::{Duration, Instant};

/// The get/set functions, each called with (vr, nvr, value) pointers of its type.
#[derive(Clone, Copy, Debug)]
enum Access {
    Get(Kind),
    Set(Kind),
    GetString,
    SetString,
}

const ACCESSES: [Access; 8] = [
    Access::Get(Kind::Real),
    Access::Get(Kind::Integer),
    Access::Get(Kind::Boolean),
    Access::GetString,
    Access::Set(Kind::Real),
    Access::Set(Kind::Integer),
    Access::Set(Kind::Boolean),
    Access::SetString,
];

/// `p`, or NULL when `null`.
fn or_null<T>(p: *mut T, null: bool) -> *mut T {
    if null {
        null_mut()
    } else {
        p
    }
}

/// Calls `access` with `vr` (NULL when `null_vr`) and room for `nvr`
/// values (NULL when `null_value`).
fn call(s: &Slave, access: Access, vr: &[u32], nvr: usize, null_vr: bool, null_value: bool) -> i32 {
    let vr = if null_vr { null() } else { vr.as_ptr() };
    let (mut r, mut i, mut b) = ([0.0; 4], [0; 4], [0; 4]);
    let mut st = [null::<std::ffi::c_char>(); 4];
    let (r, i, b) = (r.as_mut_ptr(), i.as_mut_ptr(), b.as_mut_ptr());
    let (r, i, b, st) = (
        or_null(r, null_value),
        or_null(i, null_value),
        or_null(b, null_value),
        or_null(st.as_mut_ptr(), null_value),
    );
    let api = &s.fmu.api;
    // SAFETY: live instance; non-NULL arrays hold at least `nvr` (<= 4) elements.
    unsafe {
        match access {
            Access::Get(Kind::Real) => (api.fmi2GetReal)(s.c, vr, nvr, r),
            Access::Get(Kind::Integer) => (api.fmi2GetInteger)(s.c, vr, nvr, i),
            Access::Get(Kind::Boolean) => (api.fmi2GetBoolean)(s.c, vr, nvr, b),
            Access::GetString => (api.fmi2GetString)(s.c, vr, nvr, st),
            Access::Set(Kind::Real) => (api.fmi2SetReal)(s.c, vr, nvr, r),
            Access::Set(Kind::Integer) => (api.fmi2SetInteger)(s.c, vr, nvr, i),
            Access::Set(Kind::Boolean) => (api.fmi2SetBoolean)(s.c, vr, nvr, b),
            Access::SetString => (api.fmi2SetString)(s.c, vr, nvr, st),
        }
    }
}

/// A state in which the table allows `access`: initialization mode allows all.
fn ready(fmu: &'static Fmu) -> Slave {
    reach(fmu, ModelState::InitializationMode)
}

/// A value reference of `access`'s type (a parameter's; any reference for a
/// type without variables).
fn a_vr(fmu: &Fmu, access: Access) -> u32 {
    match access {
        Access::Get(k) | Access::Set(k) => (fmu.variables.iter())
            .find(|v| v.kind == k && v.causality == Causality::Parameter)
            .map_or(0, |v| v.vr),
        Access::GetString | Access::SetString => 0,
    }
}

for_each_fmu!(
    nvr_zero_with_null_arrays_is_a_no_op_everywhere,
    null_arrays_with_nvr_positive_are_errors,
    non_finite_values_are_refused_with_the_variable_named,
);

fn nvr_zero_with_null_arrays_is_a_no_op_everywhere(fmu: &'static Fmu) {
    let mut cases = 0;
    for target in
        [ModelState::Instantiated, ModelState::InitializationMode, ModelState::StepComplete]
    {
        let s = reach(fmu, target);
        for access in ACCESSES {
            if matches!(access, Access::Get(_) | Access::GetString)
                && target == ModelState::Instantiated
            {
                continue; // not allowed there (abuse_call_order checks that)
            }
            let before = message_count(&s);
            assert_eq!(call(&s, access, &[], 0, true, true), OK, "{access:?} in {target:?}");
            assert!(messages_since(&s, before).is_empty(), "{access:?}");
            cases += 1;
        }
        let set_debug_logging = fmu.api.fmi2SetDebugLogging;
        // SAFETY: live instance; no categories.
        assert_eq!(unsafe { set_debug_logging(s.c, 1, 0, null()) }, OK);
        // SAFETY: live instance.
        assert_eq!(unsafe { set_debug_logging(s.c, 0, 0, null()) }, OK);
        assert_sound(&s);
        cases += 2;
    }
    report("nvr = 0 with NULL", cases);
}

fn null_arrays_with_nvr_positive_are_errors(fmu: &'static Fmu) {
    let mut cases = 0;
    for access in ACCESSES {
        for (null_vr, null_value) in [(true, false), (false, true), (true, true)] {
            let s = ready(fmu);
            let vr = [a_vr(fmu, access)];
            let before = message_count(&s);
            let status = call(&s, access, &vr, 1, null_vr, null_value);
            let string = matches!(access, Access::GetString | Access::SetString);
            let words: &[&str] = match (null_vr, string) {
                (true, _) => &["vr is NULL but nvr = 1"],
                (false, false) => &["value is NULL but nvr = 1"],
                // No String variables: the reference is refused first.
                (false, true) => &["is not a String variable"],
            };
            assert_rejected(&s, before, status, ERROR, words);
            assert_sound(&s);
            cases += 1;
        }
    }
    // fmi2SetDebugLogging with NULL categories but nCategories > 0.
    let s = ready(fmu);
    let before = message_count(&s);
    // SAFETY: live instance; NULL array (the case under test).
    let status = unsafe { (fmu.api.fmi2SetDebugLogging)(s.c, 1, 2, null()) };
    assert_rejected(&s, before, status, ERROR, &["categories is NULL"]);
    report("NULL with nvr > 0", cases + 1);
}

/// NaN and ±Inf for every Real input and parameter, in every state the table
/// allows setting it in: fmi2Error, one message naming the variable, nothing
/// changed (the FMU then runs normally).
fn non_finite_values_are_refused_with_the_variable_named(fmu: &'static Fmu) {
    let mut cases = 0;
    let real_settable = settable(fmu).filter(|v| v.kind == Kind::Real);
    for v in real_settable {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for target in [ModelState::Instantiated, ModelState::InitializationMode] {
                let s = reach(fmu, target);
                let before = message_count(&s);
                // SAFETY: live instance, one-element arrays.
                let status = unsafe { (fmu.api.fmi2SetReal)(s.c, &v.vr, 1, &bad) };
                assert_rejected(&s, before, status, ERROR, &[v.name, "finite"]);
                assert_eq!(state(&s), target);
                assert_sound(&s);
                cases += 1;
            }
        }
    }
    report("non-finite values, both FMUs", cases);
}

/// References that are not of `kind`: unknown ones and those of other types.
fn foreign_references(kind: Option<Kind>) -> Vec<u32> {
    let mut refs = vec![999, 1000, u32::MAX];
    let other = VARIABLES.iter().filter(|v| Some(v.kind) != kind).map(|v| v.vr);
    refs.extend(
        other.filter(|r| kind.is_none_or(|k| !VARIABLES.iter().any(|v| v.kind == k && v.vr == *r))),
    );
    refs.sort_unstable();
    refs.dedup();
    refs
}

#[test]
fn unknown_and_foreign_value_references_are_refused_per_type() {
    let mut cases = 0;
    for access in ACCESSES {
        let (kind, type_name) = match access {
            Access::Get(k) | Access::Set(k) => (Some(k), k.name()),
            Access::GetString | Access::SetString => (None, "String"),
        };
        let s = ready(pendulum());
        for r in foreign_references(kind) {
            let before = message_count(&s);
            // A known reference first (none for strings): nothing is applied either.
            let refs: &[u32] = if kind.is_some() { &[a_vr(pendulum(), access), r] } else { &[r] };
            let status = call(&s, access, refs, refs.len(), false, false);
            let reference = format!("value reference {r} is not a");
            assert_rejected(&s, before, status, ERROR, &[&reference, type_name]);
            cases += 1;
        }
        assert_start_values(&s);
        assert_sound(&s);
    }
    report("unknown/foreign references", cases);
}

/// Every settable variable still has its start value.
#[track_caller]
fn assert_start_values(s: &Slave) {
    for v in settable(pendulum()) {
        assert_eq!(get_any(s, v), v.start, "{} keeps its start value", v.name);
    }
}

/// Sets the variable `v` to `value` through its type's function.
fn set_any(s: &Slave, v: &Variable, value: f64) -> i32 {
    s.set_any(v.name, value)
}

#[test]
fn outputs_and_calculated_parameters_cannot_be_set() {
    let mut cases = 0;
    let computed = VARIABLES
        .iter()
        .filter(|v| matches!(v.causality, Causality::Output | Causality::CalculatedParameter));
    for v in computed {
        for target in [ModelState::InitializationMode, ModelState::StepComplete] {
            let s = reach(pendulum(), target);
            let old = get_any(&s, v).unwrap();
            let before = message_count(&s);
            let status = set_any(&s, v, 0.5);
            assert_rejected(&s, before, status, ERROR, &[v.name, "cannot be set"]);
            assert_eq!(get_any(&s, v).unwrap().to_bits(), old.to_bits(), "{} unchanged", v.name);
            cases += 1;
        }
    }
    report("computed variables set", cases);
}

#[test]
fn fixed_parameters_cannot_be_set_after_initialization() {
    let mut cases = 0;
    let s = reach(pendulum(), ModelState::StepComplete);
    for v in settable(pendulum()) {
        let old = get_any(&s, v).unwrap();
        let before = message_count(&s);
        let status = set_any(&s, v, old);
        if v.variability == Variability::Fixed {
            let words = [v.name, "fixed parameter", "before fmi2ExitInitializationMode"];
            assert_rejected(&s, before, status, ERROR, &words);
        } else {
            assert_eq!(status, OK, "{} is tunable or an input", v.name);
        }
        assert_eq!(get_any(&s, v), Some(old), "{}", v.name);
        cases += 1;
    }
    assert_eq!(s.step(0.0, 1e-3), OK);
    report("fixed parameters after init", cases);
}

/// Real inputs and parameters.
fn real_settable() -> impl Iterator<Item = &'static Variable> {
    settable(pendulum()).filter(|v| v.kind == Kind::Real)
}

/// Where a value of `v` is set: before initialization for fixed parameters,
/// also between steps for inputs and tunable parameters.
fn setting_states(v: &Variable) -> Vec<ModelState> {
    let mut states = vec![ModelState::Instantiated, ModelState::InitializationMode];
    if v.variability != Variability::Fixed {
        states.push(ModelState::StepComplete);
    }
    states
}

/// Sets `v = value` in `target` and expects a rejection naming `v` and
/// `words`; the previous value must stay in force.
fn expect_rejected(target: ModelState, v: &Variable, value: f64, words: &[&str]) {
    let s = reach(pendulum(), target);
    let before = message_count(&s);
    let status = set_any(&s, v, value);
    let mut all = vec![v.name];
    all.extend_from_slice(words);
    assert_rejected(&s, before, status, ERROR, &all);
    match target {
        ModelState::Instantiated => s.init(1e-4),
        // SAFETY: live instance.
        ModelState::InitializationMode => unsafe {
            assert_eq!(fmi2ExitInitializationMode(s.c), OK);
        },
        _ => {}
    }
    assert_start_values(&s);
    let t = step_status_time(&s);
    assert_eq!(s.step(t, 1e-3), OK, "still steps after {} = {value}", v.name);
}

/// The FMU's time (0 before the first step).
fn step_status_time(s: &Slave) -> f64 {
    if state(s) == ModelState::StepComplete {
        step_status(s).1
    } else {
        0.0
    }
}

#[test]
fn non_finite_values_are_refused_for_every_real_input_and_parameter() {
    let mut cases = 0;
    for v in real_settable() {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for target in setting_states(v) {
                expect_rejected(target, v, bad, &["is not a finite number", "allowed", "["]);
                cases += 1;
            }
        }
    }
    report("non-finite values", cases);
}

/// The range text of `v` in the FMU's messages.
fn range(v: &Variable) -> String {
    let (lo, hi) = (v.min.unwrap_or(f64::NEG_INFINITY), v.max.unwrap_or(f64::INFINITY));
    format!("[{lo}, {hi}]")
}

#[test]
fn physically_invalid_values_are_refused_with_the_range() {
    let positive = "must be > 0";
    let cases: &[(&str, f64, &str)] = &[
        ("l", 0.0, positive),
        ("l", -1.0, "outside its range"),
        ("a", 0.0, positive),
        ("a", -0.5, "outside its range"),
        ("d", 0.0, positive),
        ("d", -0.75, "outside its range"),
        ("I_A", 0.0, positive),
        ("I_A", -3.0, "outside its range"),
        ("k_v", 0.0, positive),
        ("k_v", -8264.0, "outside its range"),
        ("m", -1.0, "outside its range"),
        ("m_v", -0.01, "outside its range"),
        ("g", -9.81, "outside its range"),
        ("b_v", -1.0, "outside its range"),
        ("F_pre", -1.0, "outside its range"),
        ("F_pre_paper", -1.0, "outside its range"),
        ("f", -5.0, "outside its range"),
        ("n_masses", -1.0, "outside its range [0, 50]"),
        ("n_masses", 51.0, "outside its range [0, 50]"),
        ("n_masses", f64::from(i32::MIN), "outside its range [0, 50]"),
        ("n_masses", f64::from(i32::MAX), "outside its range [0, 50]"),
    ];
    for &(name, value, words) in cases {
        let v = variable(name);
        let with_range = if words == positive { String::new() } else { range(v) };
        for target in [ModelState::Instantiated, ModelState::InitializationMode] {
            expect_rejected(target, v, value, &[words, &with_range]);
        }
    }
    report("physically invalid values", 2 * cases.len());
}

/// Values set in one go, and words a message must hold.
type Assignments<'a> = &'a [(&'static str, f64)];
type Words = &'static [&'static str];

/// Parameter sets that are valid one by one but not together: fmi2EnterInitializationMode
/// (or fmi2ExitInitializationMode, when set in initialization mode) refuses them, naming
/// the variables and the allowed range, and the instance stays where it was.
#[test]
fn inconsistent_parameter_sets_are_refused_at_initialization() {
    let l_eq = 1.2f64.hypot(0.75);
    let cases: &[(Assignments, Words)] = &[
        (&[("d", 1.5)], &["d = 1.5", "l = 1", "0 < d <= l"]),
        (&[("l", 0.5)], &["d = 0.75", "l = 0.5", "0 < d <= l"]),
        (&[("F_pre", 8264.0 * l_eq)], &["F_pre", "must stay below k_v*l_eq"]),
        (&[("F_pre_paper", 8264.0 * l_eq / 11.0 + 1.0)], &["F_pre_paper", "11 segments"]),
        (&[("F_pre", 1e4), ("F_pre_paper", 200.0)], &["F_pre + (n_masses + 1)*F_pre_paper"]),
        (&[("m_v", 0.0)], &["m_v", "positive mass", "n_masses = 0"]),
    ];
    for (values, words) in cases {
        for in_init_mode in [false, true] {
            let s = if in_init_mode { ready(pendulum()) } else { Slave::new() };
            for (name, value) in *values {
                assert_eq!(s.set_any(name, *value), OK, "{name} alone is in range");
            }
            let before = message_count(&s);
            // SAFETY: live instance.
            let status = unsafe {
                if in_init_mode {
                    fmi2ExitInitializationMode(s.c)
                } else {
                    fmi2EnterInitializationMode(s.c)
                }
            };
            assert_rejected(&s, before, status, ERROR, words);
            let expected = if in_init_mode {
                ModelState::InitializationMode
            } else {
                ModelState::Instantiated
            };
            assert_eq!(state(&s), expected, "the instance stays where it was");
            assert_sound(&s);
        }
    }
    report("inconsistent parameter sets", 2 * cases.len());
}

/// What happened to a run with an extreme value.
#[derive(Debug, Default)]
struct Outcomes {
    refused: usize,
    refused_at_init: usize,
    worked: usize,
    discarded: usize,
}

/// Steps 10 ms and checks: every fmi2OK step leaves NaN-free outputs; a
/// discard comes with fmi2Terminated and the last successful time.
fn run_extreme(s: &Slave, label: &str, outcomes: &mut Outcomes) {
    let started = Instant::now();
    let mut t = step_status_time(s);
    for _ in 0..10 {
        let before = message_count(s);
        let status = s.step(t, 1e-3);
        assert_outputs_not_nan(s, label);
        if status == DISCARD {
            let (terminated, last) = step_status(s);
            assert!(terminated, "{label}: discard without fmi2Terminated");
            assert!((t..=t + 1e-3).contains(&last), "{label}: last successful time {last}");
            let new = messages_since(s, before);
            assert_eq!(new[0].0, DISCARD, "{label}: {new:?}");
            assert!(new[0].1.contains("was not completed"), "{label}: {new:?}");
            outcomes.discarded += 1;
            return;
        }
        assert_eq!(status, OK, "{label}: {:?}", messages_since(s, before));
        t += 1e-3;
    }
    assert!(started.elapsed() < Duration::from_secs(20), "{label}: took {:?}", started.elapsed());
    outcomes.worked += 1;
}

/// Extreme but finite values.
const EXTREMES: [f64; 6] = [5e-324, -5e-324, 2.2250738585072014e-308, 1e300, -1e300, f64::MAX];

/// One extreme value of `v` set in `target`, then a short run.
fn try_extreme(v: &Variable, value: f64, target: ModelState, outcomes: &mut Outcomes) {
    let label = format!("{} = {value:e} in {}", v.name, target.name());
    let s = reach(pendulum(), target);
    let before = message_count(&s);
    let status = set_any(&s, v, value);
    if status != OK {
        assert_rejected(&s, before, status, ERROR, &[v.name]);
        outcomes.refused += 1;
        return;
    }
    if target != ModelState::StepComplete {
        setup_if_instantiated(&s, target);
        // SAFETY: live instance.
        let entered = unsafe {
            if target == ModelState::Instantiated {
                fmi2EnterInitializationMode(s.c)
            } else {
                OK
            }
        };
        // SAFETY: live instance.
        let status =
            if entered == OK { unsafe { fmi2ExitInitializationMode(s.c) } } else { entered };
        if status != OK {
            // Refused in relation to other parameters: the message says which.
            assert_eq!(status, ERROR, "{label}");
            let last = problems(&s).pop().expect("refused with a message").1;
            assert!(!last.contains("internal error"), "{label}: a panic: {last}");
            outcomes.refused_at_init += 1;
            return;
        }
        assert_outputs_not_nan(&s, &label);
    }
    run_extreme(&s, &label, outcomes);
}

fn setup_if_instantiated(s: &Slave, target: ModelState) {
    if target == ModelState::Instantiated {
        setup(s);
    }
}

#[test]
fn extreme_finite_values_work_or_end_in_discard() {
    let mut outcomes = Outcomes::default();
    let mut cases = 0;
    for v in real_settable() {
        for value in EXTREMES {
            let target = if v.variability == Variability::Fixed {
                ModelState::Instantiated
            } else {
                ModelState::StepComplete
            };
            try_extreme(v, value, target, &mut outcomes);
            cases += 1;
        }
    }
    for (name, value) in [("n_masses", 0.0), ("n_masses", 50.0), ("clamp_force", 1.0)] {
        try_extreme(variable(name), value, ModelState::Instantiated, &mut outcomes);
        cases += 1;
    }
    println!("[abuse] extreme values: {outcomes:?}");
    report("extreme finite values", cases);
}

/// (toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime, words).
type Experiment = (i32, f64, f64, i32, f64, Words);

#[test]
fn bad_tolerances_and_experiments_are_refused_and_the_previous_one_stays() {
    let bad: &[Experiment] = &[
        (1, 0.0, 0.0, 0, 0.0, &["tolerance = 0", "(0, 1)"]),
        (1, -1e-4, 0.0, 0, 0.0, &["tolerance = -0.0001", "(0, 1)"]),
        (1, f64::NAN, 0.0, 0, 0.0, &["tolerance = NaN", "(0, 1)"]),
        (1, f64::INFINITY, 0.0, 0, 0.0, &["tolerance = inf", "(0, 1)"]),
        (1, 1.0, 0.0, 0, 0.0, &["tolerance = 1", "(0, 1)"]),
        (1, 1e-4, f64::NAN, 0, 0.0, &["startTime = NaN", "finite"]),
        (1, 1e-4, f64::NEG_INFINITY, 0, 0.0, &["startTime = -inf", "finite"]),
        (1, 1e-4, 0.0, 1, f64::NAN, &["stopTime = NaN", "not before startTime"]),
        (1, 1e-4, 1.0, 1, 0.5, &["stopTime = 0.5", "not before startTime = 1"]),
    ];
    for &(tol_defined, tol, start, stop_defined, stop, words) in bad {
        let s = Slave::new();
        // SAFETY: live instance.
        unsafe { assert_eq!(fmi2SetupExperiment(s.c, 1, 1e-4, 0.0, 1, 0.002), OK) };
        let before = message_count(&s);
        // SAFETY: live instance.
        let status =
            unsafe { fmi2SetupExperiment(s.c, tol_defined, tol, start, stop_defined, stop) };
        assert_rejected(&s, before, status, ERROR, words);
        // The first experiment is still in force: its stop time of 2 ms.
        // SAFETY: live instance.
        unsafe {
            assert_eq!(fmi2EnterInitializationMode(s.c), OK);
            assert_eq!(fmi2ExitInitializationMode(s.c), OK);
        }
        s.run(1e-3, 2);
        let before = message_count(&s);
        assert_rejected(&s, before, s.step(0.002, 1e-3), ERROR, &["stopTime 0.002"]);
    }
    report("bad experiments", bad.len());
}

#[test]
fn undefined_tolerance_ignores_its_value_and_tiny_ones_are_bounded() {
    // toleranceDefined = false: the value is not looked at.
    let s = Slave::new();
    // SAFETY: live instance.
    unsafe {
        assert_eq!(fmi2SetupExperiment(s.c, 0, f64::NAN, 0.0, 0, f64::NAN), OK);
        assert_eq!(fmi2EnterInitializationMode(s.c), OK);
        assert_eq!(fmi2ExitInitializationMode(s.c), OK);
    }
    s.run(1e-3, 3);
    let mut outcomes = Outcomes::default();
    for tol in [5e-324, 1e-300, 1e-20] {
        let s = Slave::new();
        s.init(tol);
        run_extreme(&s, &format!("tolerance {tol:e}"), &mut outcomes);
    }
    println!("[abuse] tiny tolerances: {outcomes:?}");
    report("undefined/tiny tolerance", 4);
}

/// A slave 10 ms into the default run, and its outputs.
fn stepped() -> (Slave, Vec<f64>) {
    let s = Slave::new();
    s.init(1e-4);
    s.run(1e-3, 10);
    let out = outputs(&s);
    (s, out)
}

/// A rejected fmi2DoStep changes neither the time nor the outputs.
#[track_caller]
fn assert_step_refused(t: f64, h: f64, words: &[&str]) {
    let (s, out) = stepped();
    let now = step_status(&s).1;
    let before = message_count(&s);
    assert_rejected(&s, before, s.step(t, h), ERROR, words);
    assert_eq!(state(&s), ModelState::StepComplete);
    assert_eq!(step_status(&s), (false, now), "time unchanged");
    assert_eq!(outputs(&s), out, "outputs unchanged");
    assert_eq!(s.step(now, 1e-3), OK, "the right step still works");
}

#[test]
fn bad_step_sizes_are_refused_and_change_nothing() {
    let h_words = ["communicationStepSize", "positive and finite"];
    let bad = [0.0, -0.0, -5e-324, -1e-3, f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
    for h in bad {
        assert_step_refused(0.01, h, &h_words);
    }
    report("bad step sizes", bad.len());
}

#[test]
fn mismatched_communication_points_are_refused_rounding_is_not() {
    let t_words = ["currentCommunicationPoint", "does not match the FMU's time 0.01"];
    let bad =
        [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.0, 0.009, 0.01 + 1e-6, 0.01 - 1e-6, 1e300];
    for t in bad {
        assert_step_refused(t, 1e-3, &t_words);
    }
    // Rounding of the master's clock within 1e-9 (relative) is accepted.
    for drift in [1e-12, -1e-12, 5e-10, -5e-10] {
        let (s, _) = stepped();
        assert_eq!(s.step(0.01 + drift, 1e-3), OK, "drift {drift:e}");
        assert!(problems(&s).is_empty());
    }
    report("communication points", bad.len() + 4);
}

#[test]
fn a_step_below_the_resolution_of_time_is_refused() {
    // At t = 1e15 s, 1 ms is below the spacing of f64 (0.125 s): t + h == t.
    for start in [1e15, 1e300] {
        let s = Slave::new();
        // SAFETY: live instance.
        unsafe {
            assert_eq!(fmi2SetupExperiment(s.c, 1, 1e-4, start, 0, 0.0), OK);
            assert_eq!(fmi2EnterInitializationMode(s.c), OK);
            assert_eq!(fmi2ExitInitializationMode(s.c), OK);
        }
        let before = message_count(&s);
        let words = ["communicationStepSize = 0.001", "does not advance the time"];
        assert_rejected(&s, before, s.step(start, 1e-3), ERROR, &words);
        assert_eq!(step_status(&s), (false, start));
    }
    // A denormal step from 0 s does advance the time: it is a valid step.
    let s = Slave::new();
    s.init(1e-4);
    assert_eq!(s.step(0.0, 5e-324), OK);
    assert_eq!(step_status(&s), (false, 5e-324));
    // Reported, not fixed here (src/solver): DOPRI5 carries the 5e-324 s step
    // into the next call, below its floor of 16 eps s, so the next step ends
    // in fmi2Discard (StepTooSmall). Allowed: it works or ends in fmi2Discard.
    let mut outcomes = Outcomes::default();
    run_extreme(&s, "after a denormal step", &mut outcomes);
    println!("[abuse] step after a denormal step: {outcomes:?}");
    report("steps below the resolution of time", 3);
}
