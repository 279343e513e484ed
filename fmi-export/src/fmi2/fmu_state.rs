//! FMU states (`fmi2FMUstate`): snapshots of an instance handed to the master as opaque
//! pointers, and their serialization.
//!
//! A snapshot is a clone of the model with the interface and the state-machine state. Its
//! serialized form is the model's payload ([`Model::encode_state`]) after the interface
//! (u8) and the state (u8, index into [`ModelState::ALL`]), in the frame of
//! [`crate::state_codec`] (magic, version, GUID, checksum).

use super::model::{state_format, Model};
use super::state_machine::{Interface, ModelState};
use super::types::Fmi2FmuState;
use crate::state_codec::{frame, unframe, Reader, Writer};
use crate::status::{FmiError, FmiResult};

/// An FMU state: a copy of an instance without its logger.
#[derive(Clone, Debug, PartialEq)]
pub struct FmuState<M> {
    pub interface: Interface,
    pub state: ModelState,
    pub model: M,
}

/// What an `fmi2FMUstate` points to: a tag that identifies live states, and the state.
#[repr(C)]
struct StateBox<M> {
    tag: u64,
    state: FmuState<M>,
}

/// "FPSTATE1": marks a live [`StateBox`]; cleared when it is freed.
const STATE_TAG: u64 = 0x4650_5354_4154_4531;

/// The state behind an `fmi2FMUstate` the FMU handed out.
///
/// # Safety
/// `ptr` is NULL or a pointer returned by this FMU's `fmi2GetFMUstate` or
/// `fmi2DeSerializeFMUstate` and not freed.
pub unsafe fn get<'a, M: Model>(ptr: Fmi2FmuState) -> FmiResult<&'a mut FmuState<M>> {
    // SAFETY: NULL or a live StateBox by the contract of this function.
    let b = unsafe { ptr.cast::<StateBox<M>>().as_mut() }
        .ok_or_else(|| FmiError::error("FMUstate is NULL"))?;
    if b.tag != STATE_TAG {
        return Err(FmiError::error(
            "FMUstate is not a state of this FMU (freed, or from another FMU)",
        ));
    }
    Ok(&mut b.state)
}

/// Stores `state` at `*out`: into the state already there, or a new one.
///
/// # Safety
/// `out` is NULL or writable; `*out` is NULL or a live state of this FMU.
pub unsafe fn store<M: Model>(out: *mut Fmi2FmuState, state: FmuState<M>) -> FmiResult {
    if out.is_null() {
        return Err(FmiError::error("the FMUstate output pointer is NULL"));
    }
    // SAFETY: `out` is non-null and writable by the contract.
    let existing = unsafe { *out };
    if existing.is_null() {
        let b = Box::new(StateBox { tag: STATE_TAG, state });
        // SAFETY: as above.
        unsafe { *out = Box::into_raw(b).cast() };
    } else {
        // SAFETY: `*out` is a live state of this FMU by the contract.
        *unsafe { get::<M>(existing) }? = state;
    }
    Ok(())
}

/// Frees the state at `*state` and sets it to NULL (nothing to do for NULL).
///
/// # Safety
/// `state` is NULL or writable, `*state` NULL or a live state of this FMU.
pub unsafe fn free<M: Model>(state: *mut Fmi2FmuState) -> FmiResult {
    if state.is_null() {
        return Err(FmiError::error("the FMUstate pointer is NULL"));
    }
    // SAFETY: non-null and writable by the contract.
    let ptr = unsafe { *state };
    if ptr.is_null() {
        return Ok(()); // nothing to free, as the standard says
    }
    // SAFETY: a live state of this FMU by the contract.
    unsafe { get::<M>(ptr) }?;
    // SAFETY: checked above: a live StateBox from Box::into_raw in `store`, freed once.
    let mut b = unsafe { Box::from_raw(ptr.cast::<StateBox<M>>()) };
    b.tag = 0;
    drop(b);
    // SAFETY: as above.
    unsafe { *state = std::ptr::null_mut() };
    Ok(())
}

/// The bytes of `state`.
pub fn serialize<M: Model>(state: &FmuState<M>) -> FmiResult<Vec<u8>> {
    let mut p = Writer::default();
    p.u8(match state.interface {
        Interface::ModelExchange => 0,
        Interface::CoSimulation => 1,
    });
    let index = ModelState::ALL.iter().position(|s| *s == state.state).expect("a listed state");
    p.u8(index as u8);
    state.model.encode_state(&mut p)?;
    Ok(frame(&state_format::<M>(), &p.bytes))
}

/// The FMU state in `bytes`, or why they are not one of this FMU.
pub fn deserialize<M: Model>(bytes: &[u8]) -> Result<FmuState<M>, String> {
    let payload = unframe(&state_format::<M>(), bytes)?;
    let mut r = Reader::new(payload);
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
    let model = M::decode_state(&mut r, interface, state)?;
    if r.remaining() != 0 {
        return Err(format!("{} unexpected bytes in the payload", r.remaining()));
    }
    Ok(FmuState { interface, state, model })
}
