//! Random sequences of FMI calls with random arguments, decoded from a byte
//! string, with the state machine table as the oracle. Shared by the
//! deterministic driver `tests/hostile/fmi2_sequences.rs` (bytes from a seeded PRNG)
//! and the cargo-fuzz target `fuzz/fuzz_targets/api_sequence.rs` (bytes from
//! libFuzzer); self-contained so that both can include it with `#[path]`.
//!
//! After every call it asserts: the status is an fmi2Status; a call the
//! table forbids returns fmi2Error with the table's message and changes no
//! state; every other non-OK status comes with a message of that status
//! (when a logger exists); the instance's state is the one the table's
//! transitions predict (a panic would show as the error state); values read
//! with fmi2OK are never NaN; a discarded step sets fmi2Terminated.
#![allow(dead_code)]

use fibre_pendulum::fmi2::c_api::Api;
use fibre_pendulum::fmi2::instance::Instance;
use fibre_pendulum::fmi2::state_machine::{Call, Interface, ModelState};
use fibre_pendulum::fmi2::types::*;
use fibre_pendulum::fmi2::Pendulum;
use fibre_pendulum::model_description::{self as md, Variable};
use std::ffi::{c_char, c_void, CStr, CString};
use std::ptr::{null, null_mut};
use std::sync::Mutex;

const OK: Fmi2Status = 0;
const DISCARD: Fmi2Status = 2;
const ERROR: Fmi2Status = 3;

/// What one sequence did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    pub calls: u64,
    pub instances: u64,
    pub ok: u64,
    pub discards: u64,
    pub errors: u64,
    /// Successful fmi2SetFMUstate and fmi2DeSerializeFMUstate calls: real states used.
    pub restored: u64,
    pub deserialized: u64,
}

impl std::ops::AddAssign for Stats {
    fn add_assign(&mut self, o: Self) {
        self.calls += o.calls;
        self.instances += o.instances;
        self.ok += o.ok;
        self.discards += o.discards;
        self.errors += o.errors;
        self.restored += o.restored;
        self.deserialized += o.deserialized;
    }
}

/// An FMU under test: its C functions (fmi-export's generic ones for its model), its
/// interface and the oracle's view of an instance's state.
pub struct Target {
    pub api: Api,
    pub guid: &'static str,
    pub variables: &'static [Variable],
    pub log_categories: &'static [&'static str],
    /// The state of a live instance (the C API has no call for it).
    pub state: unsafe fn(Fmi2Component) -> ModelState,
    pub model_exchange: bool,
    /// `canGetAndSetFMUstate`: the sequences must then restore real states.
    pub fmu_state: bool,
}

impl Target {
    /// FibrePendulum.
    pub fn pendulum() -> &'static Target {
        static TARGET: std::sync::OnceLock<Target> = std::sync::OnceLock::new();
        TARGET.get_or_init(|| Target {
            api: Api::of::<Pendulum>(),
            guid: md::GUID,
            variables: md::VARIABLES,
            log_categories: md::LOG_CATEGORIES,
            // SAFETY: `c` is a live pendulum instance by the field's contract.
            state: |c| unsafe { Instance::from_raw(c) }.expect("live").state,
            model_exchange: true,
            fmu_state: <Pendulum as fmi_export::Model>::CAPABILITIES.can_get_and_set_fmu_state,
        })
    }
}

/// The bytes, read as decisions; zeros once exhausted.
struct Input<'a> {
    data: &'a [u8],
    pos: usize,
    target: &'static Target,
}

impl Input<'_> {
    fn exhausted(&self) -> bool {
        self.pos >= self.data.len()
    }

    fn byte(&mut self) -> u8 {
        let b = self.data.get(self.pos).copied().unwrap_or(0);
        self.pos += 1;
        b
    }

    fn pick<T: Copy>(&mut self, items: &[T]) -> T {
        items[self.byte() as usize % items.len()]
    }

    fn bool(&mut self) -> bool {
        self.byte() & 1 == 1
    }

    /// A real: mostly an interesting value, sometimes raw bits.
    fn real(&mut self) -> f64 {
        const INTERESTING: [f64; 24] = [
            0.0,
            -0.0,
            1e-3,
            0.01,
            0.1,
            1.0,
            -1.0,
            0.5,
            0.75,
            1.2,
            5.0,
            2.0,
            1e-6,
            1e4,
            5e-324,
            -5e-324,
            f64::MIN_POSITIVE,
            1e300,
            -1e300,
            f64::MAX,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            1e10,
        ];
        if self.byte() < 224 {
            self.pick(&INTERESTING)
        } else {
            f64::from_le_bytes(std::array::from_fn(|_| self.byte()))
        }
    }
}

/// Messages of one instance's logger.
#[derive(Default)]
struct Recorder(Mutex<Vec<(Fmi2Status, String)>>);

/// The logger: fixed arguments as a variadic function's on the 64-bit ABIs
/// (see tests/common/mod.rs).
extern "C" fn record(
    env: *mut c_void,
    _instance: *const c_char,
    status: Fmi2Status,
    _category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: env is the Recorder given at instantiation; message a C string.
    let (log, message) = unsafe {
        (&*(env as *const Recorder), CStr::from_ptr(message).to_string_lossy().replace("%%", "%"))
    };
    log.0.lock().unwrap().push((status, message));
}

fn logger() -> CallbackLogger {
    // SAFETY: same fixed-argument ABI, as in tests/common/mod.rs.
    Some(unsafe {
        std::mem::transmute::<
            extern "C" fn(*mut c_void, *const c_char, Fmi2Status, *const c_char, *const c_char),
            unsafe extern "C" fn(
                *mut c_void,
                *const c_char,
                Fmi2Status,
                *const c_char,
                *const c_char,
                ...
            ),
        >(record)
    })
}

/// One live instance and what the oracle expects of it.
struct Slot {
    target: &'static Target,
    c: Fmi2Component,
    log: Box<Recorder>,
    logged: bool,
    interface: Interface,
    expected: ModelState,
    /// FMU states taken from (or deserialized for) this instance, with the
    /// model state each restores.
    states: Vec<(Fmi2FmuState, ModelState)>,
    /// What a successful fmi2SetFMUstate of the current call restores.
    restores: Option<ModelState>,
}

impl Slot {
    fn state(&self) -> ModelState {
        // SAFETY: `c` is a live instance created by the target's fmi2Instantiate.
        unsafe { (self.target.state)(self.c) }
    }

    fn last_message(&self) -> Option<(Fmi2Status, String)> {
        self.log.0.lock().unwrap().last().cloned()
    }

    fn message_count(&self) -> usize {
        self.log.0.lock().unwrap().len()
    }

    /// Frees the held FMU states, then the instance.
    fn free(self) {
        for (mut state, _) in self.states {
            // SAFETY: a live state of the live instance, freed once.
            assert_eq!(unsafe { (self.target.api.fmi2FreeFMUstate)(self.c, &mut state) }, OK);
        }
        // SAFETY: live instance, freed once.
        unsafe { (self.target.api.fmi2FreeInstance)(self.c) };
    }

    /// The FMU's time when it has one (stepComplete), else 0.
    fn time(&self) -> f64 {
        let mut t = 0.0;
        if self.expected == ModelState::StepComplete {
            // SAFETY: live instance, valid out pointer.
            let get_real_status = self.target.api.fmi2GetRealStatus;
            let status = unsafe { get_real_status(self.c, FMI2_LAST_SUCCESSFUL_TIME, &mut t) };
            assert_eq!(status, OK);
        }
        t
    }
}

/// A random sequence on FibrePendulum ([`run_on`]).
pub fn run(data: &[u8]) -> Stats {
    run_on(Target::pendulum(), data)
}

/// A random sequence on `target`: decodes and runs calls until the bytes run
/// out, then frees every instance.
pub fn run_on(target: &'static Target, data: &[u8]) -> Stats {
    let mut input = Input { data, pos: 0, target };
    let mut slots: Vec<Slot> = Vec::new();
    let mut stats = Stats::default();
    while !input.exhausted() {
        step(&mut input, &mut slots, &mut stats);
    }
    for slot in slots {
        slot.free();
    }
    stats
}

/// Decodes and checks one call.
fn step(input: &mut Input, slots: &mut Vec<Slot>, stats: &mut Stats) {
    stats.calls += 1;
    let op = input.byte() % 16;
    if op == 0 || slots.is_empty() {
        instantiate(input, slots, stats);
        return;
    }
    let index = input.byte() as usize % slots.len();
    if op == 1 {
        slots.swap_remove(index).free();
        return;
    }
    if op == 2 {
        // SAFETY: NULL is allowed for every instance function.
        let status = unsafe {
            (input.target.api.fmi2FreeInstance)(null_mut());
            (input.target.api.fmi2DoStep)(null_mut(), 0.0, 1e-3, 1)
        };
        assert_eq!(status, ERROR);
        return;
    }
    let slot = &mut slots[index];
    let before = slot.message_count();
    let (call, status, null_arrays) = call(input, slot, op);
    check(slot, call, status, before, stats);
    match (call, status) {
        (Call::SetFmuState, OK) => stats.restored += 1,
        (Call::DeSerializeFmuState, OK) => stats.deserialized += 1,
        _ => {}
    }
    if null_arrays && call.check(slot.interface, slot.expected).is_ok() {
        assert_eq!(status, ERROR, "{}: NULL array with n > 0 accepted", call.name());
    }
}

/// fmi2Instantiate with random arguments; checks NULL exactly when refused.
fn instantiate(input: &mut Input, slots: &mut Vec<Slot>, stats: &mut Stats) {
    let names: [Option<&[u8]>; 6] =
        [Some(b"fuzz"), Some(b""), None, Some(b"\xff\xfe"), Some(b"%s%n"), Some(b"i")];
    let guids: [Option<&[u8]>; 4] =
        [Some(input.target.guid.as_bytes()), None, Some(b"{}"), Some(input.target.guid.as_bytes())];
    let resources: [Option<&[u8]>; 4] =
        [None, Some(b"file:///tmp/x"), Some(b"file:/x%20y/"), Some(b"")];
    let (name, guid, res) = (input.pick(&names), input.pick(&guids), input.pick(&resources));
    let fmu_type = input.pick(&[1, 1, 1, 0, 2, -1]);
    let with_logger = input.byte() % 4 != 0;
    let null_callbacks = input.byte() % 16 == 0;
    let logging_on = input.pick(&[0, 1, 0, 5]);
    let log = Box::new(Recorder::default());
    let cb = CallbackFunctions {
        logger: if with_logger { logger() } else { None },
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: &*log as *const Recorder as *mut c_void,
    };
    let c_strings = [name, guid, res].map(|s| s.map(|b| CString::new(b).unwrap()));
    let p = |i: usize| c_strings[i].as_ref().map_or(null(), |s| s.as_ptr());
    let functions: *const CallbackFunctions = if null_callbacks { null() } else { &cb };
    // SAFETY: NULL or valid C strings; callbacks NULL or valid while the slot lives.
    let c = unsafe {
        (input.target.api.fmi2Instantiate)(p(0), fmu_type, p(1), p(2), functions, 0, logging_on)
    };
    let valid = name.is_some_and(|n| !n.is_empty())
        && guid == Some(input.target.guid.as_bytes())
        && (fmu_type == FMI2_CO_SIMULATION
            || (fmu_type == FMI2_MODEL_EXCHANGE && input.target.model_exchange))
        && !null_callbacks;
    assert_eq!(!c.is_null(), valid, "instantiated iff the arguments are valid");
    if c.is_null() {
        if with_logger && !null_callbacks {
            let messages = log.0.lock().unwrap();
            assert!(messages.last().is_some_and(|m| m.0 == ERROR), "refusal logged: {messages:?}");
        }
        return;
    }
    stats.instances += 1;
    let interface = if fmu_type == FMI2_MODEL_EXCHANGE {
        Interface::ModelExchange
    } else {
        Interface::CoSimulation
    };
    let expected = ModelState::Instantiated;
    slots.push(Slot {
        target: input.target,
        c,
        log,
        logged: with_logger,
        interface,
        expected,
        states: Vec::new(),
        restores: None,
    });
    if slots.len() > 4 {
        slots.remove(0).free();
    }
}

/// Value references: of every type, and unknown ones.
fn value_references(input: &mut Input, n: usize) -> Vec<u32> {
    (0..n)
        .map(|_| {
            if input.byte() < 240 {
                let variables = input.target.variables;
                variables[input.byte() as usize % variables.len()].vr
            } else {
                input.pick(&[999, u32::MAX, 1000, 121, 120])
            }
        })
        .collect()
}

/// Makes one random call on `slot`; also whether it passed a NULL array with
/// a positive length (which must be refused).
fn call(input: &mut Input, slot: &mut Slot, op: u8) -> (Call, Fmi2Status, bool) {
    let c = slot.c;
    let nvr = input.pick(&[0usize, 1, 1, 2, 3, 4]);
    let refs = value_references(input, nvr);
    let null_vr = input.byte() % 16 == 0;
    let null_values = input.byte() % 16 == 0;
    let vr_ptr = if null_vr { null() } else { refs.as_ptr() };
    let null_arrays = nvr > 0 && (null_vr || null_values) && matches!(op, 9..=11);
    // SAFETY: `c` is live; every non-NULL array holds `nvr` elements.
    let (call, status) = unsafe {
        match op {
            3 => {
                let categories = input.target.log_categories;
                let choices = [categories[0], categories[3], categories[4], "bogus", ""];
                let names: Vec<CString> = (0..input.pick(&[0usize, 1, 2, 3]))
                    .map(|_| CString::new(input.pick(&choices)).unwrap())
                    .collect();
                let ptrs: Vec<*const c_char> = names.iter().map(|s| s.as_ptr()).collect();
                let array = if null_vr { null() } else { ptrs.as_ptr() };
                let on = input.pick(&[0, 1, 2]);
                let status = (input.target.api.fmi2SetDebugLogging)(c, on, ptrs.len(), array);
                return (Call::SetDebugLogging, status, null_vr && !ptrs.is_empty());
            }
            4 => {
                let (tol_defined, tol) = (input.pick(&[0, 1, 1]), input.real());
                let start = if input.byte() < 200 { 0.0 } else { input.real() };
                let (stop_defined, stop) = (input.pick(&[0, 0, 1]), input.real().abs());
                (
                    Call::SetupExperiment,
                    (input.target.api.fmi2SetupExperiment)(
                        c,
                        tol_defined,
                        tol,
                        start,
                        stop_defined,
                        stop,
                    ),
                )
            }
            5 => (Call::EnterInitializationMode, (input.target.api.fmi2EnterInitializationMode)(c)),
            6 => (Call::ExitInitializationMode, (input.target.api.fmi2ExitInitializationMode)(c)),
            7 => (Call::Terminate, (input.target.api.fmi2Terminate)(c)),
            8 => (Call::Reset, (input.target.api.fmi2Reset)(c)),
            9 => get(input, c, &refs, vr_ptr, null_values),
            10 | 11 => set(input, c, &refs, vr_ptr, null_values),
            12 | 13 => {
                let t = if input.byte() < 230 { slot.time() } else { input.real() };
                let h =
                    input.pick(&[1e-3, 1e-3, 0.01, 0.05, 2e-4, 0.0, -1e-3, f64::NAN, 5e-324, 1e-9]);
                (Call::DoStep, (input.target.api.fmi2DoStep)(c, t, h, input.pick(&[0, 1])))
            }
            14 => status_call(input, c),
            _ if input.bool() => state_call(input, slot),
            _ => unsupported(input, c),
        }
    };
    (call, status, null_arrays)
}

/// One of the fmi2Get functions; checks that values read with fmi2OK are
/// not NaN.
///
/// # Safety
/// `c` is live; `vr` is NULL or holds `refs.len()` references.
unsafe fn get(
    input: &mut Input,
    c: Fmi2Component,
    refs: &[u32],
    vr: *const u32,
    no_values: bool,
) -> (Call, Fmi2Status) {
    let n = refs.len();
    let (mut r, mut i, mut b) = (vec![0.0f64; n], vec![0; n], vec![0; n]);
    let mut s = vec![null::<c_char>(); n];
    let or_null = |p: *mut u8| if no_values { null_mut() } else { p };
    // SAFETY: by the function's contract; value arrays hold `n` elements.
    unsafe {
        match input.byte() % 4 {
            0 => {
                let status =
                    (input.target.api.fmi2GetReal)(c, vr, n, or_null(r.as_mut_ptr().cast()).cast());
                if status == OK && !no_values {
                    assert!(r.iter().all(|x| !x.is_nan()), "NaN with fmi2OK: {refs:?} {r:?}");
                }
                (Call::GetReal, status)
            }
            1 => (
                Call::GetInteger,
                (input.target.api.fmi2GetInteger)(c, vr, n, or_null(i.as_mut_ptr().cast()).cast()),
            ),
            2 => (
                Call::GetBoolean,
                (input.target.api.fmi2GetBoolean)(c, vr, n, or_null(b.as_mut_ptr().cast()).cast()),
            ),
            _ => (
                Call::GetString,
                (input.target.api.fmi2GetString)(c, vr, n, or_null(s.as_mut_ptr().cast()).cast()),
            ),
        }
    }
}

/// One of the fmi2Set functions with random values.
///
/// # Safety
/// `c` is live; `vr` is NULL or holds `refs.len()` references.
unsafe fn set(
    input: &mut Input,
    c: Fmi2Component,
    refs: &[u32],
    vr: *const u32,
    no_values: bool,
) -> (Call, Fmi2Status) {
    let n = refs.len();
    let reals: Vec<f64> = (0..n).map(|_| input.real()).collect();
    let ints: Vec<i32> = (0..n).map(|_| input.pick(&[0, 1, 2, 10, 50, 51, -1, i32::MAX])).collect();
    let strings = vec![c"s".as_ptr(); n];
    let p = |v: *const u8| if no_values { null() } else { v };
    // SAFETY: by the function's contract; value arrays hold `n` elements.
    unsafe {
        match input.byte() % 4 {
            0 => (
                Call::SetReal,
                (input.target.api.fmi2SetReal)(c, vr, n, p(reals.as_ptr().cast()).cast()),
            ),
            1 => (
                Call::SetInteger,
                (input.target.api.fmi2SetInteger)(c, vr, n, p(ints.as_ptr().cast()).cast()),
            ),
            2 => (
                Call::SetBoolean,
                (input.target.api.fmi2SetBoolean)(c, vr, n, p(ints.as_ptr().cast()).cast()),
            ),
            _ => (
                Call::SetString,
                (input.target.api.fmi2SetString)(c, vr, n, p(strings.as_ptr().cast()).cast()),
            ),
        }
    }
}

/// One of the fmi2Get*Status functions with a random kind.
///
/// # Safety
/// `c` is live.
unsafe fn status_call(input: &mut Input, c: Fmi2Component) -> (Call, Fmi2Status) {
    let kind = input.pick(&[0, 1, 2, 3, 4, -1]);
    let no_out = input.byte() % 8 == 0;
    let (mut s, mut r, mut i, mut b, mut st) = (0, 0.0, 0, 0, null::<c_char>());
    // SAFETY: `c` is live; out pointers are NULL or point to locals.
    unsafe {
        match input.byte() % 5 {
            0 => (
                Call::GetStatus,
                (input.target.api.fmi2GetStatus)(c, kind, if no_out { null_mut() } else { &mut s }),
            ),
            1 => {
                let status = (input.target.api.fmi2GetRealStatus)(
                    c,
                    kind,
                    if no_out { null_mut() } else { &mut r },
                );
                if status == OK && !no_out {
                    assert!(r.is_finite(), "fmi2LastSuccessfulTime = {r}");
                }
                (Call::GetRealStatus, status)
            }
            2 => (
                Call::GetIntegerStatus,
                (input.target.api.fmi2GetIntegerStatus)(
                    c,
                    kind,
                    if no_out { null_mut() } else { &mut i },
                ),
            ),
            3 => (
                Call::GetBooleanStatus,
                (input.target.api.fmi2GetBooleanStatus)(
                    c,
                    kind,
                    if no_out { null_mut() } else { &mut b },
                ),
            ),
            _ => (
                Call::GetStringStatus,
                (input.target.api.fmi2GetStringStatus)(
                    c,
                    kind,
                    if no_out { null_mut() } else { &mut st },
                ),
            ),
        }
    }
}

/// The FMU-state functions on real states: fmi2GetFMUstate adds one to the
/// slot, fmi2SetFMUstate restores a held one (or NULL), fmi2FreeFMUstate
/// frees one (or NULL), fmi2SerializeFMUstate writes a held one into a buffer
/// of the right size or a short one, and fmi2DeSerializeFMUstate reads the
/// bytes of a held state either intact (a state whose bytes are the same) or
/// broken (truncated, one byte changed, all zeros, empty: refused with
/// fmi2Error).
fn state_call(input: &mut Input, slot: &mut Slot) -> (Call, Fmi2Status) {
    const MAX_HELD: usize = 4;
    let c = slot.c;
    let held = match slot.states.len() {
        0 => None,
        n if input.byte() % 8 != 0 => Some(input.byte() as usize % n),
        _ => None,
    };
    let state = held.map_or(null_mut(), |i| slot.states[i].0);
    slot.restores = held.map(|i| slot.states[i].1);
    // SAFETY: `c` is live; `state` is NULL or a live state of `c`; every
    // buffer is a local of the length passed.
    unsafe {
        match input.byte() % 6 {
            0 => {
                let mut new: Fmi2FmuState = null_mut();
                let status = (slot.target.api.fmi2GetFMUstate)(c, &mut new);
                if status == OK {
                    assert!(!new.is_null(), "fmi2GetFMUstate: OK without a state");
                    let expected = slot.expected;
                    hold(slot, new, expected, MAX_HELD);
                }
                (Call::GetFmuState, status)
            }
            1 => (Call::SetFmuState, (slot.target.api.fmi2SetFMUstate)(c, state)),
            2 => {
                let mut s = state;
                let status = (slot.target.api.fmi2FreeFMUstate)(c, &mut s);
                if let (OK, Some(i)) = (status, held) {
                    assert!(s.is_null(), "fmi2FreeFMUstate: the pointer is set to NULL");
                    slot.states.swap_remove(i);
                }
                (Call::FreeFmuState, status)
            }
            3 => {
                let mut size = 0usize;
                let status = (slot.target.api.fmi2SerializedFMUstateSize)(c, state, &mut size);
                if status == OK {
                    assert!(size > 16, "a serialized state has a header: {size} bytes");
                }
                (Call::SerializedFmuStateSize, status)
            }
            4 => {
                let want = serialized(slot.target, c, state).map_or(8, |b| b.len());
                let len = input.pick(&[want, want, want - 1, 0]);
                let mut buffer = vec![0 as Fmi2Byte; len];
                let status =
                    (slot.target.api.fmi2SerializeFMUstate)(c, state, buffer.as_mut_ptr(), len);
                if !state.is_null() {
                    assert_eq!(
                        status == OK,
                        len == want,
                        "serialized exactly into {len} of {want} bytes"
                    );
                }
                (Call::SerializeFmuState, status)
            }
            _ => {
                let source = held.and_then(|i| {
                    serialized(slot.target, c, slot.states[i].0).map(|b| (b, slot.states[i].1))
                });
                let (mut bytes, restores) = source.unwrap_or((Vec::new(), slot.expected));
                let intact = !bytes.is_empty() && input.byte() % 2 == 0;
                if !intact {
                    match input.byte() % 4 {
                        0 => bytes.truncate(input.byte() as usize % bytes.len().max(1)),
                        1 if !bytes.is_empty() => {
                            let at =
                                (input.byte() as usize * 131 + input.byte() as usize) % bytes.len();
                            bytes[at] ^= 1 << (input.byte() % 8);
                        }
                        2 => bytes.iter_mut().for_each(|b| *b = 0),
                        _ => bytes.clear(),
                    }
                }
                let mut new: Fmi2FmuState = null_mut();
                let status = (slot.target.api.fmi2DeSerializeFMUstate)(
                    c,
                    bytes.as_ptr().cast(),
                    bytes.len(),
                    &mut new,
                );
                if intact {
                    assert_eq!(status, OK, "fmi2DeSerializeFMUstate refused a state's own bytes");
                    assert_eq!(
                        serialized(slot.target, c, new),
                        Some(bytes),
                        "the state read back has other bytes"
                    );
                    hold(slot, new, restores, MAX_HELD);
                } else {
                    assert_eq!(status, ERROR, "broken bytes ({} of them) accepted", bytes.len());
                    assert!(new.is_null(), "a refused state is not handed out");
                }
                (Call::DeSerializeFmuState, status)
            }
        }
    }
}

/// Keeps `state` (restoring `restores`), freeing the oldest beyond `max`.
fn hold(slot: &mut Slot, state: Fmi2FmuState, restores: ModelState, max: usize) {
    slot.states.push((state, restores));
    if slot.states.len() > max {
        let (mut old, _) = slot.states.remove(0);
        // SAFETY: a live state of the live instance, freed once.
        assert_eq!(unsafe { (slot.target.api.fmi2FreeFMUstate)(slot.c, &mut old) }, OK);
    }
}

/// The bytes of a live state of `c` (None for NULL).
fn serialized(target: &Target, c: Fmi2Component, state: Fmi2FmuState) -> Option<Vec<u8>> {
    if state.is_null() {
        return None;
    }
    let mut size = 0usize;
    // SAFETY: `c` is live, `state` a live state of it; the buffer has `size` bytes.
    unsafe {
        assert_eq!((target.api.fmi2SerializedFMUstateSize)(c, state, &mut size), OK);
        let mut bytes = vec![0 as Fmi2Byte; size];
        assert_eq!((target.api.fmi2SerializeFMUstate)(c, state, bytes.as_mut_ptr(), size), OK);
        Some(bytes.into_iter().map(|b| b as u8).collect())
    }
}

/// The functions of capabilities the FMU does not provide (and
/// fmi2CancelStep), with random pointers.
///
/// # Safety
/// `c` is live.
unsafe fn unsupported(input: &mut Input, c: Fmi2Component) -> (Call, Fmi2Status) {
    let mut out = 0.0;
    let (vr, order, value) = (0u32, 1, 0.0);
    // SAFETY: `c` is live; every pointer points to a local of the right size.
    unsafe {
        match input.byte() % 4 {
            0 => (
                Call::GetDirectionalDerivative,
                (input.target.api.fmi2GetDirectionalDerivative)(
                    c, &vr, 1, &vr, 1, &value, &mut out,
                ),
            ),
            1 => (
                Call::SetRealInputDerivatives,
                (input.target.api.fmi2SetRealInputDerivatives)(c, &vr, 1, &order, &value),
            ),
            2 => (
                Call::GetRealOutputDerivatives,
                (input.target.api.fmi2GetRealOutputDerivatives)(c, &vr, 1, &order, &mut out),
            ),
            _ => (Call::CancelStep, (input.target.api.fmi2CancelStep)(c)),
        }
    }
}

/// The oracle: checks the outcome of `call` and moves the expected state.
fn check(slot: &mut Slot, call: Call, status: Fmi2Status, before: usize, stats: &mut Stats) {
    assert!((0..=4).contains(&status), "{} returned {status}", call.name());
    match status {
        OK => stats.ok += 1,
        DISCARD => stats.discards += 1,
        _ => stats.errors += 1,
    }
    let last = slot.last_message();
    let new_message = slot.message_count() > before;
    if let Err(message) = call.check(slot.interface, slot.expected) {
        assert_eq!(status, ERROR, "{} in {}", call.name(), slot.expected.name());
        if slot.logged {
            assert_eq!(last.map(|m| m.1), Some(message));
        }
        assert_eq!(slot.state(), slot.expected, "a refused call changes no state");
        return;
    }
    if status != OK && slot.logged {
        let last = last.as_ref().filter(|_| new_message);
        assert!(
            last.is_some_and(|m| m.0 == status),
            "{}: {status} without its message",
            call.name()
        );
    }
    if let Some((_, m)) = &last {
        assert!(!(new_message && m.contains("internal error")), "a panic inside the FMU: {m}");
    }
    slot.expected = match (call, status) {
        (Call::EnterInitializationMode, OK) => ModelState::InitializationMode,
        (Call::ExitInitializationMode, OK) if slot.interface == Interface::ModelExchange => {
            ModelState::EventMode
        }
        (Call::ExitInitializationMode, OK) | (Call::DoStep, OK) => ModelState::StepComplete,
        (Call::DoStep, DISCARD) => ModelState::StepFailed,
        (Call::Terminate, OK) => ModelState::Terminated,
        (Call::Reset, OK) => ModelState::Instantiated,
        (Call::SetFmuState, OK) => slot.restores.expect("fmi2SetFMUstate of a held state"),
        _ => slot.expected,
    };
    assert_eq!(slot.state(), slot.expected, "after {} -> {status}", call.name());
    if (call, status) == (Call::DoStep, DISCARD) {
        let mut terminated = FMI2_FALSE;
        // SAFETY: live instance, valid out pointer.
        let get_boolean_status = slot.target.api.fmi2GetBooleanStatus;
        assert_eq!(unsafe { get_boolean_status(slot.c, FMI2_TERMINATED, &mut terminated) }, OK);
        assert_eq!(terminated, FMI2_TRUE, "a discard sets fmi2Terminated");
    }
}
