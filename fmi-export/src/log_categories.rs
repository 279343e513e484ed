//! Log categories: the roles the layer logs in, the categories a model declares
//! (`LogCategories` of its model description) and which of them are enabled.
//!
//! `loggingOn` of the instantiation enables every declared category but the verbose
//! `logCalls`, which only an explicit request (`fmi2SetDebugLogging`) enables.

use crate::status::Status;

/// What a message is about; each role logs in the category of its [`Category::name`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    StatusError,
    StatusDiscard,
    StatusWarning,
    Events,
    Calls,
}

impl Category {
    pub const ALL: [Category; 5] = [
        Category::StatusError,
        Category::StatusDiscard,
        Category::StatusWarning,
        Category::Events,
        Category::Calls,
    ];

    /// The category name (as a model declares it).
    pub fn name(self) -> &'static str {
        match self {
            Category::StatusError => "logStatusError",
            Category::StatusDiscard => "logStatusDiscard",
            Category::StatusWarning => "logStatusWarning",
            Category::Events => "logEvents",
            Category::Calls => "logCalls",
        }
    }

    /// The category of a message with this status.
    pub fn of_status(status: Status) -> Category {
        match status {
            Status::Error | Status::Fatal => Category::StatusError,
            Status::Discard => Category::StatusDiscard,
            Status::Warning => Category::StatusWarning,
            Status::Ok => Category::Events,
        }
    }
}

/// The declared categories of one instance and which are enabled.
#[derive(Clone, Debug, PartialEq)]
pub struct Categories {
    declared: &'static [&'static str],
    enabled: Vec<bool>,
}

impl Categories {
    /// `declared`: the model's `LogCategories`, in declaration order.
    pub fn new(declared: &'static [&'static str], logging_on: bool) -> Self {
        let enabled =
            declared.iter().map(|name| logging_on && *name != Category::Calls.name()).collect();
        Self { declared, enabled }
    }

    /// Whether messages of `category` are enabled (never, when the model does not declare it).
    pub fn is_enabled(&self, category: Category) -> bool {
        let index = self.declared.iter().position(|name| *name == category.name());
        index.is_some_and(|i| self.enabled[i])
    }

    /// Switches the named categories (all when `names` is empty). Unknown names change
    /// nothing and are reported with the declared ones.
    pub fn set(&mut self, on: bool, names: &[&str]) -> Result<(), String> {
        if names.is_empty() {
            self.enabled.iter_mut().for_each(|e| *e = on);
            return Ok(());
        }
        let mut indices = Vec::with_capacity(names.len());
        for name in names {
            match self.declared.iter().position(|d| d == name) {
                Some(i) => indices.push(i),
                None => {
                    return Err(format!(
                        "unknown log category \"{name}\"; the declared categories are {}",
                        self.declared.join(", ")
                    ))
                }
            }
        }
        indices.into_iter().for_each(|i| self.enabled[i] = on);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DECLARED: &[&str] = &["logStatusError", "logEvents", "logCalls"];

    #[test]
    fn logging_on_enables_all_but_the_calls() {
        let c = Categories::new(DECLARED, true);
        assert!(c.is_enabled(Category::StatusError) && c.is_enabled(Category::Events));
        assert!(!c.is_enabled(Category::Calls));
        assert!(!c.is_enabled(Category::StatusWarning), "not declared");
    }

    #[test]
    fn unknown_category_changes_nothing() {
        let mut c = Categories::new(DECLARED, false);
        let e = c.set(true, &["logEvents", "nonsense"]).unwrap_err();
        assert!(e.contains("nonsense") && e.contains("logEvents"));
        assert!(!c.is_enabled(Category::Events));
        c.set(true, &["logEvents"]).unwrap();
        assert!(c.is_enabled(Category::Events) && !c.is_enabled(Category::Calls));
        c.set(true, &[]).unwrap();
        assert!(c.is_enabled(Category::Calls));
    }
}
