//! The values of all model variables, one slot per `ScalarVariable`.

use crate::model_description::{index_of, Kind, VARIABLES};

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
        Self { slots: VARIABLES.iter().map(|v| v.start.unwrap_or(f64::NAN)).collect() }
    }

    /// All slots, in the order of [`VARIABLES`].
    pub fn slots(&self) -> &[f64] {
        &self.slots
    }

    /// Values from all slots (`None` unless one per variable).
    pub fn from_slots(slots: Vec<f64>) -> Option<Self> {
        (slots.len() == VARIABLES.len()).then_some(Self { slots })
    }

    /// Value of the slot `index` of [`VARIABLES`].
    pub fn at(&self, index: usize) -> f64 {
        self.slots[index]
    }

    /// Sets the slot `index` of [`VARIABLES`].
    pub fn set_at(&mut self, index: usize, value: f64) {
        self.slots[index] = value;
    }

    /// Slot of a variable that the generated `vr::` constants guarantee to exist.
    fn slot(kind: Kind, vr: u32) -> usize {
        index_of(kind, vr).expect("value reference generated from the model description")
    }

    /// Value of the Real variable with value reference `vr` (a `vr::` constant).
    pub fn real(&self, vr: u32) -> f64 {
        self.slots[Self::slot(Kind::Real, vr)]
    }

    /// Value of the Integer variable `vr`.
    pub fn integer(&self, vr: u32) -> i64 {
        self.slots[Self::slot(Kind::Integer, vr)] as i64
    }

    /// Value of the Boolean variable `vr`.
    pub fn boolean(&self, vr: u32) -> bool {
        self.slots[Self::slot(Kind::Boolean, vr)] != 0.0
    }

    /// Sets the Real variable with value reference `vr` (a `vr::` constant).
    pub fn set_real(&mut self, vr: u32, value: f64) {
        self.slots[Self::slot(Kind::Real, vr)] = value;
    }
}
