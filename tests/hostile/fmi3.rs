//! A hostile master against the pendulum's FMI 3.0 front end (`fibre_pendulum::fmi3`), as
//! the `fmi2_*` suites are against its FMI 2.0 one: every instance function with a NULL instance;
//! every function in every reachable state of both interfaces, checked against the standard's
//! allowed-call table (`fmi_export::fmi3::testkit`, the table fmi-export's own hostile suite
//! uses for its toy model); NaN and infinite values for every settable Float64 variable, wrong
//! `nValues` and unknown value references; with `--features fault-injection`, a panic inside
//! every function. A refused call must answer fmi3Error, say why through the logger callback
//! and leave the instance as it was and usable.

use crate::common::fmi3::{array_vr, Instance, API, ERROR, OK, WARNING};
use fibre_pendulum::fmi3::types::{Fmi3Instance, Fmi3Status};
use fibre_pendulum::fmi3::variables::DESCRIPTION;
use fibre_pendulum::model_description::{vr, Causality, Kind, Variability, VARIABLES};
use fmi_export::fmi3::testkit::{
    allowed, check_against_table, context, invoke_model_independent, invoke_typed,
    reach as reach_by_legal_calls, states_of, sweep, StateDonor,
};
use fmi_export::fmi3::{Call, Interface, ModelState, VarType};
use std::ptr::null_mut;

const ME: Interface = Interface::ModelExchange;
const CS: Interface = Interface::CoSimulation;

/// What the plausible arguments of an instance with the default `n_masses` need.
struct Sizes {
    states: usize,
    event_indicators: usize,
    /// The continuous states after initialization (for `fmi3SetContinuousStates`).
    start_states: Vec<f64>,
}

fn sizes() -> Sizes {
    let fmu = reach(ME, ModelState::EventMode);
    let (states, event_indicators) = fmu.counts();
    let mut start_states = vec![0.0; states];
    // SAFETY: live instance, an array of `states`.
    let status = unsafe { (API.fmi3GetContinuousStates)(fmu.c, start_states.as_mut_ptr(), states) };
    assert_eq!(status, OK);
    Sizes { states, event_indicators, start_states }
}

/// A fresh instance of `interface` named `name`, in `state`, reached by legal calls; its
/// messages dropped.
fn reach_named(interface: Interface, state: ModelState, name: &str) -> Instance {
    let fmu = Instance::named(interface == ME, name);
    // SAFETY: a fresh live instance.
    if let Err(e) = unsafe { reach_by_legal_calls(&API, fmu.c, state) } {
        panic!("{e}: {:?}", fmu.take_log());
    }
    assert_eq!(fmu.state(), state);
    fmu.take_log();
    fmu
}

fn reach(interface: Interface, state: ModelState) -> Instance {
    reach_named(interface, state, "hostile")
}

/// The states a pendulum instance of `interface` reaches: the standard's, but Reconfiguration
/// Mode, which needs tunable structural parameters (FMI 3.0 §2.3.7) and the pendulum has
/// one fixed structural parameter, `n_masses` (see
/// `reconfiguration_mode_is_refused_without_tunable_structural_parameters`).
fn reachable_states(interface: Interface) -> Vec<ModelState> {
    states_of(interface).into_iter().filter(|s| *s != ModelState::ReconfigurationMode).collect()
}

/// `fmu` as the lender of FMU states (its log cleared after each helper call).
fn donor(fmu: &Instance) -> StateDonor<'_, impl Fn() + '_> {
    StateDonor { api: &API, instance: fmu.c, quiet: move || drop(fmu.take_log()) }
}

/// The serialized bytes of a snapshot of `fmu` (FMU states are allowed in every state of
/// FMU State Setable, FMI 3.0 §2.3.1, so there always is one).
fn serialized(fmu: &Instance) -> Vec<u8> {
    let bytes = donor(fmu).serialized();
    assert!(!bytes.is_empty(), "fmi3GetFMUState in {}", fmu.state().name());
    bytes
}

/// The pendulum's variable of `ty` that a plausible `fmi3Get<ty>`/`fmi3Set<ty>` uses (none
/// for the types it has no variable of).
fn variable_of(ty: VarType) -> Option<u32> {
    match ty {
        VarType::Float64 => Some(vr::PSI),
        VarType::Int32 => Some(vr::SOLVER),
        VarType::UInt64 => Some(vr::N_MASSES),
        VarType::Boolean => Some(vr::CLAMP_FORCE),
        _ => None,
    }
}

/// `fmi3Get<ty>` / `fmi3Set<ty>` with plausible arguments (one value of [`variable_of`]).
unsafe fn typed(inst: Fmi3Instance, ty: VarType, get: bool) -> Fmi3Status {
    let vrs: Vec<u32> = variable_of(ty).into_iter().collect();
    // SAFETY: the caller's instance; the variables are scalars.
    unsafe { invoke_typed(&API, inst, ty, get, &vrs) }
}

/// The functions with array arguments sized by the continuous states (`nx`), the event
/// indicators (`nz`) or the dependencies.
unsafe fn sized_call(inst: Fmi3Instance, call: Call, sizes: &Sizes) -> Fmi3Status {
    let (nx, nz, states) = (sizes.states, sizes.event_indicators, &sizes.start_states);
    let mut x = vec![0.0; nx];
    let mut z = vec![0.0; nz];
    // SAFETY: arrays of the lengths passed.
    unsafe {
        match call {
            Call::GetVariableDependencies => {
                // providesPerElementDependencies = false: there is no right number; none.
                let (mut element, mut independent, mut kind) = ([0usize; 2], [0u32; 1], [0i32; 1]);
                let element = element.as_mut_ptr();
                let (independent, kind) = (independent.as_mut_ptr(), kind.as_mut_ptr());
                (API.fmi3GetVariableDependencies)(
                    inst,
                    vr::PHI,
                    element,
                    independent,
                    element,
                    kind,
                    0,
                )
            }
            Call::SetContinuousStates => (API.fmi3SetContinuousStates)(inst, states.as_ptr(), nx),
            Call::GetContinuousStateDerivatives => {
                (API.fmi3GetContinuousStateDerivatives)(inst, x.as_mut_ptr(), nx)
            }
            Call::GetContinuousStates => (API.fmi3GetContinuousStates)(inst, x.as_mut_ptr(), nx),
            Call::GetNominalsOfContinuousStates => {
                (API.fmi3GetNominalsOfContinuousStates)(inst, x.as_mut_ptr(), nx)
            }
            Call::GetEventIndicators => (API.fmi3GetEventIndicators)(inst, z.as_mut_ptr(), nz),
            other => unreachable!("{other:?} has no sized arrays"),
        }
    }
}

/// Calls `call` on `inst` with plausible arguments; `fmu` (live: the same instance unless
/// `inst` is NULL) provides the FMU states the arguments need.
fn invoke(fmu: &Instance, inst: Fmi3Instance, call: Call, sizes: &Sizes) -> Fmi3Status {
    // SAFETY: an instance of the pendulum (or NULL/freed, which the layer refuses).
    // SAFETY: as above; the donor is a live instance of the pendulum.
    if let Some(status) = unsafe { invoke_model_independent(&API, inst, call) }
        .or_else(|| unsafe { donor(fmu).invoke(inst, call) })
    {
        return status;
    }
    let (mut count, mut d) = (0usize, [0.0]);
    // SAFETY: every array has the length passed with it; out pointers are writable.
    unsafe {
        match call {
            Call::Get(ty) => typed(inst, ty, true),
            Call::Set(ty) => typed(inst, ty, false),
            Call::GetNumberOfVariableDependencies => {
                (API.fmi3GetNumberOfVariableDependencies)(inst, vr::PHI, &mut count)
            }
            Call::GetDirectionalDerivative => (API.fmi3GetDirectionalDerivative)(
                inst,
                &vr::PHI,
                1,
                &vr::X,
                1,
                &1.0,
                1,
                d.as_mut_ptr(),
                1,
            ),
            Call::GetAdjointDerivative => (API.fmi3GetAdjointDerivative)(
                inst,
                &vr::PHI,
                1,
                &vr::X,
                1,
                &1.0,
                1,
                d.as_mut_ptr(),
                1,
            ),
            Call::GetVariableDependencies
            | Call::SetContinuousStates
            | Call::GetContinuousStateDerivatives
            | Call::GetEventIndicators
            | Call::GetContinuousStates
            | Call::GetNominalsOfContinuousStates => sized_call(inst, call, sizes),
            Call::GetOutputDerivatives => {
                (API.fmi3GetOutputDerivatives)(inst, &vr::PHI, 1, &1, d.as_mut_ptr(), 1)
            }
            _ => unreachable!("{call:?} is model-independent (testkit)"),
        }
    }
}

/// After a refusal the instance still works: fmi3Reset, then a legal start.
fn assert_still_usable(fmu: &Instance, context: &str) {
    // SAFETY: live instance.
    unsafe {
        assert_eq!((API.fmi3Reset)(fmu.c), OK, "{context}: fmi3Reset: {:?}", fmu.take_log());
        let status = (API.fmi3EnterInitializationMode)(fmu.c, false, 0.0, 0.0, false, 0.0);
        assert_eq!(status, OK, "{context}: {:?}", fmu.take_log());
    }
    assert_eq!(fmu.state(), ModelState::InitializationMode, "{context}");
}

/// Every (interface, state, call) the sweeps visit.
fn combinations() -> Vec<(Interface, ModelState, Call)> {
    sweep(&[ME, CS], reachable_states)
}

#[test]
fn every_function_refuses_a_null_instance() {
    let fmu = reach(CS, ModelState::StepMode);
    let sizes = sizes();
    for call in Call::all() {
        assert_eq!(invoke(&fmu, null_mut(), call, &sizes), ERROR, "{} with NULL", call.name());
    }
    // SAFETY: fmi3FreeInstance ignores NULL (FMI 3.0 §2.3.1: "If a null pointer is provided
    // for argument instance, the function call is ignored").
    unsafe { (API.fmi3FreeInstance)(null_mut()) };
    assert_eq!(fmu.state(), ModelState::StepMode, "the live instance is untouched");
    assert_eq!(fmu.step(0.0, 1e-3), OK, "{}", fmu.last_message());
}

#[test]
fn every_call_in_every_state_follows_the_standard_table() {
    let sizes = sizes();
    let mut cases = 0;
    for case in combinations() {
        let (interface, state, call) = case;
        let fmu = reach(interface, state);
        let context = context(interface, state, call);
        let model_before = serialized(&fmu);
        let status = invoke(&fmu, fmu.c, call, &sizes);
        let log = fmu.take_log();
        if let Err(e) = check_against_table(case, status, &log, fmu.state()) {
            panic!("{e}");
        }
        if !allowed(call, interface, state) {
            let changed = serialized(&fmu) != model_before;
            assert!(!changed, "{context}: a refused call changes nothing of the model");
            assert_still_usable(&fmu, &context);
        }
        cases += 1;
    }
    // 70 functions in 6 Model Exchange states (I C N E T X) and 5 Co-Simulation ones (I C N S X).
    assert_eq!(cases, 70 * (6 + 5));
}

/// Failures of allowed calls for a reason of the pendulum, not of the state: each with the
/// rule it follows.
const EXPECTED_FAILURES: &[(&str, &str)] = &[
    // n_masses is a structural parameter: Configuration Mode only (FMI 3.0 §2.3.6).
    ("fmi3SetUInt64", "Configuration Mode"),
    // §2.3.6: only structural parameters in Configuration Mode.
    ("fmi3SetFloat64", "structural"),
    ("fmi3SetInt32", "structural"),
    ("fmi3SetBoolean", "structural"),
    // Fixed parameters (solver, clamp_force) only before initialization (§2.4.7.4).
    ("fmi3SetInt32", "fmi3Reset"),
    ("fmi3SetBoolean", "fmi3Reset"),
    // §2.3.7: Reconfiguration Mode needs tunable structural parameters.
    ("fmi3EnterConfigurationMode", "no tunable structural parameters"),
    // Capabilities of the model description.
    ("fmi3GetAdjointDerivative", "providesAdjointDerivatives = false"),
    ("fmi3GetDirectionalDerivative", "providesDirectionalDerivatives = false"),
    // §2.2.10: the per-element dependencies need providesPerElementDependencies = true.
    ("fmi3GetNumberOfVariableDependencies", "providesPerElementDependencies = false"),
    ("fmi3GetVariableDependencies", "providesPerElementDependencies = false"),
];

#[test]
fn calls_the_table_allows_succeed_or_fail_for_a_documented_reason() {
    let sizes = sizes();
    for (interface, state, call) in combinations() {
        if !allowed(call, interface, state) {
            continue;
        }
        let fmu = reach(interface, state);
        let status = invoke(&fmu, fmu.c, call, &sizes);
        let log = fmu.take_log();
        if status > WARNING {
            let known = EXPECTED_FAILURES
                .iter()
                .any(|(f, why)| *f == call.name() && log.iter().any(|m| m.2.contains(why)));
            assert!(known, "{}: status {status}: {log:?}", context(interface, state, call));
        }
    }
}

#[test]
fn reconfiguration_mode_is_refused_without_tunable_structural_parameters() {
    for (interface, state) in [(ME, ModelState::EventMode), (CS, ModelState::StepMode)] {
        let fmu = reach(interface, state);
        // SAFETY: live instance.
        assert_eq!(unsafe { (API.fmi3EnterConfigurationMode)(fmu.c) }, ERROR);
        let why = fmu.last_message();
        assert!(why.contains("no tunable structural parameters"), "{why}");
        assert_eq!(fmu.state(), state);
    }
}

/// The Float64 scalars a master may set: the inputs and the parameters (not the calculated
/// ones), as the FMI 2.0 tables list them and the FMI 3.0 description keeps them.
fn settable_float64() -> Vec<(u32, Variability, &'static str)> {
    VARIABLES
        .iter()
        .filter(|v| v.kind == Kind::Real && DESCRIPTION.scalar(Kind::Real, v.vr).is_some())
        .filter(|v| matches!(v.causality, Causality::Input | Causality::Parameter))
        .map(|v| (v.vr, v.variability, v.name))
        .collect()
}

/// Sets `r` to `bad` and expects fmi3Error with a message, the value unchanged.
fn assert_bad_value_refused(fmu: &Instance, r: u32, name: &str, bad: f64) {
    let before = fmu.get(r);
    fmu.take_log();
    assert_eq!(fmu.set(r, bad), ERROR, "{name} = {bad}");
    let log = fmu.take_log();
    let said = log.iter().any(|m| {
        m.0 == ERROR && m.2.starts_with("fmi3SetFloat64: ") && m.2.contains("not a finite number")
    });
    assert!(said, "{name} = {bad}: {log:?}");
    assert_eq!(fmu.get(r).to_bits(), before.to_bits(), "{name} unchanged");
}

#[test]
fn nan_and_infinity_are_refused_for_every_settable_float64() {
    let variables = settable_float64();
    for r in [vr::X, vr::PSI, vr::F_PRE, vr::K_V] {
        assert!(variables.iter().any(|v| v.0 == r), "{r} is settable");
    }
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let fmu = Instance::co_simulation();
        for &(r, _, name) in &variables {
            assert_bad_value_refused(&fmu, r, name, bad);
        }
        assert_still_usable(&fmu, "after NaN and infinite values in Instantiated");
        // SAFETY: live instance in Initialization Mode.
        assert_eq!(unsafe { (API.fmi3ExitInitializationMode)(fmu.c) }, OK);
        // Inputs and tunable parameters also while stepping (§4.2.1).
        for &(r, variability, name) in &variables {
            if r == vr::X || r == vr::PSI || variability == Variability::Tunable {
                assert_bad_value_refused(&fmu, r, name, bad);
            }
        }
        assert_eq!(fmu.step(0.0, 1e-3), OK, "{}", fmu.last_message());
    }
}

/// Runs `bad` on a Co-Simulation instance in Step Mode, expects fmi3Error and a message of
/// `function` containing `why`, the instance still stepping.
fn assert_refused_in_step_mode(function: &str, why: &str, bad: impl FnOnce(&Instance) -> i32) {
    let fmu = reach(CS, ModelState::StepMode);
    let status = bad(&fmu);
    let log = fmu.take_log();
    assert_eq!(status, ERROR, "{function}: {why}: {log:?}");
    let said = log
        .iter()
        .any(|m| m.0 == ERROR && m.2.starts_with(&format!("{function}: ")) && m.2.contains(why));
    assert!(said, "{function}: expected \"{why}\" in {log:?}");
    assert_eq!(fmu.state(), ModelState::StepMode);
    assert_eq!(fmu.step(0.0, 1e-3), OK, "{function}: {}", fmu.last_message());
}

#[test]
fn wrong_numbers_of_values_are_refused() {
    let x1 = array_vr("fibre1.x");
    let n = fibre_pendulum::model_description::N_MASSES;
    let mut out = vec![0.0; 2 * n + 2];
    // fibre1.x: n values.
    for n_values in [0, n - 1, n + 1, 2 * n] {
        let why = format!("nValues = {n_values}");
        // SAFETY (each closure): `out` holds at least `n_values` values.
        assert_refused_in_step_mode("fmi3GetFloat64", &why, |f| unsafe {
            (API.fmi3GetFloat64)(f.c, &x1, 1, out.as_mut_ptr(), n_values)
        });
    }
    // phi and fibre1.x: n + 1 values.
    for n_values in [0, 2, n, n + 2, 2 * n + 2] {
        let why = format!("nValues = {n_values}");
        assert_refused_in_step_mode("fmi3GetFloat64", &why, |f| unsafe {
            (API.fmi3GetFloat64)(f.c, [vr::PHI, x1].as_ptr(), 2, out.as_mut_ptr(), n_values)
        });
    }
    for n_values in [0, 2] {
        let why = format!("nValues = {n_values}");
        // SAFETY (each closure): the value arrays hold 2.
        assert_refused_in_step_mode("fmi3SetFloat64", &why, |f| unsafe {
            (API.fmi3SetFloat64)(f.c, &vr::PSI, 1, [0.1, 0.2].as_ptr(), n_values)
        });
        assert_refused_in_step_mode("fmi3GetInt32", &why, |f| unsafe {
            (API.fmi3GetInt32)(f.c, &vr::SOLVER, 1, [0; 2].as_mut_ptr(), n_values)
        });
        assert_refused_in_step_mode("fmi3GetUInt64", &why, |f| unsafe {
            (API.fmi3GetUInt64)(f.c, &vr::N_MASSES, 1, [0; 2].as_mut_ptr(), n_values)
        });
        assert_refused_in_step_mode("fmi3GetBoolean", &why, |f| unsafe {
            (API.fmi3GetBoolean)(f.c, &vr::CLAMP_FORCE, 1, [false; 2].as_mut_ptr(), n_values)
        });
    }
}

#[test]
fn unknown_value_references_are_refused_for_each_type() {
    for r in [9999, u32::MAX] {
        let why = |ty: &str| format!("value reference {r} is not {ty} variable");
        // SAFETY (each closure): one-element arrays.
        assert_refused_in_step_mode("fmi3GetFloat64", &why("a Float64"), |f| unsafe {
            (API.fmi3GetFloat64)(f.c, &r, 1, &mut 0.0, 1)
        });
        assert_refused_in_step_mode("fmi3SetFloat64", &why("a Float64"), |f| unsafe {
            (API.fmi3SetFloat64)(f.c, [vr::PSI, r].as_ptr(), 2, [0.1, 0.0].as_ptr(), 2)
        });
        assert_refused_in_step_mode("fmi3GetInt32", &why("an Int32"), |f| unsafe {
            (API.fmi3GetInt32)(f.c, &r, 1, &mut 0, 1)
        });
        assert_refused_in_step_mode("fmi3GetUInt64", &why("a UInt64"), |f| unsafe {
            (API.fmi3GetUInt64)(f.c, &r, 1, &mut 0, 1)
        });
        assert_refused_in_step_mode("fmi3GetBoolean", &why("a Boolean"), |f| unsafe {
            (API.fmi3GetBoolean)(f.c, &r, 1, &mut false, 1)
        });
    }
    let psi = reach(CS, ModelState::StepMode).get(vr::PSI);
    assert_eq!(psi, 0.0, "the refused fmi3SetFloat64 of [psi, 9999] set nothing");
    // A variable of another type is unknown to this one: solver is an Int32, not a UInt64.
    assert_refused_in_step_mode(
        "fmi3GetUInt64",
        &format!("value reference {} is not a UInt64 variable", vr::SOLVER),
        // SAFETY: one-element arrays.
        |f| unsafe { (API.fmi3GetUInt64)(f.c, &vr::SOLVER, 1, &mut 0, 1) },
    );
}

/// With the feature `fault-injection` (`CARGO_TARGET_DIR=target/fault-injection cargo test
/// --release --features fault-injection --test hostile -- fmi3::`): a panic inside every function
/// allowed in every reachable state of the pendulum is an fmi3Error with the panic's message,
/// the instance goes to Terminated (FMI 3.0 §2.3.1) and fmi3Reset recovers it.
#[cfg(feature = "fault-injection")]
#[test]
fn a_panic_in_any_function_is_caught_and_terminates_the_instance() {
    let sizes = sizes();
    let previous_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let mut cases = 0;
    for (interface, state, call) in combinations() {
        if !allowed(call, interface, state) {
            continue;
        }
        let name = format!("fault-injection:panic:{}", call.name());
        let fmu = reach_named(interface, state, &name);
        let context = context(interface, state, call);
        let status = invoke(&fmu, fmu.c, call, &sizes);
        let log = fmu.take_log();
        assert_eq!(status, ERROR, "{context}: {log:?}");
        let said = format!("{}: internal error (", call.name());
        assert!(log.iter().any(|m| m.0 == ERROR && m.2.contains(&said)), "{context}: {log:?}");
        assert_eq!(fmu.state(), ModelState::Terminated, "{context}");
        assert_still_usable(&fmu, &context);
        cases += 1;
    }
    std::panic::set_hook(previous_hook);
    // The allowed (function, state, interface) combinations of the table for the pendulum.
    assert_eq!(cases, 426);
}
