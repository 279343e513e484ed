//! The pendulum as an FMI model, independent of the FMI version: values, experiment and
//! simulation of one instance, Model Exchange, derivatives and the FMU-state payload, behind
//! the version-neutral trait `fmi_export::Model` ([`api`]), which both FMI front ends call.
//!
//! Every method validates its arguments completely before it changes
//! anything, so a rejected call leaves the instance as it was (and in the
//! state it was in): the master may correct the call and go on.

mod api;
pub mod fmu_state;
mod model_exchange;

use crate::model_description::arrays::DESCRIPTION;
use crate::model_description::{vr, ContinuousState, CONTINUOUS_STATES, DEFAULT_TOLERANCE};
use crate::model_description::{Causality, Kind, Variable, N_MASSES, VARIABLES};
use crate::physics::excitation::LinearInput;
use crate::physics::parameters::Parameters;
use crate::simulation::{excitation, write_calculated_parameters, Method, Simulation};
use crate::values::Values;
use fmi_export::experiment::Experiment;
use fmi_export::model::{Context, Layout, Phase, VarType};
use fmi_export::model_description::resolve;
pub use fmi_export::model_description::Num;
pub use fmi_export::status::{FmiError, FmiResult, Status};
use fmi_export::table::{resolve_checked, settable, write_defined, F64Scalars};

/// The interface an instance was created for (the same two in FMI 2.0 and 3.0).
pub use fmi_export::interface::Interface;

/// The inputs, whose first derivatives the FMU interpolates (value reference, name).
pub(crate) const INPUTS: [(u32, &str); 2] = [(vr::X, "x"), (vr::PSI, "psi")];

/// Whether the simulation runs in `phase` (inputs and tunable parameters go into it).
fn running(phase: Phase) -> bool {
    matches!(phase, Phase::Step | Phase::Event | Phase::ContinuousTime)
}

/// Whether `v` is one of `states` or the derivative of one.
fn is_state_among(v: &Variable, states: &[ContinuousState]) -> bool {
    v.kind == Kind::Real && states.iter().any(|s| s.vr == v.vr || s.derivative_vr == v.vr)
}

/// Whether `v` is a state (or state derivative) of a point mass, which exists
/// only with the described layout (all continuous states but φ and ω).
fn is_mass_state(v: &Variable) -> bool {
    is_state_among(v, &CONTINUOUS_STATES[2..])
}

/// The pendulum model of one FMU instance; a clone is its FMU state.
#[derive(Clone, Debug, PartialEq)]
pub struct Pendulum {
    /// The interface of the instantiation.
    pub interface: Interface,
    /// How the master's description shows the per-mass variables.
    pub layout: Layout,
    /// `n_masses` an instance must keep because its model description declares the state
    /// layout for it (FMI 2.0 Model Exchange); `None`: any `n_masses`.
    pub(crate) fixed_layout: Option<usize>,
    pub(crate) run: Run,
}

/// Everything of an instance that its FMU state captures, but the state
/// machine's state.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Run {
    pub(crate) values: Values,
    pub(crate) experiment: Experiment,
    pub(crate) simulation: Option<Simulation>,
    /// Set in Instantiated/InitializationMode when a value changed after the
    /// simulation was last built from the values.
    pub(crate) stale: bool,
    pub(crate) terminated: bool,
    /// Input derivatives (`fmi2SetRealInputDerivatives`).
    pub(crate) rates: InputRates,
}

/// First derivatives of the inputs `x` and `ψ` and the communication point
/// they were given at (`None`: before initialization). They move the inputs
/// linearly from that point on, until an input is set at a later point.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct InputRates {
    pub(crate) x: f64,
    pub(crate) psi: f64,
    pub(crate) given_at: Option<f64>,
}

impl InputRates {
    /// The rates in force for inputs set at time `t` (`None`: at the start).
    fn at(&self, t: Option<f64>) -> (f64, f64) {
        if self.given_at == t {
            (self.x, self.psi)
        } else {
            (0.0, 0.0)
        }
    }
}

impl Default for Run {
    /// Right after `fmi2Instantiate`: start values, default experiment.
    fn default() -> Self {
        Self {
            values: Values::start(),
            experiment: Experiment::default_with(DEFAULT_TOLERANCE),
            simulation: None,
            stale: true,
            terminated: false,
            rates: InputRates::default(),
        }
    }
}

/// A Model Exchange instance of the description with scalars keeps its state layout, that of
/// the described `n_masses`.
pub(crate) fn fixed_layout(interface: Interface, layout: Layout) -> Option<usize> {
    (interface == Interface::ModelExchange && layout == Layout::Scalars).then_some(N_MASSES)
}

impl Pendulum {
    /// Right after instantiation: start values, default experiment.
    pub fn new(interface: Interface, layout: Layout) -> Self {
        let fixed_layout = fixed_layout(interface, layout);
        Self { interface, layout, fixed_layout, run: Run::default() }
    }

    /// Parameters from the current values, checked for consistency.
    fn parameters(&self) -> FmiResult<Parameters> {
        let p = Parameters::from_values(&self.run.values);
        p.check().map_err(FmiError::error)?;
        Ok(p)
    }

    /// Builds the simulation at the start time from the current values.
    pub(super) fn rebuild(&mut self) -> FmiResult {
        let params = self.parameters()?;
        let (x, psi) = self.inputs(self.run.experiment.start_time, None);
        let mut sim = Simulation::new(
            &params,
            excitation(&params, x, psi),
            self.run.experiment.tolerance,
            self.run.experiment.start_time,
            Method::from_parameter(self.run.values.integer(vr::SOLVER)),
        );
        if self.interface == Interface::ModelExchange {
            sim.hold_branches();
        }
        write_calculated_parameters(&params, &mut self.run.values);
        sim.write_outputs(&mut self.run.values);
        sim.write_states(&mut self.run.values);
        self.run.simulation = Some(sim);
        self.run.stale = false;
        Ok(())
    }

    /// The simulation, which exists from initialization on.
    pub fn simulation(&self) -> &Simulation {
        self.run.simulation.as_ref().expect("simulation exists after initialization")
    }

    /// Why `variable` cannot be set to `value` now, if it cannot: beyond its declaration, the
    /// parameters' physics and the state layout an instance keeps.
    fn check_set(&self, ctx: &Context, variable: &Variable, value: f64) -> Result<(), String> {
        settable(ctx, variable, value, |v, x| {
            if v.causality == Causality::Parameter {
                Parameters::check_value(v.vr, x).map_err(|e| format!("{} {e}", v.name))?;
            }
            self.check_layout(v, x)
        })
    }

    /// Carries inputs and tunable parameters set between steps into the
    /// running simulation: the inputs from their new values, the parameters
    /// all through [`Simulation::retune`] (the set is checked already).
    fn apply_to_running_simulation(&mut self, set: &[usize]) {
        let t = self.simulation().time();
        let (x, psi) = self.inputs(t, Some(t));
        let touched =
            |r| set.iter().any(|&i| VARIABLES[i].kind == Kind::Real && VARIABLES[i].vr == r);
        let (set_x, set_psi) = (touched(vr::X), touched(vr::PSI));
        let params = Parameters::from_values(&self.run.values);
        let sim = self.run.simulation.as_mut().expect("simulation exists after initialization");
        if set_x {
            sim.excitation.x = x;
        }
        if set_psi {
            sim.excitation.psi = psi;
        }
        sim.retune(&params);
    }

    /// The inputs `x`, `ψ` as set, moving from time `t` with the rates
    /// given at `given_at`.
    fn inputs(&self, t: f64, given_at: Option<f64>) -> (LinearInput, LinearInput) {
        let (rx, rpsi) = self.run.rates.at(given_at);
        let input = |vr, rate| LinearInput { value: self.run.values.real(vr), rate, t_ref: t };
        (input(vr::X, rx), input(vr::PSI, rpsi))
    }
}

impl F64Scalars for Pendulum {
    /// Values as `f64`; `Err` with `Warning` (values valid, with its message, as every
    /// warning) when `vrs` holds point-mass states of the described layout that a
    /// Co-Simulation instance running another `n_masses` does not have; they read as 0.
    /// Masters that read every variable after each step (libcosim does) must not be stopped
    /// by that.
    fn get_f64(&mut self, ctx: &Context, kind: Kind, vrs: &[u32], out: &mut [f64]) -> FmiResult {
        let indices = resolve(VARIABLES, kind, vrs).map_err(FmiError::error)?;
        if self.run.stale {
            self.rebuild()?;
        }
        // Outputs that depend directly on inputs reflect inputs set since the step.
        let mut absent = None;
        if let Some(sim) = &self.run.simulation {
            sim.write_outputs(&mut self.run.values);
            // φ and ω are outputs as well: only the other states and the
            // derivatives need the right-hand side.
            let needs_states = |v: &Variable| {
                v.causality != Causality::Output && is_state_among(v, CONTINUOUS_STATES)
            };
            if indices.iter().any(|&i| needs_states(&VARIABLES[i])) {
                sim.write_states(&mut self.run.values);
            }
            if !sim.has_described_layout() {
                absent = indices.iter().copied().find(|&i| is_mass_state(&VARIABLES[i]));
            }
        }
        let is_absent = |i: usize| absent.is_some() && is_mass_state(&VARIABLES[i]);
        let t =
            (self.run.simulation.as_ref()).map_or(self.run.experiment.start_time, Simulation::time);
        let value = |i| if is_absent(i) { 0.0 } else { self.run.values.at(i) };
        write_defined(ctx, VARIABLES, &indices, value, t, out)?;
        let Some(i) = absent else { return Ok(()) };
        let n = self.run.values.integer(vr::N_MASSES);
        Err(FmiError {
            status: Status::Warning,
            message: format!(
                "{} is a state of the layout modelDescription.xml describes, n_masses = \
                 {N_MASSES} ({} continuous states); this instance runs n_masses = {n}, whose \
                 point masses have no variables, so it and the other absent states read as 0 \
                 (with {}): read fibre1.x[i] ... fibre2.y[i] for \
                 the fibres' shape, or use an FMU built with fmu-build --n-masses {n}",
                VARIABLES[i].name,
                CONTINUOUS_STATES.len(),
                ctx.function("Warning"),
            ),
        })
    }

    /// All values are checked before any is set.
    fn set_f64(&mut self, ctx: &Context, kind: Kind, vrs: &[u32], values: &[f64]) -> FmiResult {
        let check = |v: &Variable, x| self.check_set(ctx, v, x);
        let indices = resolve_checked(VARIABLES, kind, vrs, values, check)?;
        for (&i, &value) in indices.iter().zip(values) {
            self.run.values.set_at(i, value);
        }
        if running(ctx.phase) {
            self.apply_to_running_simulation(&indices);
        } else {
            self.run.stale = true;
        }
        Ok(())
    }

    fn undeclared(&self, ctx: &Context, ty: VarType, kind: Kind, vrs: &[u32]) -> Option<u32> {
        DESCRIPTION.undeclared(ctx.layout, ty, kind, vrs)
    }
}
