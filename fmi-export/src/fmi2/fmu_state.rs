//! FMU states (`fmi2FMUstate`): snapshots of an instance handed to the master as opaque
//! pointers, and their serialization.
//!
//! A snapshot is a clone of the model with the interface and the state-machine state. Its
//! serialized form is the model's payload ([`Model::encode_state`](crate::model::Model::encode_state)) after the interface
//! (u8) and the state (u8, index into [`ModelState::ALL`]), in the frame of
//! [`crate::state_codec`] (magic, version, GUID, checksum).

use super::state_machine::ModelState;
use crate::fmu_state::Snapshot;

/// An FMU state: a copy of an instance without its logger.
pub type FmuState<M> = Snapshot<ModelState, M>;

/// "FPSTATE1": marks a live FMU state ([`crate::handle`]).
pub(crate) const STATE_TAG: u64 = 0x4650_5354_4154_4531;
