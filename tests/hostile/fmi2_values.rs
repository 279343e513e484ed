//! A hostile master's values, through the C ABI: NULL arrays, unknown value
//! references, variables that cannot be set, non-finite, denormal, huge and
//! physically invalid values for every input and parameter of the model
//! description, bad experiments and bad step arguments. A rejected call
//! returns fmi2Error with one message that names the variable (or argument)
//! and what is allowed, and the previous values stay in force (read back).
//! A value that is accepted either works or ends the step in fmi2Discard:
//! never NaN outputs with fmi2OK. Every suite runs for both FMUs
//! (`for_each_fmu!`) but those of the pendulum's physics (positivity,
//! inconsistent parameter sets).

use crate::common::{pendulum, Fmu, Slave, DISCARD, ERROR, OK};
use crate::hostile_support::*;
use fibre_pendulum::fmi2::exports::*;
use fibre_pendulum::fmi2::state_machine::ModelState;
use fibre_pendulum::model_description::{Causality, Kind, Variability, Variable};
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
    unknown_and_foreign_value_references_are_refused_per_type,
    outputs_and_calculated_parameters_cannot_be_set,
    fixed_parameters_cannot_be_set_after_initialization,
    non_finite_values_are_refused_for_every_real_input_and_parameter,
    values_outside_the_declared_range_are_refused_with_the_range,
    extreme_finite_values_work_or_end_in_discard,
    bad_tolerances_and_experiments_are_refused_and_the_previous_one_stays,
    undefined_tolerance_ignores_its_value_and_tiny_ones_are_bounded,
    bad_step_sizes_are_refused_and_change_nothing,
    mismatched_communication_points_are_refused_rounding_is_not,
    a_step_below_the_resolution_of_time_is_refused,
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
                continue; // not allowed there (fmi2_call_order checks that)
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

/// References that are not of `kind`: unknown ones and those of other types.
fn foreign_references(fmu: &Fmu, kind: Option<Kind>) -> Vec<u32> {
    let mut refs = vec![999, 1000, u32::MAX];
    let all = fmu.variables;
    let other = all.iter().filter(|v| Some(v.kind) != kind).map(|v| v.vr);
    refs.extend(
        other.filter(|r| kind.is_none_or(|k| !all.iter().any(|v| v.kind == k && v.vr == *r))),
    );
    refs.sort_unstable();
    refs.dedup();
    refs
}

fn unknown_and_foreign_value_references_are_refused_per_type(fmu: &'static Fmu) {
    let mut cases = 0;
    for access in ACCESSES {
        let (kind, type_name) = match access {
            Access::Get(k) | Access::Set(k) => (Some(k), k.name()),
            Access::GetString | Access::SetString => (None, "String"),
        };
        let s = ready(fmu);
        // A known reference first (a parameter of the type, where there is
        // one): nothing is applied either.
        let known = (fmu.variables.iter())
            .find(|v| Some(v.kind) == kind && v.causality == Causality::Parameter)
            .map(|v| v.vr);
        for r in foreign_references(fmu, kind) {
            let before = message_count(&s);
            let refs: Vec<u32> = known.into_iter().chain([r]).collect();
            let status = call(&s, access, &refs, refs.len(), false, false);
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
    for v in settable(s.fmu) {
        assert_eq!(get_any(s, v), v.start, "{} keeps its start value", v.name);
    }
}

/// Sets the variable `v` to `value` through its type's function.
fn set_any(s: &Slave, v: &Variable, value: f64) -> i32 {
    s.set_any(v.name, value)
}

fn outputs_and_calculated_parameters_cannot_be_set(fmu: &'static Fmu) {
    let mut cases = 0;
    let computed = (fmu.variables.iter())
        .filter(|v| matches!(v.causality, Causality::Output | Causality::CalculatedParameter));
    for v in computed {
        for target in [ModelState::InitializationMode, ModelState::StepComplete] {
            let s = reach(fmu, target);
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

fn fixed_parameters_cannot_be_set_after_initialization(fmu: &'static Fmu) {
    let mut cases = 0;
    let s = reach(fmu, ModelState::StepComplete);
    for v in settable(fmu) {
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

/// Real inputs and parameters of `fmu`.
fn real_settable(fmu: &Fmu) -> impl Iterator<Item = &'static Variable> {
    settable(fmu).filter(|v| v.kind == Kind::Real)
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
fn expect_rejected(
    fmu: &'static Fmu,
    target: ModelState,
    v: &Variable,
    value: f64,
    words: &[&str],
) {
    let s = reach(fmu, target);
    let before = message_count(&s);
    let status = set_any(&s, v, value);
    let mut all = vec![v.name];
    all.extend_from_slice(words);
    assert_rejected(&s, before, status, ERROR, &all);
    match target {
        ModelState::Instantiated => s.init(1e-4),
        // SAFETY: live instance.
        ModelState::InitializationMode => unsafe {
            assert_eq!((fmu.api.fmi2ExitInitializationMode)(s.c), OK);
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

/// NaN and ±Inf for every Real input and parameter, in every state the table
/// allows setting it in: fmi2Error, one message naming the variable and what
/// is allowed, nothing changed (the FMU then runs normally).
fn non_finite_values_are_refused_for_every_real_input_and_parameter(fmu: &'static Fmu) {
    let mut cases = 0;
    for v in real_settable(fmu) {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for target in setting_states(v) {
                let words = ["is not a finite number", "allowed", "["];
                expect_rejected(fmu, target, v, bad, &words);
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

/// Values just outside and far outside the declared `min`/`max` of every
/// input and parameter that declares one, before and in initialization
/// mode: refused with the range (`fmi_export::table::check_set`).
fn values_outside_the_declared_range_are_refused_with_the_range(fmu: &'static Fmu) {
    let mut cases = 0;
    for v in settable(fmu) {
        let integer = v.kind == Kind::Integer;
        let mut outside = vec![];
        if let Some(lo) = v.min {
            outside.push(if integer { lo - 1.0 } else { lo - 1e-9 * lo.abs().max(1.0) });
            outside.push(if integer { f64::from(i32::MIN) } else { -f64::MAX });
        }
        if let Some(hi) = v.max {
            outside.push(if integer { hi + 1.0 } else { hi + 1e-9 * hi.abs().max(1.0) });
            outside.push(if integer { f64::from(i32::MAX) } else { f64::MAX });
        }
        for value in outside {
            for target in [ModelState::Instantiated, ModelState::InitializationMode] {
                expect_rejected(fmu, target, v, value, &["outside its range", &range(v)]);
                cases += 1;
            }
        }
    }
    assert!(cases > 0, "{}: no declared range to check", fmu.name);
    report("values outside the declared range", cases);
}

/// The pendulum's physics refuses more than the declared ranges: lengths,
/// inertia and stiffness must be strictly positive (`Parameters::check_value`).
#[test]
fn physically_invalid_values_are_refused() {
    let names = ["l", "a", "d", "I_A", "k_v"];
    for name in names {
        let v = variable(name);
        assert_eq!(v.min, Some(0.0), "{name}: 0 is in the declared range, the physics refuses it");
        for target in [ModelState::Instantiated, ModelState::InitializationMode] {
            expect_rejected(pendulum(), target, v, 0.0, &["must be > 0"]);
        }
    }
    report("physically invalid values", 2 * names.len());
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
fn try_extreme(
    fmu: &'static Fmu,
    v: &Variable,
    value: f64,
    target: ModelState,
    outcomes: &mut Outcomes,
) {
    let label = format!("{}: {} = {value:e} in {}", fmu.name, v.name, target.name());
    let s = reach(fmu, target);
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
                (fmu.api.fmi2EnterInitializationMode)(s.c)
            } else {
                OK
            }
        };
        let exit = fmu.api.fmi2ExitInitializationMode;
        // SAFETY: live instance.
        let status = if entered == OK { unsafe { exit(s.c) } } else { entered };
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

/// Extreme Real values for every Real input and parameter, the ends of the
/// declared range of every Integer one and both values of every Boolean one.
fn extreme_finite_values_work_or_end_in_discard(fmu: &'static Fmu) {
    let mut outcomes = Outcomes::default();
    let mut cases = 0;
    for v in real_settable(fmu) {
        for value in EXTREMES {
            let target = if v.variability == Variability::Fixed {
                ModelState::Instantiated
            } else {
                ModelState::StepComplete
            };
            try_extreme(fmu, v, value, target, &mut outcomes);
            cases += 1;
        }
    }
    for v in settable(fmu) {
        let ends = match v.kind {
            Kind::Real => vec![],
            Kind::Integer => [v.min, v.max].into_iter().flatten().collect(),
            Kind::Boolean => vec![0.0, 1.0],
        };
        for value in ends {
            try_extreme(fmu, v, value, ModelState::Instantiated, &mut outcomes);
            cases += 1;
        }
    }
    println!("[hostile] extreme values: {outcomes:?}");
    report("extreme finite values", cases);
}

/// (toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime, words).
type Experiment = (i32, f64, f64, i32, f64, Words);

fn bad_tolerances_and_experiments_are_refused_and_the_previous_one_stays(fmu: &'static Fmu) {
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
        let s = Slave::of(fmu);
        // SAFETY: live instance.
        unsafe { assert_eq!((s.fmu.api.fmi2SetupExperiment)(s.c, 1, 1e-4, 0.0, 1, 0.002), OK) };
        let before = message_count(&s);
        // SAFETY: live instance.
        let status = unsafe {
            (s.fmu.api.fmi2SetupExperiment)(s.c, tol_defined, tol, start, stop_defined, stop)
        };
        assert_rejected(&s, before, status, ERROR, words);
        // The first experiment is still in force: its stop time of 2 ms.
        // SAFETY: live instance.
        unsafe {
            assert_eq!((s.fmu.api.fmi2EnterInitializationMode)(s.c), OK);
            assert_eq!((s.fmu.api.fmi2ExitInitializationMode)(s.c), OK);
        }
        s.run(1e-3, 2);
        let before = message_count(&s);
        assert_rejected(&s, before, s.step(0.002, 1e-3), ERROR, &["stopTime 0.002"]);
    }
    report("bad experiments", bad.len());
}

fn undefined_tolerance_ignores_its_value_and_tiny_ones_are_bounded(fmu: &'static Fmu) {
    // toleranceDefined = false: the value is not looked at.
    let s = Slave::of(fmu);
    // SAFETY: live instance.
    unsafe {
        assert_eq!((s.fmu.api.fmi2SetupExperiment)(s.c, 0, f64::NAN, 0.0, 0, f64::NAN), OK);
        assert_eq!((s.fmu.api.fmi2EnterInitializationMode)(s.c), OK);
        assert_eq!((s.fmu.api.fmi2ExitInitializationMode)(s.c), OK);
    }
    s.run(1e-3, 3);
    let mut outcomes = Outcomes::default();
    for tol in [5e-324, 1e-300, 1e-20] {
        let s = Slave::of(fmu);
        s.init(tol);
        run_extreme(&s, &format!("tolerance {tol:e}"), &mut outcomes);
    }
    println!("[hostile] tiny tolerances: {outcomes:?}");
    report("undefined/tiny tolerance", 4);
}

/// A slave 10 ms into the default run, and its outputs.
fn stepped(fmu: &'static Fmu) -> (Slave, Vec<f64>) {
    let s = Slave::of(fmu);
    s.init(1e-4);
    s.run(1e-3, 10);
    let out = outputs(&s);
    (s, out)
}

/// A rejected fmi2DoStep changes neither the time nor the outputs.
#[track_caller]
fn assert_step_refused(fmu: &'static Fmu, t: f64, h: f64, words: &[&str]) {
    let (s, out) = stepped(fmu);
    let now = step_status(&s).1;
    let before = message_count(&s);
    assert_rejected(&s, before, s.step(t, h), ERROR, words);
    assert_eq!(state(&s), ModelState::StepComplete);
    assert_eq!(step_status(&s), (false, now), "time unchanged");
    assert_eq!(outputs(&s), out, "outputs unchanged");
    assert_eq!(s.step(now, 1e-3), OK, "the right step still works");
}

fn bad_step_sizes_are_refused_and_change_nothing(fmu: &'static Fmu) {
    let h_words = ["communicationStepSize", "positive and finite"];
    let bad = [0.0, -0.0, -5e-324, -1e-3, f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
    for h in bad {
        assert_step_refused(fmu, 0.01, h, &h_words);
    }
    report("bad step sizes", bad.len());
}

fn mismatched_communication_points_are_refused_rounding_is_not(fmu: &'static Fmu) {
    let t_words = ["currentCommunicationPoint", "does not match the FMU's time 0.01"];
    let bad =
        [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.0, 0.009, 0.01 + 1e-6, 0.01 - 1e-6, 1e300];
    for t in bad {
        assert_step_refused(fmu, t, 1e-3, &t_words);
    }
    // Rounding of the master's clock within 1e-9 (relative) is accepted.
    for drift in [1e-12, -1e-12, 5e-10, -5e-10] {
        let (s, _) = stepped(fmu);
        assert_eq!(s.step(0.01 + drift, 1e-3), OK, "drift {drift:e}");
        assert!(problems(&s).is_empty());
    }
    report("communication points", bad.len() + 4);
}

fn a_step_below_the_resolution_of_time_is_refused(fmu: &'static Fmu) {
    // At t = 1e15 s, 1 ms is below the spacing of f64 (0.125 s): t + h == t.
    for start in [1e15, 1e300] {
        let s = Slave::of(fmu);
        // SAFETY: live instance.
        unsafe {
            assert_eq!((s.fmu.api.fmi2SetupExperiment)(s.c, 1, 1e-4, start, 0, 0.0), OK);
            assert_eq!((s.fmu.api.fmi2EnterInitializationMode)(s.c), OK);
            assert_eq!((s.fmu.api.fmi2ExitInitializationMode)(s.c), OK);
        }
        let before = message_count(&s);
        let words = ["communicationStepSize = 0.001", "does not advance the time"];
        assert_rejected(&s, before, s.step(start, 1e-3), ERROR, &words);
        assert_eq!(step_status(&s), (false, start));
    }
    // A denormal step from 0 s does advance the time: it is a valid step.
    let s = Slave::of(fmu);
    s.init(1e-4);
    assert_eq!(s.step(0.0, 5e-324), OK);
    assert_eq!(step_status(&s), (false, 5e-324));
    // Reported, not fixed here (src/solver): DOPRI5 carries the 5e-324 s step
    // into the next call, below its floor of 16 eps s, so the next step ends
    // in fmi2Discard (StepTooSmall). Allowed: it works or ends in fmi2Discard.
    let mut outcomes = Outcomes::default();
    run_extreme(&s, "after a denormal step", &mut outcomes);
    println!("[hostile] step after a denormal step: {outcomes:?}");
    report("steps below the resolution of time", 3);
}
