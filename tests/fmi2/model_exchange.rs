//! Model Exchange through the C ABI: the state machine and its error paths,
//! derivatives and event indicators against the model, the n_masses rule, and
//! an ME run with a test integrator against the Co-Simulation run.

use crate::common::{pendulum, vr, Slave, ERROR, OK, WARNING};
use crate::hostile_support::{fmi2_standard, invoke, message_count, messages_since, state};
use fibre_pendulum::fmi2::exports::*;
use fibre_pendulum::fmi2::state_machine::{Call, Interface, ModelState};
use fibre_pendulum::fmi2::types::*;
use fibre_pendulum::model_description::{
    Kind, CONTINUOUS_STATES, GUID, NUMBER_OF_EVENT_INDICATORS, N_MASSES, VARIABLES,
};
use fibre_pendulum::physics::excitation::Excitation;
use fibre_pendulum::physics::model::Model;
use fibre_pendulum::physics::parameters::Parameters;
use fibre_pendulum::physics::switching::{branch, indicator, SWITCH_HYSTERESIS};

const NX: usize = 8 * N_MASSES + 2;

fn me() -> Slave {
    Slave::instantiate(GUID, FMI2_MODEL_EXCHANGE).expect("ME instance")
}

/// An ME instance brought into `target` by a legal sequence.
fn reach(target: ModelState) -> Slave {
    let s = me();
    // SAFETY: live instance throughout.
    unsafe {
        match target {
            ModelState::Instantiated => {}
            ModelState::InitializationMode => {
                assert_eq!(fmi2SetupExperiment(s.c, 1, 1e-4, 0.0, 0, 0.0), OK);
                assert_eq!(fmi2EnterInitializationMode(s.c), OK);
            }
            ModelState::EventMode => s.init(1e-4),
            ModelState::ContinuousTimeMode => {
                s.init(1e-4);
                assert_eq!(fmi2EnterContinuousTimeMode(s.c), OK);
            }
            ModelState::Terminated => {
                s.init(1e-4);
                assert_eq!(fmi2Terminate(s.c), OK);
            }
            other => panic!("{} is not a Model Exchange state", other.name()),
        }
    }
    assert_eq!(state(&s), target);
    s
}

/// Every call in every Model Exchange state against the standard's table (FMI 2.0.4 §3.2.3,
/// `fmi2_standard`): a refused call returns fmi2Error with the one message and changes no state.
#[test]
fn every_call_in_every_model_exchange_state_follows_the_table() {
    use ModelState::*;
    let mut cases = 0;
    for target in [Instantiated, InitializationMode, EventMode, ContinuousTimeMode, Terminated] {
        for call in Call::ALL {
            let mut s = reach(target);
            let before = message_count(&s);
            // SAFETY: live instance; FreeInstance frees it.
            let Some(status) = (unsafe { invoke(pendulum(), s.c, call) }) else {
                s.c = std::ptr::null_mut();
                continue;
            };
            let new = messages_since(&s, before);
            match fmi2_standard::refusal(call, Interface::ModelExchange, target) {
                Some(message) => {
                    assert_eq!(status, ERROR, "{} in {}", call.name(), target.name());
                    assert_eq!(new, vec![(ERROR, message)], "{}", call.name());
                    assert_eq!(state(&s), target, "a rejected call changes no state");
                }
                None => {
                    let refused = new.iter().find(|m| m.1.contains("not allowed in state"));
                    assert!(refused.is_none(), "{} in {}: {refused:?}", call.name(), target.name());
                }
            }
            cases += 1;
        }
    }
    assert_eq!(cases, 5 * Call::ALL.len() - 5, "all but FreeInstance, which frees");
}

/// The continuous states, derivatives and event indicators of `s`.
fn states(s: &Slave) -> Vec<f64> {
    let mut x = vec![f64::NAN; NX];
    // SAFETY: live instance, array of NX values.
    assert_eq!(unsafe { fmi2GetContinuousStates(s.c, x.as_mut_ptr(), NX) }, OK);
    x
}

fn derivatives(s: &Slave) -> Vec<f64> {
    let mut dx = vec![f64::NAN; NX];
    // SAFETY: live instance, array of NX values.
    assert_eq!(unsafe { fmi2GetDerivatives(s.c, dx.as_mut_ptr(), NX) }, OK);
    dx
}

fn indicators(s: &Slave) -> Vec<f64> {
    let mut g = vec![f64::NAN; NUMBER_OF_EVENT_INDICATORS];
    // SAFETY: live instance, array of the declared length.
    let status = unsafe { fmi2GetEventIndicators(s.c, g.as_mut_ptr(), g.len()) };
    assert_eq!(status, OK);
    g
}

fn set_states(s: &Slave, t: f64, x: &[f64]) {
    // SAFETY: live instance, array of NX values.
    unsafe {
        assert_eq!(fmi2SetTime(s.c, t), OK);
        assert_eq!(fmi2SetContinuousStates(s.c, x.as_ptr(), x.len()), OK);
    }
}

/// `fmi2CompletedIntegratorStep`: whether the FMU asks for an event.
fn completed_step(s: &Slave) -> Fmi2Boolean {
    let (mut enter, mut terminate) = (-1, -1);
    // SAFETY: live instance, valid out pointers.
    assert_eq!(unsafe { fmi2CompletedIntegratorStep(s.c, 1, &mut enter, &mut terminate) }, OK);
    assert_eq!(terminate, FMI2_FALSE);
    enter
}

/// Event mode and back: the branches follow the present elongations.
fn handle_event(s: &Slave) {
    let mut info = EventInfo::default();
    // SAFETY: live instance, valid out pointer.
    unsafe {
        assert_eq!(fmi2EnterEventMode(s.c), OK);
        assert_eq!(fmi2NewDiscreteStates(s.c, &mut info), OK);
        assert_eq!(fmi2EnterContinuousTimeMode(s.c), OK);
    }
    assert_eq!(info, EventInfo::default(), "converged, no state jump, no time event");
}

#[test]
fn derivatives_and_indicators_are_the_models() {
    let s = reach(ModelState::ContinuousTimeMode);
    let p = Parameters::default();
    let model = Model::new(&p);
    let exc = Excitation { x0: p.x0, f: p.f, ..Default::default() };
    // A state away from the start: the pendulum swung and every mass moved.
    let t = 0.0137;
    let mut y = model.initial_state(&exc, t);
    for (k, v) in y.iter_mut().enumerate() {
        *v += 1e-3 * ((k as f64) * 0.7).sin();
    }
    let order: Vec<usize> = model.layout().fmi_order().collect();
    let x: Vec<f64> = order.iter().map(|&i| y[i]).collect();
    set_states(&s, t, &x);
    handle_event(&s); // branches for this state
    assert_eq!(states(&s), x);
    let mut g = vec![0.0; model.switch_count()];
    model.switches(&exc, t, &y, &mut g);
    // From the start (every segment slack at its rest length) to this state: taut where
    // stretched beyond the hysteresis; the indicators are the elongations shifted by it.
    let taut: Vec<bool> = g.iter().map(|&g| branch(false, g, 0.0)).collect();
    let z: Vec<f64> = g.iter().zip(&taut).map(|(&g, &b)| indicator(b, g)).collect();
    assert_eq!(indicators(&s), z, "indicators are the segment elongations -+ the hysteresis");
    assert!(z.iter().all(|z| z.abs() >= SWITCH_HYSTERESIS * 0.99));
    assert!(taut.iter().any(|b| *b) && taut.iter().any(|b| !*b), "both branches occur");
    let mut dy = vec![0.0; y.len()];
    model.derivatives(&exc, t, &y, &taut, &mut dy);
    let expected: Vec<f64> = order.iter().map(|&i| dy[i]).collect();
    assert_eq!(derivatives(&s), expected);
    // The state and derivative variables read the same numbers.
    for (k, cs) in CONTINUOUS_STATES.iter().enumerate() {
        let name = |r| VARIABLES.iter().find(|v| v.kind == Kind::Real && v.vr == r).unwrap().name;
        assert_eq!(s.get(name(cs.vr)), x[k], "{}", name(cs.vr));
        assert_eq!(s.get(name(cs.derivative_vr)), expected[k], "{}", name(cs.derivative_vr));
    }
}

#[test]
fn branches_stay_locked_until_an_event() {
    let s = reach(ModelState::ContinuousTimeMode);
    let p = Parameters::default();
    let model = Model::new(&p);
    let exc = Excitation { x0: p.x0, f: p.f, ..Default::default() };
    let order: Vec<usize> = model.layout().fmi_order().collect();
    // From slack, the branches of eq. 2 with the switching hysteresis.
    let branches = |y: &[f64]| {
        let mut g = vec![0.0; model.switch_count()];
        model.switches(&exc, 0.0, y, &mut g);
        g.iter().map(|&g| branch(false, g, 0.0)).collect::<Vec<bool>>()
    };
    let rhs = |y: &[f64], taut: &[bool]| {
        let mut dy = vec![0.0; y.len()];
        model.derivatives(&exc, 0.0, y, taut, &mut dy);
        order.iter().map(|&i| dy[i]).collect::<Vec<f64>>()
    };
    // The pendulum turned towards B by 0.01 rad, the masses where they started:
    // fibre 2's first segment is stretched, fibre 1's compressed.
    let mut y = model.initial_state(&exc, 0.0);
    let (old, x_old) = (branches(&y), states(&s));
    y[model.layout().pendulum()] = 0.01;
    let new = branches(&y);
    assert_ne!(old, new, "the move switches segments");
    let x: Vec<f64> = order.iter().map(|&i| y[i]).collect();
    set_states(&s, 0.0, &x);
    assert_eq!(derivatives(&s), rhs(&y, &old), "locked: the branches of the last event");
    assert_eq!(completed_step(&s), FMI2_TRUE, "a step event for the unseen switch");
    handle_event(&s);
    assert_eq!(completed_step(&s), FMI2_FALSE, "consistent again");
    assert_eq!(derivatives(&s), rhs(&y, &new), "switched in event mode");
    assert_ne!(rhs(&y, &old), rhs(&y, &new));
    assert_eq!(x_old[0], 0.0);
}

#[test]
fn wrong_lengths_and_values_are_refused() {
    let s = reach(ModelState::ContinuousTimeMode);
    let mut x = vec![0.0; NX + 1];
    let before = message_count(&s);
    // SAFETY: live instance, arrays longer than the lengths passed.
    unsafe {
        assert_eq!(fmi2GetContinuousStates(s.c, x.as_mut_ptr(), NX + 1), ERROR);
        assert_eq!(fmi2GetDerivatives(s.c, x.as_mut_ptr(), NX - 1), ERROR);
        assert_eq!(fmi2GetEventIndicators(s.c, x.as_mut_ptr(), 1), ERROR);
        assert_eq!(fmi2SetTime(s.c, f64::NAN), ERROR);
        x[3] = f64::INFINITY;
        assert_eq!(fmi2SetContinuousStates(s.c, x.as_ptr(), NX), ERROR);
        assert_eq!(fmi2GetDerivatives(s.c, std::ptr::null_mut(), NX), ERROR);
        assert_eq!(fmi2NewDiscreteStates(s.c, std::ptr::null_mut()), ERROR, "wrong state too");
    }
    let new = messages_since(&s, before);
    assert!(new[0].1.contains("nx = ") && new[0].1.contains(&format!("has {NX}")), "{new:?}");
    assert!(new[2].1.contains(&format!("has {NUMBER_OF_EVENT_INDICATORS}")), "{new:?}");
    assert!(new[4].1.contains("x[3] = inf"), "{new:?}");
    assert_eq!(states(&s)[3], {
        let fresh = reach(ModelState::ContinuousTimeMode);
        states(&fresh)[3]
    });
    // Tunable parameters wait for event mode.
    assert_eq!(s.set("f", 4.0), ERROR);
    assert!(s.last_message().contains("event mode"), "{}", s.last_message());
    assert_eq!(s.set("x", 0.001), OK, "inputs may change");
}

#[test]
fn n_masses_is_fixed_in_model_exchange_only() {
    let n = vr_int("n_masses");
    let other = if N_MASSES == 3 { 4 } else { 3 };
    let s = me();
    // SAFETY: live instance, one-element arrays.
    unsafe {
        assert_eq!(fmi2SetInteger(s.c, &n, 1, &other), ERROR);
        let m = s.last_message();
        assert!(
            m.contains("n_masses") && m.contains("--n-masses") && m.contains("Model Exchange"),
            "{m}"
        );
        assert_eq!(fmi2SetInteger(s.c, &n, 1, &(N_MASSES as i32)), OK, "its own value");
    }
    // Co-Simulation runs any n_masses; the described point masses' variables
    // then read as 0 with fmi2Warning, so that masters reading
    // every variable (libcosim) go on.
    let cs = Slave::new();
    // SAFETY: live instance, one-element arrays.
    assert_eq!(unsafe { fmi2SetInteger(cs.c, &n, 1, &other) }, OK);
    cs.init(1e-4);
    cs.run(1e-3, 10);
    assert!(cs.get("phi").is_finite() && cs.get("der(omega)").is_finite());
    if N_MASSES > 0 {
        let mut v = 0.0;
        // SAFETY: live instance, one-element arrays (logging off: a warning
        // is logged all the same).
        let status = unsafe { fmi2GetReal(cs.c, &vr("fibre1.mass[1].x"), 1, &mut v) };
        assert_eq!((status, v), (WARNING, 0.0));
        let m = cs.last_message();
        assert!(
            m.contains(&format!("n_masses = {N_MASSES}"))
                && m.contains(&format!("n_masses = {other}")),
            "{m}"
        );
        let logged = cs.message_count(WARNING);
        let both = [vr("phi"), vr("der(fibre2.mass[1].v_y)")];
        let mut values = [f64::NAN; 2];
        // SAFETY: live instance, two-element arrays.
        let status = unsafe { fmi2GetReal(cs.c, both.as_ptr(), 2, values.as_mut_ptr()) };
        assert_eq!(status, WARNING);
        assert_eq!(values, [cs.get("phi"), 0.0], "the other values are read as usual");
        assert_eq!(cs.message_count(WARNING), logged + 1, "every warning has its message");
        assert_eq!(cs.step(0.01, 1e-3), OK, "and the instance goes on");
    }
}

#[test]
fn co_simulation_reads_the_states_of_the_described_layout() {
    if N_MASSES == 0 {
        return;
    }
    let cs = Slave::new();
    cs.init(1e-6);
    cs.run(1e-3, 50);
    // With the default layout the fibre points i/11 are the masses.
    if N_MASSES == 10 {
        assert_eq!(cs.get("fibre1.mass[3].x"), cs.get("fibre1.x[3]"));
        assert_eq!(cs.get("fibre2.mass[7].y"), cs.get("fibre2.y[7]"));
    }
    assert_eq!(cs.get("der(fibre1.mass[2].x)"), cs.get("fibre1.mass[2].v_x"));
    assert_eq!(cs.get("der(phi)"), cs.get("omega"));
}

fn vr_int(name: &str) -> u32 {
    VARIABLES.iter().find(|v| v.name == name).unwrap().vr
}

/// An ME run with classical RK4 at a fixed step, the events located by
/// bisection on the indicators and the step events of
/// fmi2CompletedIntegratorStep handled, against the Co-Simulation run at a
/// tight tolerance: the same trajectory.
#[test]
fn a_fixed_step_run_with_events_matches_co_simulation() {
    let s = reach(ModelState::ContinuousTimeMode);
    let (h, steps) = (2e-5, 10_000); // 0.2 s
    let rk4 = |t: f64, x: &[f64], h: f64| -> Vec<f64> {
        let f = |t: f64, x: &[f64]| {
            set_states(&s, t, x);
            derivatives(&s)
        };
        let add = |a: &[f64], k: &[f64], c: f64| -> Vec<f64> {
            a.iter().zip(k).map(|(a, k)| a + c * k).collect()
        };
        let k1 = f(t, x);
        let k2 = f(t + h / 2.0, &add(x, &k1, h / 2.0));
        let k3 = f(t + h / 2.0, &add(x, &k2, h / 2.0));
        let k4 = f(t + h, &add(x, &k3, h));
        (0..x.len()).map(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])).collect()
    };
    let side = |g: &[f64]| g.iter().map(|g| *g > 0.0).collect::<Vec<_>>();
    let (mut t, mut x) = (0.0, states(&s));
    let (mut events, mut step_events) = (0, 0);
    let cs = Slave::new();
    cs.init(1e-9);
    let mut worst: f64 = 0.0;
    for k in 1..=steps {
        set_states(&s, t, &x);
        let before = side(&indicators(&s));
        let mut next = rk4(t, &x, h);
        set_states(&s, t + h, &next);
        if side(&indicators(&s)) != before {
            // Bisect the step for the first sign change, to 1e-12 s.
            let (mut a, mut b) = (0.0, h);
            while b - a > 1e-12 {
                let m = 0.5 * (a + b);
                set_states(&s, t + m, &rk4(t, &x, m));
                if side(&indicators(&s)) == before {
                    a = m;
                } else {
                    b = m;
                }
            }
            let at = rk4(t, &x, b);
            set_states(&s, t + b, &at);
            handle_event(&s);
            events += 1;
            next = rk4(t + b, &at, h - b);
            set_states(&s, t + h, &next);
        }
        // A completed step: the FMU asks for a step event where a locked
        // branch disagrees with its indicator (a switch unseen by signs).
        if completed_step(&s) == FMI2_TRUE {
            handle_event(&s);
            step_events += 1;
        }
        (t, x) = (k as f64 * h, next);
        if k % 50 == 0 {
            assert_eq!(cs.step(t - 1e-3, 1e-3), OK);
            worst = worst.max((x[0] - cs.get("phi")).abs());
        }
    }
    // RK4 at 20 us against CS at 1e-9, switches located to 1e-12 s: measured
    // 4.6e-7 rad (62 events, 10 step events). Ignoring the step events (a
    // segment left on a branch its indicator contradicts) gave 2.3e-4 rad.
    assert!(events > 10, "{events} events: the segments switch");
    assert!(worst < 2e-5, "max |phi_ME - phi_CS| = {worst} rad over 0.2 s, {events} events");
    println!(
        "ME RK4 vs CS: max |dphi| = {worst:e} rad, {events} events, {step_events} step events"
    );
}
