//! Logging through the master's `fmi2CallbackLogger`.
//!
//! Errors, discards and warnings are always reported (a master cannot explain a failure
//! without them, and FMI 2.0 section 2.1.3 wants every non-OK status with its message);
//! other messages only when their category is enabled ([`Categories`]). Messages are
//! formatted here and passed as the format string with every `%` doubled, so a
//! printf-style master prints them verbatim.

use super::types::{CallbackLogger, Fmi2ComponentEnvironment};
use crate::c_args::c_string as to_c_string;
use crate::log_categories::{Categories, Category};
use crate::status::Status;
use std::ffi::CString;

/// The master's logger and the instance's debug-logging settings.
#[derive(Debug)]
pub struct Logger {
    callback: CallbackLogger,
    environment: Fmi2ComponentEnvironment,
    instance_name: CString,
    categories: Categories,
}

impl Logger {
    /// `declared`: the model's log categories.
    pub fn new(
        callback: CallbackLogger,
        environment: Fmi2ComponentEnvironment,
        instance_name: &str,
        logging_on: bool,
        declared: &'static [&'static str],
    ) -> Self {
        Self {
            callback,
            environment,
            instance_name: to_c_string(instance_name),
            categories: Categories::new(declared, logging_on),
        }
    }

    /// Instance name as given to `fmi2Instantiate`.
    pub fn instance_name(&self) -> &str {
        self.instance_name.to_str().unwrap_or("?")
    }

    /// Whether a message of this category would reach the master.
    pub fn is_enabled(&self, category: Category) -> bool {
        self.categories.is_enabled(category)
    }

    /// `fmi2SetDebugLogging` ([`Categories::set`]).
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), String> {
        self.categories.set(on, categories)
    }

    /// Sends `message` with `status` in `category` to the master when that category is
    /// enabled, or always for a status other than fmi2OK.
    pub fn log(&self, status: Status, category: Category, message: &str) {
        let Some(callback) = self.callback else {
            return;
        };
        if status == Status::Ok && !self.is_enabled(category) {
            return;
        }
        let message = to_c_string(&message.replace('%', "%%"));
        let category = to_c_string(category.name());
        // SAFETY: `callback` is the master's fmi2CallbackLogger; every string
        // is a valid NUL-terminated C string that outlives the call, and the
        // message contains no conversion specification (every '%' is doubled),
        // so a printf-style logger reads no variadic argument.
        unsafe {
            callback(
                self.environment,
                self.instance_name.as_ptr(),
                status.code(),
                category.as_ptr(),
                message.as_ptr(),
            )
        }
    }

    /// Logs at the `logEvents` category.
    pub fn event(&self, message: &str) {
        self.log(Status::Ok, Category::Events, message);
    }
}

impl crate::model::Events for Logger {
    fn event(&self, message: &str) {
        Logger::event(self, message);
    }
}
