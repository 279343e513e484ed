//! A running simulation of the model: state, time, excitation and solver.
//! The FMI layer only drives it: in Co-Simulation it integrates with its own
//! solver ([`Simulation::advance`]); in Model Exchange the master integrates,
//! setting time and state and reading derivatives and event indicators
//! ([`Simulation::set_time`] and the following methods), while the branches of
//! the fibre segments stay locked between events ([`Simulation::hold_branches`]).

mod derivatives;

use crate::model_description::{index_of, Causality, Kind, CONTINUOUS_STATES, N_MASSES, VARIABLES};
use crate::outputs::Outputs;
use crate::physics::excitation::{Excitation, LinearInput};
use crate::physics::model::Model;
use crate::physics::parameters::Parameters;
use crate::solver::{
    self, Banded, Dopri5, OdeSystem, Outcome, Rodas4, SolverError, Stats, Stepper, Tolerance,
};
use crate::values::Values;
use fmi_export::state_codec::{Reader, Writer};

/// Budget of attempted solver steps for one call of [`Simulation::advance`]:
/// a base plus a rate per simulated second. The default case needs 3e4
/// steps/s (n = 10) and about 8e5 at n = 50; an absurdly stiff parameter set
/// needs far more and fails instead of hanging.
pub fn step_budget(span: f64) -> u64 {
    const BASE: f64 = 2e5;
    const PER_SECOND: f64 = 2e6;
    /// At most a minute or so of computation, whatever span is asked for.
    const CAP: f64 = 5e7;
    (BASE + PER_SECOND * span.max(0.0)).min(CAP) as u64
}

/// The excitation (eq. 4) of `params` with the inputs `x` and `ψ`: where the
/// tunable parameters enter the right-hand side ([`Simulation::retune`]).
pub fn excitation(params: &Parameters, x: LinearInput, psi: LinearInput) -> Excitation {
    Excitation { x0: params.x0, f: params.f, x, psi }
}

/// The model, the excitation and the branches of eq. 2 form the ODE the
/// solver integrates.
pub(crate) struct Rhs<'a> {
    pub(crate) model: &'a Model,
    pub(crate) excitation: &'a Excitation,
    pub(crate) taut: &'a [bool],
}

impl OdeSystem for Rhs<'_> {
    #[inline]
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        self.model.derivatives(self.excitation, t, y, self.taut, dy);
    }

    fn bandwidth(&self) -> Option<(usize, usize)> {
        Some(self.model.jacobian_bandwidth())
    }

    fn jacobian(&self, t: f64, y: &[f64], jac: &mut Banded) -> bool {
        self.model.jacobian(self.excitation, t, y, self.taut, jac);
        true
    }

    fn time_derivative(&self, t: f64, y: &[f64], ft: &mut [f64]) -> bool {
        self.model.time_derivative(self.excitation, t, y, self.taut, ft);
        true
    }

    fn velocity_of(&self, i: usize) -> Option<usize> {
        self.model.velocity_of(i)
    }

    fn switch_count(&self) -> usize {
        self.model.switch_count()
    }

    fn switches(&self, t: f64, y: &[f64], g: &mut [f64]) {
        self.model.switches(self.excitation, t, y, g);
    }
}

/// The order of the continuous states a master sees.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StateOrder {
    /// φ, ω, then per mass `[x, y, ẋ, ẏ]` (the FMI 2.0 description's scalars).
    PerMass,
    /// φ, ω, then per fibre all x, all y, all ẋ, all ẏ (the FMI 3.0 description's arrays).
    PerArray,
}

/// Integration method, the `solver` parameter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// The faster of the two for the fibres' stiffness and the tolerance.
    Automatic,
    /// Dormand–Prince 5(4): explicit, cheap steps, bounded by stability.
    Explicit,
    /// Rodas4 with the banded Jacobian: L-stable, steps bounded by accuracy.
    Stiff,
}

impl Method {
    /// From the value of the `solver` parameter (0..=2).
    pub fn from_parameter(value: i64) -> Self {
        match value {
            1 => Method::Explicit,
            2 => Method::Stiff,
            _ => Method::Automatic,
        }
    }

    /// The value of the `solver` parameter that selects this method.
    pub fn parameter(self) -> u8 {
        match self {
            Method::Automatic => 0,
            Method::Explicit => 1,
            Method::Stiff => 2,
        }
    }

    /// The method [`Method::Automatic`] stands for.
    ///
    /// An explicit method's step is bounded by `~3.3/λ` with `λ` the largest
    /// eigenvalue magnitude of the chain: `4 b_s/m_p` for the overdamped
    /// axial mode of the segments (damping `b_s = (n+1) b_v`, masses
    /// `m_p = m_v/n`), or `2 sqrt(k_s/m_p)` for an undamped one. Rodas4's
    /// step follows the tolerance. Measured crossover (default case, 10 s):
    /// n = 16 at tol 1e-4 (`λ ≈ 2.5e5 s⁻¹`), 25 at 1e-5, 45 at 1e-6, i.e. a
    /// threshold growing like `tol^−0.45`.
    pub fn resolve(self, p: &Parameters, tolerance: f64) -> Method {
        if self != Method::Automatic {
            return self;
        }
        if p.n_masses == 0 {
            return Method::Explicit;
        }
        let segments = p.segments() as f64;
        let m_p = p.m_v / p.n_masses as f64;
        let lambda = (4.0 * segments * p.b_v / m_p).max(2.0 * (segments * p.k_v / m_p).sqrt());
        let threshold = 2.5e5 * (1e-4 / tolerance).powf(0.45);
        if lambda > threshold {
            Method::Stiff
        } else {
            Method::Explicit
        }
    }

    /// Name for messages.
    pub fn name(self) -> &'static str {
        match self {
            Method::Automatic => "automatic",
            Method::Explicit => "Dormand-Prince 5(4)",
            Method::Stiff => "Rodas4 (banded Jacobian)",
        }
    }
}

/// What a simulation asks of its integrator, whatever the method.
trait Integrate {
    fn integrate(
        &mut self,
        sys: &Rhs<'_>,
        t: &mut f64,
        y: &mut [f64],
        t_end: f64,
        max_steps: u64,
    ) -> Result<Outcome, SolverError>;
    fn stats(&self) -> Stats;
    fn restart(&mut self);
    fn memory(&self) -> Vec<f64>;
    fn set_memory(&mut self, memory: &[f64], stats: Stats);
}

impl<M: solver::Method> Integrate for Stepper<M> {
    fn integrate(
        &mut self,
        sys: &Rhs<'_>,
        t: &mut f64,
        y: &mut [f64],
        t_end: f64,
        max_steps: u64,
    ) -> Result<Outcome, SolverError> {
        Stepper::integrate(self, sys, t, y, t_end, max_steps)
    }
    fn stats(&self) -> Stats {
        Stepper::stats(self)
    }
    fn restart(&mut self) {
        Stepper::restart(self)
    }
    fn memory(&self) -> Vec<f64> {
        Stepper::memory(self)
    }
    fn set_memory(&mut self, memory: &[f64], stats: Stats) {
        Stepper::set_memory(self, memory, stats)
    }
}

/// The integrator of a simulation: one of the two one-step methods, used
/// through [`Integrate`]. One per simulation, so the size difference of the
/// variants does not matter.
#[derive(Clone, Debug, PartialEq)]
#[allow(clippy::large_enum_variant)]
enum Integrator {
    Explicit(Dopri5),
    Stiff(Rodas4),
}

impl Integrator {
    /// The integrator of a resolved `method` for `model`'s `dim` states.
    fn new(method: Method, model: &Model, dim: usize, tol: Tolerance) -> Self {
        match method {
            Method::Stiff => Integrator::Stiff(Rodas4::new(dim, tol, model.jacobian_bandwidth())),
            _ => Integrator::Explicit(Dopri5::new(dim, tol)),
        }
    }

    /// The length of the memory an FMU state keeps for a resolved `method`.
    fn memory_len(method: Method) -> usize {
        match method {
            Method::Stiff => Rodas4::MEMORY_LEN,
            _ => Dopri5::MEMORY_LEN,
        }
    }

    fn get(&self) -> &dyn Integrate {
        match self {
            Integrator::Explicit(s) => s,
            Integrator::Stiff(s) => s,
        }
    }

    fn get_mut(&mut self) -> &mut dyn Integrate {
        match self {
            Integrator::Explicit(s) => s,
            Integrator::Stiff(s) => s,
        }
    }
}

/// State of one simulation run.
#[derive(Clone, Debug, PartialEq)]
pub struct Simulation {
    model: Model,
    pub excitation: Excitation,
    t: f64,
    y: Vec<f64>,
    /// Branch of eq. 2 of every segment (taut or slack), as the solver holds it.
    taut: Vec<bool>,
    /// Switching functions (segment elongations), scratch.
    elongation: Vec<f64>,
    /// The outputs and where their values go.
    outputs: Outputs,
    /// Where the continuous states and their derivatives go.
    state_slots: Vec<StateSlots>,
    /// Model Exchange: the branches change only in [`Self::update_branches`]
    /// (event mode), not with the state (see [`Self::hold_branches`]).
    branches_held: bool,
    solver: Integrator,
    method: Method,
}

impl Simulation {
    /// Starts at `t_start` from the initial state of `params`, integrating
    /// with `method` (resolved for the parameters and the tolerance).
    pub fn new(
        params: &Parameters,
        excitation: Excitation,
        tolerance: f64,
        t_start: f64,
        method: Method,
    ) -> Self {
        let model = Model::new(params);
        let y = model.initial_state(&excitation, t_start);
        let tol = Tolerance::uniform(tolerance);
        let method = method.resolve(params, tolerance);
        let solver = Integrator::new(method, &model, y.len(), tol);
        let switches = model.switch_count();
        let (taut, elongation) = (vec![false; switches], vec![0.0; switches]);
        let outputs = Outputs::default();
        let state_slots = state_slots(&model);
        let mut sim = Self {
            model,
            excitation,
            t: t_start,
            y,
            taut,
            elongation,
            outputs,
            state_slots,
            branches_held: false,
            solver,
            method,
        };
        sim.update_branches();
        sim
    }

    /// The integration method in use.
    pub fn method(&self) -> Method {
        self.method
    }

    /// Current time [s].
    pub fn time(&self) -> f64 {
        self.t
    }

    /// Current state vector.
    pub fn state(&self) -> &[f64] {
        &self.y
    }

    /// Solver work so far.
    pub fn stats(&self) -> Stats {
        self.solver.get().stats()
    }

    /// Whether the state layout is the one the model description declares
    /// (`n_masses` = [`N_MASSES`]): the point masses' state variables exist
    /// only then.
    pub fn has_described_layout(&self) -> bool {
        self.model.layout().n == N_MASSES
    }

    // ---------------------------------------------------------------- Model Exchange

    /// Model Exchange: from now on the branch of every segment (taut or
    /// slack) is locked and changes only in [`Self::update_branches`], which
    /// the master calls in event mode (`fmi2NewDiscreteStates`). Between
    /// events the right-hand side is then smooth (discontinuity locking), and
    /// the master's solver locates each switch by the sign change of its
    /// event indicator, the segment's elongation.
    pub fn hold_branches(&mut self) {
        self.branches_held = true;
        self.update_branches();
    }

    /// Sets the branch of every segment to the one eq. 2 selects at the
    /// current time and state. Returns the number of segments that switched.
    pub fn update_branches(&mut self) -> usize {
        let before = self.taut.clone();
        self.model.branches(
            &self.excitation,
            self.t,
            &self.y,
            &mut self.taut,
            &mut self.elongation,
        );
        before.iter().zip(&self.taut).filter(|(a, b)| a != b).count()
    }

    /// Number of segments whose locked branch is not the one eq. 2 selects
    /// at the current time and state: switches the master has not handled
    /// yet (a located root before its event, or two sign changes within one
    /// of its steps).
    pub fn missed_switches(&self) -> usize {
        let (mut taut, mut g) = (self.taut.clone(), self.elongation.clone());
        self.model.branches(&self.excitation, self.t, &self.y, &mut taut, &mut g);
        taut.iter().zip(&self.taut).filter(|(a, b)| a != b).count()
    }

    /// Sets the time (`fmi2SetTime`).
    pub fn set_time(&mut self, t: f64) {
        self.t = t;
    }

    /// Number of continuous states.
    pub fn state_count(&self) -> usize {
        self.y.len()
    }

    /// Offsets into the state vector in `order`.
    fn offsets(&self, order: StateOrder) -> Vec<usize> {
        let layout = self.model.layout();
        match order {
            StateOrder::PerMass => layout.fmi_order().collect(),
            StateOrder::PerArray => layout.grouped_order().collect(),
        }
    }

    /// The continuous states in `order`.
    pub fn continuous_states(&self, order: StateOrder, x: &mut [f64]) {
        for (x, i) in x.iter_mut().zip(self.offsets(order)) {
            *x = self.y[i];
        }
    }

    /// Sets the continuous states, given in `order`.
    pub fn set_continuous_states(&mut self, order: StateOrder, x: &[f64]) {
        for (&x, i) in x.iter().zip(self.offsets(order)) {
            self.y[i] = x;
        }
    }

    /// The derivatives of the continuous states (in `order`) with the locked branches.
    pub fn derivatives(&self, order: StateOrder, dx: &mut [f64]) {
        let dy = self.state_derivatives(&self.taut);
        for (dx, i) in dx.iter_mut().zip(self.offsets(order)) {
            *dx = dy[i];
        }
    }

    /// State `k` (`x`, `y`, `ẋ`, `ẏ`) of the masses 1..n of `fibre` (0, 1), or with
    /// `derivative` its time derivative (the branches as [`Self::write_states`] takes them).
    pub fn mass_states(&self, fibre: usize, k: usize, derivative: bool) -> Vec<f64> {
        let layout = self.model.layout();
        let dy = if derivative { self.state_derivatives(&self.current_branches()) } else { vec![] };
        let y = if derivative { &dy } else { &self.y };
        (1..=layout.n).map(|j| y[layout.mass(fibre, j) + k]).collect()
    }

    /// The elongations `l − l0` of the segments of `fibre` (0, 1), from D to its anchor.
    pub fn segment_elongations(&self, fibre: usize) -> Vec<f64> {
        let mut g = vec![0.0; self.model.switch_count()];
        self.event_indicators(&mut g);
        let per_fibre = g.len() / 2;
        g[fibre * per_fibre..(fibre + 1) * per_fibre].to_vec()
    }

    /// The branches of the derivatives a read of the states sees: in Model Exchange the
    /// locked ones (as `fmi2GetDerivatives`), else eq. 2's.
    fn current_branches(&self) -> Vec<bool> {
        let mut taut = self.taut.clone();
        if !self.branches_held {
            let mut g = vec![0.0; taut.len()];
            self.model.branches(&self.excitation, self.t, &self.y, &mut taut, &mut g);
        }
        taut
    }

    /// The event indicators: the elongation `l − l0` of every segment,
    /// fibre 1 then fibre 2, each from D to its anchor (taut where positive).
    pub fn event_indicators(&self, g: &mut [f64]) {
        self.model.switches(&self.excitation, self.t, &self.y, g);
    }

    /// `dy/dt` in state-vector order with the branches `taut`.
    fn state_derivatives(&self, taut: &[bool]) -> Vec<f64> {
        let mut dy = vec![0.0; self.y.len()];
        self.model.derivatives(&self.excitation, self.t, &self.y, taut, &mut dy);
        dy
    }

    /// Takes the tunable parameters of `params` (set between steps); the
    /// solver restarts when one of them changed the right-hand side.
    pub fn retune(&mut self, params: &Parameters) {
        let tuned = excitation(params, self.excitation.x, self.excitation.psi);
        if tuned != self.excitation {
            self.excitation = tuned;
            self.solver.get_mut().restart();
        }
    }

    /// Integrates to exactly `t_end`, switching segments between slack and
    /// taut where their elongation changes sign. On error the state stays at
    /// the last accepted solver step, whose time [`Self::time`] reports.
    pub fn advance(&mut self, t_end: f64) -> Result<(), SolverError> {
        let total = step_budget(t_end - self.t);
        let mut budget = total;
        loop {
            // Inputs may have jumped since the last call: branches from the state.
            self.model.branches(
                &self.excitation,
                self.t,
                &self.y,
                &mut self.taut,
                &mut self.elongation,
            );
            let rhs = Rhs { model: &self.model, excitation: &self.excitation, taut: &self.taut };
            let before = self.solver.get().stats();
            let outcome = self
                .solver
                .get_mut()
                .integrate(&rhs, &mut self.t, &mut self.y, t_end, budget)
                .map_err(|e| match e {
                    SolverError::TooManySteps { t, .. } => {
                        SolverError::TooManySteps { t, steps: total }
                    }
                    other => other,
                })?;
            let after = self.solver.get().stats();
            budget = budget.saturating_sub(
                after.accepted + after.rejected - before.accepted - before.rejected,
            );
            if outcome == Outcome::Reached {
                return Ok(());
            }
            if budget == 0 {
                return Err(SolverError::TooManySteps { t: self.t, steps: total });
            }
        }
    }

    /// Appends what determines the run from here on: time, state,
    /// excitation, method and the solver's step-size memory. The model itself
    /// follows from the parameters, which the caller stores.
    pub fn encode(&self, w: &mut Writer) {
        w.f64(self.t);
        w.f64s(&self.y);
        let e = &self.excitation;
        for v in [e.x0, e.f, e.x.value, e.x.rate, e.x.t_ref, e.psi.value, e.psi.rate, e.psi.t_ref] {
            w.f64(v);
        }
        w.u8(self.method.parameter());
        w.u8(self.branches_held as u8);
        self.taut.iter().for_each(|&b| w.u8(b as u8));
        w.f64s(&self.solver.get().memory());
        let s = self.solver.get().stats();
        [s.accepted, s.rejected, s.rhs_evals].into_iter().for_each(|v| w.u64(v));
    }

    /// The simulation [`Self::encode`] wrote, for `params` and `tolerance`.
    pub fn decode(r: &mut Reader, params: &Parameters, tolerance: f64) -> Result<Self, String> {
        let t = r.f64()?;
        let len = Model::new(params).layout().len();
        let y = r.f64s(len, "state vector")?;
        let mut v = [0.0; 8];
        for x in &mut v {
            *x = r.f64()?;
        }
        let input = |value, rate, t_ref| LinearInput { value, rate, t_ref };
        let excitation = Excitation {
            x0: v[0],
            f: v[1],
            x: input(v[2], v[3], v[4]),
            psi: input(v[5], v[6], v[7]),
        };
        let method = match r.u8()? {
            m @ 1..=2 => Method::from_parameter(m.into()),
            m @ 3..=4 => {
                return Err(format!(
                "the FMU state was saved with integration method {m} ({}), which this FMU does \
                 not contain (it ships solver 0-2; the work-precision study's candidates are \
                 documented in docs/work_precision.md): restore it with the FMU that saved it, \
                 or start the run afresh with solver 0, 1 or 2",
                if m == 3 { "RKC" } else { "ROS2 W-method" }
            ))
            }
            m => return Err(format!("unknown integration method {m}")),
        };
        let branches_held = r.u8()? != 0;
        let taut = (0..Model::new(params).switch_count())
            .map(|_| r.u8().map(|b| b != 0))
            .collect::<Result<Vec<_>, _>>()?;
        let memory = r.f64s(Integrator::memory_len(method), "solver memory")?;
        let stats = Stats { accepted: r.u64()?, rejected: r.u64()?, rhs_evals: r.u64()? };
        if !(t.is_finite() && y.iter().chain(&v).chain(&memory).all(|x| x.is_finite())) {
            return Err("non-finite time, state, excitation or step size".into());
        }
        let mut sim = Simulation::new(params, excitation, tolerance, t, method);
        sim.y = y;
        (sim.branches_held, sim.taut) = (branches_held, taut);
        sim.solver.get_mut().set_memory(&memory, stats);
        Ok(sim)
    }

    /// Mechanical energy of the pendulum and fibres [J].
    pub fn energy(&self) -> f64 {
        self.model.energy(&self.excitation, self.t, &self.y)
    }

    /// Writes the outputs for the current time, state and inputs.
    pub fn write_outputs(&self, values: &mut Values) {
        let anchors = self.excitation.anchors(self.t);
        self.outputs.evaluate(&self.model, &anchors, &self.y, |slot, v| values.set_at(slot, v));
    }

    /// Writes the continuous states and their derivatives (one evaluation of
    /// the right-hand side: only for reads that ask for them).
    pub fn write_states(&self, values: &mut Values) {
        let y = &self.y[..];
        let dy = self.state_derivatives(&self.current_branches());
        for (s, i) in self.state_slots.iter().zip(self.model.layout().fmi_order()) {
            values.set_at(s.state, y[i]);
            values.set_at(s.derivative, dy[i]);
        }
    }
}

/// The slots of a continuous state and of its derivative.
#[derive(Clone, Debug, PartialEq)]
struct StateSlots {
    state: usize,
    derivative: usize,
}

/// The slots of the model description's continuous states that `model` has:
/// all of them with the described layout, else φ and ω only.
fn state_slots(model: &Model) -> Vec<StateSlots> {
    let slot = |vr| index_of(Kind::Real, vr).expect("generated from the model description");
    let described = model.layout().n == N_MASSES;
    (CONTINUOUS_STATES.iter().take(if described { CONTINUOUS_STATES.len() } else { 2 }))
        .map(|s| StateSlots { state: slot(s.vr), derivative: slot(s.derivative_vr) })
        .collect()
}

/// Writes the calculated parameters of `params`: each of the model
/// description with its formula ([`Parameters::calculated`], which has one
/// for each: a unit test there), so that adding one needs no code here.
pub fn write_calculated_parameters(params: &Parameters, values: &mut Values) {
    let calculated = VARIABLES.iter().enumerate();
    for (slot, v) in calculated.filter(|(_, v)| v.causality == Causality::CalculatedParameter) {
        if let Some(value) = params.calculated(v.name) {
            values.set_at(slot, value);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model_description::vr;
    use crate::physics::excitation::LinearInput;

    #[test]
    fn energy_is_conserved_without_damping_and_excitation() {
        for n in [0, 3, 10] {
            let p = Parameters { b_v: 0.0, phi_start: 0.05, n_masses: n, ..Parameters::default() };
            let exc = Excitation { x0: 0.0, f: 5.0, ..Default::default() };
            let mut sim = Simulation::new(&p, exc, 1e-9, 0.0, Method::Explicit);
            let e0 = sim.energy();
            let mut worst: f64 = 0.0;
            for i in 1..=50 {
                sim.advance(i as f64 * 0.01).unwrap();
                worst = worst.max((sim.energy() - e0).abs());
            }
            // A swing of 0.05 rad stores ~4 J in the fibres; at tol 1e-9 the
            // drift over 0.5 s (2.5 periods, ~10 slack/taut switches of each
            // segment) stays far below 1e-6 of it.
            let swing = p.equilibrium_stiffness() * 0.05 * 0.05 / 2.0;
            assert!(worst < 1e-6 * swing, "n = {n}: energy drift {worst} J of {swing} J");
        }
    }

    #[test]
    fn free_vibration_has_the_natural_period() {
        // Amplitude 1e-5 rad: the piecewise-linear fibre law shifts the
        // frequency by about -0.29 x amplitude [rad] (measured 2.9e-4 at 1e-3,
        // 2.9e-5 at 1e-4), here 3e-6.
        let p = Parameters { phi_start: 1e-5, n_masses: 0, ..Parameters::default() };
        let exc = Excitation { x0: 0.0, f: 5.0, ..Default::default() };
        let mut sim = Simulation::new(&p, exc, 1e-12, 0.0, Method::Explicit);
        // Time the upward zero crossings of ω over 20 periods.
        let (dt, mut crossings) = (1e-4, Vec::new());
        let mut prev = sim.state()[1];
        for i in 1..=40_000 {
            sim.advance(i as f64 * dt).unwrap();
            let w = sim.state()[1];
            if prev < 0.0 && w >= 0.0 {
                crossings.push(sim.time() - dt * w / (w - prev));
            }
            prev = w;
        }
        let periods = (crossings.len() - 1) as f64;
        let f = periods / (crossings.last().unwrap() - crossings[0]);
        // Damped frequency f_n sqrt(1 - ζ²), ζ = c/(2 sqrt(K I_A)) with the
        // torsional damping c = b_v (a d/l_eq)² of the one taut fibre (ζ ≈ 0.008).
        let lever = p.a * p.d / p.l_eq();
        let zeta = p.b_v * lever * lever / (2.0 * (p.equilibrium_stiffness() * p.i_a).sqrt());
        let expected = p.f_natural() * (1.0 - zeta * zeta).sqrt();
        assert!((f / expected - 1.0).abs() < 1e-5, "{f} Hz vs {expected} Hz");
    }

    #[test]
    fn automatic_method_follows_the_chain_stiffness() {
        let auto = |n_masses, m_v, tol| {
            Method::Automatic.resolve(&Parameters { n_masses, m_v, ..Parameters::default() }, tol)
        };
        assert_eq!(auto(0, 0.017783, 1e-4), Method::Explicit);
        assert_eq!(auto(10, 0.017783, 1e-4), Method::Explicit, "the default case");
        assert_eq!(auto(40, 0.017783, 1e-4), Method::Stiff);
        assert_eq!(auto(10, 0.003846, 1e-4), Method::Stiff, "carbon fibres are 4.6x stiffer");
        assert_eq!(auto(40, 0.017783, 1e-6), Method::Explicit, "Rodas4's steps grow with accuracy");
        assert_eq!(Method::Stiff.resolve(&Parameters::default(), 1e-4), Method::Stiff);
    }

    #[test]
    fn explicit_and_stiff_methods_agree_on_the_default_case() {
        // 1 s of the default case at tol 1e-7: the two methods' differences
        // in φ stay within a few 1e-7 rad (measured 6e-8).
        let p = Parameters::default();
        let exc = Excitation { x0: p.x0, f: p.f, ..Default::default() };
        let mut sims =
            [Method::Explicit, Method::Stiff].map(|m| Simulation::new(&p, exc, 1e-7, 0.0, m));
        let pend = 4 * p.n_masses;
        let mut worst: f64 = 0.0;
        for i in 1..=100 {
            for sim in &mut sims {
                sim.advance(i as f64 * 0.01).unwrap();
            }
            worst = worst.max((sims[0].state()[pend] - sims[1].state()[pend]).abs());
        }
        assert!(worst < 1e-6, "max |Δφ| = {worst}");
    }

    #[test]
    fn a_state_of_a_method_this_fmu_lacks_is_refused_with_the_reason() {
        let p = Parameters { n_masses: 2, ..Parameters::default() };
        let exc = Excitation { x0: p.x0, f: p.f, ..Default::default() };
        let sim = Simulation::new(&p, exc, 1e-4, 0.0, Method::Stiff);
        let mut w = Writer { bytes: Vec::new() };
        sim.encode(&mut w);
        // t, the length-prefixed state, 8 excitation values, then the method.
        let at = 8 + 8 + 8 * sim.state_count() + 8 * 8;
        assert_eq!(w.bytes[at], 2);
        assert!(Simulation::decode(&mut Reader::new(&w.bytes), &p, 1e-4).is_ok());
        for (m, name) in [(3, "RKC"), (4, "ROS2 W-method")] {
            w.bytes[at] = m;
            let err = Simulation::decode(&mut Reader::new(&w.bytes), &p, 1e-4).unwrap_err();
            assert!(err.contains(name) && err.contains("solver 0, 1 or 2"), "{err}");
        }
        w.bytes[at] = 5;
        let err = Simulation::decode(&mut Reader::new(&w.bytes), &p, 1e-4).unwrap_err();
        assert!(err.contains("unknown integration method 5"), "{err}");
    }

    #[test]
    fn input_x_shifts_both_anchors() {
        let p = Parameters { n_masses: 0, ..Parameters::default() };
        let exc = Excitation {
            x0: 0.0,
            f: 5.0,
            x: LinearInput { value: 0.01, ..Default::default() },
            ..Default::default()
        };
        let sim = Simulation::new(&p, exc, 1e-4, 0.0, Method::Automatic);
        let mut v = Values::start();
        sim.write_outputs(&mut v);
        assert_eq!((v.real(vr::X_B), v.real(vr::X_C)), (0.01, 0.01));
        // B moves away from the pivot and C towards it: fibre 1 stretches, fibre 2 slackens.
        assert!(v.real(vr::F_V1) > 0.0 && v.real(vr::F_V2) == 0.0);
    }
}
