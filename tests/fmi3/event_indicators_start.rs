//! No event indicator at round-off level at the start of Model Exchange: with no preload every
//! segment starts exactly at its rest length, where its elongation is ±1e-16 m of round-off;
//! the switching hysteresis (`physics::switching::SWITCH_HYSTERESIS`) starts each segment slack
//! with its indicator at −δ, so that a master's root finder (CVODE) does not start on a root.
//! Checked after initialization in both FMI versions (FMI 2.0: the in-process FMU's layout;
//! FMI 3.0: n_masses 0, 2, 10 set in Configuration Mode) and, for the FMI 2.0 layouts the test
//! binary cannot instantiate, on the simulation both front ends drive.

use crate::common::fmi3::{Instance, API};
use crate::common::{Slave, OK};
use fibre_pendulum::fmi2::exports::*;
use fibre_pendulum::fmi2::types::*;
use fibre_pendulum::model_description::{GUID, NUMBER_OF_EVENT_INDICATORS};
use fibre_pendulum::physics::parameters::Parameters;
use fibre_pendulum::physics::switching::SWITCH_HYSTERESIS;
use fibre_pendulum::simulation::{excitation, Method, Simulation};

/// The bound of the "done when".
const FLOOR: f64 = 1e-12;

fn check(z: &[f64], what: &str) {
    assert!(!z.is_empty(), "{what}");
    let least = z.iter().fold(f64::INFINITY, |m, z| m.min(z.abs()));
    assert!(least >= FLOOR, "{what}: min |z| = {least:e}, z = {z:?}");
    // Slack at the rest length: every indicator is −δ up to the round-off of the elongation.
    for z in z {
        assert!((z + SWITCH_HYSTERESIS).abs() < 1e-15, "{what}: z = {z:e}");
    }
}

#[test]
fn fmi2_indicators_are_off_zero_after_initialization() {
    let s = Slave::instantiate(GUID, FMI2_MODEL_EXCHANGE).expect("ME instance");
    s.init(1e-4);
    let mut z = vec![f64::NAN; NUMBER_OF_EVENT_INDICATORS];
    // SAFETY: live instance, arrays of the declared lengths, valid out pointers.
    unsafe {
        assert_eq!(fmi2GetEventIndicators(s.c, z.as_mut_ptr(), z.len()), OK);
        check(&z, "FMI 2.0 after fmi2ExitInitializationMode");
        // The initial event iteration switches nothing, and the first step asks for no event.
        let mut info = EventInfo::default();
        assert_eq!(fmi2NewDiscreteStates(s.c, &mut info), OK);
        assert_eq!(fmi2EnterContinuousTimeMode(s.c), OK);
        assert_eq!(fmi2GetEventIndicators(s.c, z.as_mut_ptr(), z.len()), OK);
        check(&z, "FMI 2.0 in continuous-time mode");
        let (mut enter, mut terminate) = (-1, -1);
        assert_eq!(fmi2CompletedIntegratorStep(s.c, 1, &mut enter, &mut terminate), OK);
        assert_eq!((enter, terminate), (FMI2_FALSE, FMI2_FALSE));
    }
}

#[test]
fn fmi3_indicators_are_off_zero_after_initialization_for_0_2_10_masses() {
    for n in [0usize, 2, 10] {
        let s = Instance::model_exchange();
        assert_eq!(s.configure(n as u64), OK);
        s.init(1e-4);
        let mut z = vec![f64::NAN; 2 * n + 2];
        // SAFETY: live instance, array of its event indicator count.
        let status = unsafe { (API.fmi3GetEventIndicators)(s.c, z.as_mut_ptr(), z.len()) };
        assert_eq!(status, OK);
        check(&z, &format!("FMI 3.0, n_masses = {n}"));
    }
}

#[test]
fn the_shared_simulation_starts_off_zero_for_0_2_10_masses() {
    for n in [0usize, 2, 10] {
        let p = Parameters { n_masses: n, ..Parameters::default() };
        let exc = excitation(&p, Default::default(), Default::default());
        let mut sim = Simulation::new(&p, exc, 1e-4, 0.0, Method::Explicit);
        sim.hold_branches();
        let mut z = vec![f64::NAN; 2 * n + 2];
        sim.event_indicators(&mut z);
        check(&z, &format!("simulation, n_masses = {n}"));
        assert_eq!(sim.update_branches(), 0, "n_masses = {n}: nothing switches at the start");
    }
}
