//! The experiment a master sets up and the steps it asks for, checked the
//! same way for every FMU of the layer (version-neutral: FMI 2.0's
//! `fmi2SetupExperiment`/`fmi2DoStep` and FMI 3.0's
//! `fmi3EnterInitializationMode`/`fmi3DoStep` take the same numbers).

use crate::model_description::Num;
use crate::state_codec::{Reader, Writer};

/// Relative slack accepted between the master's communication point and the
/// instance's time, and past the stop time (rounding of the master's clock).
pub const TIME_SLACK: f64 = 1e-9;

/// A tolerance (if defined) in (0, 1), a finite start time and a stop time
/// (if defined) not before it.
pub fn check_experiment(
    tolerance: Option<f64>,
    start_time: f64,
    stop_time: Option<f64>,
) -> Result<(), String> {
    if let Some(tol) = tolerance.filter(|&tol| !(tol > 0.0 && tol < 1.0)) {
        return Err(format!(
            "tolerance = {} is invalid: it must be in (0, 1), e.g. 1e-4 (the relative \
             tolerance of the FMU's computation)",
            Num(tol)
        ));
    }
    if !start_time.is_finite() {
        return Err(format!("startTime = {} must be finite", Num(start_time)));
    }
    if let Some(stop) = stop_time.filter(|&stop| stop.is_nan() || stop < start_time) {
        return Err(format!(
            "stopTime = {} is invalid: it must be a number not before startTime = {}",
            Num(stop),
            Num(start_time)
        ));
    }
    Ok(())
}

/// The end `t + h` of a step from `t` of an instance at time `now` with the
/// stop time `stop_time`: `h` positive and finite, `t` the instance's time
/// (within [`TIME_SLACK`]), an end that advances the time and does not pass
/// the stop time.
pub fn check_step(now: f64, t: f64, h: f64, stop_time: Option<f64>) -> Result<f64, String> {
    if !(h > 0.0 && h.is_finite()) {
        return Err(format!(
            "communicationStepSize = {} is invalid: it must be positive and finite",
            Num(h)
        ));
    }
    let mismatch = (t - now).abs();
    if mismatch.is_nan() || mismatch > TIME_SLACK * now.abs().max(1.0) {
        return Err(format!(
            "currentCommunicationPoint = {} s does not match the FMU's time {} s: step from \
             the end of the previous step",
            Num(t),
            Num(now)
        ));
    }
    let end = t + h;
    // A step too small for the resolution of time (at t = 1e15 s, 1 ms)
    // would not advance it.
    if end <= now {
        return Err(format!(
            "communicationStepSize = {} s does not advance the time {} s (below the resolution \
             of a double there); use a larger step or an earlier startTime",
            Num(h),
            Num(now)
        ));
    }
    if let Some(stop) = stop_time.filter(|&stop| end > stop + TIME_SLACK * stop.abs().max(1.0)) {
        return Err(format!(
            "a step to {} s would pass the experiment's stopTime {} s; use a shorter step or \
             a later stopTime",
            Num(end),
            Num(stop)
        ));
    }
    Ok(end)
}

/// The experiment of an instance (`fmi2SetupExperiment`, the arguments of
/// `fmi3EnterInitializationMode`), and its part of a serialized state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Experiment {
    pub tolerance: f64,
    pub start_time: f64,
    pub stop_time: Option<f64>,
}

impl Experiment {
    /// Before the master sets one up: `tolerance` (the default experiment's), from 0 s on,
    /// without a stop time.
    pub const fn default_with(tolerance: f64) -> Self {
        Self { tolerance, start_time: 0.0, stop_time: None }
    }

    /// The experiment from arguments [`check_experiment`] accepts, `default_tolerance` where the
    /// master defines none.
    pub fn new(
        tolerance: Option<f64>,
        default_tolerance: f64,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Result<Self, String> {
        check_experiment(tolerance, start_time, stop_time)?;
        Ok(Self { tolerance: tolerance.unwrap_or(default_tolerance), start_time, stop_time })
    }

    /// `tolerance f64 | start f64 | stop defined u8 | stop f64` (0 if undefined).
    pub fn encode(&self, w: &mut Writer) {
        w.f64(self.tolerance);
        w.f64(self.start_time);
        w.u8(self.stop_time.is_some() as u8);
        w.f64(self.stop_time.unwrap_or(0.0));
    }

    /// The experiment written by [`Self::encode`], checked as the master's would be.
    pub fn decode(r: &mut Reader) -> Result<Self, String> {
        let (tolerance, start_time) = (r.f64()?, r.f64()?);
        let (has_stop, stop) = (r.u8()?, r.f64()?);
        // A stop time may be +inf, never NaN or before the start.
        let stop_ok = has_stop == 0 || !(stop.is_nan() || stop < start_time);
        if !(tolerance > 0.0 && tolerance < 1.0 && start_time.is_finite() && stop_ok) {
            return Err(format!(
                "invalid experiment: tolerance {tolerance}, start {start_time}, stop {stop}"
            ));
        }
        Ok(Self { tolerance, start_time, stop_time: (has_stop != 0).then_some(stop) })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn experiments() {
        assert_eq!(check_experiment(Some(1e-4), 0.0, Some(1.0)), Ok(()));
        assert_eq!(check_experiment(None, -1.0, None), Ok(()));
        assert!(check_experiment(Some(1.0), 0.0, None).unwrap_err().contains("tolerance = 1"));
        assert!(check_experiment(None, f64::NAN, None).unwrap_err().contains("startTime = NaN"));
        let e = check_experiment(None, 1.0, Some(0.5)).unwrap_err();
        assert!(e.contains("stopTime = 0.5") && e.contains("not before startTime = 1"), "{e}");
    }

    #[test]
    fn steps() {
        assert_eq!(check_step(1.0, 1.0 + 1e-12, 0.5, Some(1.5)), Ok(1.5 + 1e-12));
        assert!(check_step(1.0, 1.0, 0.0, None).unwrap_err().contains("positive and finite"));
        assert!(check_step(1.0, 0.9, 0.1, None).unwrap_err().contains("does not match"));
        assert!(check_step(1e15, 1e15, 1e-3, None).unwrap_err().contains("does not advance"));
        assert!(check_step(1.0, 1.0, 0.6, Some(1.5)).unwrap_err().contains("stopTime 1.5"));
    }
}
