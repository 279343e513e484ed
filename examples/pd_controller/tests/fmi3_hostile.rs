//! A hostile master against PdController's FMI 3.0 front end, as fmi-export's
//! tests/fmi3_hostile.rs is against its toy model and the pendulum's tests/hostile/fmi3.rs
//! against the pendulum: every instance function in every reachable state of Co-Simulation
//! (the controller has no Model Exchange), checked against the standard's allowed-call table
//! (`fmi_export::fmi3::testkit`, shared by the three suites); a NULL instance; NULL arrays and
//! out-pointers; NaN and infinite values for every settable Float64 and every Float64
//! argument; wrong `nValues`; unknown value references; refused instantiations; with
//! `--features fault-injection`, a panic inside every function. A refused call must answer
//! fmi3Error, say why through the logger callback and leave the instance as it was and
//! usable.
//!
//! The suite drives the generic C functions (`Api::of::<PdController>()`), not the exported
//! symbols: it runs without the feature `export`.

use fmi_export::fmi3::testkit::{
    check_against_table, context, invoke_model_independent, invoke_typed, states_of, sweep, Logged,
    Message,
};
use fmi_export::fmi3::types::{Fmi3Instance, Fmi3InstanceEnvironment, Fmi3Status};
use fmi_export::fmi3::{Call, Interface, ModelState, VarType};
use fmi_export::model_description::{Causality, Kind, Variability};
use pd_controller::controller::model_description::{arrays as fmi3, vr, VARIABLES};
use pd_controller::controller::PdController;
use std::ffi::CString;
use std::ptr::{null, null_mut};

const CS: Interface = Interface::CoSimulation;
const OK: Fmi3Status = 0;
const WARNING: Fmi3Status = 1;
const ERROR: Fmi3Status = 3;

type Fmu = Logged<PdController>;
const API: fmi_export::fmi3::c_api::Api = Fmu::API;

fn reach(state: ModelState) -> Fmu {
    Fmu::reach_named(CS, state, "hostile")
}

/// The states a controller instance reaches: Co-Simulation's, but Configuration and
/// Reconfiguration Mode, which need structural parameters (FMI 3.0 §2.3.6, §2.3.7) and the
/// controller has none (`configuration_mode_is_refused_without_structural_parameters`).
fn reachable_states(interface: Interface) -> Vec<ModelState> {
    let configuring = [ModelState::ConfigurationMode, ModelState::ReconfigurationMode];
    states_of(interface).into_iter().filter(|s| !configuring.contains(s)).collect()
}

fn combinations() -> Vec<(Interface, ModelState, Call)> {
    sweep(&[CS], reachable_states)
}

/// The controller's variables of `ty` that a plausible `fmi3Get<ty>`/`fmi3Set<ty>` uses: the
/// input phi for Float64 (settable in every state that allows a set), none for the other
/// types, of which it has no variables.
fn variables_of(ty: VarType) -> &'static [u32] {
    match ty {
        VarType::Float64 => &[vr::PHI],
        _ => &[],
    }
}

/// Calls `call` on `inst` with plausible arguments (NULL: the layer refuses it). The
/// controller has no FMU state (canGetAndSetFMUstate = false), so the FMU-state calls pass
/// NULL states and the layer refuses them for that reason.
fn invoke(inst: Fmi3Instance, call: Call) -> Fmi3Status {
    // SAFETY: an instance of the controller, or NULL.
    if let Some(status) = unsafe { invoke_model_independent(&API, inst, call) } {
        return status;
    }
    let (mut count, mut d, mut state, mut size) = (0usize, [0.0], null_mut(), 0usize);
    let mut bytes = [0u8; 16];
    let (mut element, mut independent, mut kind) = ([0usize; 1], [0u32; 1], [0i32; 1]);
    // SAFETY: every array has the length passed with it; out pointers are writable.
    unsafe {
        match call {
            Call::Get(ty) => invoke_typed(&API, inst, ty, true, variables_of(ty)),
            Call::Set(ty) => invoke_typed(&API, inst, ty, false, variables_of(ty)),
            Call::GetNumberOfVariableDependencies => {
                (API.fmi3GetNumberOfVariableDependencies)(inst, vr::X, &mut count)
            }
            Call::GetVariableDependencies => (API.fmi3GetVariableDependencies)(
                inst,
                vr::X,
                element.as_mut_ptr(),
                independent.as_mut_ptr(),
                element.as_mut_ptr(),
                kind.as_mut_ptr(),
                0,
            ),
            Call::GetDirectionalDerivative => (API.fmi3GetDirectionalDerivative)(
                inst,
                &vr::X,
                1,
                &vr::PHI,
                1,
                &1.0,
                1,
                d.as_mut_ptr(),
                1,
            ),
            Call::GetAdjointDerivative => (API.fmi3GetAdjointDerivative)(
                inst,
                &vr::X,
                1,
                &vr::PHI,
                1,
                &1.0,
                1,
                d.as_mut_ptr(),
                1,
            ),
            Call::GetOutputDerivatives => {
                (API.fmi3GetOutputDerivatives)(inst, &vr::X, 1, &1, d.as_mut_ptr(), 1)
            }
            // Model Exchange only: no states and no event indicators, arrays of 0.
            Call::SetContinuousStates => (API.fmi3SetContinuousStates)(inst, d.as_ptr(), 0),
            Call::GetContinuousStateDerivatives => {
                (API.fmi3GetContinuousStateDerivatives)(inst, d.as_mut_ptr(), 0)
            }
            Call::GetEventIndicators => (API.fmi3GetEventIndicators)(inst, d.as_mut_ptr(), 0),
            Call::GetContinuousStates => (API.fmi3GetContinuousStates)(inst, d.as_mut_ptr(), 0),
            Call::GetNominalsOfContinuousStates => {
                (API.fmi3GetNominalsOfContinuousStates)(inst, d.as_mut_ptr(), 0)
            }
            Call::GetFmuState => (API.fmi3GetFMUState)(inst, &mut state),
            Call::SetFmuState => (API.fmi3SetFMUState)(inst, state),
            Call::FreeFmuState => (API.fmi3FreeFMUState)(inst, &mut state),
            Call::SerializedFmuStateSize => {
                (API.fmi3SerializedFMUStateSize)(inst, state, &mut size)
            }
            Call::SerializeFmuState => {
                (API.fmi3SerializeFMUState)(inst, state, bytes.as_mut_ptr(), bytes.len())
            }
            Call::DeserializeFmuState => {
                (API.fmi3DeserializeFMUState)(inst, bytes.as_ptr(), bytes.len(), &mut state)
            }
            _ => unreachable!("{call:?} is model-independent (testkit)"),
        }
    }
}

/// After a refusal the instance still works: fmi3Reset, then a legal start.
fn assert_still_usable(fmu: &Fmu, context: &str) {
    if let Err(e) = fmu.still_usable() {
        panic!("{context}: {e}");
    }
}

fn model(fmu: &Fmu) -> PdController {
    fmu.with(|i| i.model.clone())
}

#[test]
fn every_call_in_every_state_follows_the_standard_table() {
    let mut cases = 0;
    for case in combinations() {
        let (interface, state, call) = case;
        let fmu = reach(state);
        let before = model(&fmu);
        let status = invoke(fmu.c, call);
        let log = fmu.take_log();
        let context = context(interface, state, call);
        if let Err(e) = check_against_table(case, status, &log, fmu.state()) {
            panic!("{e}");
        }
        if status == ERROR {
            // Refused by the table or for a reason of the arguments: nothing changed.
            assert_eq!(model(&fmu), before, "{context}: a refused call changes nothing");
            assert_still_usable(&fmu, &context);
        }
        cases += 1;
    }
    // 70 functions in the 4 Co-Simulation states the controller reaches (I N S X).
    assert_eq!(cases, 70 * 4);
}

/// Failures of allowed calls for a reason of the controller, not of the state: each with the
/// rule it follows.
const EXPECTED_FAILURES: &[(&str, &str)] = &[
    // §2.3.6: no structural parameters, no Configuration Mode.
    ("fmi3EnterConfigurationMode", "no structural parameters"),
    // Capabilities of the model description.
    ("fmi3GetFMUState", "canGetAndSetFMUState is false"),
    ("fmi3SetFMUState", "canGetAndSetFMUState is false"),
    ("fmi3FreeFMUState", "canGetAndSetFMUState is false"),
    ("fmi3SerializedFMUStateSize", "canSerializeFMUState is false"),
    ("fmi3SerializeFMUState", "canSerializeFMUState is false"),
    ("fmi3DeserializeFMUState", "canSerializeFMUState is false"),
    ("fmi3GetDirectionalDerivative", "providesDirectionalDerivatives = false"),
    ("fmi3GetAdjointDerivative", "providesAdjointDerivatives = false"),
    ("fmi3GetOutputDerivatives", "maxOutputDerivativeOrder = 0"),
    // §2.2.10: the per-element dependencies need providesPerElementDependencies = true.
    ("fmi3GetNumberOfVariableDependencies", "providesPerElementDependencies = false"),
    ("fmi3GetVariableDependencies", "providesPerElementDependencies = false"),
];

#[test]
fn calls_the_table_allows_succeed_or_fail_for_a_documented_reason() {
    let mut cases = 0;
    for (interface, state, call) in combinations() {
        if !fmi_export::fmi3::testkit::allowed(call, interface, state) {
            continue;
        }
        let fmu = reach(state);
        let status = invoke(fmu.c, call);
        let log = fmu.take_log();
        if status > WARNING {
            let known = EXPECTED_FAILURES
                .iter()
                .any(|(f, why)| *f == call.name() && log.iter().any(|m| m.2.contains(why)));
            assert!(known, "{}: status {status}: {log:?}", context(interface, state, call));
        }
        cases += 1;
    }
    assert_eq!(cases, ALLOWED);
}

/// The (function, state) pairs of the table allowed in the controller's four states.
const ALLOWED: usize = 145;

#[test]
fn configuration_mode_is_refused_without_structural_parameters() {
    let fmu = reach(ModelState::Instantiated);
    // SAFETY: live instance.
    assert_eq!(unsafe { (API.fmi3EnterConfigurationMode)(fmu.c) }, ERROR);
    let log = fmu.texts();
    assert!(
        log.contains("fmi3EnterConfigurationMode: this FMU has no structural parameters"),
        "{log}"
    );
    assert_eq!(fmu.state(), ModelState::Instantiated);
    let fmu = reach(ModelState::StepMode);
    // SAFETY: live instance.
    assert_eq!(unsafe { (API.fmi3EnterConfigurationMode)(fmu.c) }, ERROR);
    let log = fmu.texts();
    let why = "fmi3EnterConfigurationMode: this FMU has no structural parameters, so \
               Reconfiguration Mode must not be entered";
    assert!(log.contains(why), "{log}");
    assert_eq!(fmu.state(), ModelState::StepMode);
}

#[test]
fn every_function_refuses_a_null_instance() {
    let fmu = reach(ModelState::StepMode);
    for call in Call::all() {
        assert_eq!(invoke(null_mut(), call), ERROR, "{} with NULL", call.name());
    }
    // SAFETY: fmi3FreeInstance ignores NULL (FMI 3.0 §2.3.1).
    unsafe { (API.fmi3FreeInstance)(null_mut()) };
    assert_eq!(fmu.state(), ModelState::StepMode, "the live instance is untouched");
    assert!(fmu.take_log().is_empty(), "nothing reached the live instance's logger");
}

/// Runs `bad` on an instance in `state`, expects fmi3Error with `why` in a message of
/// `function` at status fmi3Error, the state and the model unchanged, the instance usable.
fn refused(state: ModelState, function: &str, why: &str, bad: impl FnOnce(&Fmu) -> Fmi3Status) {
    let fmu = reach(state);
    let before = model(&fmu);
    let status = bad(&fmu);
    let log: Vec<Message> = fmu.take_log();
    let context = format!("{function} in {}: {why}", state.name());
    assert_eq!(status, ERROR, "{context}: {log:?}");
    let said = log
        .iter()
        .any(|m| m.0 == ERROR && m.2.starts_with(&format!("{function}: ")) && m.2.contains(why));
    assert!(said, "{context}: not in {log:?}");
    assert_eq!((fmu.state(), model(&fmu)), (state, before), "{context}: nothing changed");
    assert_still_usable(&fmu, &context);
}

#[test]
fn null_arrays_and_out_pointers_are_refused_with_their_names() {
    use ModelState::*;
    let mut x = [0.0; 2];
    // SAFETY (every closure): NULL where the test says, valid pointers elsewhere.
    unsafe {
        refused(
            StepMode,
            "fmi3GetFloat64",
            "valueReferences is NULL but nValueReferences = 1",
            |f| (API.fmi3GetFloat64)(f.c, null(), 1, x.as_mut_ptr(), 1),
        );
        refused(StepMode, "fmi3GetFloat64", "values is NULL but nValues = 1", |f| {
            (API.fmi3GetFloat64)(f.c, &vr::X, 1, null_mut(), 1)
        });
        refused(
            StepMode,
            "fmi3SetFloat64",
            "valueReferences is NULL but nValueReferences = 1",
            |f| (API.fmi3SetFloat64)(f.c, null(), 1, x.as_ptr(), 1),
        );
        for state in [Instantiated, InitializationMode, StepMode] {
            refused(state, "fmi3SetFloat64", "values is NULL but nValues = 1", |f| {
                (API.fmi3SetFloat64)(f.c, &vr::PHI, 1, null(), 1)
            });
        }
        for which in 0..4 {
            refused(StepMode, "fmi3DoStep", "an output argument is NULL", |f| {
                let (mut a, mut b, mut c, mut t) = (false, false, false, 0.0);
                let (a, b, c) = (&mut a as *mut bool, &mut b as *mut bool, &mut c as *mut bool);
                let nul = |i: usize, p: *mut bool| if i == which { null_mut() } else { p };
                let t = if which == 3 { null_mut() } else { &mut t as *mut f64 };
                (API.fmi3DoStep)(f.c, 0.0, 1e-3, false, nul(0, a), nul(1, b), nul(2, c), t)
            });
        }
        refused(StepMode, "fmi3SetDebugLogging", "categories is NULL but nCategories = 1", |f| {
            (API.fmi3SetDebugLogging)(f.c, true, 1, null())
        });
    }
}

/// The Float64 scalars a master may set: the inputs and the parameters (not the output x,
/// not time), with their variability.
fn settable_float64() -> Vec<(u32, Variability, &'static str)> {
    VARIABLES
        .iter()
        .filter(|v| v.kind == Kind::Real)
        .filter(|v| matches!(v.causality, Causality::Input | Causality::Parameter))
        .map(|v| (v.vr, v.variability, v.name))
        .collect()
}

/// Sets `r` to `bad` and expects fmi3Error with a message, the model unchanged.
fn assert_bad_value_refused(fmu: &Fmu, r: u32, name: &str, bad: f64) {
    let before = model(fmu);
    // SAFETY: live instance, one-element arrays.
    assert_eq!(unsafe { (API.fmi3SetFloat64)(fmu.c, &r, 1, &bad, 1) }, ERROR, "{name} = {bad}");
    let log = fmu.take_log();
    let said = log.iter().any(|m| {
        m.0 == ERROR && m.2.starts_with("fmi3SetFloat64: ") && m.2.contains("not a finite number")
    });
    assert!(said, "{name} = {bad}: {log:?}");
    assert_eq!(model(fmu), before, "{name} = {bad} changed nothing");
}

#[test]
fn nan_and_infinity_are_refused_for_every_settable_float64() {
    let variables = settable_float64();
    let names: Vec<&str> = variables.iter().map(|v| v.2).collect();
    assert_eq!(names, ["phi", "omega", "Kp", "Kd", "x_max"]);
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        // Every settable variable before and during initialization.
        for state in [ModelState::Instantiated, ModelState::InitializationMode] {
            let fmu = reach(state);
            for &(r, _, name) in &variables {
                assert_bad_value_refused(&fmu, r, name, bad);
            }
            assert_still_usable(&fmu, "after NaN and infinite values");
        }
        // The inputs and the tunable parameters (none) while stepping (§4.2.1).
        let fmu = reach(ModelState::StepMode);
        for &(r, variability, name) in &variables {
            if variability != Variability::Fixed {
                assert_bad_value_refused(&fmu, r, name, bad);
            }
        }
        let (mut e, mut t, mut early, mut last) = (false, false, false, 0.0);
        // SAFETY: live instance, writable outs.
        let step = unsafe {
            (API.fmi3DoStep)(fmu.c, 0.0, 1e-3, true, &mut e, &mut t, &mut early, &mut last)
        };
        assert_eq!(step, OK, "{:?}", fmu.take_log());
    }
}

/// `fmi3DoStep(t, h)` with writable outs.
fn do_step(f: &Fmu, t: f64, h: f64) -> Fmi3Status {
    let (mut e, mut term, mut early, mut last) = (false, false, false, 0.0);
    // SAFETY: live instance, writable outs.
    unsafe { (API.fmi3DoStep)(f.c, t, h, true, &mut e, &mut term, &mut early, &mut last) }
}

#[test]
fn nan_and_infinite_arguments_are_refused() {
    use ModelState::*;
    let enter = |f: &Fmu, tol: Option<f64>, start: f64, stop: Option<f64>| unsafe {
        // SAFETY: live instance.
        (API.fmi3EnterInitializationMode)(
            f.c,
            tol.is_some(),
            tol.unwrap_or(0.0),
            start,
            stop.is_some(),
            stop.unwrap_or(0.0),
        )
    };
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let e = "fmi3EnterInitializationMode";
        refused(Instantiated, e, "tolerance = ", |f| enter(f, Some(bad), 0.0, None));
        refused(Instantiated, e, "startTime = ", |f| enter(f, None, bad, None));
        refused(Instantiated, e, "stopTime = ", |f| enter(f, None, 0.0, Some(bad)));
        refused(StepMode, "fmi3DoStep", "currentCommunicationPoint = ", |f| do_step(f, bad, 1e-3));
        refused(StepMode, "fmi3DoStep", "communicationStepSize = ", |f| do_step(f, 0.0, bad));
    }
    for h in [0.0, -1e-3] {
        refused(StepMode, "fmi3DoStep", "must be finite and > 0", |f| do_step(f, 0.0, h));
    }
    refused(Instantiated, "fmi3EnterInitializationMode", "not before startTime", |f| {
        enter(f, None, 1.0, Some(0.5))
    });
    refused(Instantiated, "fmi3EnterInitializationMode", "tolerance = 0", |f| {
        enter(f, Some(0.0), 0.0, None)
    });
    // The controller's own rules: x_max > 0 (its range is [0, inf)), steps that follow each
    // other within the stop time (here 1 s, the testkit's).
    refused(Instantiated, "fmi3SetFloat64", "x_max must be > 0, got 0", |f| unsafe {
        // SAFETY: one-element arrays.
        (API.fmi3SetFloat64)(f.c, &vr::X_MAX, 1, &0.0, 1)
    });
    refused(Instantiated, "fmi3SetFloat64", "outside its range", |f| unsafe {
        // SAFETY: one-element arrays.
        (API.fmi3SetFloat64)(f.c, &vr::X_MAX, 1, &-1.0, 1)
    });
    refused(StepMode, "fmi3DoStep", "does not match", |f| do_step(f, 0.5, 1e-3));
    refused(StepMode, "fmi3DoStep", "stopTime", |f| do_step(f, 0.0, 2.0));
}

#[test]
fn wrong_numbers_of_values_are_refused() {
    use ModelState::*;
    let mut v = [0.0; 3];
    // SAFETY (every closure): the arrays hold at least the lengths passed.
    for n_values in [0, 2, 3] {
        let why =
            format!("nValues = {n_values} but the value references [{}] hold 1 values", vr::X);
        refused(StepMode, "fmi3GetFloat64", &why, |f| unsafe {
            (API.fmi3GetFloat64)(f.c, &vr::X, 1, v.as_mut_ptr(), n_values)
        });
        let why =
            format!("nValues = {n_values} but the value references [{}] hold 1 values", vr::PHI);
        for state in [Instantiated, StepMode] {
            refused(state, "fmi3SetFloat64", &why, |f| unsafe {
                (API.fmi3SetFloat64)(f.c, &vr::PHI, 1, v.as_ptr(), n_values)
            });
        }
    }
    for n_values in [0, 1, 3] {
        let vrs = [vr::PHI, vr::OMEGA];
        let why = format!("nValues = {n_values}");
        refused(StepMode, "fmi3GetFloat64", &why, |f| unsafe {
            (API.fmi3GetFloat64)(f.c, vrs.as_ptr(), 2, v.as_mut_ptr(), n_values)
        });
        refused(StepMode, "fmi3SetFloat64", &why, |f| unsafe {
            (API.fmi3SetFloat64)(f.c, vrs.as_ptr(), 2, v.as_ptr(), n_values)
        });
    }
}

#[test]
fn unknown_value_references_are_refused_for_each_type() {
    use ModelState::*;
    for r in [3, 99, u32::MAX] {
        let why = format!("value reference {r} is not a Float64 variable");
        // SAFETY (every closure): arrays of the lengths passed.
        refused(StepMode, "fmi3GetFloat64", &why, |f| unsafe {
            (API.fmi3GetFloat64)(f.c, &r, 1, &mut 0.0, 1)
        });
        // A known reference first: the refused call sets nothing of it.
        refused(Instantiated, "fmi3SetFloat64", &why, |f| unsafe {
            (API.fmi3SetFloat64)(f.c, [vr::PHI, r].as_ptr(), 2, [0.1, 0.0].as_ptr(), 2)
        });
    }
    // The controller has Float64 variables only: phi is no variable of any other type.
    for (function, ty) in [("fmi3GetInt32", "an Int32"), ("fmi3GetBoolean", "a Boolean")] {
        let why = format!("value reference {} is not {ty} variable", vr::PHI);
        refused(StepMode, function, &why, |f| unsafe {
            if ty == "an Int32" {
                (API.fmi3GetInt32)(f.c, &vr::PHI, 1, &mut 0, 1)
            } else {
                (API.fmi3GetBoolean)(f.c, &vr::PHI, 1, &mut false, 1)
            }
        });
    }
    refused(Instantiated, "fmi3SetUInt64", "is not a UInt64 variable", |f| unsafe {
        (API.fmi3SetUInt64)(f.c, &vr::KP, 1, &1, 1)
    });
    // Known, but not settable: the output and the independent variable.
    refused(Instantiated, "fmi3SetFloat64", "x is an output and cannot be set", |f| unsafe {
        (API.fmi3SetFloat64)(f.c, &vr::X, 1, &0.0, 1)
    });
    refused(StepMode, "fmi3SetFloat64", "time is the independent variable", |f| unsafe {
        (API.fmi3SetFloat64)(f.c, &fmi3::TIME_VR, 1, &0.0, 1)
    });
    // A fixed parameter after initialization.
    refused(StepMode, "fmi3SetFloat64", "Kp is a fixed parameter", |f| unsafe {
        (API.fmi3SetFloat64)(f.c, &vr::KP, 1, &0.5, 1)
    });
}

/// The `fmi3LogMessageCallback` of the instantiation test: its environment is a list of
/// (status, message).
unsafe extern "C" fn collect(
    env: Fmi3InstanceEnvironment,
    status: Fmi3Status,
    _: *const std::ffi::c_char,
    message: *const std::ffi::c_char,
) {
    // SAFETY: the test's list; a NUL-terminated message.
    let (log, text) = unsafe {
        (
            &mut *(env as *mut Vec<(Fmi3Status, String)>),
            std::ffi::CStr::from_ptr(message).to_string_lossy().into_owned(),
        )
    };
    log.push((status, text));
}

#[test]
fn refused_instantiations_return_null_and_say_why() {
    let mut log: Vec<(Fmi3Status, String)> = Vec::new();
    let env = &mut log as *mut Vec<(Fmi3Status, String)> as Fmi3InstanceEnvironment;
    let name = CString::new("x").unwrap();
    let token = CString::new(fmi3::INSTANTIATION_TOKEN).unwrap();
    // The FMI 2.0 guid is not the FMI 3.0 token.
    let guid = CString::new(pd_controller::controller::model_description::GUID).unwrap();
    let cs = |token: *const std::ffi::c_char, event_mode: bool| unsafe {
        // SAFETY: valid strings; no required intermediate variables.
        (API.fmi3InstantiateCoSimulation)(
            name.as_ptr(),
            token,
            null(),
            false,
            true,
            event_mode,
            false,
            null(),
            0,
            env,
            Some(collect),
            None,
        )
    };
    // SAFETY: valid strings.
    let me = || unsafe {
        (API.fmi3InstantiateModelExchange)(
            name.as_ptr(),
            token.as_ptr(),
            null(),
            false,
            true,
            env,
            Some(collect),
        )
    };
    // SAFETY: valid strings; the optional callbacks absent.
    let se = || unsafe {
        (API.fmi3InstantiateScheduledExecution)(
            name.as_ptr(),
            token.as_ptr(),
            null(),
            false,
            true,
            env,
            Some(collect),
            None,
            None,
            None,
        )
    };
    let cases: [(&dyn Fn() -> Fmi3Instance, &str, &str); 5] = [
        (&|| cs(guid.as_ptr(), false), "fmi3InstantiateCoSimulation", "does not match"),
        (&|| cs(null(), false), "fmi3InstantiateCoSimulation", "instantiationToken NULL"),
        (&|| cs(token.as_ptr(), true), "fmi3InstantiateCoSimulation", "eventModeUsed = fmi3True"),
        (&me, "fmi3InstantiateModelExchange", "Model Exchange"),
        (&se, "fmi3InstantiateScheduledExecution", "Scheduled Execution"),
    ];
    for (instantiate, function, why) in cases {
        assert!(instantiate().is_null(), "{function}: {why}");
        let messages = std::mem::take(&mut log);
        let said = messages.iter().any(|m| {
            m.0 == ERROR && m.1.starts_with(&format!("{function}: ")) && m.1.contains(why)
        });
        assert!(said, "{function}: {why}: {messages:?}");
    }
    let fine = cs(token.as_ptr(), false);
    assert!(!fine.is_null(), "{log:?}");
    // SAFETY: the live instance, freed once.
    unsafe { (API.fmi3FreeInstance)(fine) };
}

/// With the feature `fault-injection` (`cargo test --release -p pd-controller --features
/// fault-injection --test fmi3_hostile`): a panic inside every function allowed in every
/// reachable state of the controller is an fmi3Error with the panic's message, the instance
/// goes to Terminated (FMI 3.0 §2.3.1) and fmi3Reset recovers it.
#[cfg(feature = "fault-injection")]
#[test]
fn a_panic_in_any_function_is_caught_and_terminates_the_instance() {
    let previous_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let mut cases = 0;
    for (interface, state, call) in combinations() {
        if !fmi_export::fmi3::testkit::allowed(call, interface, state) {
            continue;
        }
        let name = format!("fault-injection:panic:{}", call.name());
        let fmu = Fmu::reach_named(interface, state, &name);
        let context = context(interface, state, call);
        let status = invoke(fmu.c, call);
        let log = fmu.take_log();
        assert_eq!(status, ERROR, "{context}: {log:?}");
        let said = format!("{}: internal error (", call.name());
        assert!(log.iter().any(|m| m.0 == ERROR && m.2.contains(&said)), "{context}: {log:?}");
        assert_eq!(fmu.state(), ModelState::Terminated, "{context}");
        assert_still_usable(&fmu, &context);
        cases += 1;
    }
    std::panic::set_hook(previous_hook);
    assert_eq!(cases, ALLOWED);
}

/// A panic inside an instantiation function returns NULL with the panic's message.
#[cfg(feature = "fault-injection")]
#[test]
fn a_panic_in_instantiation_returns_null() {
    let previous_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let mut log: Vec<(Fmi3Status, String)> = Vec::new();
    let env = &mut log as *mut Vec<(Fmi3Status, String)> as Fmi3InstanceEnvironment;
    let name = CString::new("fault-injection:panic:fmi3InstantiateCoSimulation").unwrap();
    let token = CString::new(fmi3::INSTANTIATION_TOKEN).unwrap();
    // SAFETY: valid strings; no required intermediate variables.
    let c = unsafe {
        (API.fmi3InstantiateCoSimulation)(
            name.as_ptr(),
            token.as_ptr(),
            null(),
            false,
            true,
            false,
            false,
            null(),
            0,
            env,
            Some(collect),
            None,
        )
    };
    std::panic::set_hook(previous_hook);
    assert!(c.is_null());
    assert!(log.iter().any(|m| m.0 == ERROR && m.1.contains("internal error")), "{log:?}");
}
