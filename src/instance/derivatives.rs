//! `fmi2GetRealOutputDerivatives` and `fmi2GetDirectionalDerivative`:
//! argument checks and the choice of the derivative; the derivatives come
//! from [`crate::simulation::Simulation`] (`simulation/derivatives.rs`).

use super::{FmiError, FmiResult, Num, Pendulum, INPUTS};
use crate::model_description::{Causality, VARIABLES};
use crate::simulation::Simulation;
use fmi_export::model::{Context, Model, Phase};
use fmi_export::table::{list_inputs, of_causality, write_derivatives};

impl Pendulum {
    /// The simulation the outputs are read from, brought up to date.
    fn current_simulation(&mut self) -> FmiResult<&Simulation> {
        if self.run.stale {
            self.rebuild()?;
        }
        self.run
            .simulation
            .as_ref()
            .ok_or_else(|| FmiError::error("the model has not been initialized; call Reset"))
    }

    /// `fmi2GetRealOutputDerivatives`: `d(output)/dt` for order 1 (the
    /// only order: `maxOutputDerivativeOrder = 1`).
    pub fn output_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        out: &mut [f64],
    ) -> FmiResult {
        let slots = of_causality(VARIABLES, vrs, &[Causality::Output], "vr:")?;
        if let Some((&order, &i)) = orders.iter().zip(&slots).find(|(&o, _)| o != 1) {
            return Err(FmiError::error(format!(
                "order {order} for {}: this FMU provides the first time derivative of its \
                 outputs only (order = 1; maxOutputDerivativeOrder = {})",
                VARIABLES[i].name,
                <Pendulum as Model>::CAPABILITIES.max_output_derivative_order
            )));
        }
        let sim = self.current_simulation()?;
        let mut by_slot = vec![f64::NAN; VARIABLES.len()];
        sim.output_time_derivatives(|slot, d| by_slot[slot] = d);
        write_derivatives(VARIABLES, &by_slot, &slots, out, sim.time())
    }

    /// `fmi2GetDirectionalDerivative`: `dvUnknown = ∂(unknowns)/∂(knowns) dvKnown`
    /// for Real outputs as unknowns (in Initialization Mode also the
    /// calculated parameters, InitialUnknowns that depend on parameters
    /// only: 0) and the inputs `x`, `ψ` as knowns (a known listed twice adds
    /// its seeds).
    pub fn directional_derivative(
        &mut self,
        ctx: &Context,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> FmiResult {
        let initial = ctx.phase == Phase::Initialization;
        let unknown_kinds: &[Causality] = if initial {
            &[Causality::Output, Causality::CalculatedParameter]
        } else {
            &[Causality::Output]
        };
        let slots = of_causality(VARIABLES, unknowns, unknown_kinds, "unknown:")?;
        let mut direction = [0.0; 2];
        for (&r, &s) in knowns.iter().zip(seed) {
            let Some(k) = INPUTS.iter().position(|&(v, _)| v == r) else {
                return Err(FmiError::error(format!(
                    "known: value reference {r} is not an input; the knowns are the inputs {} \
                     (derivatives with respect to parameters are not provided)",
                    list_inputs(&INPUTS)
                )));
            };
            if !s.is_finite() {
                return Err(FmiError::error(format!(
                    "dvKnown for {} = {} is not a finite number",
                    INPUTS[k].1,
                    Num(s)
                )));
            }
            direction[k] += s;
        }
        let sim = self.current_simulation()?;
        let mut by_slot: Vec<f64> = (VARIABLES.iter())
            .map(|v| if v.causality == Causality::CalculatedParameter { 0.0 } else { f64::NAN })
            .collect();
        sim.output_input_derivatives((direction[0], direction[1]), initial, |slot, d| {
            by_slot[slot] = d
        });
        write_derivatives(VARIABLES, &by_slot, &slots, out, sim.time())
    }
}
