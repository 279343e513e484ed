//! The values of all model variables, one slot per `ScalarVariable`.

use crate::model_description::{index_of_real, VARIABLES};

/// Current values of all variables, indexed like [`VARIABLES`].
///
/// Variables with a start value begin at it; computed variables (outputs,
/// calculated parameters) begin as NaN until the model computes them, so a
/// variable the model forgets to compute is visible.
#[derive(Clone, Debug, PartialEq)]
pub struct Values {
    slots: Vec<f64>,
}

impl Default for Values {
    fn default() -> Self {
        Self::start()
    }
}

impl Values {
    /// All variables at their start values.
    pub fn start() -> Self {
        Self {
            slots: VARIABLES
                .iter()
                .map(|v| v.start.unwrap_or(f64::NAN))
                .collect(),
        }
    }

    /// Value of the slot `index` of [`VARIABLES`].
    pub fn at(&self, index: usize) -> f64 {
        self.slots[index]
    }

    /// Sets the slot `index` of [`VARIABLES`].
    pub fn set_at(&mut self, index: usize, value: f64) {
        self.slots[index] = value;
    }

    /// Value of the Real variable with value reference `vr` (a `vr::` constant).
    pub fn real(&self, vr: u32) -> f64 {
        self.slots[index_of_real(vr)]
    }

    /// Sets the Real variable with value reference `vr` (a `vr::` constant).
    pub fn set_real(&mut self, vr: u32, value: f64) {
        self.slots[index_of_real(vr)] = value;
    }
}
