//! What a model with a generated variable table ([`crate::model_description`]) needs beyond
//! the table's types, whatever the model: its Integer and Boolean scalars kept as `f64`
//! behind the typed Get/Set of [`crate::Model`] ([`F64Scalars`], [`get_as`], [`set_as`],
//! [`f64_scalar_access!`]), the value references of one call split into the table's scalars
//! and other variables such as arrays ([`Split`]), the checks of a set value ([`settable`],
//! [`resolve_checked`]), the refusal of undefined values ([`write_defined`]), the table's
//! variables of given causalities ([`of_causality`]) and their derivatives
//! ([`write_derivatives`], [`output_derivatives`], [`directional_derivative`]), the ranges of
//! stored values ([`check_ranges`]), the checks of input derivatives ([`first_derivatives`]),
//! and the description with arrays generated beside the table ([`Arrays`]: its variables,
//! their Get/Set, sizes, derivatives and nominals).

use crate::model::{Capabilities, Context, Layout, Model, Phase, VarType, VariableInfo};
use crate::model_description::{index_in, resolve, Causality, ContinuousState, Kind, Num};
use crate::model_description::{Variability, Variable};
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
        let filled = self.try_fill(scalars, out, |v| Ok::<_, std::convert::Infallible>(value(v)));
        filled.unwrap_or_else(|never| match never {})
    }

    /// [`Self::fill`] with values that may fail to be computed: the first error, in order.
    pub fn try_fill<E>(
        &self,
        scalars: Vec<f64>,
        out: &mut [f64],
        mut value: impl FnMut(&V) -> Result<Vec<f64>, E>,
    ) -> Result<(), E> {
        let mut scalars = scalars.into_iter();
        let mut rest = out;
        for v in &self.others {
            let chunk = match v {
                None => vec![scalars.next().expect("one value per scalar")],
                Some(v) => value(v)?,
            };
            let len = chunk.len().min(rest.len());
            let (head, tail) = std::mem::take(&mut rest).split_at_mut(len);
            head.copy_from_slice(&chunk[..len]);
            rest = tail;
        }
        Ok(())
    }
}

/// Whether a master may set `variable` to `value` by what the model
/// description declares: its causality, its variability (`initializing`:
/// before `<api>ExitInitializationMode`, where fixed parameters may change) and
/// its range; the function names in messages are the front end's (`ctx`).
/// Every FMU of the layer checks this first; a model adds the checks of its
/// own physics after it.
pub fn check_set(
    variable: &Variable,
    value: f64,
    initializing: bool,
    ctx: &Context,
) -> Result<(), String> {
    let name = variable.name;
    match variable.causality {
        Causality::Output => return Err(format!("{name} is an output and cannot be set")),
        Causality::CalculatedParameter | Causality::Local => {
            return Err(format!("{name} is computed by the FMU and cannot be set"))
        }
        Causality::Independent => return Err(format!("{name} is the independent variable")),
        Causality::Parameter if variable.variability == Variability::Fixed && !initializing => {
            return Err(format!(
                "{name} is a fixed parameter: set it before {} (or call {} first)",
                ctx.function("ExitInitializationMode"),
                ctx.function("Reset")
            ));
        }
        _ => {}
    }
    let (lo, hi) =
        (variable.min.unwrap_or(f64::NEG_INFINITY), variable.max.unwrap_or(f64::INFINITY));
    if !value.is_finite() {
        return Err(format!(
            "{name} = {value} is not a finite number; allowed: finite values in [{lo}, {hi}]"
        ));
    }
    if value < lo || value > hi {
        return Err(format!("{name} = {} is outside its range [{lo}, {hi}]", Num(value)));
    }
    Ok(())
}

/// Why `variable` cannot be set to `value` now, if it cannot: what its declaration says
/// ([`check_set`]; fixed parameters until initialization is done), then the model's own rules
/// (`own`), then Model Exchange's continuous-time mode, in which only the continuous inputs
/// change.
pub fn settable(
    ctx: &Context,
    variable: &Variable,
    value: f64,
    own: impl FnOnce(&Variable, f64) -> Result<(), String>,
) -> Result<(), String> {
    let initializing =
        matches!(ctx.phase, Phase::Instantiated | Phase::Configuration | Phase::Initialization);
    check_set(variable, value, initializing, ctx)?;
    own(variable, value)?;
    if ctx.phase == Phase::ContinuousTime && variable.causality != Causality::Input {
        return Err(format!(
            "{} can be set in event mode only ({}): in continuous-time \
             mode only the continuous inputs change",
            variable.name,
            ctx.function("EnterEventMode")
        ));
    }
    Ok(())
}

/// Indices into `variables` of the scalars `vrs` of `kind` once `check` accepted each of
/// `values` (the first refusal, in order, is the error): a Set changes nothing before every
/// value is checked.
pub fn resolve_checked(
    variables: &[Variable],
    kind: Kind,
    vrs: &[u32],
    values: &[f64],
    mut check: impl FnMut(&Variable, f64) -> Result<(), String>,
) -> FmiResult<Vec<usize>> {
    let indices = resolve(variables, kind, vrs).map_err(FmiError::error)?;
    for (&i, &value) in indices.iter().zip(values) {
        check(&variables[i], value).map_err(FmiError::error)?;
    }
    Ok(indices)
}

/// Copies `value(i)` for the variables `indices` of `variables` to `out`, unless one is NaN:
/// a value the model leaves undefined (e.g. a phase `2 pi f t` that overflows) for the current
/// inputs and parameters at time `t`, refused naming the variable (nothing is copied).
pub fn write_defined(
    ctx: &Context,
    variables: &[Variable],
    indices: &[usize],
    value: impl Fn(usize) -> f64,
    t: f64,
    out: &mut [f64],
) -> FmiResult {
    if let Some(&i) = indices.iter().find(|&&i| value(i).is_nan()) {
        return Err(FmiError::error(format!(
            "{} is undefined (NaN) at t = {} s for the current inputs and parameters; \
             change them (e.g. smaller values) or call {}",
            variables[i].name,
            Num(t),
            ctx.function("Reset")
        )));
    }
    for (o, &i) in out.iter_mut().zip(indices) {
        *o = value(i);
    }
    Ok(())
}

/// `Ok` when an array of `n` elements (`what` of a call: `nx`, `ni`) has the model's current
/// count `expected`; the message adds `counts`, what the model's counts follow from.
pub fn check_count(
    n: usize,
    expected: usize,
    what: &str,
    counts: impl Fn() -> String,
) -> FmiResult {
    if n == expected {
        return Ok(());
    }
    Err(FmiError::error(format!("{what} = {n}, but this instance has {expected} ({})", counts())))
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

/// The first time derivatives of the Real outputs `vrs` of `variables` (orders `orders`,
/// order 1 only; `max_order`: `maxOutputDerivativeOrder` for the message), from
/// `derivative()`: the derivatives by variable and their time.
pub fn output_derivatives(
    variables: &[Variable],
    vrs: &[u32],
    orders: &[i32],
    out: &mut [f64],
    max_order: u32,
    derivative: impl FnOnce() -> FmiResult<(Vec<f64>, f64)>,
) -> FmiResult {
    let indices = of_causality(variables, vrs, &[Causality::Output], "vr:")?;
    if let Some((&order, &i)) = orders.iter().zip(&indices).find(|(&o, _)| o != 1) {
        return Err(FmiError::error(format!(
            "order {order} for {}: this FMU provides the first time derivative of its \
             outputs only (order = 1; maxOutputDerivativeOrder = {max_order})",
            variables[i].name
        )));
    }
    let (by_index, t) = derivative()?;
    write_derivatives(variables, &by_index, &indices, out, t)
}

/// `dvUnknown = d(unknowns)/d(knowns) dvKnown` for the Real outputs of `variables` as
/// unknowns (in Initialization Mode also the calculated parameters) and `inputs` (value
/// reference, name) as knowns (a known listed twice adds its seeds): `derivative(direction,
/// initial)` gives the derivatives by variable in the direction of the inputs (one seed
/// per input) and their time.
#[allow(clippy::too_many_arguments)]
pub fn directional_derivative(
    ctx: &Context,
    variables: &[Variable],
    inputs: &[(u32, &str)],
    unknowns: &[u32],
    knowns: &[u32],
    seed: &[f64],
    out: &mut [f64],
    derivative: impl FnOnce(&[f64], bool) -> FmiResult<(Vec<f64>, f64)>,
) -> FmiResult {
    let initial = ctx.phase == Phase::Initialization;
    let unknown_kinds: &[Causality] = if initial {
        &[Causality::Output, Causality::CalculatedParameter]
    } else {
        &[Causality::Output]
    };
    let indices = of_causality(variables, unknowns, unknown_kinds, "unknown:")?;
    let mut direction = vec![0.0; inputs.len()];
    for (&r, &s) in knowns.iter().zip(seed) {
        let Some(k) = inputs.iter().position(|&(v, _)| v == r) else {
            return Err(FmiError::error(format!(
                "known: value reference {r} is not an input; the knowns are the inputs {} \
                 (derivatives with respect to parameters are not provided)",
                list_inputs(inputs)
            )));
        };
        if !s.is_finite() {
            return Err(FmiError::error(format!(
                "dvKnown for {} = {} is not a finite number",
                inputs[k].1,
                Num(s)
            )));
        }
        direction[k] += s;
    }
    let (by_index, t) = derivative(&direction, initial)?;
    write_derivatives(variables, &by_index, &indices, out, t)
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

// ------------------------------------------------------------ the description with arrays

/// A variable that the description with arrays ([`Layout::Arrays`]) declares beyond the
/// scalars it keeps of the table: an array, sized by the structural parameter, or a scalar
/// only that description declares. The model computes its values from `quantity`, what it
/// holds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Array<Q: 'static> {
    pub name: &'static str,
    pub vr: u32,
    /// Sized by the structural parameter (else one value).
    pub array: bool,
    /// `causality = output`.
    pub output: bool,
    /// The `nominal` attribute of its elements (1 where it has none).
    pub nominal: f64,
    pub quantity: Q,
}

/// The description with arrays of a model whose generated table ([`Variable`]s) is its
/// description with scalars ([`Layout::Scalars`]), generated with the table by the build
/// script: what it declares beyond the table's scalars, and which of them it does not keep.
#[derive(Debug)]
pub struct Arrays<Q: 'static> {
    /// The table (the description with scalars).
    pub scalars: &'static [Variable],
    /// Value reference of the independent variable `time` (declared with arrays only).
    pub time: u32,
    /// Value reference of the structural parameter that sizes the arrays: an Integer of the
    /// table, a `UInt64` with arrays.
    pub dimension: Option<u32>,
    /// The arrays and the other variables declared with arrays only, but `time`.
    pub variables: &'static [Array<Q>],
    /// The Real scalars of the table that are array elements with arrays (not declared there).
    pub elements: &'static [u32],
    /// The continuous states with arrays, in the order of the state vector: the table's
    /// scalar states and [`Self::variables`].
    pub states: &'static [u32],
}

/// A `Float64` variable of a description.
#[derive(Debug, PartialEq)]
pub enum Float64<Q: 'static> {
    /// A Real scalar of the table (with scalars: any value reference, which the table then
    /// resolves or refuses).
    Scalar,
    /// The independent variable `time`.
    Time,
    /// One of [`Arrays::variables`].
    Other(&'static Array<Q>),
}

impl<Q> Clone for Float64<Q> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<Q> Copy for Float64<Q> {}

/// The message for a master that sets `time` in a model of capabilities `c`.
pub fn time_is_independent(ctx: &Context, c: &Capabilities) -> String {
    let through = match (c.model_exchange, c.co_simulation) {
        (true, true) => format!(
            "{} (Model Exchange) or {} (Co-Simulation)",
            ctx.function("SetTime"),
            ctx.function("DoStep")
        ),
        (true, false) => ctx.function("SetTime"),
        _ => ctx.function("DoStep"),
    };
    format!("time is the independent variable: it advances through {through}")
}

impl<Q> Arrays<Q> {
    /// The `Float64` variable with value reference `vr` of the description of `layout`, if
    /// there is one.
    pub fn float64(&self, layout: Layout, vr: u32) -> Option<Float64<Q>> {
        if layout == Layout::Scalars {
            return Some(Float64::Scalar);
        }
        if let Some(a) = self.variables.iter().find(|a| a.vr == vr) {
            return Some(Float64::Other(a));
        }
        if vr == self.time {
            return Some(Float64::Time);
        }
        self.scalar(Kind::Real, vr).map(|_| Float64::Scalar)
    }

    /// Index into the table of its scalar of `kind` with value reference `vr` that the
    /// description with arrays keeps (not an array element).
    pub fn scalar(&self, kind: Kind, vr: u32) -> Option<usize> {
        let element = kind == Kind::Real && self.elements.contains(&vr);
        index_in(self.scalars, kind, vr).filter(|_| !element)
    }

    /// Whether the description of `layout` declares every one of `vrs` as a scalar of type
    /// `ty` (the table's kind `kind`), else the first that it does not: with arrays, the
    /// structural parameter is a UInt64 and array elements are no scalars. With scalars, the
    /// table decides.
    pub fn undeclared(&self, layout: Layout, ty: VarType, kind: Kind, vrs: &[u32]) -> Option<u32> {
        let declared = |r: u32| match ty {
            VarType::UInt64 => Some(r) == self.dimension,
            _ => {
                let dimension = kind == Kind::Integer && Some(r) == self.dimension;
                self.scalar(kind, r).is_some() && !dimension
            }
        };
        match layout {
            Layout::Scalars => None,
            Layout::Arrays => vrs.iter().copied().find(|&r| !declared(r)),
        }
    }

    /// Size and role of the variable `r` of type `ty` in the description of `layout`, the
    /// arrays of `size` elements (for the front end's checks of `nValues` and of the modes).
    pub fn variable_info(
        &self,
        layout: Layout,
        ty: VarType,
        r: u32,
        size: usize,
    ) -> Option<VariableInfo> {
        let declared = |kind| self.undeclared(layout, ty, kind, &[r]).is_none();
        match ty {
            VarType::Float64 => match self.float64(layout, r)? {
                Float64::Other(a) if a.array => Some(VariableInfo::array(size)),
                _ => Some(VariableInfo::SCALAR),
            },
            VarType::UInt64 => (Some(r) == self.dimension).then_some(VariableInfo {
                count: 1,
                structural_parameter: Some(Variability::Fixed),
            }),
            VarType::Int32 => declared(Kind::Integer).then_some(VariableInfo::SCALAR),
            VarType::Boolean => declared(Kind::Boolean).then_some(VariableInfo::SCALAR),
            _ => None,
        }
    }

    /// Get Float64: the table's scalars through [`F64Scalars::get_f64`] (one call), then
    /// `time` and the other variables from `value` (the front end checked `nValues` against
    /// the sizes of [`Self::variable_info`]).
    pub fn get_float64<M: F64Scalars>(
        &self,
        model: &mut M,
        ctx: &Context,
        vrs: &[u32],
        out: &mut [f64],
        mut value: impl FnMut(&mut M, Float64<Q>) -> FmiResult<Vec<f64>>,
    ) -> FmiResult {
        let split = Split::new(vrs, |r| match self.float64(ctx.layout, r) {
            None => Err(not_a(ctx, VarType::Float64, r)),
            Some(Float64::Scalar) => Ok(None),
            Some(v) => Ok(Some(v)),
        })?;
        if split.scalars_only() {
            return model.get_f64(ctx, Kind::Real, vrs, out);
        }
        let scalars = split.scalars();
        let mut values = vec![0.0; scalars.len()];
        model.get_f64(ctx, Kind::Real, &scalars, &mut values)?;
        split.try_fill(values, out, |&v| value(model, v))
    }

    /// Set Float64: `time`, the continuous states and the computed variables of the
    /// description with arrays are refused, the table's scalars set through
    /// [`F64Scalars::set_f64`].
    pub fn set_float64<M: F64Scalars + Model>(
        &self,
        model: &mut M,
        ctx: &Context,
        vrs: &[u32],
        values: &[f64],
    ) -> FmiResult {
        for &r in vrs {
            let variable = self.float64(ctx.layout, r);
            let why = match variable.ok_or_else(|| not_a(ctx, VarType::Float64, r))? {
                Float64::Scalar => continue,
                Float64::Time => time_is_independent(ctx, &M::CAPABILITIES),
                Float64::Other(a) if self.states.contains(&a.vr) => format!(
                    "{} is a continuous state: it cannot be set by {} (its start follows \
                     from the parameters; in Model Exchange use {})",
                    a.name,
                    ctx.function("SetFloat64"),
                    ctx.function("SetContinuousStates")
                ),
                Float64::Other(a) => format!("{} is computed by the FMU and cannot be set", a.name),
            };
            return Err(FmiError::error(why));
        }
        model.set_f64(ctx, Kind::Real, vrs, values)
    }

    /// `Ok(Some(array))` for an array, `Ok(None)` for a scalar `Float64` output candidate (an
    /// error for `time`, the other scalars of the description with arrays and unknown
    /// references).
    fn output_array(&self, ctx: &Context, r: u32) -> FmiResult<Option<&'static Array<Q>>> {
        match self.float64(ctx.layout, r) {
            Some(Float64::Other(a)) if a.array => Ok(Some(a)),
            Some(Float64::Scalar) => Ok(None),
            Some(_) => Err(FmiError::error(format!(
                "value reference {r} is not an output of this FMU (see ModelStructure in the {} \
                 modelDescription.xml)",
                ctx.standard()
            ))),
            None => Err(not_a(ctx, VarType::Float64, r)),
        }
    }

    /// Output derivatives of the scalar outputs only (`scalars`, after every reference is
    /// checked): arrays are refused.
    pub fn output_derivatives(
        &self,
        ctx: &Context,
        vrs: &[u32],
        scalars: impl FnOnce() -> FmiResult,
    ) -> FmiResult {
        for &r in vrs {
            if let Some(a) = self.output_array(ctx, r)? {
                let outputs: Vec<&str> = (self.scalars.iter())
                    .filter(|v| v.causality == Causality::Output)
                    .filter(|v| v.kind == Kind::Real && self.scalar(Kind::Real, v.vr).is_some())
                    .map(|v| v.name)
                    .collect();
                return Err(FmiError::error(format!(
                    "{} is an array: {} provides the derivatives of the scalar outputs ({}) only",
                    a.name,
                    ctx.function("GetOutputDerivatives"),
                    outputs.join(", ")
                )));
            }
        }
        scalars()
    }

    /// Directional derivative with output arrays among the unknowns: the scalars' by one call
    /// of `scalars(unknowns, sensitivity)`, each array's from `array`.
    pub fn directional_derivative(
        &self,
        ctx: &Context,
        unknowns: &[u32],
        sensitivity: &mut [f64],
        scalars: impl FnOnce(&[u32], &mut [f64]) -> FmiResult,
        array: impl FnMut(&&'static Array<Q>) -> Vec<f64>,
    ) -> FmiResult {
        let split = Split::new(unknowns, |r| match self.output_array(ctx, r)? {
            Some(a) if !a.output => Err(FmiError::error(format!(
                "unknown: {} is not an output (the unknowns are the outputs)",
                a.name
            ))),
            array => Ok(array),
        })?;
        if split.scalars_only() {
            return scalars(unknowns, sensitivity);
        }
        let scalar_unknowns = split.scalars();
        let mut values = vec![0.0; scalar_unknowns.len()];
        scalars(&scalar_unknowns, &mut values)?;
        split.fill(values, sensitivity, array);
        Ok(())
    }

    /// The `nominal` attributes of the continuous states of the description of `layout`
    /// (`states`: the table's), the arrays of `size` elements.
    pub fn state_nominals(
        &self,
        layout: Layout,
        states: &[ContinuousState],
        size: usize,
    ) -> Vec<f64> {
        if layout == Layout::Scalars {
            return states.iter().map(|s| s.nominal).collect();
        }
        let mut out = Vec::new();
        for &r in self.states {
            match self.variables.iter().find(|a| a.vr == r) {
                Some(a) => out.extend(std::iter::repeat_n(a.nominal, size)),
                None => {
                    let state = states.iter().find(|s| s.vr == r);
                    out.push(state.expect("a scalar state is one of the table's").nominal);
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Silent;
    impl crate::model::Events for Silent {
        fn event(&self, _: &str) {}
    }

    #[test]
    fn sets_follow_causality_variability_and_range() {
        let [u, k, y] = &crate::model_description::tests::VARIABLES;
        let ctx = crate::model::Context {
            events: &Silent,
            interface: crate::interface::Interface::CoSimulation,
            layout: crate::model::Layout::Scalars,
            phase: crate::model::Phase::Step,
            early_return_allowed: false,
            spelling: &crate::fmi2::instance::SPELLING,
        };
        let ctx = &ctx;
        assert_eq!(check_set(u, -1.0, false, ctx), Ok(()));
        assert!(check_set(u, -1.5, false, ctx)
            .unwrap_err()
            .contains("u = -1.5 is outside its range [-1, inf]"));
        assert!(check_set(u, f64::NAN, true, ctx)
            .unwrap_err()
            .contains("u = NaN is not a finite number"));
        assert_eq!(check_set(k, 5.0, true, ctx), Ok(()));
        let e = check_set(k, 5.0, false, ctx).unwrap_err();
        assert!(
            e.contains("k is a fixed parameter: set it before fmi2ExitInitializationMode"),
            "{e}"
        );
        assert!(check_set(k, 6.0, true, ctx).unwrap_err().contains("[-inf, 5]"));
        assert!(check_set(y, 0.0, true, ctx)
            .unwrap_err()
            .contains("y is an output and cannot be set"));
    }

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

    #[test]
    fn a_description_with_arrays_declares_its_variables_beside_the_table() {
        const fn var(name: &'static str, vr: u32, kind: Kind, causality: Causality) -> Variable {
            let variability = Variability::Continuous;
            Variable { name, vr, kind, causality, variability, start: None, min: None, max: None }
        }
        static SCALARS: [Variable; 4] = [
            var("u", 0, Kind::Real, Causality::Input),
            var("n", 1, Kind::Integer, Causality::Parameter),
            var("y[1]", 5, Kind::Real, Causality::Output),
            var("phi", 2, Kind::Real, Causality::Output),
        ];
        static ARRAYS: [Array<u8>; 2] = [
            Array { name: "y", vr: 10, array: true, output: true, nominal: 2.0, quantity: 7 },
            Array { name: "z", vr: 11, array: false, output: false, nominal: 1.0, quantity: 8 },
        ];
        let arrays = Arrays {
            scalars: &SCALARS,
            time: 99,
            dimension: Some(1),
            variables: &ARRAYS,
            elements: &[5],
            states: &[2, 10],
        };
        assert_eq!(arrays.float64(Layout::Arrays, 10), Some(Float64::Other(&ARRAYS[0])));
        assert_eq!(arrays.float64(Layout::Arrays, 99), Some(Float64::Time));
        assert_eq!(arrays.float64(Layout::Arrays, 0), Some(Float64::Scalar));
        assert_eq!(arrays.float64(Layout::Arrays, 5), None, "an element");
        assert_eq!(arrays.float64(Layout::Scalars, 5), Some(Float64::Scalar));
        assert_eq!(arrays.undeclared(Layout::Arrays, VarType::UInt64, Kind::Integer, &[1]), None);
        assert_eq!(arrays.undeclared(Layout::Arrays, VarType::Int32, Kind::Integer, &[1]), Some(1));
        assert_eq!(arrays.undeclared(Layout::Scalars, VarType::Int32, Kind::Integer, &[1]), None);
        let info = |vr| arrays.variable_info(Layout::Arrays, VarType::Float64, vr, 3);
        assert_eq!(
            (info(10), info(11)),
            (Some(VariableInfo::array(3)), Some(VariableInfo::SCALAR))
        );
        let states = [ContinuousState { vr: 2, derivative_vr: 3, nominal: 4.0 }];
        assert_eq!(arrays.state_nominals(Layout::Arrays, &states, 2), [4.0, 2.0, 2.0]);
        assert_eq!(arrays.state_nominals(Layout::Scalars, &states, 2), [4.0]);
    }
}
