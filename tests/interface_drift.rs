//! The code serves every variable of modelDescription.xml: each output and
//! calculated parameter is computed, and each parameter and input reaches
//! the model. A variable added to the XML but not handled fails here.

mod common;
use common::{Slave, OK};
use fibre_pendulum::model_description::{Causality, Kind, VARIABLES};

fn computed() -> impl Iterator<Item = &'static str> {
    VARIABLES
        .iter()
        .filter(|v| matches!(v.causality, Causality::Output | Causality::CalculatedParameter))
        .map(|v| v.name)
}

#[test]
fn every_output_and_calculated_parameter_is_computed() {
    let s = Slave::new();
    s.init(1e-6);
    s.run(1e-3, 100);
    for name in computed() {
        assert!(s.get(name).is_finite(), "{name} is not computed");
    }
}

/// All computed values after 0.2 s with `name` changed from its start value.
fn response(name: &str, value: Option<f64>) -> Vec<f64> {
    let s = Slave::new();
    if let Some(v) = value {
        assert_eq!(s.set_any(name, v), OK, "{name} = {v}: {}", s.last_message());
    }
    s.init(1e-8);
    s.run(1e-3, 200);
    computed().map(|n| s.get(n)).collect()
}

#[test]
fn every_parameter_and_input_reaches_the_model() {
    let base = response("", None);
    for v in
        VARIABLES.iter().filter(|v| matches!(v.causality, Causality::Parameter | Causality::Input))
    {
        let start = v.start.expect("parameters and inputs have start values");
        let candidates: Vec<f64> = match v.kind {
            // A 5 % change, or a small value for a zero start (within every range).
            Kind::Real if start == 0.0 => vec![0.01],
            Kind::Real => vec![start * 1.05],
            // Neighbouring values within the declared range (one of them may
            // coincide with the start value's effect, e.g. solver 0 = 1 here).
            Kind::Integer => [1.0, -1.0, 2.0, -2.0]
                .map(|d| start + d)
                .into_iter()
                .filter(|c| v.min.is_none_or(|m| *c >= m) && v.max.is_none_or(|m| *c <= m))
                .collect(),
            Kind::Boolean => vec![1.0 - start],
        };
        let changes = candidates.iter().any(|&c| response(v.name, Some(c)) != base);
        assert!(changes, "{} has no effect (tried {candidates:?})", v.name);
    }
}
