//! What a model with a generated variable table ([`crate::model_description`]) needs beyond
//! the table's types, whatever the model: its Integer and Boolean scalars kept as `f64`
//! behind the typed Get/Set of [`crate::Model`] ([`F64Scalars`], [`get_as`], [`set_as`],
//! [`f64_scalar_access!`]), the value references of one call split into the table's scalars
//! and other variables such as arrays ([`Split`]), the table's variables of given causalities
//! ([`of_causality`]) and their derivatives ([`write_derivatives`]), the ranges of stored
//! values ([`check_ranges`]) and the checks of input derivatives ([`first_derivatives`]).

use crate::model::{Context, VarType};
use crate::model_description::{index_in, Causality, Kind, Num, Variable};
use crate::status::{FmiError, FmiResult};

/// The error for a value reference `r` that is no variable of type `ty` in the front end's
/// description.
pub fn not_a(ctx: &Context, ty: VarType, r: u32) -> FmiError {
    let name = ctx.type_name(ty);
    // "an Int32", "a UInt64" (said "you-int").
    let article = if name.starts_with('I') { "an" } else { "a" };
    FmiError::error(format!(
        "value reference {r} is not {article} {name} variable of this FMU (see the {} \
         modelDescription.xml)",
        ctx.standard()
    ))
}

/// A model that keeps its scalars of every type as `f64` (exact for the ranges of Integer
/// and Boolean values) and reads and writes them through one pair of methods.
pub trait F64Scalars {
    /// The scalars `vrs` of `kind` as `f64`; `Err` with `Warning` keeps the values.
    fn get_f64(&mut self, ctx: &Context, kind: Kind, vrs: &[u32], out: &mut [f64]) -> FmiResult;
    /// Sets the scalars `vrs` of `kind`: all values are checked before any is set.
    fn set_f64(&mut self, ctx: &Context, kind: Kind, vrs: &[u32], values: &[f64]) -> FmiResult;
    /// The first of `vrs` that the front end's description does not declare as a scalar of
    /// `ty` (kind `kind`), if any.
    fn undeclared(&self, ctx: &Context, ty: VarType, kind: Kind, vrs: &[u32]) -> Option<u32>;
}

/// A value of a typed Get/Set as the `f64` an [`F64Scalars`] model stores.
pub trait AsF64: Copy {
    fn from_f64(v: f64) -> Self;
    fn to_f64(self) -> f64;
}

impl AsF64 for i32 {
    fn from_f64(v: f64) -> Self {
        v as i32
    }
    fn to_f64(self) -> f64 {
        f64::from(self)
    }
}

impl AsF64 for u64 {
    fn from_f64(v: f64) -> Self {
        v as u64
    }
    /// Beyond 2^53 it rounds; a model's range check refuses such values.
    fn to_f64(self) -> f64 {
        self as f64
    }
}

impl AsF64 for bool {
    fn from_f64(v: f64) -> Self {
        v != 0.0
    }
    fn to_f64(self) -> f64 {
        if self {
            1.0
        } else {
            0.0
        }
    }
}

/// Get of the scalars `vrs` of `ty` (kind `kind`): checked against the description, read as
/// `f64` and converted.
pub fn get_as<M: F64Scalars, T: AsF64>(
    model: &mut M,
    ctx: &Context,
    (ty, kind): (VarType, Kind),
    vrs: &[u32],
    out: &mut [T],
) -> FmiResult {
    if let Some(r) = model.undeclared(ctx, ty, kind, vrs) {
        return Err(not_a(ctx, ty, r));
    }
    let mut buffer = vec![0.0; vrs.len()];
    let result = model.get_f64(ctx, kind, vrs, &mut buffer);
    for (o, &v) in out.iter_mut().zip(&buffer) {
        *o = T::from_f64(v);
    }
    result
}

/// Set of the scalars `vrs` of `ty` (kind `kind`) from `values`, as `f64`.
pub fn set_as<M: F64Scalars, T: AsF64>(
    model: &mut M,
    ctx: &Context,
    (ty, kind): (VarType, Kind),
    vrs: &[u32],
    values: &[T],
) -> FmiResult {
    let values: Vec<f64> = values.iter().map(|v| v.to_f64()).collect();
    if let Some(r) = model.undeclared(ctx, ty, kind, vrs) {
        return Err(not_a(ctx, ty, r));
    }
    model.set_f64(ctx, kind, vrs, &values)
}

/// Inside `impl Model for M` of an [`F64Scalars`] model: the typed Get/Set methods of the
/// listed types through [`get_as`] and [`set_as`], e.g.
/// `fmi_export::f64_scalar_access! { get_int32, set_int32, i32, Int32, Integer; }`
/// (method names, Rust type, [`VarType`], [`Kind`] of the table).
#[macro_export]
macro_rules! f64_scalar_access {
    ($($get:ident, $set:ident, $t:ty, $ty:ident, $kind:ident;)*) => {
        $(
            fn $get(
                &mut self,
                ctx: &$crate::model::Context,
                vrs: &[u32],
                out: &mut [$t],
            ) -> $crate::status::FmiResult {
                let ty = ($crate::model::VarType::$ty, $crate::model_description::Kind::$kind);
                $crate::table::get_as(self, ctx, ty, vrs, out)
            }
            fn $set(
                &mut self,
                ctx: &$crate::model::Context,
                vrs: &[u32],
                values: &[$t],
            ) -> $crate::status::FmiResult {
                let ty = ($crate::model::VarType::$ty, $crate::model_description::Kind::$kind);
                $crate::table::set_as(self, ctx, ty, vrs, values)
            }
        )*
    };
}

/// The value references of one call, each a scalar of the table (`None`) or another
/// variable `V` (an array, `time`, ...): the scalars are read in one call, the others one by
/// one, and their values go back to back into the `nValues` values of the call.
pub struct Split<'a, V> {
    vrs: &'a [u32],
    others: Vec<Option<V>>,
}

impl<'a, V> Split<'a, V> {
    /// `other(r)`: `Ok(None)` for a scalar, `Ok(Some(v))` for another variable, `Err` (the
    /// first, in order) for a reference that is neither.
    pub fn new<E>(
        vrs: &'a [u32],
        other: impl FnMut(u32) -> Result<Option<V>, E>,
    ) -> Result<Self, E> {
        let others = vrs.iter().copied().map(other).collect::<Result<_, _>>()?;
        Ok(Self { vrs, others })
    }

    /// Whether every reference is a scalar.
    pub fn scalars_only(&self) -> bool {
        self.others.iter().all(Option::is_none)
    }

    /// The scalars' references, in order.
    pub fn scalars(&self) -> Vec<u32> {
        let scalar = self.vrs.iter().zip(&self.others).filter(|(_, v)| v.is_none());
        scalar.map(|(&r, _)| r).collect()
    }

    /// Writes the values back to back into `out`, as far as it reaches: `scalars` (one per
    /// scalar reference, in order) and `value(v)` for each other variable.
    pub fn fill(&self, scalars: Vec<f64>, out: &mut [f64], mut value: impl FnMut(&V) -> Vec<f64>) {
        let mut scalars = scalars.into_iter();
        let mut rest = out;
        for v in &self.others {
            let chunk = match v {
                None => vec![scalars.next().expect("one value per scalar")],
                Some(v) => value(v),
            };
            let len = chunk.len().min(rest.len());
            let (head, tail) = std::mem::take(&mut rest).split_at_mut(len);
            head.copy_from_slice(&chunk[..len]);
            rest = tail;
        }
    }
}

/// Indices into `variables` of the Real variables `vrs` whose causality is one of `allowed`
/// (the outputs of a derivative, say); the message names the first that is not one and the
/// argument it was given in (`what`, e.g. `unknown:`).
pub fn of_causality(
    variables: &[Variable],
    vrs: &[u32],
    allowed: &[Causality],
    what: &str,
) -> FmiResult<Vec<usize>> {
    (vrs.iter())
        .map(|&r| {
            index_in(variables, Kind::Real, r)
                .filter(|&i| allowed.contains(&variables[i].causality))
                .ok_or_else(|| {
                    FmiError::error(format!(
                        "{what} value reference {r} is not a Real output{} of this FMU (see \
                         ModelStructure in modelDescription.xml)",
                        if allowed.len() > 1 { " or calculated parameter" } else { "" }
                    ))
                })
        })
        .collect()
}

/// Copies the derivatives `by_index` (one per variable of `variables`) of the variables at
/// `indices` to `out`, refusing undefined ones (at time `t`).
pub fn write_derivatives(
    variables: &[Variable],
    by_index: &[f64],
    indices: &[usize],
    out: &mut [f64],
    t: f64,
) -> FmiResult {
    for (o, &i) in out.iter_mut().zip(indices) {
        *o = by_index[i];
        if !o.is_finite() {
            return Err(FmiError::error(format!(
                "the derivative of {} is undefined ({}) at t = {} s for the current state, \
                 inputs and parameters",
                variables[i].name,
                Num(*o),
                Num(t)
            )));
        }
    }
    Ok(())
}

/// `Ok` if every parameter and input of `variables` has a finite value within its range in
/// `values` (one per variable, in order) that `check` (the model's own rules) accepts: the
/// values of a serialized state, as a Set would have accepted them.
pub fn check_ranges(
    variables: &[Variable],
    values: &[f64],
    check: impl Fn(&Variable, f64) -> Result<(), String>,
) -> Result<(), String> {
    for (v, &x) in variables.iter().zip(values) {
        if !matches!(v.causality, Causality::Parameter | Causality::Input) {
            continue;
        }
        let (lo, hi) = (v.min.unwrap_or(f64::NEG_INFINITY), v.max.unwrap_or(f64::INFINITY));
        if !(x.is_finite() && x >= lo && x <= hi) {
            return Err(format!("{} = {x} is outside its range [{lo}, {hi}]", v.name));
        }
        check(v, x)?;
    }
    Ok(())
}

/// `inputs` (value reference, name) as a message lists them: `x (5) and psi (6)`.
pub fn list_inputs(inputs: &[(u32, &str)]) -> String {
    let named: Vec<String> = inputs.iter().map(|(r, name)| format!("{name} ({r})")).collect();
    match named.split_last() {
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} and {last}", rest.join(", ")),
        None => "none".into(),
    }
}

/// The first derivatives `rates` of the Real inputs `vrs` (`fmi2SetRealInputDerivatives`,
/// orders `orders`) for a model that interpolates `inputs` (value reference, name) linearly:
/// for each, the index into `inputs` and the rate, or the message for the first reference
/// that is no input, order other than 1 or rate that is not finite.
pub fn first_derivatives(
    inputs: &[(u32, &str)],
    vrs: &[u32],
    orders: &[i32],
    rates: &[f64],
) -> FmiResult<Vec<(usize, f64)>> {
    (vrs.iter().zip(orders).zip(rates))
        .map(|((&r, &order), &rate)| {
            let Some(k) = inputs.iter().position(|&(v, _)| v == r) else {
                return Err(FmiError::error(format!(
                    "value reference {r} is not a Real input; the inputs are {}",
                    list_inputs(inputs)
                )));
            };
            let name = inputs[k].1;
            if order != 1 {
                return Err(FmiError::error(format!(
                    "order {order} for {name}: only first derivatives are interpolated (order = 1)"
                )));
            }
            if !rate.is_finite() {
                return Err(FmiError::error(format!(
                    "the derivative of {name} = {rate} is not finite"
                )));
            }
            Ok((k, rate))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn input_derivatives_are_first_order_finite_and_of_inputs() {
        let inputs = [(5, "x"), (6, "psi")];
        assert_eq!(list_inputs(&inputs), "x (5) and psi (6)");
        assert_eq!(list_inputs(&inputs[..1]), "x (5)");
        let ok = first_derivatives(&inputs, &[6, 5], &[1, 1], &[2.0, 3.0]);
        assert_eq!(ok.unwrap(), vec![(1, 2.0), (0, 3.0)]);
        let e = first_derivatives(&inputs, &[7], &[1], &[0.0]).unwrap_err().message;
        assert_eq!(e, "value reference 7 is not a Real input; the inputs are x (5) and psi (6)");
        let e = first_derivatives(&inputs, &[5], &[2], &[0.0]).unwrap_err().message;
        assert!(e.starts_with("order 2 for x: only first derivatives"), "{e}");
        let e = first_derivatives(&inputs, &[6], &[1], &[f64::NAN]).unwrap_err().message;
        assert_eq!(e, "the derivative of psi = NaN is not finite");
    }

    #[test]
    fn a_split_fills_scalars_and_others_back_to_back() {
        let vrs = [1, 9, 2];
        let split = Split::new(&vrs, |r| Ok::<_, ()>((r == 9).then_some(3))).unwrap();
        assert!(!split.scalars_only());
        assert_eq!(split.scalars(), vec![1, 2]);
        let mut out = [0.0; 5];
        split.fill(vec![1.0, 2.0], &mut out, |&n| vec![7.0; n]);
        assert_eq!(out, [1.0, 7.0, 7.0, 7.0, 2.0]);
        let mut short = [0.0; 2];
        split.fill(vec![1.0, 2.0], &mut short, |&n| vec![7.0; n]);
        assert_eq!(short, [1.0, 7.0]);
    }
}
