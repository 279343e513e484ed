//! The pendulum's part of a serialized FMU state (`fmi2SerializeFMUstate`,
//! `fmi3SerializeFMUState`): pointer-free, versioned, checked. `fmi_export` frames it (the
//! front end's magic, version, GUID or instantiation token, checksum) after the interface and
//! the state machine's state:
//!
//! ```text
//! payload: all variable values | tolerance, start, stop? | stale u8 | terminated u8 |
//!          input rates x, ψ, given at? | simulation? (see Simulation::encode)
//! ```
//!
//! All numbers little-endian. Loading checks that every value lies in its
//! declared range, so a state from another build, a truncated or a corrupted
//! one is refused with a message.

use super::{fixed_layout, InputRates, Interface, Pendulum, Run};
use crate::model_description::{vr, VARIABLES};
use crate::physics::parameters::Parameters;
use crate::simulation::Simulation;
use crate::values::Values;
use fmi_export::experiment::Experiment;
use fmi_export::model::Layout;
use fmi_export::state_codec::{Reader, Writer};
use fmi_export::table::check_ranges;

/// Version of the payload; 2: the interface (Model Exchange or Co-Simulation) and the
/// locked branches.
pub const VERSION: u64 = 2;

/// Writes the payload of `model`.
pub fn encode(model: &Pendulum, p: &mut Writer) {
    let run = &model.run;
    p.f64s(run.values.slots());
    run.experiment.encode(p);
    p.u8(run.stale as u8);
    p.u8(run.terminated as u8);
    let r = run.rates;
    p.f64(r.x);
    p.f64(r.psi);
    p.u8(r.given_at.is_some() as u8);
    p.f64(r.given_at.unwrap_or(0.0));
    p.u8(run.simulation.is_some() as u8);
    if let Some(sim) = &run.simulation {
        sim.encode(p);
    }
}

/// The model of an instance of `interface` and `layout` from its payload, checked.
pub fn decode(r: &mut Reader, interface: Interface, layout: Layout) -> Result<Pendulum, String> {
    let fixed_layout = fixed_layout(interface, layout);
    let values = Values::from_slots(r.f64s(VARIABLES.len(), "variable values")?)
        .expect("length checked by the reader");
    check_ranges(VARIABLES, values.slots(), |v, x| {
        Parameters::check_value(v.vr, x).map_err(|e| format!("{} {e}", v.name))
    })?;
    let experiment = Experiment::decode(r)?;
    let (stale, terminated) = (r.u8()? != 0, r.u8()? != 0);
    let (rx, rpsi, has_given, given) = (r.f64()?, r.f64()?, r.u8()?, r.f64()?);
    if !(rx.is_finite() && rpsi.is_finite() && given.is_finite()) {
        return Err("non-finite input derivatives".into());
    }
    let rates = InputRates { x: rx, psi: rpsi, given_at: (has_given != 0).then_some(given) };
    let simulation = match r.u8()? {
        0 => None,
        _ => {
            let params = Parameters::from_values(&values);
            params.check()?;
            Some(Simulation::decode(r, &params, experiment.tolerance)?)
        }
    };
    if let Some(n) = fixed_layout.filter(|&n| values.integer(vr::N_MASSES) != n as i64) {
        return Err(format!("n_masses of the state is not this instance's {n}"));
    }
    Ok(Pendulum {
        interface,
        layout,
        fixed_layout,
        run: Run { values, experiment, simulation, stale, terminated, rates },
    })
}
