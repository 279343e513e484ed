//! The model description's variables as a model's code sees them: the types of the table
//! that `fmi-codegen` generates from `modelDescription.xml` for each FMU.

/// Base type of a scalar variable. Integer and Boolean values are stored as
/// `f64` (exact for the ranges used here).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Real,
    Integer,
    Boolean,
}

/// FMI 2.0 `causality`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

/// FMI 2.0 `variability`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

/// One `ScalarVariable` of the model description.
#[derive(Clone, Copy, Debug)]
pub struct Variable {
    pub name: &'static str,
    pub vr: u32,
    pub kind: Kind,
    pub causality: Causality,
    pub variability: Variability,
    pub start: Option<f64>,
    pub min: Option<f64>,
    pub max: Option<f64>,
}

/// A continuous state of Model Exchange: the state variable, its derivative
/// and its nominal value (`ModelStructure/Derivatives`, in that order).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContinuousState {
    pub vr: u32,
    pub derivative_vr: u32,
    pub nominal: f64,
}

impl Kind {
    /// The FMI type name, for messages.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Real => "Real",
            Kind::Integer => "Integer",
            Kind::Boolean => "Boolean",
        }
    }
}

/// Index into `variables` of the variable with this type and value reference.
pub fn index_in(variables: &[Variable], kind: Kind, vr: u32) -> Option<usize> {
    variables.iter().position(|v| v.kind == kind && v.vr == vr)
}
