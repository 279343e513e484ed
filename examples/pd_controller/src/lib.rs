//! PdController: an FMI 2.0 and FMI 3.0 Co-Simulation FMU of a PD law with actuator saturation that
//! stabilises FibrePendulum through its input `x`, the common displacement of both anchors:
//!
//! ```text
//! x = clamp(−(Kp φ + Kd ω), −x_max, x_max)
//! ```
//!
//! Packaged by `cargo run --release -p fmu-build -- --controller` (`PdController.fmu`); connected
//! to the pendulum by `examples/closed_loop_cosim.py` (libcosim), and the same loop in plain fmpy
//! is `examples/closed_loop.py`, which also computes the gains.
//!
//! # The linearised plant
//!
//! With the excitation off (`x0 = 0`) both anchors sit at `x_B = x_C = x`, so eq. 3 gives the
//! fibre lengths `l_1 = |(a + x − d sin φ, −d cos φ)|`, `l_2 = |(a − x + d sin φ, −d cos φ)|`, and
//! about the upright position (`φ = 0`, `x = 0`, `l_i = l_eq = sqrt(a² + d²)`)
//!
//! ```text
//! ∂l_1/∂φ = −a d/l_eq,  ∂l_1/∂x = +a/l_eq,   ∂l_2/∂φ = +a d/l_eq,  ∂l_2/∂x = −a/l_eq,
//! ```
//!
//! so both elongations are `±(a/l_eq)(d φ − x)`: moving the anchors by `x = d φ` undoes the
//! stretch of a deflection `φ`. The lever arm of each fibre about A (eq. 1) is `a d/l_eq`.
//! With `F_pre = 0` both fibres are exactly at their free length upright and eq. 2's Heaviside
//! leaves only the stretched one taut: fibre 2 for `d φ > x`, fibre 1 for `d φ < x`. Either
//! one pulls back with the same moment, so the piecewise-linear moment has equal slopes on both
//! sides and is linear after all (no preload is needed for the linear model; a preload would
//! make both fibres act, double the fibre stiffness and add the tension's geometric stiffness,
//! see `Parameters::equilibrium_stiffness`). To first order (the tension is first order, so
//! the change of the lever arms contributes only at second order):
//!
//! ```text
//! I_A φ̈ = −K φ − c ω + B x,
//! K = k_v (a d/l_eq)² − m g l/2,   c = b_v (a d/l_eq)²,   B = k_v (a d/l_eq)²/d,
//! ```
//!
//! `K` is the stiffness behind `f_natural` (5.04 Hz for the paper's values), `c` the fibres'
//! damping: `ζ = c/(2 sqrt(K I_A)) = 0.008`, a decay time `2 I_A/c = 3.9 s`, so the free pendulum
//! rings for many seconds after a deflection. The damping term of eq. 2 also sees the anchors'
//! velocity, `b_v (a d/l_eq)² ẋ/d`; a master holds `x` constant over each communication step
//! and the FMU takes `ẋ = 0` there, so in the sampled loop `x` acts through `B` only.
//! `B = 4457 N m/m` for the paper's values.
//!
//! # The law
//!
//! `x = −(Kp φ + Kd ω)` gives `I_A φ̈ + (c + B Kd) ω + (K + B Kp) φ = 0`. Placing its poles at
//! damping ratio `ζ_c` and natural frequency `ω_c`:
//!
//! ```text
//! Kp = (I_A ω_c² − K)/B,   Kd = (2 ζ_c ω_c I_A − c)/B.
//! ```
//!
//! The start values are for `ζ_c = 0.7` (4.6 % overshoot) and a 2 % settling time
//! `4/(ζ_c ω_c) = 0.15 s`, i.e. `ω_c = 38.1 rad/s = 1.20 ω_n`: `Kp = 0.3315 m/rad`,
//! `Kd = 0.03897 m s/rad`. Near `ω_c = ω_n` the effort is least (the fibres already supply the
//! stiffness; the controller mostly adds damping); a 5° deflection then needs at most 43 mm,
//! within the limit `x_max = 0.05 m` (4 % of `a`: the lever arms `a ± x` stay within 4 % of the
//! linear model's). Larger deflections saturate the actuator; the clamp keeps the command
//! physical and the loop still settles, more slowly.
//!
//! # Sampling
//!
//! The law is algebraic: `x` is computed from the inputs whenever it is read (a direct
//! feedthrough, declared in `ModelStructure`). A Jacobi master such as libcosim reads `x` after
//! each step and passes it to the pendulum for the next one, so the pendulum steps over
//! `[t_k, t_k+1]` with the command computed from `φ(t_k−1)`, `ω(t_k−1)`: one step of delay,
//! `h = 1 ms`, a phase lag of `ω_c h = 2.2°`. The closed-loop poles of that sampled loop are in
//! `examples/closed_loop.py` and checked by `tests/python/test_closed_loop.py`.
//!
//! The FMI layer is the workspace crate `fmi-export`: [`controller::PdController`] implements
//! version-neutral model trait, and with the feature `export` this library's cdylib exports
//! the FMI 2.0 and the FMI 3.0 functions ([`fmi_export::export_fmi2!`],
//! [`fmi_export::export_fmi3!`]; `PdController.fmu` and `PdController-fmi3.fmu`).
#![deny(unsafe_op_in_unsafe_fn)]

pub mod controller;

#[cfg(feature = "export")]
fmi_export::export_fmi2!(controller::PdController);
#[cfg(feature = "export")]
fmi_export::export_fmi3!(controller::PdController);

/// The PD law with its actuator limit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PdLaw {
    /// Proportional gain `Kp` [m/rad].
    pub kp: f64,
    /// Derivative gain `Kd` [m s/rad].
    pub kd: f64,
    /// Actuator limit `x_max` [m], > 0.
    pub x_max: f64,
}

impl PdLaw {
    /// The commanded displacement `clamp(−(Kp φ + Kd ω), −x_max, x_max)` [m].
    pub fn command(&self, phi: f64, omega: f64) -> f64 {
        (-(self.kp * phi + self.kd * omega)).clamp(-self.x_max, self.x_max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn law_opposes_the_deflection_and_saturates() {
        let law = PdLaw { kp: 0.3, kd: 0.04, x_max: 0.05 };
        // φ > 0 (towards B): move the anchors towards C (x < 0), which stretches fibre 2.
        assert!(law.command(0.01, 0.0) < 0.0);
        assert_eq!(law.command(0.01, 0.1), -(0.3 * 0.01 + 0.04 * 0.1));
        assert_eq!(law.command(1.0, 0.0), -0.05);
        assert_eq!(law.command(-1.0, -10.0), 0.05);
    }
}
