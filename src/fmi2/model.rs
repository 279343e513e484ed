//! The pendulum behind the generic FMI 2.0 layer: `impl fmi_export::fmi2::Model`.
//! Each method forwards to the pendulum's own (`instance.rs`, `model_exchange.rs`,
//! `instance/derivatives.rs`, `fmu_state.rs`).

use super::fmu_state;
use super::instance::{FmiResult, Pendulum};
use crate::model_description::{Kind, GUID, LOG_CATEGORIES};
use fmi_export::fmi2::state_machine::{Interface, ModelState};
use fmi_export::fmi2::types::EventInfo;
use fmi_export::fmi2::{Capabilities, Context, Model};
use fmi_export::state_codec::{Reader, Writer};

/// Reads variables of `kind` as `f64` and converts them for the master.
fn get_as<T>(
    p: &mut Pendulum,
    kind: Kind,
    vrs: &[u32],
    out: &mut [T],
    convert: impl Fn(f64) -> T,
) -> FmiResult {
    let mut buffer = vec![0.0; vrs.len()];
    let result = p.get(kind, vrs, &mut buffer);
    for (o, &v) in out.iter_mut().zip(&buffer) {
        *o = convert(v);
    }
    result
}

impl Model for Pendulum {
    const GUID: &'static str = GUID;
    const LOG_CATEGORIES: &'static [&'static str] = LOG_CATEGORIES;
    const CAPABILITIES: Capabilities = Capabilities {
        model_exchange: true,
        co_simulation: true,
        can_get_and_set_fmu_state: true,
        can_serialize_fmu_state: true,
    };
    const STATE_MAGIC: &'static [u8; 8] = fmu_state::MAGIC;
    const STATE_VERSION: u64 = fmu_state::VERSION;

    fn instantiate(interface: Interface) -> Self {
        Pendulum::new(interface)
    }

    fn setup_experiment(
        &mut self,
        ctx: &Context,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> FmiResult {
        Pendulum::setup_experiment(self, ctx, tolerance, start_time, stop_time)
    }

    fn enter_initialization_mode(&mut self, ctx: &Context) -> FmiResult {
        Pendulum::enter_initialization_mode(self, ctx)
    }

    fn exit_initialization_mode(&mut self, ctx: &Context) -> FmiResult {
        Pendulum::exit_initialization_mode(self, ctx)
    }

    fn terminate(&mut self, ctx: &Context) -> FmiResult {
        Pendulum::terminate(self, ctx);
        Ok(())
    }

    fn get_real(&mut self, _: &Context, vrs: &[u32], out: &mut [f64]) -> FmiResult {
        self.get(Kind::Real, vrs, out)
    }

    fn get_integer(&mut self, _: &Context, vrs: &[u32], out: &mut [i32]) -> FmiResult {
        get_as(self, Kind::Integer, vrs, out, |v| v as i32)
    }

    fn get_boolean(&mut self, _: &Context, vrs: &[u32], out: &mut [bool]) -> FmiResult {
        get_as(self, Kind::Boolean, vrs, out, |v| v != 0.0)
    }

    fn set_real(&mut self, ctx: &Context, vrs: &[u32], values: &[f64]) -> FmiResult {
        self.set(ctx, Kind::Real, vrs, values)
    }

    fn set_integer(&mut self, ctx: &Context, vrs: &[u32], values: &[i32]) -> FmiResult {
        let values: Vec<f64> = values.iter().map(|&v| f64::from(v)).collect();
        self.set(ctx, Kind::Integer, vrs, &values)
    }

    fn set_boolean(&mut self, ctx: &Context, vrs: &[u32], values: &[bool]) -> FmiResult {
        let values: Vec<f64> = values.iter().map(|&v| if v { 1.0 } else { 0.0 }).collect();
        self.set(ctx, Kind::Boolean, vrs, &values)
    }

    fn do_step(&mut self, _: &Context, t: f64, h: f64) -> FmiResult {
        Pendulum::do_step(self, t, h)
    }

    fn last_successful_time(&self) -> f64 {
        Pendulum::last_successful_time(self)
    }

    fn is_terminated(&self) -> bool {
        Pendulum::is_terminated(self)
    }

    fn set_real_input_derivatives(
        &mut self,
        ctx: &Context,
        vrs: &[u32],
        orders: &[i32],
        values: &[f64],
    ) -> FmiResult {
        self.set_input_derivatives(ctx, vrs, orders, values)
    }

    fn get_real_output_derivatives(
        &mut self,
        _: &Context,
        vrs: &[u32],
        orders: &[i32],
        out: &mut [f64],
    ) -> FmiResult {
        self.output_derivatives(vrs, orders, out)
    }

    fn get_directional_derivative(
        &mut self,
        ctx: &Context,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> FmiResult {
        self.directional_derivative(ctx, unknowns, knowns, seed, out)
    }

    fn set_time(&mut self, _: &Context, t: f64) -> FmiResult {
        Pendulum::set_time(self, t)
    }

    fn set_continuous_states(&mut self, _: &Context, x: &[f64]) -> FmiResult {
        Pendulum::set_continuous_states(self, x)
    }

    fn get_continuous_states(&mut self, _: &Context, x: &mut [f64]) -> FmiResult {
        self.continuous_states(x)
    }

    fn get_derivatives(&mut self, _: &Context, dx: &mut [f64]) -> FmiResult {
        self.derivatives(dx)
    }

    fn get_event_indicators(&mut self, _: &Context, g: &mut [f64]) -> FmiResult {
        self.event_indicators(g)
    }

    fn get_nominals_of_continuous_states(&mut self, _: &Context, x: &mut [f64]) -> FmiResult {
        self.nominals(x)
    }

    fn new_discrete_states(&mut self, ctx: &Context) -> FmiResult<EventInfo> {
        Pendulum::new_discrete_states(self, ctx)
    }

    fn completed_integrator_step(&mut self, ctx: &Context) -> FmiResult<(bool, bool)> {
        Pendulum::completed_integrator_step(self, ctx)
    }

    fn encode_state(&self, w: &mut Writer) -> FmiResult {
        fmu_state::encode(self, w);
        Ok(())
    }

    fn decode_state(r: &mut Reader, interface: Interface, _: ModelState) -> Result<Self, String> {
        fmu_state::decode(r, interface)
    }
}
