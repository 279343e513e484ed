//! Model parameters, their validation and the quantities derived from them.

/// The calculated parameters' declared dependencies (`fibre-pendulum-structure`, which the
/// build script shares).
pub use fibre_pendulum_structure::calculated;

use crate::model_description::vr;
use crate::values::Values;

/// Parameters of the pendulum and its fibres (symbols of the paper, Fig. 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Parameters {
    /// Pendulum length `l` [m].
    pub l: f64,
    /// Horizontal distance of the anchors B and C from the pivot A, `a` [m].
    pub a: f64,
    /// Distance A-D of the fibre attachment, `d` [m].
    pub d: f64,
    /// Moment of inertia about A, `I_A` [kg m²].
    pub i_a: f64,
    /// Pendulum mass `m` [kg].
    pub m: f64,
    /// Gravitational acceleration `g` [m/s²].
    pub g: f64,
    /// Fibre stiffness `k_v` [N/m].
    pub k_v: f64,
    /// Fibre damping coefficient `b_v` [N s/m].
    pub b_v: f64,
    /// Physical preload: static fibre tension at the upright equilibrium [N].
    pub f_pre: f64,
    /// Preload in the paper's convention: every segment spring shortened by
    /// `f_pre_paper/k_v` [N].
    pub f_pre_paper: f64,
    /// Point masses per fibre (0: massless fibres).
    pub n_masses: usize,
    /// Mass of one fibre [kg].
    pub m_v: f64,
    /// Clamp negative (pushing) fibre forces of eq. 2 at zero.
    pub clamp_force: bool,
    /// Excitation amplitude `x0` [m], eq. 4.
    pub x0: f64,
    /// Excitation frequency `f` [Hz], eq. 4.
    pub f: f64,
    /// Initial angle [rad].
    pub phi_start: f64,
    /// Initial angular velocity [rad/s].
    pub omega_start: f64,
}

impl Default for Parameters {
    /// The start values of the model description (the paper's values).
    fn default() -> Self {
        Self::from_values(&Values::start())
    }
}

impl Parameters {
    /// Reads the parameters from the variable values.
    pub fn from_values(v: &Values) -> Self {
        Self {
            l: v.real(vr::L),
            a: v.real(vr::A),
            d: v.real(vr::D),
            i_a: v.real(vr::I_A),
            m: v.real(vr::M),
            g: v.real(vr::G),
            k_v: v.real(vr::K_V),
            b_v: v.real(vr::B_V),
            f_pre: v.real(vr::F_PRE),
            f_pre_paper: v.real(vr::F_PRE_PAPER),
            n_masses: v.integer(vr::N_MASSES) as usize,
            m_v: v.real(vr::M_V),
            clamp_force: v.boolean(vr::CLAMP_FORCE),
            x0: v.real(vr::X0),
            f: v.real(vr::F),
            phi_start: v.real(vr::PHI_START),
            omega_start: v.real(vr::OMEGA_START),
        }
    }

    /// Checks a single parameter value beyond its declared `min`/`max`:
    /// lengths, inertia and stiffness must be strictly positive.
    pub fn check_value(vr: u32, value: f64) -> Result<(), String> {
        const POSITIVE: [u32; 5] = [vr::L, vr::A, vr::D, vr::I_A, vr::K_V];
        if POSITIVE.contains(&vr) && value <= 0.0 {
            return Err(format!("must be > 0, got {value}"));
        }
        Ok(())
    }

    /// Checks the relations between parameters that single-variable ranges
    /// cannot express. Returns a message naming the variables and the fix.
    pub fn check(&self) -> Result<(), String> {
        if self.d > self.l {
            return Err(format!(
                "d = {} m exceeds the pendulum length l = {} m: the fibres must be attached \
                 on the pendulum (0 < d <= l)",
                self.d, self.l
            ));
        }
        let max_pre = self.k_v * self.l_eq();
        if self.f_static() >= max_pre {
            return Err(format!(
                "the preload (F_pre = {} N, F_pre_paper = {} N with {} segments: a static \
                 tension of {} N) would shorten the fibres to zero or negative length; the \
                 static tension F_pre + (n_masses + 1)*F_pre_paper must stay below \
                 k_v*l_eq = {max_pre} N",
                self.f_pre,
                self.f_pre_paper,
                self.segments(),
                self.f_static()
            ));
        }
        if !(self.f_natural().is_finite() && self.l_v0().is_finite()) {
            return Err(format!(
                "the parameters overflow the derived quantities (f_natural = {}, l_v0 = {}): \
                 I_A = {:e} kg m2 and k_v = {:e} N/m are far outside any physical range",
                self.f_natural(),
                self.l_v0(),
                self.i_a,
                self.k_v
            ));
        }
        if self.n_masses > 0 && self.m_v <= 0.0 {
            return Err(format!(
                "m_v = {} kg: point-mass fibres need a positive mass (or set n_masses = 0 \
                 for massless fibres)",
                self.m_v
            ));
        }
        Ok(())
    }

    /// Fibre length at the upright equilibrium, `l_eq = sqrt(a² + d²)` (eq. 3, φ = 0, x = 0).
    pub fn l_eq(&self) -> f64 {
        self.a.hypot(self.d)
    }

    /// Spring-damper segments per fibre, `n_masses + 1`.
    pub fn segments(&self) -> usize {
        self.n_masses + 1
    }

    /// Static tension of each fibre at the upright equilibrium [N] (fibre
    /// weight neglected): `F_pre`, plus `F_pre_paper` for each segment spring
    /// shortened by `F_pre_paper/k_v` (each segment has stiffness
    /// `(n+1) k_v`, so its tension is `(n+1) F_pre_paper`).
    pub fn f_static(&self) -> f64 {
        self.f_pre + self.segments() as f64 * self.f_pre_paper
    }

    /// Unstretched fibre length, `l_v0 = l_eq − F_static/k_v`: the length whose
    /// eq. 2 tension at the upright equilibrium is the static tension.
    pub fn l_v0(&self) -> f64 {
        self.l_eq() - self.f_static() / self.k_v
    }

    /// Torsional stiffness of the upright equilibrium [N m/rad], `K = −dM/dφ` at φ = 0.
    ///
    /// With `M(φ)` the moment of eq. 1 about A and `x = 0`, each fibre's lever
    /// arm is `d a cos φ / l_i` and `dl_1/dφ = −a d/l_eq`, `dl_2/dφ = +a d/l_eq`,
    /// so a taut fibre of tension `T` contributes
    /// `k_v (a d/l_eq)² − T a² d²/l_eq³` (elastic stiffness less the
    /// destabilising geometric stiffness of its tension), and gravity `−m g l/2`.
    /// - `T = F_static > 0`: both fibres are taut, `K = 2 (a d/l_eq)² (k_v − T/l_eq) − m g l/2`.
    /// - `T = 0`: only the stretched fibre acts on either side of φ = 0; the
    ///   system is piecewise linear with equal slopes, so linear with
    ///   `K = k_v (a d/l_eq)² − m g l/2`.
    ///
    /// This is the massless-fibre linearization. Point-mass fibres add their
    /// inertia and sag under their weight; the sag tension keeps the
    /// unloaded fibre partly taut, so their free vibration runs faster (steel
    /// wire, 10 masses: 5.24 Hz at 1°, against 5.02 Hz for massless fibres).
    pub fn equilibrium_stiffness(&self) -> f64 {
        let lever = self.a * self.d / self.l_eq();
        let elastic = self.k_v * lever * lever;
        let gravity = self.m * self.g * self.l / 2.0;
        let tension = self.f_static();
        if tension > 0.0 {
            2.0 * (elastic - tension * lever * lever / self.l_eq()) - gravity
        } else {
            elastic - gravity
        }
    }

    /// Linearized natural frequency of the upright equilibrium,
    /// `f_n = sqrt(K/I_A)/(2π)` [Hz] (damping neglected); 0 when `K <= 0`
    /// (the upright equilibrium is unstable). 5.04 Hz for the paper's values.
    pub fn f_natural(&self) -> f64 {
        let k = self.equilibrium_stiffness();
        if k > 0.0 {
            (k / self.i_a).sqrt() / std::f64::consts::TAU
        } else {
            0.0
        }
    }

    /// The value of the calculated parameter `name` of the model description,
    /// if it is one: the formulas above, whose dependencies
    /// [`calculated::CALCULATED_PARAMETERS`] declares beside this list.
    pub fn calculated(&self, name: &str) -> Option<f64> {
        Some(match name {
            "l_eq" => self.l_eq(),
            "l_v0" => self.l_v0(),
            "f_natural" => self.f_natural(),
            "F_static" => self.f_static(),
            _ => return None,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model_description::{Causality, VARIABLES};

    #[test]
    fn every_calculated_parameter_has_a_formula_and_a_declaration() {
        // build.rs stops at one without a declaration; this checks that the
        // declarations and the formulas name the same variables.
        let described: Vec<&str> = (VARIABLES.iter())
            .filter(|v| v.causality == Causality::CalculatedParameter)
            .map(|v| v.name)
            .collect();
        let declared: Vec<&str> = calculated::CALCULATED_PARAMETERS.iter().map(|c| c.0).collect();
        assert_eq!(described, declared);
        let p = Parameters::default();
        assert!(described.iter().all(|name| p.calculated(name).is_some()), "{described:?}");
        assert_eq!(p.calculated("l"), None, "a parameter is not calculated");
    }

    #[test]
    fn paper_natural_frequency_is_5_04_hz() {
        // Paper, section 3: "The natural frequency of the linearized system ... is 5.04 Hz".
        let f = Parameters::default().f_natural();
        assert!((f - 5.04).abs() < 0.005, "f_natural = {f}");
    }

    #[test]
    fn preload_stiffens_then_destabilises() {
        // A small preload makes both fibres act: about sqrt(2) times the frequency.
        let p = Parameters { f_pre: 1e-6, ..Parameters::default() };
        assert!((p.f_natural() / Parameters::default().f_natural() - 2f64.sqrt()).abs() < 0.01);
        // The geometric stiffness of the tension cancels the elastic one near k_v*l_eq.
        let p = Parameters { f_pre: 0.995 * 8264.0 * 1.2f64.hypot(0.75), ..Parameters::default() };
        assert_eq!(p.f_natural(), 0.0);
    }

    #[test]
    fn paper_convention_preload_is_n_plus_1_times_the_quoted_force() {
        // 165 N quoted, 10 masses: 11 segments each shortened by 165/k_v.
        let p = Parameters { f_pre_paper: 165.0, ..Parameters::default() };
        assert!((p.f_static() - 1815.0).abs() < 1e-9);
        let same = Parameters { f_pre: 1815.0, ..Parameters::default() };
        assert_eq!((p.l_v0(), p.f_natural()), (same.l_v0(), same.f_natural()));
    }

    #[test]
    fn rejects_inconsistent_geometry_and_preload() {
        let p = Parameters { d: 1.5, ..Parameters::default() };
        assert!(p.check().unwrap_err().contains("d = 1.5"));
        let p = Parameters { f_pre: 1e5, ..Parameters::default() };
        assert!(p.check().unwrap_err().contains("F_pre"));
        let p = Parameters { i_a: 5e-324, ..Parameters::default() };
        assert!(p.check().unwrap_err().contains("f_natural = inf"));
        assert!(Parameters::default().check().is_ok());
    }
}
