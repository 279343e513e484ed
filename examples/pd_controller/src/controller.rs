//! The controller as an FMI model: its variables, one instance's values and the checks on
//! every value.

use crate::PdLaw;
use fmi_export::fmi2::state_machine::{Interface, ModelState};
use fmi_export::fmi2::{Capabilities, Context, Model};
use fmi_export::status::{FmiError, FmiResult};

/// `guid` of `modelDescription.xml` (checked against it by a test).
pub const GUID: &str = "{f72982c9-0343-4eba-a1d4-c0bec74ed84d}";
/// `LogCategories` of `modelDescription.xml`, in declaration order.
pub const LOG_CATEGORIES: &[&str] =
    &["logStatusError", "logStatusDiscard", "logStatusWarning", "logEvents", "logCalls"];

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Input,
    Output,
    Parameter,
}

/// A Real variable of `modelDescription.xml`.
#[derive(Debug)]
pub struct Variable {
    pub name: &'static str,
    pub vr: u32,
    pub causality: Causality,
    /// The start value; `None` for the output.
    pub start: Option<f64>,
}

pub const PHI: u32 = 0;
pub const OMEGA: u32 = 1;
pub const X: u32 = 2;
pub const KP: u32 = 10;
pub const KD: u32 = 11;
pub const X_MAX: u32 = 12;

/// Every variable, as declared (the tests check the declaration against this table).
pub const VARIABLES: [Variable; 6] = [
    Variable { name: "phi", vr: PHI, causality: Causality::Input, start: Some(0.0) },
    Variable { name: "omega", vr: OMEGA, causality: Causality::Input, start: Some(0.0) },
    Variable { name: "x", vr: X, causality: Causality::Output, start: None },
    Variable {
        name: "Kp",
        vr: KP,
        causality: Causality::Parameter,
        start: Some(0.3314664015212004),
    },
    Variable {
        name: "Kd",
        vr: KD,
        causality: Causality::Parameter,
        start: Some(0.038969949983865756),
    },
    Variable { name: "x_max", vr: X_MAX, causality: Causality::Parameter, start: Some(0.05) },
];

/// Relative slack accepted between the master's communication point and the instance's time.
const TIME_SLACK: f64 = 1e-9;

fn variable(vr: u32) -> Result<&'static Variable, String> {
    VARIABLES.iter().find(|v| v.vr == vr).ok_or_else(|| {
        let known: Vec<_> = VARIABLES.iter().map(|v| format!("{} ({})", v.name, v.vr)).collect();
        format!("unknown value reference {vr}; the Real variables are {}", known.join(", "))
    })
}

fn start(vr: u32) -> f64 {
    variable(vr).ok().and_then(|v| v.start).expect("inputs and parameters have start values")
}

/// One controller instance; `fmi2Reset` returns it to its start values.
#[derive(Clone, Debug, PartialEq)]
pub struct PdController {
    phi: f64,
    omega: f64,
    law: PdLaw,
    /// The end of the last step (the start time before the first).
    time: f64,
    stop_time: Option<f64>,
}

impl Default for PdController {
    fn default() -> Self {
        Self {
            phi: start(PHI),
            omega: start(OMEGA),
            law: PdLaw { kp: start(KP), kd: start(KD), x_max: start(X_MAX) },
            time: 0.0,
            stop_time: None,
        }
    }
}

impl Model for PdController {
    const GUID: &'static str = GUID;
    const LOG_CATEGORIES: &'static [&'static str] = LOG_CATEGORIES;
    const CAPABILITIES: Capabilities = Capabilities {
        model_exchange: false,
        co_simulation: true,
        can_get_and_set_fmu_state: false,
        can_serialize_fmu_state: false,
    };

    fn instantiate(_: Interface) -> Self {
        Self::default()
    }

    fn reset(&mut self, ctx: &Context) {
        *self = Self::default();
        ctx.event("reset to the start values");
    }

    fn setup_experiment(
        &mut self,
        _: &Context,
        _tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> FmiResult {
        if !start_time.is_finite() {
            return Err(FmiError::error(format!("startTime = {start_time} must be finite")));
        }
        if let Some(stop) = stop_time.filter(|&stop| stop.is_nan() || stop < start_time) {
            return Err(FmiError::error(format!(
                "stopTime = {stop} s must not precede startTime = {start_time} s"
            )));
        }
        (self.time, self.stop_time) = (start_time, stop_time);
        Ok(())
    }

    fn enter_initialization_mode(&mut self, _: &Context) -> FmiResult {
        Ok(())
    }

    fn exit_initialization_mode(&mut self, ctx: &Context) -> FmiResult {
        let PdLaw { kp, kd, x_max } = self.law;
        ctx.event(&format!("initialized: Kp = {kp} m/rad, Kd = {kd} m s/rad, x_max = {x_max} m"));
        Ok(())
    }

    fn terminate(&mut self, ctx: &Context) -> FmiResult {
        ctx.event(&format!("terminated at t = {} s", self.time));
        Ok(())
    }

    /// `fmi2GetReal`: fills `values` only when every reference is known.
    fn get_real(&mut self, _: &Context, vrs: &[u32], values: &mut [f64]) -> FmiResult {
        let read: Vec<f64> = vrs
            .iter()
            .map(|&vr| {
                variable(vr).map(|v| match v.vr {
                    PHI => self.phi,
                    OMEGA => self.omega,
                    X => self.law.command(self.phi, self.omega),
                    KP => self.law.kp,
                    KD => self.law.kd,
                    _ => self.law.x_max,
                })
            })
            .collect::<Result<_, _>>()?;
        values.copy_from_slice(&read);
        Ok(())
    }

    /// `fmi2SetReal`: changes nothing unless every value is acceptable.
    fn set_real(&mut self, ctx: &Context, vrs: &[u32], values: &[f64]) -> FmiResult {
        let initializing =
            matches!(ctx.state, ModelState::Instantiated | ModelState::InitializationMode);
        for (&vr, &value) in vrs.iter().zip(values) {
            let v = variable(vr)?;
            if v.causality == Causality::Output {
                return Err(FmiError::error(format!(
                    "{} is an output (computed from phi and omega); set the inputs instead",
                    v.name
                )));
            }
            if v.causality == Causality::Parameter && !initializing {
                return Err(FmiError::error(format!(
                    "{} is a fixed parameter; set it before fmi2ExitInitializationMode",
                    v.name
                )));
            }
            if !value.is_finite() || (vr == X_MAX && value <= 0.0) {
                let range = if vr == X_MAX { "positive and finite" } else { "finite" };
                return Err(FmiError::error(format!(
                    "{} = {value} is invalid: it must be {range}",
                    v.name
                )));
            }
        }
        for (&vr, &value) in vrs.iter().zip(values) {
            match vr {
                PHI => self.phi = value,
                OMEGA => self.omega = value,
                KP => self.law.kp = value,
                KD => self.law.kd = value,
                _ => self.law.x_max = value,
            }
        }
        Ok(())
    }

    /// `fmi2DoStep`: the law is algebraic, so a step only advances the time.
    fn do_step(&mut self, _: &Context, t: f64, h: f64) -> FmiResult {
        if !(h > 0.0 && h.is_finite()) {
            return Err(FmiError::error(format!(
                "communicationStepSize = {h} must be positive and finite"
            )));
        }
        let now = self.time;
        let mismatch = (t - now).abs();
        if mismatch.is_nan() || mismatch > TIME_SLACK * now.abs().max(1.0) {
            return Err(FmiError::error(format!(
                "currentCommunicationPoint = {t} s does not match the instance's time {now} s: \
                 step from the end of the previous step"
            )));
        }
        let end = t + h;
        if end <= now {
            return Err(FmiError::error(format!(
                "communicationStepSize = {h} s does not advance the time {now} s (below the \
                 resolution of a double there)"
            )));
        }
        if let Some(stop) =
            self.stop_time.filter(|&stop| end > stop + TIME_SLACK * stop.abs().max(1.0))
        {
            return Err(FmiError::error(format!(
                "a step to {end} s would pass the stopTime {stop} s set in fmi2SetupExperiment"
            )));
        }
        self.time = end;
        Ok(())
    }

    /// `fmi2LastSuccessfulTime`.
    fn last_successful_time(&self) -> f64 {
        self.time
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use fmi_export::fmi2::logger::Logger;

    fn logger() -> Logger {
        Logger::new(None, std::ptr::null_mut(), "test", false, LOG_CATEGORIES)
    }

    fn ctx(logger: &Logger, state: ModelState) -> Context<'_> {
        Context { logger, interface: Interface::CoSimulation, state }
    }

    fn message<T: std::fmt::Debug>(r: FmiResult<T>) -> String {
        r.unwrap_err().message
    }

    #[test]
    fn output_follows_the_inputs_and_the_parameters() {
        let (logger, mut i) = (logger(), PdController::default());
        let c = ctx(&logger, ModelState::Instantiated);
        i.set_real(&c, &[PHI, OMEGA, KP, KD, X_MAX], &[0.02, -0.5, 1.0, 0.1, 0.5]).unwrap();
        let mut x = [0.0];
        i.get_real(&c, &[X], &mut x).unwrap();
        assert_eq!(x[0], -(0.02 + 0.1 * -0.5));
    }

    #[test]
    fn misuse_is_refused_and_changes_nothing() {
        let (logger, mut i) = (logger(), PdController::default());
        let c = ctx(&logger, ModelState::Instantiated);
        for (vrs, values, needle) in [
            (&[PHI, X][..], &[0.1, 0.0][..], "x is an output"),
            (&[PHI, 99], &[0.1, 0.0], "unknown value reference 99"),
            (&[OMEGA], &[f64::NAN], "omega = NaN"),
            (&[X_MAX], &[0.0], "positive"),
        ] {
            let e = message(i.set_real(&c, vrs, values));
            assert!(e.contains(needle), "{e}");
        }
        let mut out = [1.0, 1.0];
        let e = message(i.get_real(&c, &[PHI, 7], &mut out));
        assert!(e.contains("unknown value reference 7"), "{e}");
        assert_eq!(out, [1.0, 1.0]);
        i.get_real(&c, &[PHI, X_MAX], &mut out).unwrap();
        assert_eq!(out, [0.0, 0.05]);

        i.set_real(&ctx(&logger, ModelState::InitializationMode), &[KP], &[0.5]).unwrap();
        let running = ctx(&logger, ModelState::StepComplete);
        assert!(message(i.set_real(&running, &[KP], &[0.6])).contains("fixed parameter"));
        i.set_real(&running, &[PHI], &[0.1]).unwrap();
    }

    #[test]
    fn steps_must_follow_each_other_within_the_stop_time() {
        let (logger, mut i) = (logger(), PdController::default());
        let c = ctx(&logger, ModelState::StepComplete);
        i.setup_experiment(&c, None, 1.0, Some(1.002)).unwrap();
        i.do_step(&c, 1.0, 1e-3).unwrap();
        assert!(message(i.do_step(&c, 1.0, 1e-3)).contains("does not match"));
        assert!(message(i.do_step(&c, 1.001, 0.0)).contains("positive"));
        i.do_step(&c, 1.001, 1e-3).unwrap();
        assert!(message(i.do_step(&c, 1.002, 1e-3)).contains("stopTime"));
        assert_eq!(i.last_successful_time(), 1.0 + 1e-3 + 1e-3);
        assert!(i.setup_experiment(&c, None, 1.0, Some(0.5)).is_err());
    }
}
