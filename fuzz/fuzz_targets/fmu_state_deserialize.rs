//! Placeholder for the FMU-state deserializer, which does not exist yet
//! (canSerializeFMUstate = false): today fmi2DeSerializeFMUstate must refuse
//! every byte string with fmi2Error and a message, and never read past
//! `size`. When serialization lands, this becomes the real target: every
//! byte string must be either refused with fmi2Error and a message (bad
//! version, truncated, inconsistent sizes, NaN/out-of-range values) or give
//! a state that fmi2SetFMUstate accepts and that steps without NaN; and
//! fmi2SerializeFMUstate of that state must give the same bytes back. Seed
//! the corpus with serialized states of the default experiment then.
#![no_main]

use fibre_pendulum::fmi2::exports::*;
use fibre_pendulum::fmi2::types::*;
use fibre_pendulum::model_description::GUID;
use libfuzzer_sys::fuzz_target;
use std::ffi::CString;
use std::ptr::{null, null_mut};

fuzz_target!(|data: &[u8]| {
    let (name, guid) = (CString::new("fuzz").unwrap(), CString::new(GUID).unwrap());
    let cb = CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: null_mut(),
    };
    // SAFETY: valid C strings and callbacks; the instance is freed below.
    unsafe {
        let c =
            fmi2Instantiate(name.as_ptr(), FMI2_CO_SIMULATION, guid.as_ptr(), null(), &cb, 0, 0);
        assert!(!c.is_null());
        let mut state: Fmi2FmuState = null_mut();
        let status = fmi2DeSerializeFMUstate(c, data.as_ptr().cast(), data.len(), &mut state);
        assert_eq!(status, 3, "not supported yet: fmi2Error");
        assert!(state.is_null());
        fmi2FreeInstance(c);
    }
});
