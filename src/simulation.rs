//! A running simulation of the model: state, time, excitation and solver.
//! The FMI layer only drives it: in Co-Simulation it integrates with its own
//! solver ([`Simulation::advance`]); in Model Exchange the master integrates,
//! setting time and state and reading derivatives and event indicators
//! ([`Simulation::set_time`] and the following methods), while the branches of
//! the fibre segments stay locked between events ([`Simulation::hold_branches`]).
//!
//! One job a module: `method` the `solver` parameter and the automatic
//! rule, `integrator` the dispatch to the methods, `rhs` the right-hand side
//! the solver integrates, `co_simulation` the stepping to a communication
//! point, `model_exchange` the master-driven API, `codec` the FMU state,
//! `slots` the writing of variables, `derivatives` the outputs' derivatives.

mod co_simulation;
mod codec;
mod derivatives;
mod integrator;
mod method;
mod model_exchange;
mod rhs;
mod slots;

pub use co_simulation::step_budget;
pub use method::Method;
pub use model_exchange::StateOrder;
pub(crate) use rhs::Rhs;
pub use slots::write_calculated_parameters;

use crate::model_description::N_MASSES;
use crate::outputs::Outputs;
use crate::physics::chain::ChainBuffers;
use crate::physics::excitation::Excitation;
use crate::physics::excitation::LinearInput;
use crate::physics::model::Model;
use crate::physics::parameters::Parameters;
use crate::solver::{Stats, Tolerance};
use integrator::Integrator;
use slots::{state_slots, StateSlots};
use std::cell::RefCell;

/// The excitation (eq. 4) of `params` with the inputs `x` and `ψ`: where the
/// tunable parameters enter the right-hand side ([`Simulation::retune`]).
pub fn excitation(params: &Parameters, x: LinearInput, psi: LinearInput) -> Excitation {
    Excitation { x0: params.x0, f: params.f, x, psi }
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
    /// Switching functions (segment elongations; event indicators in Model Exchange), scratch.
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
    /// The state vector's offsets in the masters' orders ([`StateOrder`]: per mass, per
    /// array), once: Model Exchange permutes with them at every call.
    orders: [Vec<usize>; 2],
    /// The chain's arrays for the right-hand side evaluations, the solver's
    /// ([`Rhs`]) and those the FMI calls ask for ([`Self::state_derivatives`]),
    /// kept rather than allocated at each call.
    chain: Scratch<ChainBuffers>,
}

/// Working memory that is no part of a simulation's state: two simulations are
/// equal whatever it holds.
#[derive(Clone, Debug)]
struct Scratch<T>(RefCell<T>);

impl<T> PartialEq for Scratch<T> {
    fn eq(&self, _: &Self) -> bool {
        true
    }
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
        let layout = model.layout();
        let orders = [layout.fmi_order().collect(), layout.grouped_order().collect()];
        let chain = Scratch(RefCell::new(ChainBuffers::new(layout.n, &taut)));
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
            orders,
            chain,
        };
        sim.initial_branches();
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

    /// Sets the branch of every segment (taut or slack). In Co-Simulation the
    /// one eq. 2 selects at the current time and state: the FMU's own solver
    /// locates every switch at `l = l0` itself. In Model Exchange
    /// ([`Self::hold_branches`]) a master's root finder locates them, by the
    /// sign of the event indicators: there a segment switches where its
    /// indicator, the elongation with the switching hysteresis
    /// ([`crate::physics::switching::indicator`]), has crossed zero since its
    /// branch was set ([`Model::switch_branches`]), so that no indicator
    /// starts an integration on its root.
    fn select_branches(&mut self) {
        let (exc, g) = (&self.excitation, &mut self.elongation);
        if self.branches_held {
            self.model.switch_branches(exc, self.t, &self.y, &mut self.taut, g);
        } else {
            self.model.branches(exc, self.t, &self.y, &mut self.taut, g);
        }
    }

    /// The branches at the start from the state alone ([`Self::select_branches`]);
    /// in Model Exchange every segment slack unless stretched by more than the
    /// hysteresis (with no preload every segment starts at its rest length:
    /// slack, its indicator at −δ).
    fn initial_branches(&mut self) {
        self.taut.fill(false);
        self.select_branches();
    }

    /// Mechanical energy of the pendulum and fibres [J].
    pub fn energy(&self) -> f64 {
        self.model.energy(&self.excitation, self.t, &self.y)
    }
}
