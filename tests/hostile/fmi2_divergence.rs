//! Integration failure under a hostile master, through the C ABI: absurd
//! stiffness, divergence and unresolvable excitation end the step with
//! fmi2Discard within bounded CPU time, with fmi2Terminated = true, the last
//! successful time, outputs that are never NaN with fmi2OK, and an instance
//! that fmi2Reset brings back to a normal run. The cases are the pendulum's
//! physics; for both FMUs, the model's own failing step (`Fmu::fail_step`)
//! ends the same way, and a model that cannot fail a step never does.

use crate::common::{Fmu, Slave, DISCARD, ERROR, OK};
use crate::hostile_support::*;
use fibre_pendulum::fmi2::state_machine::ModelState;
use fibre_pendulum::model_description::{Causality, Kind};
use std::time::Duration;

/// A failing run: parameters set before initialization, or an input (or
/// tunable parameter) set after two normal steps; then one step of `h`, and
/// the words its message must hold.
struct Case {
    parameters: &'static [(&'static str, f64)],
    input: Option<(&'static str, f64)>,
    h: f64,
    words: &'static str,
}

const DIVERGED: &str = "became non-finite";
const TOO_STIFF: &str = "too stiff or singular";
const TOO_LONG: &str = "integration steps";

const CASES: &[Case] = &[
    Case { parameters: &[("k_v", 1e300)], input: None, h: 1e-3, words: TOO_STIFF },
    Case { parameters: &[("b_v", 1e300)], input: None, h: 1e-3, words: "" },
    // I_A = 5e-324 is refused at initialization (f_natural overflows):
    // fmi2::lifecycle / parameters tests.
    Case { parameters: &[("m_v", 5e-324)], input: None, h: 1e-3, words: DIVERGED },
    Case { parameters: &[("g", 1e300)], input: None, h: 1e-3, words: TOO_STIFF },
    Case { parameters: &[("m", 1e300)], input: None, h: 1e-3, words: TOO_STIFF },
    Case { parameters: &[("l", 1e300)], input: None, h: 1e-3, words: TOO_STIFF },
    Case { parameters: &[("a", 1e300)], input: None, h: 1e-3, words: DIVERGED },
    Case { parameters: &[("omega_start", 1e300)], input: None, h: 1e-3, words: TOO_STIFF },
    Case { parameters: &[("omega_start", -1e300)], input: None, h: 1e-3, words: TOO_STIFF },
    Case { parameters: &[("x0", 1e300)], input: None, h: 1e-3, words: TOO_STIFF },
    Case { parameters: &[("f", 1e300)], input: None, h: 1e-3, words: TOO_STIFF },
    // Both failures say "too stiff": the step budget or the step size floor.
    Case {
        parameters: &[("n_masses", 0.0), ("k_v", 1e22)],
        input: None,
        h: 1e-3,
        words: "too stiff",
    },
    Case { parameters: &[], input: Some(("x", 1e200)), h: 1e-3, words: "" },
    Case { parameters: &[], input: Some(("x", -1e300)), h: 1e-3, words: DIVERGED },
    Case { parameters: &[], input: Some(("x0", 1e300)), h: 1e-3, words: "" },
    // 1 MHz excitation: far more steps than the budget of a 0.1 s step.
    Case { parameters: &[], input: Some(("f", 1e6)), h: 0.1, words: TOO_LONG },
];

/// Runs one case and checks everything a master relies on after a discard.
fn check(case: &Case) {
    let label = format!("{:?} {:?}", case.parameters, case.input);
    println!("[hostile] divergence case {label}");
    let s = Slave::new();
    for (name, value) in case.parameters {
        assert_eq!(s.set_any(name, *value), OK, "{label}");
    }
    s.init(1e-4);
    if let Some((name, value)) = case.input {
        s.run(1e-3, 2);
        assert_eq!(s.set(name, value), OK, "{label}");
    }
    let t = step_status(&s).1;
    let (started, before) = (thread_cpu_time(), message_count(&s));
    let status = s.step(t, case.h);
    let spent = thread_cpu_time() - started;
    assert!(spent < Duration::from_secs(10), "{label}: the discard took {spent:?} of CPU");
    assert_discarded(&s, before, status, (t, case.h), case.words, &label);
}

/// The CPU time of the calling thread: the bound on a discarded step is on the work the FMU does,
/// which a loaded machine does not stretch as it stretches wall time.
fn thread_cpu_time() -> Duration {
    let mut now = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: a valid clock id and a pointer to a live timespec.
    let status = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut now) };
    assert_eq!(status, 0, "clock_gettime(CLOCK_THREAD_CPUTIME_ID)");
    Duration::new(now.tv_sec as u64, now.tv_nsec as u32)
}

/// What a master relies on after the step from `t` of `h` = `step` that
/// returned `status` (its messages after the first `before`): fmi2Discard
/// with one message holding `words`, stepFailed, fmi2Terminated and a last
/// successful time within the step, outputs never NaN with fmi2OK, no
/// further step, and fmi2Terminate and fmi2Reset back to a normal run.
fn assert_discarded(
    s: &Slave,
    before: usize,
    status: i32,
    (t, h): (f64, f64),
    words: &str,
    label: &str,
) {
    let words = ["was not completed", "last successful time", words];
    assert_rejected(s, before, status, DISCARD, &words);
    assert_eq!(state(s), ModelState::StepFailed);
    let (terminated, last) = step_status(s);
    assert!(terminated, "{label}: fmi2Terminated");
    assert!((t..t + h).contains(&last), "{label}: last successful time {last}");
    assert_outputs_not_nan(s, label);
    let before = message_count(s);
    let status = s.step(last, h);
    assert_rejected(s, before, status, ERROR, &["not allowed in state stepFailed"]);
    // SAFETY: live instance.
    assert_eq!(unsafe { (s.fmu.api.fmi2Terminate)(s.c) }, OK, "{label}");
    assert_sound(s);
}

#[test]
fn every_failure_ends_in_discard_with_the_last_successful_time() {
    for case in CASES {
        check(case);
    }
    report("integration failures", CASES.len());
}

for_each_fmu!(a_failed_step_is_discarded_and_a_model_that_cannot_fail_never_discards);

/// A model that can fail a step (`Fmu::fail_step`: the pendulum with an
/// overflowing anchor displacement) ends it as the cases above do. One that
/// cannot (the controller's algebraic law) completes every step, with
/// outputs never NaN, whatever finite extremes its inputs take together.
fn a_failed_step_is_discarded_and_a_model_that_cannot_fail_never_discards(fmu: &'static Fmu) {
    let s = Slave::of(fmu);
    s.init(1e-4);
    s.run(1e-3, 1);
    if let Some(fail_step) = fmu.fail_step {
        let before = message_count(&s);
        fail_step(&s);
        assert_discarded(&s, before, DISCARD, (1e-3, 1e-3), "", fmu.name);
        report("the model's own step failure", 1);
        return;
    }
    let inputs: Vec<_> = (fmu.variables.iter())
        .filter(|v| v.causality == Causality::Input && v.kind == Kind::Real)
        .collect();
    let extremes = [f64::MAX, -f64::MAX, 1e300, -5e-324, 0.0];
    let combinations = extremes.len().pow(inputs.len() as u32);
    for c in 0..combinations {
        let values: Vec<f64> = (0..inputs.len())
            .map(|i| extremes[c / extremes.len().pow(i as u32) % extremes.len()])
            .collect();
        for (v, &value) in inputs.iter().zip(&values) {
            assert_eq!(s.set(v.name, value), OK, "{} = {value:e}", v.name);
        }
        let label = format!("{}: inputs {values:?}", fmu.name);
        let t = step_status(&s).1;
        assert_eq!(s.step(t, 1e-3), OK, "{label}: {:?}", problems(&s));
        assert_outputs_not_nan(&s, &label);
    }
    report("extreme inputs of a model that cannot fail a step", combinations);
}
