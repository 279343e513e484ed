//! The calculated parameters with the parameters their formulas read
//! (`fibre_pendulum::physics::Parameters`: `l_eq`, `l_v0`, `f_natural`, `f_static`), for
//! `ModelStructure/InitialUnknowns` (see [`crate::chains`]).

/// `(calculated parameter, the parameters it depends on)`.
pub const CALCULATED_PARAMETERS: &[(&str, &[&str])] = &[
    ("l_eq", &["a", "d"]),
    ("l_v0", &["a", "d", "k_v", "F_pre", "F_pre_paper", "n_masses"]),
    ("f_natural", &["l", "a", "d", "I_A", "m", "g", "k_v", "F_pre", "F_pre_paper", "n_masses"]),
    ("F_static", &["F_pre", "F_pre_paper", "n_masses"]),
];
