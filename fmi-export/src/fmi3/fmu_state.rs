//! FMU states (`fmi3FMUState`, FMI 3.0 §2.2.9): snapshots of an instance handed to the master
//! as opaque pointers ([`crate::handle`]), and their serialization.
//!
//! A snapshot is a clone of the model with the interface and the state-machine state. Its
//! serialized form is the interface (u8), the state (u8, index into [`ModelState::ALL`]) and
//! the model's payload ([`Model::encode_state`](crate::model::Model::encode_state)) in the frame of [`crate::state_codec`]
//! (magic, version, instantiation token, checksum).

use super::state_machine::{Interface, ModelState};
use crate::fmu_state::Snapshot;

/// An FMU state: a copy of an instance without its logger.
pub type FmuState<M> = Snapshot<ModelState, M>;

/// "FMI3STAT": marks a live FMU state ([`crate::handle`]).
pub(crate) const STATE_TAG: u64 = 0x464d_4933_5354_4154;

/// A snapshot can be restored into an instance of its own interface, except one in Fatal
/// (there is no such snapshot: fmi3GetFMUState is refused after fmi3Fatal).
pub(crate) fn restorable(state: ModelState, interface: Interface) -> bool {
    state.is_of(interface) && state != ModelState::Fatal
}
