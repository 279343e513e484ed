//! The variables of the description with arrays ([`Layout::Arrays`], the FMI 3.0 FMU's) and
//! where their values come from; the description with scalars only ([`Layout::Scalars`])
//! is the table of [`crate::model_description`].
//!
//! `build/fmi3.rs` generates the arrays' description from the interface source, and the tables
//! included here: every FMI 2.0 variable keeps its value reference, except the flattened
//! elements of the source's arrays ([`FMI2_ELEMENTS`]), which are the arrays [`ARRAYS`] of size
//! `n_masses` (the current value of the structural parameter). For `n_masses` = 0 the arrays are empty (zero-size
//! arrays, FMI 3.0 §2.4.7.7): massless fibres have no point masses, and the straight
//! segment from D to the anchor has only `fibre<f>.elongation_D`.
//!
//! - `fibre<f>.x`, `fibre<f>.y`: the positions of the point masses 1..n (continuous states,
//!   and outputs: the fibre's shape; with n = 10 they are the FMI 2.0 points
//!   `fibre<f>.<x|y>[1..10]`), `fibre<f>.v_x`, `fibre<f>.v_y` their velocities;
//! - `der(...)`: their time derivatives (with the locked branches in Model Exchange);
//! - `fibre<f>.elongation_D` and `fibre<f>.elongation`: the event indicators, the elongation
//!   `l − l0` of the segment at D and of the segments from mass j towards the anchor.

use crate::model_description::{index_of, vr, Kind, CONTINUOUS_STATES};
use crate::simulation::{Simulation, StateOrder};
use fmi_export::model::{Layout, VarType};

/// What an array holds, per point mass of its fibre.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// State `k` of a point mass: 0 x, 1 y, 2 ẋ, 3 ẏ.
    State(usize),
    /// The time derivative of state `k`.
    Derivative(usize),
    /// The elongation of the segment from the mass towards the anchor (an event indicator).
    Elongation,
}

/// An array variable of the FMI 3.0 description, of size `n_masses`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Array {
    pub name: &'static str,
    pub vr: u32,
    /// 0 or 1.
    pub fibre: usize,
    pub quantity: Quantity,
    /// `causality = output`.
    pub output: bool,
    /// The `nominal` attribute of its elements (1 where it has none).
    pub nominal: f64,
}

include!(concat!(env!("OUT_DIR"), "/fmi3_description.rs"));

/// A `Float64` variable of a description.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Float64 {
    /// A `Real` scalar of [`crate::model_description::VARIABLES`] (for [`Layout::Scalars`]:
    /// any value reference, which the scalar table then resolves or refuses).
    Scalar,
    /// The independent variable `time`.
    Time,
    /// `fibre<f>.elongation_D` of fibre `f`.
    ElongationD(usize),
    Array(&'static Array),
}

/// The `Float64` variable with value reference `vr` of the description of `layout`, if there
/// is one.
pub fn float64(layout: Layout, vr: u32) -> Option<Float64> {
    if layout == Layout::Scalars {
        return Some(Float64::Scalar);
    }
    if let Some(a) = ARRAYS.iter().find(|a| a.vr == vr) {
        return Some(Float64::Array(a));
    }
    if vr == TIME_VR {
        return Some(Float64::Time);
    }
    if let Some(f) = ELONGATION_D.iter().position(|&r| r == vr) {
        return Some(Float64::ElongationD(f));
    }
    scalar(Kind::Real, vr).map(|_| Float64::Scalar)
}

/// Whether the description of `layout` declares every one of `vrs` as a scalar of type `ty`
/// (FMI 2.0 kind `kind`), else the first that it does not: with arrays, `n_masses` is a
/// UInt64 and the per-mass scalars are array elements. With scalars, the table decides.
pub fn undeclared(layout: Layout, ty: VarType, kind: Kind, vrs: &[u32]) -> Option<u32> {
    let declared = |r: u32| match ty {
        VarType::UInt64 => r == vr::N_MASSES,
        _ => scalar(kind, r).is_some() && !(kind == Kind::Integer && r == vr::N_MASSES),
    };
    match layout {
        Layout::Scalars => None,
        Layout::Arrays => vrs.iter().copied().find(|&r| !declared(r)),
    }
}

/// The order of the continuous states in the description of `layout`: per mass (scalars) or
/// per array (its `ContinuousStateDerivative` elements, arrays row-major).
pub fn state_order(layout: Layout) -> StateOrder {
    match layout {
        Layout::Scalars => StateOrder::PerMass,
        Layout::Arrays => StateOrder::PerArray,
    }
}

/// The FMI 2.0 scalar of `kind` with value reference `vr` that the FMI 3.0 description keeps
/// (not an array element).
pub fn scalar(kind: Kind, vr: u32) -> Option<usize> {
    index_of(kind, vr).filter(|_| kind != Kind::Real || !FMI2_ELEMENTS.contains(&vr))
}

/// The values of `array` for the current state of `sim` (`n_masses` of them).
pub fn array_values(sim: &Simulation, array: &Array) -> Vec<f64> {
    match array.quantity {
        Quantity::State(k) => sim.mass_states(array.fibre, k, false),
        Quantity::Derivative(k) => sim.mass_states(array.fibre, k, true),
        Quantity::Elongation => sim.segment_indicators(array.fibre).split_off(1),
    }
}

/// The `nominal` attributes of the continuous states for `n_masses` point masses per fibre
/// (scalars: the described layout's states; arrays: φ, ω, then per fibre the arrays x, y,
/// v_x, v_y).
pub fn state_nominals(layout: Layout, n_masses: usize) -> Vec<f64> {
    if layout == Layout::Scalars {
        return CONTINUOUS_STATES.iter().map(|s| s.nominal).collect();
    }
    let mut out: Vec<f64> = CONTINUOUS_STATES[..2].iter().map(|s| s.nominal).collect();
    for fibre in 0..2 {
        for k in 0..4 {
            let array = ARRAYS
                .iter()
                .find(|a| a.fibre == fibre && a.quantity == Quantity::State(k))
                .expect("every state of a point mass has its array");
            out.extend(std::iter::repeat_n(array.nominal, n_masses));
        }
    }
    out
}
