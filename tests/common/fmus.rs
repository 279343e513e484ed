//! The FMUs under test, as a master in the same process sees them: the generic C functions
//! of `fmi_export` for the model ([`Api`]), its interface and what a test needs to know
//! about it (how to fail a step, which state sizes it has).

use super::{Slave, DISCARD, OK};
use fibre_pendulum::fmi2::state_machine::ModelState;
use fibre_pendulum::fmi2::types::Fmi2Component;
use fibre_pendulum::fmi2::Pendulum;
use fibre_pendulum::model_description::{self as pendulum_md, Variable};
use fmi_export::fmi2::c_api::Api;
use fmi_export::fmi2::instance::Instance;
use fmi_export::Model;
use pd_controller::controller::{model_description as controller_md, PdController};
use std::sync::OnceLock;

/// One FMU under test.
pub struct Fmu {
    pub name: &'static str,
    pub api: Api,
    pub guid: &'static str,
    pub variables: &'static [Variable],
    pub log_categories: &'static [&'static str],
    /// The instance's state (the oracle's view; the C API has no call for it).
    pub state: unsafe fn(Fmi2Component) -> ModelState,
    /// The instance's name as its logger keeps it.
    pub instance_name: unsafe fn(Fmi2Component) -> String,
    /// The library's crate name (`lib<name>.so`) and whether its fmi2* exports need the
    /// package's feature `export` (off in the test binary, which links both models).
    pub library: &'static str,
    pub exports_behind_feature: bool,
    pub model_exchange: bool,
    /// Continuous states and event indicators (Model Exchange).
    pub n_states: usize,
    pub n_indicators: usize,
    /// A Real variable readable in every state after instantiation and settable (an input).
    pub input: &'static str,
    /// Makes the next step of a slave stepping at 1 ms from 1 ms fail (fmi2Discard), if the
    /// model can fail a step.
    pub fail_step: Option<fn(&Slave)>,
    /// Outputs of a normal run of a fresh instance (`hostile_support::normal_run`).
    pub reference: OnceLock<Vec<f64>>,
}

impl Fmu {
    /// The variable `name`.
    pub fn variable(&self, name: &str) -> &'static Variable {
        let all = self.variables;
        all.iter().find(|v| v.name == name).unwrap_or_else(|| panic!("{}: no {name}", self.name))
    }

    /// Value reference of the variable `name`.
    pub fn vr(&self, name: &str) -> u32 {
        self.variable(name).vr
    }
}

/// The state of the live instance `c` of `M`.
///
/// # Safety
/// `c` is a live instance of `M` from its `fmi2Instantiate`.
unsafe fn state_of<M: Model>(c: Fmi2Component) -> ModelState {
    // SAFETY: by the contract of this function.
    unsafe { Instance::<M>::from_raw(c) }.expect("a live instance").state
}

/// The name of the live instance `c` of `M`.
///
/// # Safety
/// `c` is a live instance of `M` from its `fmi2Instantiate`.
unsafe fn name_of<M: Model>(c: Fmi2Component) -> String {
    // SAFETY: by the contract of this function.
    let instance = unsafe { Instance::<M>::from_raw(c) }.expect("a live instance");
    instance.logger.instance_name().to_string()
}

/// FibrePendulum; an anchor displacement of 1e300 m overflows the fibre force.
pub fn pendulum() -> &'static Fmu {
    static FMU: OnceLock<Fmu> = OnceLock::new();
    FMU.get_or_init(|| Fmu {
        name: "FibrePendulum",
        api: Api::of::<Pendulum>(),
        guid: pendulum_md::GUID,
        variables: pendulum_md::VARIABLES,
        log_categories: pendulum_md::LOG_CATEGORIES,
        state: state_of::<Pendulum>,
        instance_name: name_of::<Pendulum>,
        library: "fibre_pendulum",
        exports_behind_feature: false,
        model_exchange: true,
        n_states: pendulum_md::CONTINUOUS_STATES.len(),
        n_indicators: pendulum_md::NUMBER_OF_EVENT_INDICATORS,
        input: "x",
        fail_step: Some(|s| {
            assert_eq!(s.set("x", 1e300), OK);
            assert_eq!(s.step(1e-3, 1e-3), DISCARD);
        }),
        reference: OnceLock::new(),
    })
}

/// PdController: its algebraic law cannot fail a step.
pub fn controller() -> &'static Fmu {
    static FMU: OnceLock<Fmu> = OnceLock::new();
    FMU.get_or_init(|| Fmu {
        name: "PdController",
        api: Api::of::<PdController>(),
        guid: controller_md::GUID,
        variables: controller_md::VARIABLES,
        log_categories: controller_md::LOG_CATEGORIES,
        state: state_of::<PdController>,
        instance_name: name_of::<PdController>,
        library: "pd_controller",
        exports_behind_feature: true,
        model_exchange: false,
        n_states: 0,
        n_indicators: 0,
        input: "phi",
        fail_step: None,
        reference: OnceLock::new(),
    })
}

/// Both FMUs.
pub fn all() -> [&'static Fmu; 2] {
    [pendulum(), controller()]
}
