//! The pendulum behind both FMI front ends: `impl fmi_export::Model for Pendulum`.
//!
//! The two descriptions of the interface differ in one respect, [`Layout`]: with scalars
//! only (the FMI 2.0 FMU) every point mass has variables of its own and a Model Exchange
//! instance keeps the described `n_masses`; with arrays (the FMI 3.0 FMU) `n_masses` is a
//! structural parameter (Configuration Mode) and sizes the per-mass arrays
//! ([`crate::model_description::arrays`]), in both interfaces.

use super::{fmu_state, FmiError, FmiResult, Interface, Num, Pendulum, Status, INPUTS};
use crate::model_description::arrays::{DESCRIPTION, INSTANTIATION_TOKEN};
use crate::model_description::{vr, Causality, CONTINUOUS_STATES, DEFAULT_TOLERANCE};
use crate::model_description::{Variable, GUID, LOG_CATEGORIES, VARIABLES};
use crate::physics::excitation::LinearInput;
use crate::physics::parameters::Parameters;
use crate::simulation::StateOrder;
use fmi_export::experiment::{check_step, Experiment};
use fmi_export::model::{Capabilities, Context, Description, DiscreteStates, Layout, Model};
use fmi_export::model::{Phase, StepOutcome, VarType, VariableInfo};
use fmi_export::state_codec::{Reader, Writer};
use fmi_export::table::{directional_derivative, first_derivatives, output_derivatives, Float64};

impl Model for Pendulum {
    const LOG_CATEGORIES: &'static [&'static str] = LOG_CATEGORIES;
    const CAPABILITIES: Capabilities = Capabilities {
        can_get_and_set_fmu_state: true,
        can_serialize_fmu_state: true,
        // Co-Simulation only with arrays (see get_directional_derivative).
        provides_directional_derivatives: true,
        max_output_derivative_order: 1,
        can_handle_variable_communication_step_size: true,
        needs_completed_integrator_step: true,
        has_structural_parameters: true,
        ..Capabilities::basic(true, true)
    };
    const STATE_VERSION: u64 = fmu_state::VERSION;

    fn description(layout: Layout) -> Description {
        match layout {
            Layout::Scalars => Description { token: GUID, state_magic: b"FPSTATE\0" },
            Layout::Arrays => Description { token: INSTANTIATION_TOKEN, state_magic: b"FPSTATE3" },
        }
    }

    fn instantiate(interface: Interface, layout: Layout) -> Self {
        Pendulum::new(interface, layout)
    }

    fn variable_info(&self, ty: VarType, r: u32) -> Option<VariableInfo> {
        DESCRIPTION.variable_info(self.layout, ty, r, self.n_masses())
    }

    fn setup_experiment(
        &mut self,
        ctx: &Context,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> FmiResult {
        self.run.experiment = Experiment::new(tolerance, DEFAULT_TOLERANCE, start_time, stop_time)
            .map_err(FmiError::error)?;
        self.run.stale = true;
        ctx.event(&format!(
            "experiment: tolerance {} ({}), start {start_time} s, stop {}",
            self.run.experiment.tolerance,
            if tolerance.is_some() { "from the master" } else { "default" },
            stop_time.map_or("undefined".into(), |s| format!("{s} s")),
        ));
        Ok(())
    }

    fn enter_initialization_mode(&mut self, ctx: &Context) -> FmiResult {
        self.rebuild()?;
        ctx.event("entered initialization mode");
        Ok(())
    }

    /// Then stepComplete (Co-Simulation) or event mode (Model Exchange: the branches from
    /// the initial state, held since the rebuild; the event update switches them for set
    /// inputs).
    fn exit_initialization_mode(&mut self, ctx: &Context) -> FmiResult {
        if self.run.stale {
            self.rebuild()?;
        }
        if self.interface == Interface::ModelExchange {
            // The initial branches from the initial state, which the master may have set in
            // initialization mode: slack unless stretched beyond the hysteresis.
            self.current()?.hold_branches();
        }
        let p = Parameters::from_values(&self.run.values);
        ctx.event(&format!(
            "initialized: l_eq = {} m, l_v0 = {} m, f_natural = {} Hz; {} states, solver {}",
            p.l_eq(),
            p.l_v0(),
            p.f_natural(),
            self.simulation().state().len(),
            self.simulation().method().name()
        ));
        Ok(())
    }

    fn terminate(&mut self, ctx: &Context) -> FmiResult {
        if let Some(sim) = &self.run.simulation {
            let s = sim.stats();
            ctx.event(&format!(
                "terminated at t = {} s; solver: {} steps accepted, {} rejected, {} RHS evaluations",
                sim.time(),
                s.accepted,
                s.rejected,
                s.rhs_evals
            ));
        }
        Ok(())
    }

    /// Scalars through `F64Scalars::get_f64` (one call), then the arrays, `time` and the
    /// elongations at D from the simulation.
    fn get_float64(&mut self, ctx: &Context, vrs: &[u32], out: &mut [f64]) -> FmiResult {
        DESCRIPTION.get_float64(self, ctx, vrs, out, |m, v| {
            let sim = m.current()?;
            Ok(match v {
                Float64::Time => vec![sim.time()],
                Float64::Other(a) => sim.quantity(a.quantity),
                Float64::Scalar => unreachable!("scalars are filled from their values"),
            })
        })
    }

    fn set_float64(&mut self, ctx: &Context, vrs: &[u32], values: &[f64]) -> FmiResult {
        DESCRIPTION.set_float64(self, ctx, vrs, values)
    }

    // `n_masses` is the UInt64 (the FMI 3.0 front end allows it in Configuration Mode only);
    // its range 0..=50 is checked as every value's.
    fmi_export::f64_scalar_access! {
        get_int32, set_int32, i32, Int32, Integer;
        get_uint64, set_uint64, u64, UInt64, Integer;
        get_boolean, set_boolean, bool, Boolean, Boolean;
    }

    // ------------------------------------------------------------ Model Exchange

    /// `8 n_masses + 2` for the layout of the values.
    fn number_of_continuous_states(&self) -> usize {
        8 * self.n_masses() + 2
    }

    /// One per fibre segment: `2 n_masses + 2`.
    fn number_of_event_indicators(&self) -> usize {
        2 * self.n_masses() + 2
    }

    fn set_time(&mut self, _: &Context, t: f64) -> FmiResult {
        if !t.is_finite() {
            return Err(FmiError::error(format!("time = {t} is not finite")));
        }
        self.current()?.set_time(t);
        Ok(())
    }

    fn set_continuous_states(&mut self, ctx: &Context, x: &[f64]) -> FmiResult {
        self.check_state_count(x.len())?;
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(FmiError::error(format!("x[{i}] = {} is not finite", x[i])));
        }
        self.current()?.set_continuous_states(StateOrder::of(ctx.layout), x);
        Ok(())
    }

    fn get_continuous_states(&mut self, ctx: &Context, x: &mut [f64]) -> FmiResult {
        self.check_state_count(x.len())?;
        self.current()?.continuous_states(StateOrder::of(ctx.layout), x);
        Ok(())
    }

    /// With the branches locked at the last event; Discard where they are not finite (the
    /// master may retry with a smaller step).
    fn get_continuous_state_derivatives(&mut self, ctx: &Context, dx: &mut [f64]) -> FmiResult {
        self.check_state_count(dx.len())?;
        let sim = self.current()?;
        sim.derivatives(StateOrder::of(ctx.layout), dx);
        if let Some(i) = dx.iter().position(|v| !v.is_finite()) {
            return Err(FmiError {
                status: Status::Discard,
                message: format!(
                    "the derivative {i} is not finite at t = {} s: the state is outside the \
                     model's range (diverged motion); reduce the step or the parameters",
                    sim.time()
                ),
            });
        }
        Ok(())
    }

    fn get_event_indicators(&mut self, _: &Context, z: &mut [f64]) -> FmiResult {
        self.check_count(z.len(), self.number_of_event_indicators(), "ni")?;
        self.current()?.event_indicators(z);
        Ok(())
    }

    /// The `nominal` attributes of the states (constant for a layout and `n_masses`).
    fn get_nominals_of_continuous_states(&mut self, ctx: &Context, n: &mut [f64]) -> FmiResult {
        self.check_state_count(n.len())?;
        let nominals = DESCRIPTION.state_nominals(ctx.layout, CONTINUOUS_STATES, self.n_masses());
        for (o, s) in n.iter_mut().zip(nominals) {
            *o = s;
        }
        Ok(())
    }

    /// Switches the segments whose indicator changed sign. Nothing else is discrete, so one
    /// call converges: no further iteration, no time event, states and nominals unchanged.
    fn update_discrete_states(&mut self, ctx: &Context) -> FmiResult<DiscreteStates> {
        let sim = self.current()?;
        let switched = sim.update_branches();
        let t = sim.time();
        if switched > 0 {
            ctx.event(&format!("t = {t} s: {switched} fibre segment(s) switched taut/slack"));
        }
        Ok(DiscreteStates::default())
    }

    /// A step event where a held branch disagrees with its indicator: a switch the master's
    /// root finder has not handled yet. That is a double crossing inside its step, or a root
    /// it located and will handle next (fmpy calls this at each root, before
    /// fmi2EnterEventMode): the event updates the branches.
    fn completed_integrator_step(&mut self, ctx: &Context) -> FmiResult<(bool, bool)> {
        let missed = self.current()?.missed_switches();
        if missed > 0 {
            let t = self.simulation().time();
            ctx.event(&format!(
                "t = {t} s: the held branch of {missed} segment(s) differs from the sign of its \
                 event indicator: step event"
            ));
        }
        Ok((missed > 0, false))
    }

    // ------------------------------------------------------------ Co-Simulation

    /// A step the solver cannot complete is discarded (the front end moves the instance to
    /// its state for it).
    fn do_step(&mut self, _: &Context, t: f64, h: f64) -> FmiResult<StepOutcome> {
        let now = self.simulation().time();
        let stop = self.run.experiment.stop_time;
        let t_end = check_step(now, t, h, stop).map_err(FmiError::error)?;
        let sim = self.run.simulation.as_mut().expect("simulation exists after initialization");
        // Outputs are derived from the state when read (`get_f64`), not here.
        if let Err(e) = sim.advance(t_end) {
            self.run.terminated = true;
            // The front end adds what the master may do next (FMI 2.0: read the last
            // successful time; FMI 3.0: the FMU is put back as before the call).
            let message =
                format!("the step from {} s to {} s was not completed: {e}", Num(t), Num(t_end));
            return Err(FmiError { status: Status::Discard, message });
        }
        Ok(StepOutcome::completed(self.last_successful_time()))
    }

    fn last_successful_time(&self) -> f64 {
        self.simulation().time()
    }

    fn is_terminated(&self) -> bool {
        self.run.terminated
    }

    /// First derivatives of `x` and `ψ`.
    fn set_input_derivatives(
        &mut self,
        ctx: &Context,
        vrs: &[u32],
        orders: &[i32],
        rates: &[f64],
    ) -> FmiResult {
        let mut new = self.run.rates;
        for (k, rate) in first_derivatives(&INPUTS, vrs, orders, rates)? {
            *(if k == 0 { &mut new.x } else { &mut new.psi }) = rate;
        }
        match ctx.phase {
            Phase::Step => {
                let sim =
                    self.run.simulation.as_mut().expect("simulation exists after initialization");
                let t = sim.time();
                if new.given_at != Some(t) {
                    // Rates given at an earlier point expire: only those given now apply.
                    new.x = if vrs.contains(&vr::X) { new.x } else { 0.0 };
                    new.psi = if vrs.contains(&vr::PSI) { new.psi } else { 0.0 };
                }
                new.given_at = Some(t);
                // From the inputs' present values, so they stay continuous.
                let from = |u: &LinearInput, rate| LinearInput { value: u.at(t).0, rate, t_ref: t };
                if vrs.contains(&vr::X) {
                    sim.excitation.x = from(&sim.excitation.x, new.x);
                }
                if vrs.contains(&vr::PSI) {
                    sim.excitation.psi = from(&sim.excitation.psi, new.psi);
                }
                self.run.rates = new;
            }
            _ => {
                new.given_at = None;
                self.run.rates = new;
                self.run.stale = true;
            }
        }
        Ok(())
    }

    /// First derivatives of the scalar outputs (the arrays' are not provided), `d(output)/dt`
    /// for order 1, the only order (`maxOutputDerivativeOrder = 1`); they come from
    /// `Simulation::output_time_derivatives` (`simulation/derivatives.rs`).
    fn get_output_derivatives(
        &mut self,
        ctx: &Context,
        vrs: &[u32],
        orders: &[i32],
        out: &mut [f64],
    ) -> FmiResult {
        let max_order = Self::CAPABILITIES.max_output_derivative_order;
        DESCRIPTION.output_derivatives(ctx, vrs, || {
            output_derivatives(VARIABLES, vrs, orders, out, max_order, || {
                let sim = self.current_simulation()?;
                let mut by_slot = vec![f64::NAN; VARIABLES.len()];
                sim.output_time_derivatives(|slot, d| by_slot[slot] = d);
                Ok((by_slot, sim.time()))
            })
        })
    }

    /// The scalar outputs with respect to the inputs `x`, `ψ` (dual numbers,
    /// `Simulation::output_input_derivatives`); in Initialization Mode also the calculated
    /// parameters, InitialUnknowns that depend on parameters only: 0. The output arrays
    /// `fibre<f>.<x|y>` are continuous states, which do not depend on the inputs at an
    /// instant: their sensitivities are 0. The description with arrays declares them for
    /// Co-Simulation only.
    fn get_directional_derivative(
        &mut self,
        ctx: &Context,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        sensitivity: &mut [f64],
    ) -> FmiResult {
        if ctx.interface == Interface::ModelExchange && ctx.layout == Layout::Arrays {
            return Err(FmiError::unsupported(
                &format!("{} in Model Exchange", ctx.function("GetDirectionalDerivative")),
                "providesDirectionalDerivatives = false in <ModelExchange>",
            ));
        }
        let n = self.n_masses();
        // Calculated parameters depend on the parameters only: 0; an output not written: NaN.
        let unset = |v: &Variable| match v.causality {
            Causality::CalculatedParameter => 0.0,
            _ => f64::NAN,
        };
        let scalars = |unknowns: &[u32], out: &mut [f64]| {
            let derivative = |d: &[f64], initial| {
                let sim = self.current_simulation()?;
                let mut by_slot: Vec<f64> = VARIABLES.iter().map(unset).collect();
                sim.output_input_derivatives((d[0], d[1]), initial, |slot, x| by_slot[slot] = x);
                Ok((by_slot, sim.time()))
            };
            directional_derivative(ctx, VARIABLES, &INPUTS, unknowns, knowns, seed, out, derivative)
        };
        DESCRIPTION.directional_derivative(ctx, unknowns, sensitivity, scalars, |_| vec![0.0; n])
    }

    // ------------------------------------------------------------ FMU state

    fn encode_state(&self, w: &mut Writer) -> FmiResult {
        fmu_state::encode(self, w);
        Ok(())
    }

    fn decode_state(r: &mut Reader, i: Interface, layout: Layout) -> Result<Self, String> {
        fmu_state::decode(r, i, layout)
    }
}
