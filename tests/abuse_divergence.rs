//! Integration failure under a hostile master, through the C ABI: absurd
//! stiffness, divergence and unresolvable excitation end the step with
//! fmi2Discard within bounded wall time, with fmi2Terminated = true, the last
//! successful time, outputs that are never NaN with fmi2OK, and an instance
//! that fmi2Reset brings back to a normal run.

mod abuse_support;
mod common;

use abuse_support::*;
use common::{Slave, DISCARD, ERROR, OK};
use fibre_pendulum::fmi2::exports::*;
use fibre_pendulum::fmi2::state_machine::ModelState;
use std::time::{Duration, Instant};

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
    // fmi_lifecycle / parameters tests.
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
    println!("[abuse] divergence case {label}");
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
    let (started, before) = (Instant::now(), message_count(&s));
    let status = s.step(t, case.h);
    let elapsed = started.elapsed();
    assert!(elapsed < Duration::from_secs(10), "{label}: the discard took {elapsed:?}");
    let words = ["was not completed", "last successful time", case.words];
    assert_rejected(&s, before, status, DISCARD, &words);
    assert_eq!(state(&s), ModelState::StepFailed);
    let (terminated, last) = step_status(&s);
    assert!(terminated, "{label}: fmi2Terminated");
    assert!((t..t + case.h).contains(&last), "{label}: last successful time {last}");
    assert_outputs_not_nan(&s, &label);
    let before = message_count(&s);
    let status = s.step(last, case.h);
    assert_rejected(&s, before, status, ERROR, &["not allowed in state stepFailed"]);
    // SAFETY: live instance.
    assert_eq!(unsafe { fmi2Terminate(s.c) }, OK, "{label}");
    assert_sound(&s);
}

#[test]
fn every_failure_ends_in_discard_with_the_last_successful_time() {
    for case in CASES {
        check(case);
    }
    report("integration failures", CASES.len());
}
