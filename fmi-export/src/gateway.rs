//! The instance gateway both FMI versions share: from the master's instance pointer to a
//! checked call of the model.
//!
//! [`run`] logs the call (`logCalls`), checks it against the version's state-machine table
//! ([`Table`]), runs the body so that no panic crosses `extern "C"` (a panic's payload is
//! logged and the instance goes to the version's state for it, [`Gated::PANIC_STATE`]),
//! logs a failure with the function's name and performs the table's transition. With the
//! feature `fault-injection`, every function can be made to panic here. Each front end brings
//! its handle's tag, its state for a panic, its table and its logger ([`Gated`]);
//! `impl_gated!` gives its instance the tagged handle and emits its `with_instance` and
//! `with_model`, which look the pointer up and call [`run`].

use crate::interface::Interface;
use crate::log_categories::Category;
use crate::status::{FmiResult, Status};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// A state-machine table of one FMI version: its calls, as the gateway uses them.
pub trait Table: Copy {
    type State: Copy + PartialEq + 'static;
    /// The C function name.
    fn name(self) -> &'static str;
    /// `Ok` when the call is allowed for `interface` in `state`, else the message.
    fn check(self, interface: Interface, state: Self::State) -> Result<(), String>;
    /// The state after the call returned `status` in `state`.
    fn transition(self, interface: Interface, state: Self::State, status: Status) -> Self::State;
}

/// The state type of `G`'s table.
pub type StateOf<G> = <<G as Gated>::Call as Table>::State;

/// An instance of one FMI version, as the gateway uses it.
pub trait Gated {
    type Call: Table;
    /// The state a panic leaves the instance in, and what the master can do then.
    const PANIC_STATE: StateOf<Self>;
    const PANIC_RECOVERY: &'static str;
    fn interface(&self) -> Interface;
    fn state_mut(&mut self) -> &mut StateOf<Self>;
    fn is_enabled(&self, category: Category) -> bool;
    fn log(&self, status: Status, category: Category, message: &str);
    /// Test-only (feature `fault-injection`): the instance name and the flag that a fault
    /// was injected already (faults are injected once per instance, so a reset recovers it).
    #[cfg(feature = "fault-injection")]
    fn fault_injection(&mut self) -> (&str, &mut bool);
}

/// Runs `body` on `instance` if `call` is allowed in its state; the status for the master.
/// `describe` formats the call's arguments for the `logCalls` category.
pub fn run<G: Gated>(
    instance: &mut G,
    call: G::Call,
    describe: impl FnOnce() -> String,
    body: impl FnOnce(&mut G) -> FmiResult,
) -> Status {
    if instance.is_enabled(Category::Calls) {
        instance.log(Status::Ok, Category::Calls, &format!("{}({})", call.name(), describe()));
    }
    let (interface, state) = (instance.interface(), *instance.state_mut());
    if let Err(message) = call.check(interface, state) {
        instance.log(Status::Error, Category::StatusError, &message);
        return Status::Error;
    }
    let result = guarded(|| {
        #[cfg(feature = "fault-injection")]
        inject_fault(instance, call);
        body(instance)
    });
    match result {
        Ok(result) => {
            let status = match result {
                Ok(()) => Status::Ok,
                Err(e) => {
                    let text = format!("{}: {}", call.name(), e.message);
                    instance.log(e.status, Category::of_status(e.status), &text);
                    e.status
                }
            };
            // fmi*SetFMUState sets the state of its snapshot: only the standard's own moves
            // (and the end after a fatal status) change that.
            if *instance.state_mut() == state || status == Status::Fatal {
                *instance.state_mut() = call.transition(interface, state, status);
            }
            status
        }
        Err(what) => {
            *instance.state_mut() = G::PANIC_STATE;
            let text = internal_error(call.name(), &what, G::PANIC_RECOVERY);
            instance.log(Status::Error, Category::StatusError, &text);
            Status::Error
        }
    }
}

#[cfg(feature = "fault-injection")]
fn inject_fault<G: Gated>(instance: &mut G, call: G::Call) {
    let (name, injected) = instance.fault_injection();
    if !*injected {
        *injected = true;
        crate::fault_injection::maybe_panic(name, call.name());
        *instance.fault_injection().1 = false;
    }
}

/// Runs `body`; `Err` with the panic's message if it panicked.
pub fn guarded<T>(body: impl FnOnce() -> FmiResult<T>) -> Result<FmiResult<T>, String> {
    catch_unwind(AssertUnwindSafe(body)).map_err(|p| crate::handle::panic_message(&*p))
}

/// The message of a panic inside `function`; `recovery` says what the master can do.
pub fn internal_error(function: &str, what: &str, recovery: &str) -> String {
    format!("{function}: internal error ({what}); {recovery}. Please report this as a bug.")
}

/// Implements [`Table`] for `Call` and [`Gated`] for `Instance<M>` of the front end where it
/// is invoked (which has `Call`, `Instance`, `Model`, `ModelState`, `Interface`, `Status`,
/// `Category` and `Context` in scope; the instance has the fields `logger`, `interface`,
/// `state`, `fault_injected` and a method `parts`): where a panic leaves the instance and what
/// the master can do then. It also gives the instance its handle (the pointer the master
/// holds, marked with `tag`, [`crate::handle`]) and emits the front end's `with_instance` and
/// `with_model`, the gateway from that pointer to a checked call.
macro_rules! impl_gated {
    (tag: $tag:expr, $panic_state:expr, $panic_recovery:expr) => {
        impl<M: Model> Instance<M> {
            /// The pointer handed to the master.
            pub fn into_raw(self) -> *mut std::ffi::c_void {
                crate::handle::into_raw($tag, self)
            }

            /// The instance behind the master's pointer, `None` for NULL or a pointer that is
            /// not a live instance of this FMU.
            ///
            /// # Safety
            /// `c` is NULL or points to readable memory of at least an instance handle that no
            /// one else accesses now (a pointer from the instantiation, not yet freed).
            pub unsafe fn from_raw<'a>(c: *mut std::ffi::c_void) -> Option<&'a mut Self> {
                // SAFETY: forwarded contract.
                unsafe { crate::handle::get(c, $tag) }
            }

            /// Frees an instance (NULL and foreign pointers are ignored).
            ///
            /// # Safety
            /// `c` is NULL or a live instance of this FMU, not used afterwards.
            pub unsafe fn free(c: *mut std::ffi::c_void) {
                // SAFETY: forwarded contract.
                unsafe { crate::handle::free::<Self>(c, $tag) };
            }
        }

        /// Runs `body` on the instance behind `c` ([`crate::gateway::run`]).
        ///
        /// # Safety
        /// `c` is NULL or a pointer returned by this FMU's instantiation and not yet freed,
        /// not used concurrently by another thread.
        pub unsafe fn with_instance<M: Model>(
            c: *mut std::ffi::c_void,
            call: Call,
            describe: impl FnOnce() -> String,
            body: impl FnOnce(&mut Instance<M>) -> crate::status::FmiResult,
        ) -> std::ffi::c_int {
            // SAFETY: by the contract of this function.
            match unsafe { Instance::<M>::from_raw(c) } {
                Some(instance) => crate::gateway::run(instance, call, describe, body).code(),
                None => Status::Error.code(),
            }
        }

        /// Like [`with_instance`] for a call of the model with its context.
        ///
        /// # Safety
        /// As for [`with_instance`].
        pub unsafe fn with_model<M: Model>(
            c: *mut std::ffi::c_void,
            call: Call,
            describe: impl FnOnce() -> String,
            body: impl FnOnce(&mut M, &Context) -> crate::status::FmiResult,
        ) -> std::ffi::c_int {
            let run = |i: &mut Instance<M>| {
                let (model, ctx) = i.parts();
                body(model, &ctx)
            };
            // SAFETY: forwarded contract.
            unsafe { with_instance(c, call, describe, run) }
        }

        impl crate::gateway::Table for Call {
            type State = ModelState;
            fn name(self) -> &'static str {
                Call::name(self)
            }
            fn check(self, interface: Interface, state: ModelState) -> Result<(), String> {
                Call::check(self, interface, state)
            }
            fn transition(
                self,
                interface: Interface,
                state: ModelState,
                status: Status,
            ) -> ModelState {
                Call::transition(self, interface, state, status)
            }
        }

        impl<M: Model> crate::gateway::Gated for Instance<M> {
            type Call = Call;
            const PANIC_STATE: ModelState = $panic_state;
            const PANIC_RECOVERY: &'static str = $panic_recovery;
            fn interface(&self) -> Interface {
                self.interface
            }
            fn state_mut(&mut self) -> &mut ModelState {
                &mut self.state
            }
            fn is_enabled(&self, category: Category) -> bool {
                self.logger.is_enabled(category)
            }
            fn log(&self, status: Status, category: Category, message: &str) {
                self.logger.log(status, category, message)
            }
            #[cfg(feature = "fault-injection")]
            fn fault_injection(&mut self) -> (&str, &mut bool) {
                (self.logger.instance_name(), &mut self.fault_injected)
            }
        }
    };
}
pub(crate) use impl_gated;

/// Declares a front end's `ModelState` from one list (`Variant = bit => "name in the
/// standard",`): the enum (each a bit, for the tables' state sets), `ModelState::ALL` in
/// declaration order (the index of a serialized state) and `ModelState::name`.
macro_rules! model_states {
    ($(#[$doc:meta])* $($state:ident = $bit:literal => $name:literal,)*) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub enum ModelState {
            $($state = 1 << $bit,)*
        }

        impl ModelState {
            pub const ALL: [ModelState; [$($name),*].len()] = [$(ModelState::$state),*];

            /// Name as in the standard, for messages.
            pub fn name(self) -> &'static str {
                match self {
                    $(ModelState::$state => $name,)*
                }
            }

            /// The names of the states of `interface` in the set `bits`.
            pub fn names_in(bits: u32, interface: Interface) -> Vec<&'static str> {
                let of = |s: &ModelState| s.is_of(interface) && bits & *s as u32 != 0;
                ModelState::ALL.into_iter().filter(of).map(ModelState::name).collect()
            }
        }
    };
}
pub(crate) use model_states;

/// `Err` when `function` belongs to the other interface (`own`) than the instance's.
pub fn check_interface(
    function: &str,
    own: Option<Interface>,
    interface: Interface,
) -> Result<(), String> {
    match own {
        Some(own) if own != interface => Err(format!(
            "{function} is a {} function; this instance was instantiated for {}",
            own.name(),
            interface.name()
        )),
        _ => Ok(()),
    }
}

/// The refusal of `function` in `state` (as the message names it), given the names of the
/// states where it is allowed.
pub fn not_allowed(function: &str, state: &str, allowed: &[&str]) -> String {
    if allowed.is_empty() {
        return format!("{function} is never allowed for this FMU");
    }
    format!("{function} is not allowed in {state}; it is allowed in: {}", allowed.join(", "))
}
