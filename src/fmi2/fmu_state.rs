//! Serialized FMU states (`fmi2SerializeFMUstate`): pointer-free, versioned,
//! checked.
//!
//! ```text
//! "FPSTATE\0" | version u64 | GUID (u64 length + bytes) | payload (u64 length + bytes) | FNV-1a-64 of payload
//! payload: interface u8 | state machine state u8 | all variable values | tolerance, start, stop? |
//!          stale u8 | terminated u8 | input rates x, ψ, given at? |
//!          simulation? (see Simulation::encode)
//! ```
//!
//! All numbers little-endian. Loading checks magic, version, GUID, lengths,
//! checksum, and that every value lies in its declared range, so a state from
//! another build, a truncated or a corrupted one is refused with a message.

use super::instance::{Experiment, FmuState, InputRates, Run};
use super::state_machine::{Interface, ModelState};
use crate::codec::{fnv1a, Reader, Writer};
use crate::model_description::{Causality, GUID, VARIABLES};
use crate::physics::parameters::Parameters;
use crate::simulation::Simulation;
use crate::values::Values;

const MAGIC: &[u8; 8] = b"FPSTATE\0";
/// 2: the interface (Model Exchange or Co-Simulation) and the locked branches.
const VERSION: u64 = 2;

/// The bytes of `state`.
pub fn serialize(state: &FmuState) -> Vec<u8> {
    let mut p = Writer::default();
    p.u8(match state.interface {
        Interface::ModelExchange => 0,
        Interface::CoSimulation => 1,
    });
    let index = ModelState::ALL.iter().position(|s| *s == state.state).expect("a listed state");
    p.u8(index as u8);
    let run = &state.run;
    p.f64s(run.values.slots());
    let e = run.experiment;
    p.f64(e.tolerance);
    p.f64(e.start_time);
    p.u8(e.stop_time.is_some() as u8);
    p.f64(e.stop_time.unwrap_or(0.0));
    p.u8(run.stale as u8);
    p.u8(run.terminated as u8);
    let r = run.rates;
    p.f64(r.x);
    p.f64(r.psi);
    p.u8(r.given_at.is_some() as u8);
    p.f64(r.given_at.unwrap_or(0.0));
    p.u8(run.simulation.is_some() as u8);
    if let Some(sim) = &run.simulation {
        sim.encode(&mut p);
    }
    let mut w = Writer::default();
    w.bytes.extend_from_slice(MAGIC);
    w.u64(VERSION);
    w.bytes(GUID.as_bytes());
    w.bytes(&p.bytes);
    w.u64(fnv1a(&p.bytes));
    w.bytes
}

/// The FMU state in `bytes`, or why they are not one of this FMU.
pub fn deserialize(bytes: &[u8]) -> Result<FmuState, String> {
    let mut r = Reader::new(bytes);
    let magic = (0..8).map(|_| r.u8()).collect::<Result<Vec<u8>, _>>()?;
    if magic != MAGIC {
        return Err("not a serialized FibrePendulum state (wrong magic bytes)".into());
    }
    let version = r.u64()?;
    if version != VERSION {
        return Err(format!("format version {version}; this FMU reads version {VERSION}"));
    }
    let guid = r.bytes()?;
    if guid != GUID.as_bytes() {
        return Err(format!(
            "the state belongs to the FMU with GUID {:?}, not to this one ({GUID})",
            String::from_utf8_lossy(guid)
        ));
    }
    let payload = r.bytes()?;
    let checksum = r.u64()?;
    if r.remaining() != 0 {
        return Err(format!("{} unexpected bytes after the state", r.remaining()));
    }
    if fnv1a(payload) != checksum {
        return Err("checksum mismatch: the state is corrupted".into());
    }
    let state = decode_payload(&mut Reader::new(payload))?;
    Ok(state)
}

fn decode_payload(r: &mut Reader) -> Result<FmuState, String> {
    let interface = match r.u8()? {
        0 => Interface::ModelExchange,
        1 => Interface::CoSimulation,
        i => return Err(format!("unknown interface {i}")),
    };
    let index = r.u8()? as usize;
    let state =
        *ModelState::ALL.get(index).ok_or(format!("unknown state machine state {index}"))?;
    if !state.is_of(interface) {
        return Err(format!("state {} is not one of {}", state.name(), interface.name()));
    }
    let values = Values::from_slots(r.f64s(VARIABLES.len(), "variable values")?)
        .expect("length checked by the reader");
    check_values(&values)?;
    let (tolerance, start_time) = (r.f64()?, r.f64()?);
    let (has_stop, stop) = (r.u8()?, r.f64()?);
    // The rules of fmi2SetupExperiment: a stop time may be +inf, never NaN or before the start.
    let stop_ok = has_stop == 0 || !(stop.is_nan() || stop < start_time);
    if !(tolerance > 0.0 && tolerance < 1.0 && start_time.is_finite() && stop_ok) {
        return Err(format!(
            "invalid experiment: tolerance {tolerance}, start {start_time}, stop {stop}"
        ));
    }
    let experiment =
        Experiment { tolerance, start_time, stop_time: (has_stop != 0).then_some(stop) };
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
            Some(Simulation::decode(r, &params, tolerance)?)
        }
    };
    if r.remaining() != 0 {
        return Err(format!("{} unexpected bytes in the payload", r.remaining()));
    }
    Ok(FmuState {
        interface,
        state,
        run: Run { values, experiment, simulation, stale, terminated, rates },
    })
}

/// Parameters and inputs as `fmi2Set*` would accept them.
fn check_values(values: &Values) -> Result<(), String> {
    for (v, &x) in VARIABLES.iter().zip(values.slots()) {
        if !matches!(v.causality, Causality::Parameter | Causality::Input) {
            continue;
        }
        let (lo, hi) = (v.min.unwrap_or(f64::NEG_INFINITY), v.max.unwrap_or(f64::INFINITY));
        if !(x.is_finite() && x >= lo && x <= hi) {
            return Err(format!("{} = {x} is outside its range [{lo}, {hi}]", v.name));
        }
        Parameters::check_value(v.vr, x).map_err(|e| format!("{} {e}", v.name))?;
    }
    Ok(())
}
