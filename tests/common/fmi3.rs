//! A minimal FMI 3.0 master for the integration tests of the pendulum's FMI 3.0 front end:
//! it calls the generic C functions (`fmi_export::fmi3::c_api`, the code the `fmi3*` exports
//! run) with raw pointers and a C logger, and records every message.

use fibre_pendulum::fmi3::c_api::Api;
use fibre_pendulum::fmi3::state_machine::ModelState;
use fibre_pendulum::fmi3::types::{Fmi3Instance, Fmi3InstanceEnvironment, Fmi3Status, Fmi3String};
use fibre_pendulum::fmi3::variables::ARRAYS;
use fibre_pendulum::fmi3::Pendulum;
use fibre_pendulum::model_description::vr;
use std::ffi::{CStr, CString};
use std::ptr::null;
use std::sync::Mutex;

pub const OK: Fmi3Status = 0;
pub const WARNING: Fmi3Status = 1;
pub const DISCARD: Fmi3Status = 2;
pub const ERROR: Fmi3Status = 3;

/// The pendulum's FMI 3.0 functions.
pub static API: Api = Api::of::<Pendulum>();

/// Messages received by the logger of one instance: (status, category, message).
#[derive(Default, Debug)]
pub struct Log(pub Mutex<Vec<(Fmi3Status, String, String)>>);

unsafe extern "C" fn record(
    env: Fmi3InstanceEnvironment,
    status: Fmi3Status,
    category: Fmi3String,
    message: Fmi3String,
) {
    // SAFETY: env is the `Log` given at instantiation; the strings are valid C strings.
    let (log, category, message) = unsafe {
        (
            &*(env as *const Log),
            CStr::from_ptr(category).to_string_lossy().into_owned(),
            CStr::from_ptr(message).to_string_lossy().into_owned(),
        )
    };
    log.0.lock().unwrap().push((status, category, message));
}

/// Value reference of the array `name` (`fibre1.x`, ...).
pub fn array_vr(name: &str) -> u32 {
    ARRAYS.iter().find(|a| a.name == name).unwrap_or_else(|| panic!("no array {name}")).vr
}

/// One FMI 3.0 instance with its log.
pub struct Instance {
    pub c: Fmi3Instance,
    pub log: Box<Log>,
}

impl Instance {
    /// A Co-Simulation instance (no event mode, no early return).
    pub fn co_simulation() -> Self {
        Self::new(false, None)
    }

    /// A Co-Simulation instance given `resource_path` as its resourcePath.
    pub fn co_simulation_with_resources(resource_path: &str) -> Self {
        Self::new(false, Some(resource_path))
    }

    /// A Model Exchange instance.
    pub fn model_exchange() -> Self {
        Self::new(true, None)
    }

    /// A Model Exchange (`model_exchange`) or Co-Simulation instance named `name` (e.g. a
    /// `fault-injection:panic:<function>` name).
    pub fn named(model_exchange: bool, name: &str) -> Self {
        Self::with(model_exchange, None, name)
    }

    fn new(model_exchange: bool, resource_path: Option<&str>) -> Self {
        Self::with(model_exchange, resource_path, "test")
    }

    fn with(model_exchange: bool, resource_path: Option<&str>, name: &str) -> Self {
        let log = Box::new(Log::default());
        let name = CString::new(name).unwrap();
        let token = CString::new(fibre_pendulum::fmi3::variables::INSTANTIATION_TOKEN).unwrap();
        let env = &*log as *const Log as Fmi3InstanceEnvironment;
        let resources = resource_path.map(|p| CString::new(p).unwrap());
        let resources = resources.as_ref().map_or(null(), |p| p.as_ptr());
        // SAFETY: valid C strings; the logger and its environment (the Box) outlive the instance.
        let c = unsafe {
            if model_exchange {
                (API.fmi3InstantiateModelExchange)(
                    name.as_ptr(),
                    token.as_ptr(),
                    resources,
                    false,
                    true,
                    env,
                    Some(record),
                )
            } else {
                (API.fmi3InstantiateCoSimulation)(
                    name.as_ptr(),
                    token.as_ptr(),
                    resources,
                    false,
                    true,
                    false,
                    false,
                    null(),
                    0,
                    env,
                    Some(record),
                    None,
                )
            }
        };
        assert!(!c.is_null(), "instantiation failed: {:?}", log.0.lock().unwrap());
        Self { c, log }
    }

    /// Sets `n_masses` in Configuration Mode.
    pub fn configure(&self, n_masses: u64) -> Fmi3Status {
        // SAFETY: live instance, one-element arrays.
        unsafe {
            assert_eq!((API.fmi3EnterConfigurationMode)(self.c), OK);
            let status = (API.fmi3SetUInt64)(self.c, &vr::N_MASSES, 1, &n_masses, 1);
            assert_eq!((API.fmi3ExitConfigurationMode)(self.c), OK);
            status
        }
    }

    /// Initialization with `tolerance` from 0 s, no stop time.
    pub fn init(&self, tolerance: f64) {
        // SAFETY: live instance.
        unsafe {
            assert_eq!(
                (API.fmi3EnterInitializationMode)(self.c, true, tolerance, 0.0, false, 0.0),
                OK
            );
            assert_eq!((API.fmi3ExitInitializationMode)(self.c), OK, "{}", self.last_message());
        }
    }

    pub fn set(&self, r: u32, value: f64) -> Fmi3Status {
        // SAFETY: live instance, one-element arrays.
        unsafe { (API.fmi3SetFloat64)(self.c, &r, 1, &value, 1) }
    }

    /// The values of the `Float64` variables `vrs` (`n` values in all).
    pub fn get_values(&self, vrs: &[u32], n: usize) -> Result<Vec<f64>, String> {
        let mut out = vec![f64::NAN; n];
        // SAFETY: live instance, arrays of the given lengths.
        match unsafe { (API.fmi3GetFloat64)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), n) }
        {
            OK => Ok(out),
            _ => Err(self.last_message()),
        }
    }

    pub fn get(&self, r: u32) -> f64 {
        self.get_values(&[r], 1).unwrap()[0]
    }

    /// `fmi3DoStep` from `t` by `h`.
    pub fn step(&self, t: f64, h: f64) -> Fmi3Status {
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, f64::NAN);
        // SAFETY: live instance, valid out pointers.
        unsafe {
            (API.fmi3DoStep)(self.c, t, h, true, &mut event, &mut terminate, &mut early, &mut last)
        }
    }

    /// The number of continuous states and event indicators.
    pub fn counts(&self) -> (usize, usize) {
        let (mut nx, mut nz) = (usize::MAX, usize::MAX);
        // SAFETY: live instance, valid out pointers.
        unsafe {
            assert_eq!((API.fmi3GetNumberOfContinuousStates)(self.c, &mut nx), OK);
            assert_eq!((API.fmi3GetNumberOfEventIndicators)(self.c, &mut nz), OK);
        }
        (nx, nz)
    }

    /// The layer's state of the instance (read through the layer's own lookup).
    pub fn state(&self) -> ModelState {
        // SAFETY: a live instance of the pendulum, not used concurrently.
        unsafe { fibre_pendulum::fmi3::instance::Instance::from_raw(self.c) }
            .expect("a live instance")
            .state
    }

    /// Takes the messages logged so far: (status, category, message).
    pub fn take_log(&self) -> Vec<(Fmi3Status, String, String)> {
        std::mem::take(&mut *self.log.0.lock().unwrap())
    }

    /// The last message logged, "" when none.
    pub fn last_message(&self) -> String {
        self.log.0.lock().unwrap().last().map(|m| m.2.clone()).unwrap_or_default()
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        // SAFETY: the instance is freed once, here.
        unsafe { (API.fmi3FreeInstance)(self.c) }
    }
}
