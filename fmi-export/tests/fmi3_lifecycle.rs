//! The FMI 3.0 front end driven through its whole C API by an in-process master, on the toy
//! model `Decay` (`fmi3_support`): structural parameters, arrays, Model Exchange,
//! Co-Simulation, FMU states, derivatives, logging. Each test asserts what the standard (or
//! the layer's documented contract) says the master sees.

mod fmi3_support;

use fmi3_support::*;
use fmi_export::fmi3::types::{Fmi3Instance, Fmi3Status};
use fmi_export::fmi3::{Interface, ModelState};
use std::ffi::{CStr, CString};
use std::ptr::{null, null_mut};

const ME: Interface = Interface::ModelExchange;
const CS: Interface = Interface::CoSimulation;

#[test]
fn get_version_is_3_0() {
    // SAFETY: no arguments; a static string.
    let v = unsafe { CStr::from_ptr(fmi_export::fmi3::c_api::fmi3GetVersion()) };
    assert_eq!(v.to_str().unwrap(), "3.0");
}

#[test]
fn structural_parameter_sizes_the_state_array_and_the_counts() {
    let fmu = Fmu::new(ME);
    let count = |f: unsafe extern "C" fn(Fmi3Instance, *mut usize) -> Fmi3Status| {
        let mut n = usize::MAX;
        // SAFETY: live instance, writable out.
        assert_eq!(unsafe { f(fmu.instance, &mut n) }, OK);
        n
    };
    assert_eq!(count(API.fmi3GetNumberOfContinuousStates), 2);
    assert_eq!(fmu.enter_configuration(), OK);
    assert_eq!(fmu.state(), ModelState::ConfigurationMode);
    assert_eq!(fmu.set_n(5), OK, "{}", fmu.texts());
    assert_eq!(fmu.exit_configuration(), OK);
    assert_eq!(fmu.state(), ModelState::Instantiated);
    assert_eq!(count(API.fmi3GetNumberOfContinuousStates), 5);
    assert_eq!(count(API.fmi3GetNumberOfEventIndicators), 5);
    // x is now an array of 5: nValues must be 5 + 1 for [x, k].
    let (s, v) = fmu.get_f64(&[X, K], 6);
    assert_eq!((s, v), (OK, vec![1.0, 1.0, 1.0, 1.0, 1.0, 1.0]));
    let (s, _) = fmu.get_f64(&[X, K], 3);
    assert_eq!(s, ERROR);
    let log = fmu.texts();
    assert!(
        log.contains("fmi3GetFloat64: nValues = 3 but the value references [3, 2] hold 6"),
        "{log}"
    );
}

#[test]
fn model_exchange_runs_through_event_and_continuous_time_mode() {
    let fmu = Fmu::new(ME);
    assert_eq!(fmu.set_f64(&[K], &[2.0]), OK);
    assert_eq!(fmu.enter_initialization(), OK);
    assert_eq!(fmu.exit_initialization(), OK);
    assert_eq!(fmu.state(), ModelState::EventMode);
    let (mut a, mut b, mut c, mut d, mut e, mut t) = (true, true, true, true, true, 1.0);
    // SAFETY: live instance, six writable outs.
    let s = unsafe {
        (API.fmi3UpdateDiscreteStates)(fmu.instance, &mut a, &mut b, &mut c, &mut d, &mut e, &mut t)
    };
    assert_eq!((s, a, b, c, d, e), (OK, false, false, false, false, false));
    assert_eq!(fmu.enter_continuous_time(), OK);
    assert_eq!(fmu.state(), ModelState::ContinuousTimeMode);
    // SAFETY: live instance; arrays of 2.
    unsafe {
        assert_eq!((API.fmi3SetTime)(fmu.instance, 0.5), OK);
        assert_eq!((API.fmi3SetContinuousStates)(fmu.instance, [3.0, 4.0].as_ptr(), 2), OK);
        let mut dx = [0.0; 2];
        assert_eq!((API.fmi3GetContinuousStateDerivatives)(fmu.instance, dx.as_mut_ptr(), 2), OK);
        assert_eq!(dx, [-6.0, -8.0], "dx/dt = -k x with k = 2");
        let mut z = [0.0; 2];
        assert_eq!((API.fmi3GetEventIndicators)(fmu.instance, z.as_mut_ptr(), 2), OK);
        assert_eq!(z, [2.5, 3.5]);
        let mut nominal = [0.0; 2];
        let s = (API.fmi3GetNominalsOfContinuousStates)(fmu.instance, nominal.as_mut_ptr(), 2);
        assert_eq!((s, nominal), (OK, [1.0, 1.0]));
        let mut x = [0.0; 2];
        assert_eq!((API.fmi3GetContinuousStates)(fmu.instance, x.as_mut_ptr(), 2), OK);
        assert_eq!(x, [3.0, 4.0]);
        let (mut enter, mut term) = (true, true);
        let s = (API.fmi3CompletedIntegratorStep)(fmu.instance, true, &mut enter, &mut term);
        assert_eq!((s, enter, term), (OK, false, false));
        assert_eq!((API.fmi3EnterEventMode)(fmu.instance), OK);
    }
    assert_eq!(fmu.state(), ModelState::EventMode);
    assert_eq!(fmu.model().steps, 1);
    assert_eq!(fmu.terminate(), OK);
    assert_eq!(fmu.state(), ModelState::Terminated);
    let (s, v) = fmu.get_f64(&[DER_X], 2);
    assert_eq!((s, v), (OK, vec![-6.0, -8.0]), "values stay readable in Terminated");
    assert_eq!(fmu.reset(), OK);
    assert_eq!(fmu.state(), ModelState::Instantiated);
    assert_eq!(fmu.model(), fmi_export::Model::instantiate(ME, fmi_export::model::Layout::Arrays));
}

#[test]
fn co_simulation_steps_with_the_out_arguments_of_fmi3_do_step() {
    let fmu = Fmu::new(CS);
    assert_eq!(fmu.enter_initialization(), OK);
    assert_eq!(fmu.exit_initialization(), OK);
    assert_eq!(fmu.state(), ModelState::StepMode, "no Event Mode in CS: straight to Step Mode");
    let (s, event, term, early, last) = fmu.do_step(0.0, 0.5);
    assert_eq!((s, event, term, early, last), (OK, false, false, false, 0.5));
    let (_, x) = fmu.get_f64(&[X], 2);
    assert!((x[0] - (-0.5f64).exp()).abs() < 1e-15, "x(0.5) = e^-0.5, got {}", x[0]);
    // Output derivatives: d x / dt = -x.
    let mut d = [0.0; 2];
    // SAFETY: arrays of 1 reference / order and 2 values.
    let s = unsafe { (API.fmi3GetOutputDerivatives)(fmu.instance, &X, 1, &1, d.as_mut_ptr(), 2) };
    assert_eq!((s, d), (OK, [-x[0], -x[1]]));
    // SAFETY: as above, order 2 > maxOutputDerivativeOrder = 1.
    let s = unsafe { (API.fmi3GetOutputDerivatives)(fmu.instance, &X, 1, &2, d.as_mut_ptr(), 2) };
    assert_eq!(s, ERROR);
    assert!(fmu.texts().contains("order 2 is not available: orders are 1..=1"));
    // Discard: the FMU stays where it was (FMI 3.0 section 4.2.1).
    let before = fmu.model();
    let (s, event, term, early, last) = fmu.do_step(0.5, 2.0);
    assert_eq!((s, event, term, early, last), (DISCARD, false, false, false, 0.5));
    assert_eq!((fmu.model(), fmu.state()), (before, ModelState::StepMode));
    assert!(fmu.texts().contains("fmi3DoStep: h = 2 > 1: step refused"));
}

#[test]
fn reconfiguration_mode_changes_a_tunable_structural_parameter_while_stepping() {
    let fmu = Fmu::new(CS);
    assert_eq!(fmu.enter_initialization(), OK);
    assert_eq!(fmu.exit_initialization(), OK);
    assert_eq!(fmu.do_step(0.0, 0.1).0, OK);
    assert_eq!(fmu.enter_configuration(), OK);
    assert_eq!(fmu.state(), ModelState::ReconfigurationMode);
    assert_eq!(fmu.set_f64(&[K], &[3.0]), ERROR, "only structural parameters here");
    assert!(fmu.texts().contains("value reference 2 is not a tunable structural parameter"));
    assert_eq!(fmu.set_n(3), OK);
    assert_eq!(fmu.exit_configuration(), OK);
    assert_eq!(fmu.state(), ModelState::StepMode, "back to where the simulation runs");
    let (s, x) = fmu.get_f64(&[X], 3);
    assert_eq!(s, OK);
    assert_eq!(x[2], 1.0, "the new element starts at its start value");
}

#[test]
fn structural_parameters_are_set_only_in_configuration_mode() {
    let fmu = Fmu::new(ME);
    assert_eq!(fmu.set_n(4), ERROR);
    let log = fmu.texts();
    assert!(log.contains("value reference 1 is a structural parameter"), "{log}");
    assert_eq!(fmu.model().n, 2, "nothing set");
    assert_eq!(fmu.enter_configuration(), OK);
    assert_eq!(fmu.set_f64(&[K], &[3.0]), ERROR);
    assert!(fmu.texts().contains("only structural parameters can be set in Configuration Mode"));
    assert_eq!(fmu.set_n(0), ERROR, "the model's own range check");
    assert!(fmu.texts().contains("n = 0: must be in 1..=16"));
}

#[test]
fn fmu_state_round_trips_through_get_set_serialize_and_deserialize() {
    let fmu = Fmu::new(CS);
    assert_eq!(fmu.enter_initialization(), OK);
    assert_eq!(fmu.exit_initialization(), OK);
    assert_eq!(fmu.do_step(0.0, 0.25).0, OK);
    let mut state = null_mut();
    // SAFETY: live instance; `state` NULL then a live state of this FMU.
    unsafe {
        assert_eq!((API.fmi3GetFMUState)(fmu.instance, &mut state), OK);
        let snapshot = fmu.model();
        assert_eq!(fmu.do_step(0.25, 0.25).0, OK);
        assert_ne!(fmu.model(), snapshot);
        let mut size = 0;
        assert_eq!((API.fmi3SerializedFMUStateSize)(fmu.instance, state, &mut size), OK);
        let mut bytes = vec![0u8; size];
        let s = (API.fmi3SerializeFMUState)(fmu.instance, state, bytes.as_mut_ptr(), size);
        assert_eq!(s, OK);
        let mut restored = null_mut();
        let s = (API.fmi3DeserializeFMUState)(fmu.instance, bytes.as_ptr(), size, &mut restored);
        assert_eq!(s, OK, "{}", fmu.texts());
        assert_eq!((API.fmi3SetFMUState)(fmu.instance, restored), OK);
        assert_eq!(fmu.model(), snapshot);
        assert_eq!(fmu.state(), ModelState::StepMode);
        // A corrupted byte is refused with the reason, and nothing changes.
        bytes[size - 1] ^= 0xff;
        let s = (API.fmi3DeserializeFMUState)(fmu.instance, bytes.as_ptr(), size, &mut restored);
        assert_eq!(s, ERROR);
        assert!(fmu.texts().contains("fmi3DeserializeFMUState: the serialized state is refused"));
        assert_eq!((API.fmi3FreeFMUState)(fmu.instance, &mut state), OK);
        assert!(state.is_null(), "fmi3FreeFMUState sets the pointer to NULL");
        assert_eq!((API.fmi3FreeFMUState)(fmu.instance, &mut restored), OK);
        assert_eq!((API.fmi3FreeFMUState)(fmu.instance, &mut restored), OK, "NULL: no-op");
    }
}

#[test]
fn an_fmu_state_of_one_interface_is_refused_by_the_other() {
    let (me, cs) = (Fmu::new(ME), Fmu::new(CS));
    let mut state = null_mut();
    // SAFETY: live instances; `state` a live state of this FMU (of the ME instance).
    unsafe {
        assert_eq!((API.fmi3GetFMUState)(me.instance, &mut state), OK);
        assert_eq!((API.fmi3SetFMUState)(cs.instance, state), ERROR);
        assert!(cs.texts().contains("taken from a Model Exchange instance"));
        assert_eq!((API.fmi3FreeFMUState)(me.instance, &mut state), OK);
    }
}

/// `fmi3GetDirectionalDerivative` or `fmi3GetAdjointDerivative` (`f`) of d der(x) / d x
/// with `seed` and room for `n_sensitivity` values.
fn derivative(
    fmu: &Fmu,
    f: unsafe extern "C" fn(
        Fmi3Instance,
        *const u32,
        usize,
        *const u32,
        usize,
        *const f64,
        usize,
        *mut f64,
        usize,
    ) -> Fmi3Status,
    seed: &[f64],
    n_sensitivity: usize,
) -> (Fmi3Status, Vec<f64>) {
    let mut out = vec![0.0; n_sensitivity];
    let (s, n) = (seed.as_ptr(), seed.len());
    // SAFETY: one unknown, one known, arrays of the given lengths.
    let status = unsafe { f(fmu.instance, &DER_X, 1, &X, 1, s, n, out.as_mut_ptr(), out.len()) };
    (status, out)
}

#[test]
fn directional_derivative_is_computed_and_adjoint_is_refused_by_default() {
    let fmu = Fmu::reach(ME, ModelState::EventMode);
    let d = derivative(&fmu, API.fmi3GetDirectionalDerivative, &[1.0, 2.0], 2);
    assert_eq!(d, (OK, vec![-1.0, -2.0]), "d der(x) / d x = -k I, k = 1");
    let (s, _) = derivative(&fmu, API.fmi3GetAdjointDerivative, &[1.0, 2.0], 2);
    assert_eq!(s, ERROR);
    let log = fmu.texts();
    assert!(log.contains("fmi3GetAdjointDerivative is not provided by this FMU"), "{log}");
    assert!(log.contains("providesAdjointDerivatives = false"), "{log}");
    // A seed of the wrong size for the knowns' values.
    let (s, _) = derivative(&fmu, API.fmi3GetDirectionalDerivative, &[1.0], 2);
    assert_eq!(s, ERROR);
    assert!(fmu.texts().contains("nSeed = 1 but the value references [3] hold 2 values"));
}

#[test]
fn variable_dependencies_list_each_element() {
    let fmu = Fmu::new(ME);
    let mut n = 0;
    // SAFETY: live instance; arrays of `n` elements.
    unsafe {
        assert_eq!((API.fmi3GetNumberOfVariableDependencies)(fmu.instance, DER_X, &mut n), OK);
        assert_eq!(n, 2);
        let (mut e, mut i, mut ei, mut k) = ([0; 2], [0; 2], [0; 2], [0; 2]);
        let mut call = |n| {
            let (e, i, ei, k) = (e.as_mut_ptr(), i.as_mut_ptr(), ei.as_mut_ptr(), k.as_mut_ptr());
            (API.fmi3GetVariableDependencies)(fmu.instance, DER_X, e, i, ei, k, n)
        };
        assert_eq!(call(2), OK);
        assert_eq!(call(1), ERROR);
        assert_eq!((e, i, ei, k), ([1, 2], [X, X], [1, 2], [5, 5]));
        assert!(fmu.texts().contains("nDependencies = 1, but value reference 4 has 2"));
    }
}

#[test]
fn typed_values_of_int32_and_boolean() {
    let fmu = Fmu::new(CS);
    // SAFETY: arrays of one.
    unsafe {
        assert_eq!((API.fmi3SetBoolean)(fmu.instance, &FROZEN, 1, &true, 1), OK);
        let mut b = false;
        assert_eq!((API.fmi3GetBoolean)(fmu.instance, &FROZEN, 1, &mut b, 1), OK);
        assert!(b);
        let mut steps = -1;
        assert_eq!((API.fmi3GetInt32)(fmu.instance, &STEPS, 1, &mut steps, 1), OK);
        assert_eq!(steps, 0);
        // A type the model has no variables of: the default answers with the reason.
        let mut v = 0i8;
        assert_eq!((API.fmi3GetInt8)(fmu.instance, &STEPS, 1, &mut v, 1), ERROR);
        assert!(fmu
            .texts()
            .contains("value reference 5 is not an Int8 variable: this FMU has none"));
        // nValueReferences = 0 is a valid call for any type.
        assert_eq!((API.fmi3GetInt8)(fmu.instance, null(), 0, null_mut(), 0), OK);
        let mut s = null();
        assert_eq!((API.fmi3GetString)(fmu.instance, &STEPS, 1, &mut s, 1), ERROR);
    }
}

#[test]
fn logging_goes_through_the_callback_with_the_instance_environment() {
    let fmu = Fmu::new(CS);
    let log = fmu.take_log();
    assert_eq!(log.len(), 1, "{log:?}");
    assert_eq!(
        (log[0].category.as_str(), log[0].text.as_str()),
        ("logEvents", "instantiated (Co-Simulation, resources none)")
    );
    // loggingOn enables every declared category but logCalls.
    assert_eq!(fmu.set_n(3), ERROR);
    let log = fmu.take_log();
    assert_eq!(log.len(), 1, "{log:?}");
    assert_eq!((log[0].status, log[0].category.as_str()), (ERROR, "logStatusError"));
    let calls = CString::new("logCalls").unwrap();
    // SAFETY: one category string.
    let s = unsafe { (API.fmi3SetDebugLogging)(fmu.instance, true, 1, &calls.as_ptr()) };
    assert_eq!(s, OK);
    assert_eq!((fmu.enter_initialization(), fmu.exit_initialization()), (OK, OK));
    assert_eq!(fmu.do_step(0.0, 0.0).0, ERROR, "h = 0 is refused");
    let log = fmu.take_log();
    assert!(log.iter().any(|m| m.category == "logCalls" && m.text.starts_with("fmi3DoStep(")));
    assert!(log
        .iter()
        .any(|m| m.text.contains("communicationStepSize = 0: must be finite and > 0")));
    // All categories off: nothing reaches the master, even an error.
    // SAFETY: no categories (all).
    assert_eq!(unsafe { (API.fmi3SetDebugLogging)(fmu.instance, false, 0, null()) }, OK);
    let log = fmu.take_log();
    assert!(log.iter().all(|m| m.text.starts_with("fmi3SetDebugLogging(")), "{log:?}");
    assert_eq!(fmu.set_n(3), ERROR);
    assert!(fmu.take_log().is_empty());
    // An unknown category is refused with the declared ones.
    // SAFETY: as above, logging of errors back on first.
    unsafe {
        let e = CString::new("logStatusError").unwrap();
        assert_eq!((API.fmi3SetDebugLogging)(fmu.instance, true, 1, &e.as_ptr()), OK);
        let bad = CString::new("logNonsense").unwrap();
        assert_eq!((API.fmi3SetDebugLogging)(fmu.instance, true, 1, &bad.as_ptr()), ERROR);
    }
    let log = fmu.texts();
    assert!(log.contains("unknown log category \"logNonsense\""), "{log}");
}

#[test]
fn logging_off_at_instantiation_means_the_callback_is_never_called() {
    let fmu = Fmu::with_logging(CS, false);
    assert_eq!(fmu.set_n(3), ERROR);
    assert_eq!(fmu.do_step(0.0, 1.0).0, ERROR);
    assert!(fmu.take_log().is_empty(), "FMI 3.0 section 2.3.1: loggingOn = fmi3False");
}
