//! The scalar the formulation is written over (Pinocchio's way: its algorithms are templated on
//! `Scalar`, and its code generation runs the same code over a symbolic type).
//!
//! Every equation of the model (joints, kinematics, mass matrix, force elements, tyres, outputs)
//! is one function generic over `S: Scalar`. The generic solver runs it with `f64`; the
//! compiler runs it with its traced scalar (`vdyn-gen`'s `Sym`), which records each operation
//! into the plan instead of computing it, folding constants and exact zeros on the way.
//!
//! What the trait offers is what both can do: arithmetic (also with plain `f64` constants on
//! the right), the transcendental functions the formulation and the Magic Formula use, and
//! *selects* in place of branches on values (`if x > 0 { a } else { b }` is
//! `x.select_positive(a, b)`): a traced scalar has no value to branch on, so a branch on a
//! value must be a select, and both arms are computed. Branches on the *structure* of a model
//! (which joint kind, whether a switch in a `.tir` file is on) stay ordinary `if`s on `f64`
//! model data or on [`Scalar::as_constant`].

use std::fmt::Debug;
use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// A real scalar of the formulation: `f64`, or the compiler's traced scalar.
pub trait Scalar:
    Copy
    + Debug
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
    + DivAssign
{
    /// A constant known when the code is written (or traced).
    fn constant(c: f64) -> Self;

    fn zero() -> Self {
        Self::constant(0.0)
    }

    fn one() -> Self {
        Self::constant(1.0)
    }

    /// The value, when it is known now: always for `f64`; for a traced scalar only when it has
    /// folded to a constant. For decisions on structure (skip an exact zero), never on values
    /// that vary at run time.
    fn as_constant(self) -> Option<f64>;

    /// `true` when the value is known to be exactly zero (`0.0` or `-0.0`).
    fn is_zero(self) -> bool {
        self.as_constant() == Some(0.0)
    }

    fn sin(self) -> Self;
    fn cos(self) -> Self;
    fn tan(self) -> Self;
    fn atan(self) -> Self;
    /// `atan2(self, x)`: the angle of the point `(x, self)`.
    fn atan2(self, x: Self) -> Self;
    fn sqrt(self) -> Self;
    fn exp(self) -> Self;
    fn ln(self) -> Self;
    fn abs(self) -> Self;
    /// `self^e`.
    fn powf(self, e: Self) -> Self;

    /// `acos(self)` for `self` in [-1, 1] (the Magic Formula's turn-slip moment shape).
    fn acos(self) -> Self {
        ((Self::one() - self) * (Self::one() + self))
            .sqrt()
            .atan2(self)
    }

    /// √(self² + other²) (the speed of a tyre's contact centre; `f64::hypot` on `f64`).
    fn hypot(self, other: Self) -> Self {
        (self * self + other * other).sqrt()
    }

    /// `log10(self)` (the MF 5.2 contact-length default).
    fn log10(self) -> Self {
        self.ln() / std::f64::consts::LN_10
    }

    /// The real cube root (the MF 6.1 contact width).
    fn cbrt(self) -> Self {
        let root = self.abs().powf(Self::constant(1.0 / 3.0));
        self.select_less(Self::zero(), -root, root)
    }

    /// `if self > 0 { a } else { b }`, both arms evaluated (`NaN` selects `b`).
    fn select_positive(self, a: Self, b: Self) -> Self;

    /// `if self < other { a } else { b }`.
    fn select_less(self, other: Self, a: Self, b: Self) -> Self {
        (other - self).select_positive(a, b)
    }

    /// [`Scalar::select_less`] with the arms computed on demand: `f64` computes only the arm
    /// it takes (an expensive arm of a rarely taken branch costs nothing), a traced scalar
    /// both.
    fn select_less_with(
        self,
        other: Self,
        a: impl FnOnce() -> Self,
        b: impl FnOnce() -> Self,
    ) -> Self {
        self.select_less(other, a(), b())
    }

    /// The larger of two values (`f64::max` for finite values).
    fn max(self, other: Self) -> Self {
        (self - other).select_positive(self, other)
    }

    /// The smaller of two values (`f64::min` for finite values).
    fn min(self, other: Self) -> Self {
        (other - self).select_positive(self, other)
    }

    /// `self · self`.
    fn squared(self) -> Self {
        self * self
    }
}

impl Scalar for f64 {
    #[inline(always)]
    fn constant(c: f64) -> f64 {
        c
    }

    #[inline(always)]
    fn as_constant(self) -> Option<f64> {
        Some(self)
    }

    #[inline(always)]
    fn sin(self) -> f64 {
        f64::sin(self)
    }

    #[inline(always)]
    fn cos(self) -> f64 {
        f64::cos(self)
    }

    #[inline(always)]
    fn tan(self) -> f64 {
        f64::tan(self)
    }

    #[inline(always)]
    fn atan(self) -> f64 {
        f64::atan(self)
    }

    #[inline(always)]
    fn atan2(self, x: f64) -> f64 {
        f64::atan2(self, x)
    }

    #[inline(always)]
    fn sqrt(self) -> f64 {
        f64::sqrt(self)
    }

    #[inline(always)]
    fn exp(self) -> f64 {
        f64::exp(self)
    }

    #[inline(always)]
    fn ln(self) -> f64 {
        f64::ln(self)
    }

    #[inline(always)]
    fn abs(self) -> f64 {
        f64::abs(self)
    }

    #[inline(always)]
    fn powf(self, e: f64) -> f64 {
        f64::powf(self, e)
    }

    #[inline(always)]
    fn acos(self) -> f64 {
        f64::acos(self)
    }

    #[inline(always)]
    fn hypot(self, other: f64) -> f64 {
        f64::hypot(self, other)
    }

    #[inline(always)]
    fn log10(self) -> f64 {
        f64::log10(self)
    }

    #[inline(always)]
    fn cbrt(self) -> f64 {
        f64::cbrt(self)
    }

    #[inline(always)]
    fn select_positive(self, a: f64, b: f64) -> f64 {
        if self > 0.0 {
            a
        } else {
            b
        }
    }

    // f64 keeps its own comparisons (the default through a difference is the same for finite
    // values; these also agree for infinities).
    #[inline(always)]
    fn select_less(self, other: f64, a: f64, b: f64) -> f64 {
        if self < other {
            a
        } else {
            b
        }
    }

    #[inline(always)]
    fn select_less_with(self, other: f64, a: impl FnOnce() -> f64, b: impl FnOnce() -> f64) -> f64 {
        if self < other {
            a()
        } else {
            b()
        }
    }

    #[inline(always)]
    fn max(self, other: f64) -> f64 {
        f64::max(self, other)
    }

    #[inline(always)]
    fn min(self, other: f64) -> f64 {
        f64::min(self, other)
    }
}

#[cfg(test)]
mod tests {
    use super::Scalar;

    fn generic_polynomial<S: Scalar>(x: S) -> S {
        (x * 2.0 + 1.0) * x - S::constant(3.0)
    }

    #[test]
    fn f64_runs_generic_code_as_plain_arithmetic() {
        assert_eq!(generic_polynomial(2.0_f64), 7.0);
        assert_eq!(Scalar::max(2.0_f64, -1.0), 2.0);
        assert_eq!(Scalar::min(2.0_f64, -1.0), -1.0);
        assert_eq!(1.0_f64.select_less(2.0, 10.0, 20.0), 10.0);
        assert_eq!(
            3.0_f64.select_less_with(2.0, || unreachable!(), || 20.0),
            20.0
        );
        assert_eq!((-1.0_f64).select_positive(10.0, 20.0), 20.0);
        assert_eq!(f64::NAN.select_positive(10.0, 20.0), 20.0);
        assert!(0.0_f64.is_zero() && (-0.0_f64).is_zero() && !1e-300_f64.is_zero());
    }

    /// A scalar with only the required methods: the provided ones run their defaults (what a
    /// traced scalar gets unless it overrides them).
    #[derive(Debug, Clone, Copy)]
    struct Minimal(f64);

    macro_rules! minimal_op {
        ($tr:ident, $f:ident, $atr:ident, $af:ident, $op:tt) => {
            impl std::ops::$tr for Minimal {
                type Output = Minimal;
                fn $f(self, o: Minimal) -> Minimal {
                    Minimal(self.0 $op o.0)
                }
            }
            impl std::ops::$tr<f64> for Minimal {
                type Output = Minimal;
                fn $f(self, o: f64) -> Minimal {
                    Minimal(self.0 $op o)
                }
            }
            impl std::ops::$atr for Minimal {
                fn $af(&mut self, o: Minimal) {
                    self.0 = self.0 $op o.0;
                }
            }
        };
    }
    minimal_op!(Add, add, AddAssign, add_assign, +);
    minimal_op!(Sub, sub, SubAssign, sub_assign, -);
    minimal_op!(Mul, mul, MulAssign, mul_assign, *);
    minimal_op!(Div, div, DivAssign, div_assign, /);

    impl std::ops::Neg for Minimal {
        type Output = Minimal;
        fn neg(self) -> Minimal {
            Minimal(-self.0)
        }
    }

    impl Scalar for Minimal {
        fn constant(c: f64) -> Minimal {
            Minimal(c)
        }
        fn as_constant(self) -> Option<f64> {
            Some(self.0)
        }
        fn sin(self) -> Minimal {
            Minimal(self.0.sin())
        }
        fn cos(self) -> Minimal {
            Minimal(self.0.cos())
        }
        fn tan(self) -> Minimal {
            Minimal(self.0.tan())
        }
        fn atan(self) -> Minimal {
            Minimal(self.0.atan())
        }
        fn atan2(self, x: Minimal) -> Minimal {
            Minimal(self.0.atan2(x.0))
        }
        fn sqrt(self) -> Minimal {
            Minimal(self.0.sqrt())
        }
        fn exp(self) -> Minimal {
            Minimal(self.0.exp())
        }
        fn ln(self) -> Minimal {
            Minimal(self.0.ln())
        }
        fn abs(self) -> Minimal {
            Minimal(self.0.abs())
        }
        fn powf(self, e: Minimal) -> Minimal {
            Minimal(self.0.powf(e.0))
        }
        fn select_positive(self, a: Minimal, b: Minimal) -> Minimal {
            if self.0 > 0.0 {
                a
            } else {
                b
            }
        }
    }

    #[test]
    fn provided_functions_agree_with_libm() {
        let close = |a: f64, b: f64| (a - b).abs() <= 4.0 * f64::EPSILON * b.abs().max(1.0);
        for k in -20..=20 {
            let x = k as f64 / 20.0;
            assert!(close(Minimal(x).acos().0, x.acos()), "acos {x}");
            let y = 7.3 * x;
            assert!(close(Minimal(y).cbrt().0, y.cbrt()), "cbrt {y}");
            assert!(
                close(Minimal(y).hypot(Minimal(2.5)).0, y.hypot(2.5)),
                "hypot {y}"
            );
            let z = 10f64.powf(3.0 * x);
            assert!(close(Minimal(z).log10().0, z.log10()), "log10 {z}");
            assert_eq!(
                Minimal(y)
                    .select_less_with(Minimal(0.0), || Minimal(1.0), || Minimal(2.0))
                    .0,
                if y < 0.0 { 1.0 } else { 2.0 }
            );
            assert_eq!(Minimal(y).max(Minimal(x)).0, y.max(x));
            assert_eq!(Minimal(y).min(Minimal(x)).0, y.min(x));
        }
    }
}
