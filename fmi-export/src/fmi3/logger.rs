//! Logging through the master's `fmi3LogMessageCallback(instanceEnvironment, status,
//! category, message)`.
//!
//! FMI 3.0 §2.3.1: with `loggingOn = fmi3False` at instantiation "any logging is disabled and
//! the logMessage callback function is not called by the FMU"; with `fmi3True` the FMU enables
//! its set of categories (here every declared one but the verbose `logCalls`), and
//! `fmi3SetDebugLogging` chooses the categories after that ("only messages ... that have a
//! category according to a call to fmi3SetDebugLogging"). So, unlike FMI 2.0, a message of any
//! status reaches the master only when its category is enabled ([`Categories`]). The message
//! is passed as it is (the callback is not printf-style in FMI 3.0).

use super::types::{Fmi3InstanceEnvironment, LogMessageCallback};
use crate::c_args::c_string as to_c_string;
use crate::log_categories::{Categories, Category};
use crate::status::Status;

/// The master's callback and the instance's debug-logging settings.
#[derive(Debug)]
pub struct Logger {
    callback: LogMessageCallback,
    environment: Fmi3InstanceEnvironment,
    instance_name: String,
    categories: Categories,
}

impl Logger {
    /// `declared`: the model's log categories.
    pub fn new(
        callback: LogMessageCallback,
        environment: Fmi3InstanceEnvironment,
        instance_name: &str,
        logging_on: bool,
        declared: &'static [&'static str],
    ) -> Self {
        Self {
            callback,
            environment,
            instance_name: instance_name.to_string(),
            categories: Categories::new(declared, logging_on),
        }
    }

    /// Instance name as given to `fmi3Instantiate*`.
    pub fn instance_name(&self) -> &str {
        &self.instance_name
    }

    /// Whether a message of this category would reach the master.
    pub fn is_enabled(&self, category: Category) -> bool {
        self.categories.is_enabled(category)
    }

    /// `fmi3SetDebugLogging` ([`Categories::set`]).
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), String> {
        self.categories.set(on, categories)
    }

    /// Sends `message` with `status` in `category` when that category is enabled.
    pub fn log(&self, status: Status, category: Category, message: &str) {
        let Some(callback) = self.callback else {
            return;
        };
        if !self.is_enabled(category) {
            return;
        }
        let message = to_c_string(message);
        let category = to_c_string(category.name());
        // SAFETY: `callback` is the master's fmi3LogMessageCallback; both strings are valid
        // NUL-terminated C strings that outlive the call.
        unsafe { callback(self.environment, status.code(), category.as_ptr(), message.as_ptr()) }
    }

    /// Logs a non-OK status in the category of its status.
    pub fn status(&self, status: Status, message: &str) {
        self.log(status, Category::of_status(status), message);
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
