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

/// A number in a message: as Rust prints it where that is short, else in
/// exponent form (`1e300`, not 301 digits).
pub struct Num(pub f64);

impl std::fmt::Display for Num {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let x = self.0;
        if x == 0.0 || !x.is_finite() || (1e-5..1e16).contains(&x.abs()) {
            write!(f, "{x}")
        } else {
            write!(f, "{x:e}")
        }
    }
}

/// Indices into `variables` of the references `vrs` of type `kind`
/// (fmi2Get/Set<type>); the message names the first that is not one.
pub fn resolve(variables: &[Variable], kind: Kind, vrs: &[u32]) -> Result<Vec<usize>, String> {
    (vrs.iter())
        .map(|&r| {
            index_in(variables, kind, r).ok_or_else(|| {
                let article = if kind == Kind::Integer { "an" } else { "a" };
                format!(
                    "value reference {r} is not {article} {} variable of this FMU (see \
                     modelDescription.xml)",
                    kind.name()
                )
            })
        })
        .collect()
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// Variables of three kinds of declaration, for the tests of this crate.
    pub(crate) const VARIABLES: [Variable; 3] = [
        Variable {
            name: "u",
            vr: 0,
            kind: Kind::Real,
            causality: Causality::Input,
            variability: Variability::Continuous,
            start: Some(0.0),
            min: Some(-1.0),
            max: None,
        },
        Variable {
            name: "k",
            vr: 0,
            kind: Kind::Integer,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            start: Some(1.0),
            min: None,
            max: Some(5.0),
        },
        Variable {
            name: "y",
            vr: 1,
            kind: Kind::Real,
            causality: Causality::Output,
            variability: Variability::Continuous,
            start: None,
            min: None,
            max: None,
        },
    ];

    #[test]
    fn references_resolve_by_type() {
        assert_eq!(resolve(&VARIABLES, Kind::Real, &[1, 0]), Ok(vec![2, 0]));
        assert_eq!(resolve(&VARIABLES, Kind::Integer, &[0]), Ok(vec![1]));
        let e = resolve(&VARIABLES, Kind::Integer, &[0, 1]).unwrap_err();
        assert!(e.starts_with("value reference 1 is not an Integer variable"), "{e}");
        assert!(resolve(&VARIABLES, Kind::Boolean, &[0]).unwrap_err().contains("a Boolean"));
    }

    #[test]
    fn numbers_in_messages_are_plain_in_range_else_exponential() {
        assert_eq!(Num(1e300).to_string(), "1e300");
        assert_eq!(Num(0.25).to_string(), "0.25");
    }
}
