//! The numbers the model's kinematics and fibre law are written over: `f64`,
//! a forward-mode dual number that carries one directional derivative
//! along with the value, or two `f64` lanes (the two fibres at once).
//!
//! A [`Dual`] `v + d ε` with `ε² = 0` obeys `f(v + d ε) = f(v) + f'(v) d ε`
//! for every smooth `f`, so evaluating a function on duals whose `d` parts
//! are a direction `δ` of its arguments yields the exact (to rounding)
//! derivative `J δ` in the `d` part of the result. The simulation evaluates
//! its outputs with `f64`, their time derivatives and their partial
//! derivatives with respect to the inputs with [`Dual`]: one code path, so
//! the derivatives are those of the values returned.
//!
//! The rules (`a = a_v + a_d ε`, `b` alike):
//!
//! ```text
//! a ± b = (a_v ± b_v) + (a_d ± b_d) ε        a b = a_v b_v + (a_d b_v + a_v b_d) ε
//! a / b = a_v/b_v + (a_d − (a_v/b_v) b_d)/b_v ε
//! √a = √a_v + a_d/(2 √a_v) ε                 sin a = sin a_v + cos a_v a_d ε
//! cos a = cos a_v − sin a_v a_d ε
//! ```
//!
//! Branches (slack or taut) are chosen on the value part only: the result is
//! the derivative of the branch that produced the value.

use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub};

/// The arithmetic of the fibre geometry ([`super::fibre::Element`]) and the
/// segment law: the field operations and the square root, lane by lane for
/// [`Lanes`]. Operations with a plain `f64` take it as a constant.
pub trait Real:
    Copy
    + std::fmt::Debug
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
{
    /// The constant `v` (no derivative; in every lane).
    fn constant(v: f64) -> Self;
    /// The square root (correctly rounded in each lane).
    fn sqrt(self) -> Self;
}

/// A real number type the physics can be evaluated over: one number with
/// a value to branch on. For `f64` every method is the plain operation, so
/// generic code compiles to the same instructions.
pub trait Scalar: Real {
    /// The value part.
    fn value(self) -> f64;
    fn sin_cos(self) -> (Self, Self);
    /// Zero, derivative included: a shortcut taken on it must not drop a
    /// derivative.
    fn is_zero(self) -> bool;
}

impl Real for f64 {
    #[inline]
    fn constant(v: f64) -> Self {
        v
    }
    #[inline]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
}

impl Scalar for f64 {
    #[inline]
    fn value(self) -> f64 {
        self
    }
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        super::chain::sin_cos(self)
    }
    #[inline]
    fn is_zero(self) -> bool {
        self == 0.0
    }
}

/// A forward-mode dual number `value + deriv ε`, `ε² = 0`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Dual {
    pub value: f64,
    pub deriv: f64,
}

impl Dual {
    pub fn new(value: f64, deriv: f64) -> Self {
        Self { value, deriv }
    }
}

impl Real for Dual {
    fn constant(v: f64) -> Self {
        Self::new(v, 0.0)
    }
    fn sqrt(self) -> Self {
        let s = self.value.sqrt();
        Self::new(s, self.deriv / (2.0 * s))
    }
}

impl Scalar for Dual {
    fn value(self) -> f64 {
        self.value
    }
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = self.value.sin_cos();
        (Self::new(s, c * self.deriv), Self::new(c, -s * self.deriv))
    }
    fn is_zero(self) -> bool {
        self.value == 0.0 && self.deriv == 0.0
    }
}

impl Add for Dual {
    type Output = Self;
    fn add(self, b: Self) -> Self {
        Self::new(self.value + b.value, self.deriv + b.deriv)
    }
}

impl Sub for Dual {
    type Output = Self;
    fn sub(self, b: Self) -> Self {
        Self::new(self.value - b.value, self.deriv - b.deriv)
    }
}

impl Mul for Dual {
    type Output = Self;
    fn mul(self, b: Self) -> Self {
        Self::new(self.value * b.value, self.deriv * b.value + self.value * b.deriv)
    }
}

impl Div for Dual {
    type Output = Self;
    fn div(self, b: Self) -> Self {
        let q = self.value / b.value;
        Self::new(q, (self.deriv - q * b.deriv) / b.value)
    }
}

impl Neg for Dual {
    type Output = Self;
    fn neg(self) -> Self {
        Self::new(-self.value, -self.deriv)
    }
}

impl AddAssign for Dual {
    fn add_assign(&mut self, b: Self) {
        *self = *self + b;
    }
}

impl Add<f64> for Dual {
    type Output = Self;
    fn add(self, b: f64) -> Self {
        Self::new(self.value + b, self.deriv)
    }
}

impl Sub<f64> for Dual {
    type Output = Self;
    fn sub(self, b: f64) -> Self {
        Self::new(self.value - b, self.deriv)
    }
}

impl Mul<f64> for Dual {
    type Output = Self;
    fn mul(self, b: f64) -> Self {
        Self::new(self.value * b, self.deriv * b)
    }
}

/// Two `f64` lanes, every operation lane by lane: the same IEEE operation in
/// each lane as on one `f64`, so a lane's result is bit for bit that of the
/// scalar code (the compiler emits one two-lane instruction for both).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Lanes(pub [f64; 2]);

impl Lanes {
    /// `f` on each lane.
    #[inline(always)]
    fn map(self, f: impl Fn(f64) -> f64) -> Self {
        Self([f(self.0[0]), f(self.0[1])])
    }

    /// `f` on each pair of lanes.
    #[inline(always)]
    fn zip(self, b: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        Self([f(self.0[0], b.0[0]), f(self.0[1], b.0[1])])
    }
}

impl Real for Lanes {
    #[inline(always)]
    fn constant(v: f64) -> Self {
        Self([v; 2])
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        self.map(f64::sqrt)
    }
}

/// The operators of [`Lanes`], lane by lane, with `Lanes` and with `f64`.
macro_rules! lane_operators {
    ($($op:ident $method:ident),*) => {$(
        impl $op for Lanes {
            type Output = Self;
            #[inline(always)]
            fn $method(self, b: Self) -> Self {
                self.zip(b, |a, b| a.$method(b))
            }
        }
        impl $op<f64> for Lanes {
            type Output = Self;
            #[inline(always)]
            fn $method(self, b: f64) -> Self {
                self.map(|a| a.$method(b))
            }
        }
    )*};
}

lane_operators!(Add add, Sub sub, Mul mul, Div div);

impl Neg for Lanes {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        self.map(|a| -a)
    }
}

impl AddAssign for Lanes {
    #[inline(always)]
    fn add_assign(&mut self, b: Self) {
        *self = *self + b;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A function of the kind the model evaluates: lengths, angles, quotients.
    fn f<S: Scalar>(x: S) -> S {
        let (s, c) = (x * 3.0).sin_cos();
        (x * x + 1.0).sqrt() * s / (c + 2.0) - x
    }

    #[test]
    fn dual_part_is_the_derivative() {
        let (x, h) = (0.7, 1e-5);
        let d = f(Dual::new(x, 1.0)).deriv;
        // Central difference: truncation ~ h² f'''/6 ~ 1e-9, rounding ~ 1e-16/h.
        let fd = (f(x + h) - f(x - h)) / (2.0 * h);
        assert!((d - fd).abs() < 1e-8, "{d} vs {fd}");
        assert_eq!(f(Dual::new(x, 1.0)).value, f(x), "the value is the f64 evaluation");
        assert!((f(Dual::new(x, 2.5)).deriv - 2.5 * d).abs() < 1e-14, "linear in the seed");
    }

    #[test]
    fn zero_with_a_derivative_is_not_zero() {
        assert!(Dual::new(0.0, 0.0).is_zero() && !Dual::new(0.0, 1.0).is_zero());
    }
}
