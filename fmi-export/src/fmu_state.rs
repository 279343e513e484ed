//! FMU states of both FMI versions (`fmi2FMUstate`, `fmi3FMUState`): snapshots of an instance
//! handed to the master as opaque pointers ([`crate::handle`]), and the bodies of the six
//! FMU-state functions, which are the same in FMI 2.0 and 3.0 but for the spelling. Each front
//! end implements [`Snapshots`] for its instance and calls these inside its gateway.

use crate::c_args::{array, array_mut};
use crate::gateway::{Gated, StateOf};
use crate::handle;
use crate::interface::Interface;
use crate::log_categories::Category;
use crate::state_codec::{read_snapshot, write_snapshot, Format, Reader, Writer};
use crate::status::{require, FmiError, FmiResult, Status};
use std::ffi::c_void;

/// An FMU state: a copy of an instance without its logger.
#[derive(Clone, Debug, PartialEq)]
pub struct Snapshot<S, M> {
    pub interface: Interface,
    pub state: S,
    pub model: M,
}

/// The snapshot type of the instance type `I`.
pub type SnapshotOf<I> = Snapshot<StateOf<I>, <I as Snapshots>::Model>;

/// What an instance of one FMI version tells the FMU-state functions.
pub trait Snapshots: Gated + Sized {
    type Model: Clone;
    /// Marks a live snapshot of this version.
    const TAG: u64;
    /// How the version spells the word: "FMUstate", "FMUState".
    const WORD: &'static str;
    /// The name of the size function, for the message of a too small buffer.
    const SIZE_FUNCTION: &'static str;
    /// `canGetAndSetFMU{s,S}tate`: whether the model has it, and the attribute's name.
    fn can_get_and_set() -> (bool, &'static str);
    /// `canSerializeFMU{s,S}tate`, likewise.
    fn can_serialize() -> (bool, &'static str);
    fn model_mut(&mut self) -> &mut Self::Model;
    fn state_name(state: StateOf<Self>) -> &'static str;
    /// The states in the order of their serialized index.
    const STATES: &'static [StateOf<Self>];
    /// Whether a snapshot in `state` can be restored into an instance of `interface`.
    fn restorable(state: StateOf<Self>, interface: Interface) -> bool;
    /// The frame of the model's serialized states.
    fn format() -> Format;
    /// The model's payload of a serialized state.
    fn encode_model(model: &Self::Model, w: &mut Writer) -> FmiResult;
    /// The model from its payload, checked.
    fn decode_model(
        r: &mut Reader,
        interface: Interface,
        state: StateOf<Self>,
    ) -> Result<Self::Model, String>;
}

/// The bytes of a snapshot: interface (u8), state (u8, index into [`Snapshots::STATES`]) and
/// the model's payload, in the frame of [`crate::state_codec`] (magic, version, token,
/// checksum).
pub fn encode<I: Snapshots>(s: &SnapshotOf<I>) -> FmiResult<Vec<u8>> {
    let index = I::STATES.iter().position(|x| *x == s.state).expect("a listed state");
    write_snapshot(&I::format(), s.interface, index, |w| I::encode_model(&s.model, w))
}

/// The snapshot in `bytes`, or why they are not one of this FMU.
pub fn decode<I: Snapshots>(bytes: &[u8]) -> Result<SnapshotOf<I>, String> {
    read_snapshot(&I::format(), bytes, |interface, index, r| {
        let state = *I::STATES.get(index).ok_or(format!("unknown state machine state {index}"))?;
        if !I::restorable(state, interface) {
            let name = I::state_name(state);
            return Err(format!("state {name} is not one of {}", interface.name()));
        }
        let model = I::decode_model(r, interface, state)?;
        Ok(Snapshot { interface, state, model })
    })
}

fn get_and_set<I: Snapshots>() -> FmiResult {
    let (supported, attribute) = I::can_get_and_set();
    require(supported, attribute)
}

/// The snapshot behind `ptr`, or the error for the master.
///
/// # Safety
/// `ptr` is NULL or a live FMU state of this FMU.
unsafe fn live<'a, I: Snapshots>(ptr: *mut c_void) -> FmiResult<&'a mut SnapshotOf<I>> {
    // SAFETY: forwarded contract.
    unsafe { handle::checked(ptr, I::TAG, I::WORD) }
}

/// `fmi*GetFMUState`: a snapshot of `i` at `*out` (into the one there, or a new one).
///
/// # Safety
/// `out` is NULL or writable; `*out` NULL or a live FMU state of this FMU.
pub unsafe fn get<I: Snapshots>(i: &mut I, out: *mut *mut c_void) -> FmiResult {
    get_and_set::<I>()?;
    let state = *i.state_mut();
    let snapshot = Snapshot { interface: i.interface(), state, model: i.model_mut().clone() };
    // SAFETY: forwarded contract.
    unsafe { handle::store(out, I::TAG, snapshot, I::WORD) }
}

/// `fmi*SetFMUState`: `i` becomes the snapshot `ptr` (model and state-machine state).
///
/// # Safety
/// `ptr` is NULL or a live FMU state of this FMU.
pub unsafe fn set<I: Snapshots>(i: &mut I, ptr: *mut c_void) -> FmiResult {
    get_and_set::<I>()?;
    // SAFETY: forwarded contract.
    let s = unsafe { live::<I>(ptr) }?;
    if s.interface != i.interface() {
        return Err(FmiError::error(format!(
            "the FMU state was taken from a {} instance; this instance is {}",
            s.interface.name(),
            i.interface().name()
        )));
    }
    *i.state_mut() = s.state;
    i.model_mut().clone_from(&s.model);
    let message = format!("FMU state restored (state {})", I::state_name(s.state));
    i.log(Status::Ok, Category::Events, &message);
    Ok(())
}

/// `fmi*FreeFMUState`: frees `*ptr` and sets it to NULL (nothing to do for NULL).
///
/// # Safety
/// `ptr` is NULL or writable, `*ptr` NULL or a live FMU state of this FMU.
pub unsafe fn free<I: Snapshots>(ptr: *mut *mut c_void) -> FmiResult {
    get_and_set::<I>()?;
    // SAFETY: forwarded contract.
    unsafe { handle::release::<SnapshotOf<I>>(ptr, I::TAG, I::WORD) }
}

/// The serialized bytes of the live FMU state `ptr`.
///
/// # Safety
/// `ptr` is NULL or a live FMU state of this FMU.
unsafe fn serialized<I: Snapshots>(ptr: *mut c_void) -> FmiResult<Vec<u8>> {
    let (supported, attribute) = I::can_serialize();
    require(supported, attribute)?;
    // SAFETY: forwarded contract.
    encode::<I>(unsafe { live::<I>(ptr) }?)
}

/// `fmi*SerializedFMUStateSize`: the size of `ptr`'s bytes at `*size`.
///
/// # Safety
/// `ptr` is NULL or a live FMU state of this FMU; `size` NULL or writable.
pub unsafe fn size<I: Snapshots>(ptr: *mut c_void, size: *mut usize) -> FmiResult {
    // SAFETY: forwarded contract.
    let len = unsafe { serialized::<I>(ptr) }?.len();
    if size.is_null() {
        return Err(FmiError::error("size is NULL"));
    }
    // SAFETY: non-null, writable by the contract.
    unsafe { size.write(len) };
    Ok(())
}

/// `fmi*SerializeFMUState`: `ptr`'s bytes into `bytes` (room for `size`).
///
/// # Safety
/// `ptr` is NULL or a live FMU state of this FMU; `bytes` NULL or writable for `size` bytes.
pub unsafe fn serialize<I: Snapshots>(ptr: *mut c_void, bytes: *mut u8, size: usize) -> FmiResult {
    // SAFETY: forwarded contract.
    let data = unsafe { serialized::<I>(ptr) }?;
    if size < data.len() {
        return Err(FmiError::error(format!(
            "size = {size} bytes, the state needs {} ({})",
            data.len(),
            I::SIZE_FUNCTION
        )));
    }
    // SAFETY: NULL or writable for `size` >= `data.len()` bytes.
    let out = unsafe { array_mut(bytes, data.len(), "serializedState", "size") }?;
    out.copy_from_slice(&data);
    Ok(())
}

/// `fmi*DeserializeFMUState`: the FMU state of `bytes` at `*out`.
///
/// # Safety
/// `bytes` NULL or `size` readable bytes; `out` NULL or writable, `*out` NULL or a live FMU
/// state of this FMU.
pub unsafe fn deserialize<I: Snapshots>(
    bytes: *const u8,
    size: usize,
    out: *mut *mut c_void,
) -> FmiResult {
    let (supported, attribute) = I::can_serialize();
    require(supported, attribute)?;
    // SAFETY: NULL or `size` readable bytes.
    let data = unsafe { array(bytes, size, "serializedState", "size") }?;
    let restored = decode::<I>(data)
        .map_err(|e| FmiError::error(format!("the serialized state is refused: {e}")))?;
    // SAFETY: forwarded contract.
    unsafe { handle::store(out, I::TAG, restored, I::WORD) }
}

/// Implements [`Snapshots`] for `Instance<M>` of the front end where it is invoked (which has
/// `Instance`, `Model`, `ModelState`, `Interface` and `state_format` in scope) and declares its
/// six generic FMU-state C functions on this module's bodies. Arguments: the state tag, the
/// version prefix ("fmi2") and its spelling of the word ("FMUstate"); the `restorable` rule
/// ([`Snapshots::restorable`]); the C types of instance, status, FMU state and byte; the six
/// function names and the `Call` of the last (`DeSerializeFmuState` in 2.0).
macro_rules! fmu_state_api {
    (
        $tag:expr, $prefix:literal, $word:literal, $restorable:expr;
        $inst:ty, $status:ty, $state:ty, $byte:ty;
        $get:ident, $set:ident, $free:ident, $size:ident, $serialize:ident,
        $deserialize:ident => $deserialize_call:ident
    ) => {
        impl<M: Model> crate::fmu_state::Snapshots for Instance<M> {
            type Model = M;
            const TAG: u64 = $tag;
            const WORD: &'static str = $word;
            const SIZE_FUNCTION: &'static str = concat!($prefix, "Serialized", $word, "Size");
            const STATES: &'static [ModelState] = &ModelState::ALL;
            fn can_get_and_set() -> (bool, &'static str) {
                (M::CAPABILITIES.can_get_and_set_fmu_state, concat!("canGetAndSet", $word))
            }
            fn can_serialize() -> (bool, &'static str) {
                (M::CAPABILITIES.can_serialize_fmu_state, concat!("canSerialize", $word))
            }
            fn model_mut(&mut self) -> &mut M {
                &mut self.model
            }
            fn state_name(state: ModelState) -> &'static str {
                state.name()
            }
            fn restorable(state: ModelState, interface: Interface) -> bool {
                $restorable(state, interface)
            }
            fn format() -> crate::state_codec::Format {
                state_format::<M>(LAYOUT)
            }
            fn encode_model(
                model: &M,
                w: &mut crate::state_codec::Writer,
            ) -> crate::status::FmiResult {
                model.encode_state(w)
            }
            fn decode_model(
                r: &mut crate::state_codec::Reader,
                interface: Interface,
                _: ModelState,
            ) -> Result<M, String> {
                M::decode_state(r, interface, LAYOUT)
            }
        }

        /// # Safety
        /// `instance` is NULL or a live instance; `state` NULL or writable, `*state` NULL or a
        /// state of this FMU.
        pub unsafe extern "C" fn $get<M: Model>(instance: $inst, state: *mut $state) -> $status {
            // SAFETY: pointer contract of this function.
            let body = |i: &mut Instance<M>| unsafe { crate::fmu_state::get(i, state) };
            // SAFETY: `instance` is a live instance by the FMI contract.
            unsafe { with_instance(instance, Call::GetFmuState, String::new, body) }
        }

        /// # Safety
        /// `instance` is NULL or a live instance; `state` NULL or a state of this FMU.
        pub unsafe extern "C" fn $set<M: Model>(instance: $inst, state: $state) -> $status {
            // SAFETY: pointer contract of this function.
            let body = |i: &mut Instance<M>| unsafe { crate::fmu_state::set(i, state) };
            // SAFETY: `instance` is a live instance by the FMI contract.
            unsafe { with_instance(instance, Call::SetFmuState, String::new, body) }
        }

        /// # Safety
        /// `instance` is NULL or a live instance; `state` NULL or writable, `*state` NULL or a
        /// state of this FMU.
        pub unsafe extern "C" fn $free<M: Model>(instance: $inst, state: *mut $state) -> $status {
            // SAFETY: pointer contract of this function.
            let body =
                |_: &mut Instance<M>| unsafe { crate::fmu_state::free::<Instance<M>>(state) };
            // SAFETY: `instance` is a live instance by the FMI contract.
            unsafe { with_instance(instance, Call::FreeFmuState, String::new, body) }
        }

        /// # Safety
        /// `instance` is NULL or a live instance; `state` a state of this FMU; `size` NULL or
        /// writable.
        pub unsafe extern "C" fn $size<M: Model>(
            instance: $inst,
            state: $state,
            size: *mut usize,
        ) -> $status {
            // SAFETY: pointer contract of this function.
            let body =
                |_: &mut Instance<M>| unsafe { crate::fmu_state::size::<Instance<M>>(state, size) };
            // SAFETY: `instance` is a live instance by the FMI contract.
            unsafe { with_instance(instance, Call::SerializedFmuStateSize, String::new, body) }
        }

        /// # Safety
        /// `instance` is NULL or a live instance; `state` a state of this FMU; `bytes` NULL or
        /// writable for `size` bytes.
        pub unsafe extern "C" fn $serialize<M: Model>(
            instance: $inst,
            state: $state,
            bytes: *mut $byte,
            size: usize,
        ) -> $status {
            let body = |_: &mut Instance<M>| {
                // SAFETY: pointer contract of this function (a byte is 8 bits in both versions).
                unsafe { crate::fmu_state::serialize::<Instance<M>>(state, bytes.cast(), size) }
            };
            // SAFETY: `instance` is a live instance by the FMI contract.
            unsafe { with_instance(instance, Call::SerializeFmuState, String::new, body) }
        }

        /// # Safety
        /// `instance` is NULL or a live instance; `bytes` NULL or `size` readable bytes;
        /// `state` NULL or writable, `*state` NULL or a state of this FMU.
        pub unsafe extern "C" fn $deserialize<M: Model>(
            instance: $inst,
            bytes: *const $byte,
            size: usize,
            state: *mut $state,
        ) -> $status {
            let body = |_: &mut Instance<M>| {
                // SAFETY: pointer contract of this function (a byte is 8 bits in both versions).
                unsafe { crate::fmu_state::deserialize::<Instance<M>>(bytes.cast(), size, state) }
            };
            // SAFETY: `instance` is a live instance by the FMI contract.
            unsafe { with_instance(instance, Call::$deserialize_call, String::new, body) }
        }
    };
}
pub(crate) use fmu_state_api;
