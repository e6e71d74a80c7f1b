//! Tracing: the lowering runs the solver's equations over [`Sym`], a scalar handle into the
//! kernel being built. Every operation folds constants, drops exact zeros and ones and reuses
//! an identical earlier instruction (hash-consing), so structural zeros of the topology vanish
//! by themselves and the emitted code touches only non-zeros.
//!
//! The builder is thread-local: [`trace`] installs a fresh one, runs the lowering and returns
//! the instructions. `Sym` is therefore a plain `Copy` index with operator overloading.

use std::cell::RefCell;
use std::collections::HashMap;
use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

use vdyn_formulation::scalar::Scalar;

use super::plan::{Load, Op, TableParts, ValueId, TYRE_ARGUMENTS};

/// A scalar of the kernel being traced.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Sym(pub ValueId);

/// Hashable image of an [`Op`] (constants by their bits).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum Key {
    Constant(u64),
    Load(Load),
    Binary(u8, ValueId, ValueId),
    Unary(u8, ValueId),
    Select(ValueId, ValueId, ValueId),
    TableCall(usize, [ValueId; 2]),
    TableOutput(ValueId, usize, u8),
    TyreCall(usize, [ValueId; TYRE_ARGUMENTS]),
    TyreOutput(ValueId, u8),
}

fn key(op: &Op) -> Key {
    match *op {
        // -0.0 and 0.0 are one structural zero.
        Op::Constant(c) => Key::Constant(if c == 0.0 { 0 } else { c.to_bits() }),
        Op::Load(l) => Key::Load(l),
        Op::Add(a, b) => Key::Binary(0, a.min(b), a.max(b)),
        Op::Mul(a, b) => Key::Binary(1, a.min(b), a.max(b)),
        Op::Sub(a, b) => Key::Binary(2, a, b),
        Op::Div(a, b) => Key::Binary(3, a, b),
        Op::Atan2(a, b) => Key::Binary(4, a, b),
        Op::Powf(a, b) => Key::Binary(5, a, b),
        Op::Neg(a) => Key::Unary(0, a),
        Op::Sin(a) => Key::Unary(1, a),
        Op::Cos(a) => Key::Unary(2, a),
        Op::Sqrt(a) => Key::Unary(3, a),
        Op::Tan(a) => Key::Unary(4, a),
        Op::Atan(a) => Key::Unary(5, a),
        Op::Exp(a) => Key::Unary(6, a),
        Op::Ln(a) => Key::Unary(7, a),
        Op::Abs(a) => Key::Unary(8, a),
        Op::SelectPositive(c, a, b) => Key::Select(c, a, b),
        Op::TableCall {
            table, arguments, ..
        } => Key::TableCall(table, arguments),
        Op::TableOutput { call, output, part } => Key::TableOutput(call, output, part),
        Op::TyreCall { tyre, arguments } => Key::TyreCall(tyre, arguments),
        Op::TyreOutput { call, output } => Key::TyreOutput(call, output),
    }
}

#[derive(Default)]
struct Builder {
    instructions: Vec<Op>,
    seen: HashMap<Key, ValueId>,
    /// `(stage name, first instruction)` in the order [`stage`] was called.
    stages: Vec<(String, usize)>,
}

thread_local! {
    static BUILDER: RefCell<Option<Builder>> = const { RefCell::new(None) };
}

fn with<R>(f: impl FnOnce(&mut Builder) -> R) -> R {
    BUILDER.with(|b| {
        let mut b = b.borrow_mut();
        // `trace` installs the builder; a Sym is only made inside it.
        let builder = b.get_or_insert_with(Builder::default);
        f(builder)
    })
}

/// Runs `lower` with a fresh builder and returns its instructions with what `lower` returned.
pub fn trace<R>(lower: impl FnOnce() -> R) -> (Vec<Op>, R) {
    let (instructions, _, result) = trace_stages(lower);
    (instructions, result)
}

/// [`trace`], also returning the stages `lower` marked with [`stage`]: `(name, first
/// instruction)`, in order; a stage owns the instructions up to the next stage's first.
pub fn trace_stages<R>(lower: impl FnOnce() -> R) -> (Vec<Op>, Vec<(String, usize)>, R) {
    let previous = BUILDER.with(|b| b.borrow_mut().replace(Builder::default()));
    let result = lower();
    let built = BUILDER.with(|b| std::mem::replace(&mut *b.borrow_mut(), previous));
    let built = built.unwrap_or_default();
    (built.instructions, built.stages, result)
}

/// Marks the start of a stage of the lowering (kinematics of a joint, a force element, ...):
/// the instructions created from here on are attributed to it (the op-count report; an
/// instruction reused by hash-consing stays with the stage that created it).
pub fn stage(name: impl Into<String>) {
    with(|b| {
        let at = b.instructions.len();
        b.stages.push((name.into(), at));
    })
}

// The algebraic rewrites below compare floats with `==` in guards on purpose: `0.0` also
// matches `-0.0`, which is what a structural zero means.
fn emit(op: Op) -> Sym {
    with(|b| {
        let k = key(&op);
        if let Some(&id) = b.seen.get(&k) {
            return Sym(id);
        }
        let id = b.instructions.len() as ValueId;
        b.instructions.push(op);
        b.seen.insert(k, id);
        Sym(id)
    })
}

impl Sym {
    pub fn constant(c: f64) -> Sym {
        emit(Op::Constant(if c == 0.0 { 0.0 } else { c }))
    }

    pub fn zero() -> Sym {
        Sym::constant(0.0)
    }

    pub fn one() -> Sym {
        Sym::constant(1.0)
    }

    pub fn load(l: Load) -> Sym {
        emit(Op::Load(l))
    }

    /// The constant this value is, if it is one.
    pub fn as_constant(self) -> Option<f64> {
        with(|b| match b.instructions[self.0 as usize] {
            Op::Constant(c) => Some(c),
            _ => None,
        })
    }

    pub fn is_zero(self) -> bool {
        self.as_constant() == Some(0.0)
    }

    fn is_one(self) -> bool {
        self.as_constant() == Some(1.0)
    }

    fn negated(self) -> Option<Sym> {
        with(|b| match b.instructions[self.0 as usize] {
            Op::Neg(a) => Some(Sym(a)),
            _ => None,
        })
    }

    pub fn sin(self) -> Sym {
        match self.as_constant() {
            Some(c) => Sym::constant(c.sin()),
            None => emit(Op::Sin(self.0)),
        }
    }

    pub fn cos(self) -> Sym {
        match self.as_constant() {
            Some(c) => Sym::constant(c.cos()),
            None => emit(Op::Cos(self.0)),
        }
    }

    pub fn sqrt(self) -> Sym {
        match self.as_constant() {
            Some(c) => Sym::constant(c.sqrt()),
            None => emit(Op::Sqrt(self.0)),
        }
    }

    pub fn tan(self) -> Sym {
        match self.as_constant() {
            Some(c) => Sym::constant(c.tan()),
            None => emit(Op::Tan(self.0)),
        }
    }

    pub fn atan(self) -> Sym {
        match self.as_constant() {
            Some(c) => Sym::constant(c.atan()),
            None => emit(Op::Atan(self.0)),
        }
    }

    pub fn exp(self) -> Sym {
        match self.as_constant() {
            Some(c) => Sym::constant(c.exp()),
            None => emit(Op::Exp(self.0)),
        }
    }

    /// The natural logarithm.
    pub fn ln(self) -> Sym {
        match self.as_constant() {
            Some(c) => Sym::constant(c.ln()),
            None => emit(Op::Ln(self.0)),
        }
    }

    /// `|self|`; `|−a| = |a|` and `||a|| = |a|` exactly (the sign bit is cleared).
    pub fn abs(self) -> Sym {
        if let Some(c) = self.as_constant() {
            return Sym::constant(c.abs());
        }
        if let Some(a) = self.negated() {
            return a.abs();
        }
        let is_abs = with(|b| matches!(b.instructions[self.0 as usize], Op::Abs(_)));
        if is_abs {
            self
        } else {
            emit(Op::Abs(self.0))
        }
    }

    #[allow(clippy::redundant_guards)]
    /// `self^e`. `x^1 = x` and `x^0 = 1` for every `x` (NaN included: C `pow` and Rust
    /// `powf` define both), so those fold.
    pub fn powf(self, e: Sym) -> Sym {
        match (self.as_constant(), e.as_constant()) {
            (Some(a), Some(b)) => Sym::constant(a.powf(b)),
            (_, Some(one)) if one == 1.0 => self,
            (_, Some(z)) if z == 0.0 => Sym::one(),
            _ => emit(Op::Powf(self.0, e.0)),
        }
    }

    /// `atan2(self, x)`: the angle of the point `(x, self)`.
    pub fn atan2(self, x: Sym) -> Sym {
        match (self.as_constant(), x.as_constant()) {
            (Some(y), Some(x)) => Sym::constant(y.atan2(x)),
            _ => emit(Op::Atan2(self.0, x.0)),
        }
    }

    /// `if self > 0 { a } else { b }`.
    pub fn select_positive(self, a: Sym, b: Sym) -> Sym {
        match self.as_constant() {
            Some(c) => {
                if c > 0.0 {
                    a
                } else {
                    b
                }
            }
            None if a == b => a,
            None => emit(Op::SelectPositive(self.0, a.0, b.0)),
        }
    }
}

/// The result of a tyre call (`vdyn_formulation::tyre_force::tyre_call`).
#[derive(Debug, Clone, Copy)]
pub struct TyreCall(Sym);

impl TyreCall {
    pub fn new(tyre: usize, arguments: [Sym; TYRE_ARGUMENTS]) -> TyreCall {
        TyreCall(emit(Op::TyreCall {
            tyre,
            arguments: arguments.map(|a| a.0),
        }))
    }

    /// Result `output` (`tyre_call`'s order).
    pub fn output(&self, output: u8) -> Sym {
        emit(Op::TyreOutput {
            call: self.0 .0,
            output,
        })
    }
}

/// The result of a table call: every output's value and derivatives.
#[derive(Debug, Clone, Copy)]
pub struct TableCall(Sym);

impl TableCall {
    /// Calls table `table` at `arguments` (1 or 2; a missing second is unused).
    pub fn new(table: usize, arguments: &[Sym]) -> TableCall {
        let second = arguments.get(1).copied().unwrap_or_else(Sym::zero);
        TableCall(emit(Op::TableCall {
            table,
            arguments: [arguments[0].0, second.0],
            parts: TableParts::ALL,
        }))
    }

    fn part(&self, output: usize, part: u8) -> Sym {
        emit(Op::TableOutput {
            call: self.0 .0,
            output,
            part,
        })
    }

    pub fn value(&self, output: usize) -> Sym {
        self.part(output, 0)
    }

    /// `∂/∂x_i` of an output.
    pub fn d(&self, output: usize, i: usize) -> Sym {
        self.part(output, 1 + i as u8)
    }

    /// `∂²/∂x_i∂x_j` of an output.
    pub fn dd(&self, output: usize, i: usize, j: usize) -> Sym {
        self.part(output, 3 + 2 * i as u8 + j as u8)
    }
}

#[allow(clippy::redundant_guards)]
impl Add for Sym {
    type Output = Sym;
    fn add(self, rhs: Sym) -> Sym {
        match (self.as_constant(), rhs.as_constant()) {
            (Some(a), Some(b)) => Sym::constant(a + b),
            (Some(z), _) if z == 0.0 => rhs,
            (_, Some(z)) if z == 0.0 => self,
            // a + (-b) = a - b; (-a) + b = b - a (exact, the sign of a zero result included:
            // x + (-x) and x - x are both +0 under round-to-nearest)
            _ => match (rhs.negated(), self.negated()) {
                (Some(r), _) => self - r,
                (None, Some(l)) => rhs - l,
                (None, None) => emit(Op::Add(self.0, rhs.0)),
            },
        }
    }
}

#[allow(clippy::redundant_guards)]
impl Sub for Sym {
    type Output = Sym;
    fn sub(self, rhs: Sym) -> Sym {
        match (self.as_constant(), rhs.as_constant()) {
            (Some(a), Some(b)) => Sym::constant(a - b),
            (_, Some(z)) if z == 0.0 => self,
            (Some(z), _) if z == 0.0 => -rhs,
            _ => match rhs.negated() {
                Some(r) => self + r,
                None => emit(Op::Sub(self.0, rhs.0)),
            },
        }
    }
}

#[allow(clippy::redundant_guards)]
impl Mul for Sym {
    type Output = Sym;
    fn mul(self, rhs: Sym) -> Sym {
        match (self.as_constant(), rhs.as_constant()) {
            (Some(a), Some(b)) => Sym::constant(a * b),
            (Some(z), _) | (_, Some(z)) if z == 0.0 => Sym::zero(),
            _ if self.is_one() => rhs,
            _ if rhs.is_one() => self,
            (Some(m), _) if m == -1.0 => -rhs,
            (_, Some(m)) if m == -1.0 => -self,
            // (-a) b = -(a b), a (-b) = -(a b), (-a)(-b) = a b: IEEE products round the
            // magnitude and take the sign apart, so these are exact (zeros' signs included).
            // The negation moves outwards, where an addition or subtraction absorbs it.
            _ => match (self.negated(), rhs.negated()) {
                (None, None) => emit(Op::Mul(self.0, rhs.0)),
                (Some(a), None) => -(a * rhs),
                (None, Some(b)) => -(self * b),
                (Some(a), Some(b)) => a * b,
            },
        }
    }
}

#[allow(clippy::redundant_guards)]
impl Div for Sym {
    type Output = Sym;
    fn div(self, rhs: Sym) -> Sym {
        match (self.as_constant(), rhs.as_constant()) {
            (Some(a), Some(b)) => Sym::constant(a / b),
            (Some(z), _) if z == 0.0 => Sym::zero(),
            _ if rhs.is_one() => self,
            // as for products: (-a)/b = a/(-b) = -(a/b), (-a)/(-b) = a/b exactly
            _ => match (self.negated(), rhs.negated()) {
                (None, None) => emit(Op::Div(self.0, rhs.0)),
                (Some(a), None) => -(a / rhs),
                (None, Some(b)) => -(self / b),
                (Some(a), Some(b)) => a / b,
            },
        }
    }
}

impl Neg for Sym {
    type Output = Sym;
    fn neg(self) -> Sym {
        if let Some(c) = self.as_constant() {
            return Sym::constant(-c);
        }
        match self.negated() {
            Some(a) => a,
            None => emit(Op::Neg(self.0)),
        }
    }
}

impl Add<f64> for Sym {
    type Output = Sym;
    fn add(self, rhs: f64) -> Sym {
        self + Sym::constant(rhs)
    }
}

impl Mul<f64> for Sym {
    type Output = Sym;
    fn mul(self, rhs: f64) -> Sym {
        self * Sym::constant(rhs)
    }
}

impl Sub<f64> for Sym {
    type Output = Sym;
    fn sub(self, rhs: f64) -> Sym {
        self - Sym::constant(rhs)
    }
}

impl Div<f64> for Sym {
    type Output = Sym;
    fn div(self, rhs: f64) -> Sym {
        self / Sym::constant(rhs)
    }
}

impl AddAssign for Sym {
    fn add_assign(&mut self, rhs: Sym) {
        *self = *self + rhs;
    }
}

impl SubAssign for Sym {
    fn sub_assign(&mut self, rhs: Sym) {
        *self = *self - rhs;
    }
}

impl MulAssign for Sym {
    fn mul_assign(&mut self, rhs: Sym) {
        *self = *self * rhs;
    }
}

impl DivAssign for Sym {
    fn div_assign(&mut self, rhs: Sym) {
        *self = *self / rhs;
    }
}

/// The traced scalar runs the formulation (`vdyn_formulation`'s generic code) into the plan: each
/// operation is recorded, folded and shared as above.
impl Scalar for Sym {
    fn constant(c: f64) -> Sym {
        Sym::constant(c)
    }

    fn as_constant(self) -> Option<f64> {
        Sym::as_constant(self)
    }

    fn sin(self) -> Sym {
        Sym::sin(self)
    }

    fn cos(self) -> Sym {
        Sym::cos(self)
    }

    fn tan(self) -> Sym {
        Sym::tan(self)
    }

    fn atan(self) -> Sym {
        Sym::atan(self)
    }

    fn atan2(self, x: Sym) -> Sym {
        Sym::atan2(self, x)
    }

    fn sqrt(self) -> Sym {
        Sym::sqrt(self)
    }

    fn exp(self) -> Sym {
        Sym::exp(self)
    }

    fn ln(self) -> Sym {
        Sym::ln(self)
    }

    fn abs(self) -> Sym {
        Sym::abs(self)
    }

    fn powf(self, e: Sym) -> Sym {
        Sym::powf(self, e)
    }

    fn select_positive(self, a: Sym, b: Sym) -> Sym {
        Sym::select_positive(self, a, b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zeros_ones_and_constants_fold_and_duplicates_are_shared() {
        let (ops, (a, b, c, d)) = trace(|| {
            let x = Sym::load(Load::Coordinate(0));
            let y = Sym::load(Load::Coordinate(1));
            let zero = Sym::zero();
            let a = x * zero + y * Sym::one(); // = y
            let b = x * y + y * x; // x*y shared
            let c = Sym::constant(2.0) * Sym::constant(3.0);
            let d = x - (-y); // x + y
            (a, b, c, d)
        });
        assert_eq!(ops[a.0 as usize], Op::Load(Load::Coordinate(1)));
        let Op::Add(l, r) = ops[b.0 as usize] else {
            panic!("expected an addition, got {:?}", ops[b.0 as usize]);
        };
        assert_eq!(l, r);
        assert_eq!(ops[c.0 as usize], Op::Constant(6.0));
        assert!(matches!(ops[d.0 as usize], Op::Add(..)));
        // x, y, 0, 1, x*y, x*y+x*y, 2, 3, 6, -y, x+y (dead code is dropped later).
        assert_eq!(ops.len(), 11);
    }

    /// Operands the negation rewrites must hold for bit for bit: signed zeros, subnormals,
    /// infinities, values whose sum or product rounds.
    fn samples() -> Vec<f64> {
        vec![
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.1,
            -0.3,
            1.0 / 3.0,
            -2.5e-310,
            f64::MIN_POSITIVE,
            1e308,
            -7.25e-5,
            f64::INFINITY,
            f64::NEG_INFINITY,
            std::f64::consts::PI,
        ]
    }

    /// `f64` evaluation of a traced expression over the loads `Coordinate(0)`, `Coordinate(1)`.
    fn evaluate(ops: &[Op], at: Sym, a: f64, b: f64) -> f64 {
        let mut v: Vec<f64> = Vec::with_capacity(ops.len());
        for op in ops {
            let x: f64 = match *op {
                Op::Constant(c) => c,
                Op::Load(Load::Coordinate(0)) => a,
                Op::Load(Load::Coordinate(1)) => b,
                Op::Add(l, r) => v[l as usize] + v[r as usize],
                Op::Sub(l, r) => v[l as usize] - v[r as usize],
                Op::Mul(l, r) => v[l as usize] * v[r as usize],
                Op::Div(l, r) => v[l as usize] / v[r as usize],
                Op::Neg(x) => -v[x as usize],
                Op::Tan(x) => v[x as usize].tan(),
                Op::Atan(x) => v[x as usize].atan(),
                Op::Exp(x) => v[x as usize].exp(),
                Op::Ln(x) => v[x as usize].ln(),
                Op::Abs(x) => v[x as usize].abs(),
                Op::Powf(x, e) => v[x as usize].powf(v[e as usize]),
                Op::Sin(x) => v[x as usize].sin(),
                Op::Cos(x) => v[x as usize].cos(),
                Op::Sqrt(x) => v[x as usize].sqrt(),
                Op::Atan2(y, x) => v[y as usize].atan2(v[x as usize]),
                Op::SelectPositive(c, a, b) => {
                    if v[c as usize] > 0.0 {
                        v[a as usize]
                    } else {
                        v[b as usize]
                    }
                }
                ref other => panic!("not in these tests: {other:?}"),
            };
            v.push(x);
        }
        v[at.0 as usize]
    }

    /// Traces `build` over two loads and checks, at every pair of samples, that the traced
    /// (rewritten) expression equals `reference` bit for bit (NaN: any NaN); returns the ops.
    fn check_exact(
        build: impl FnOnce(Sym, Sym) -> Sym,
        reference: impl Fn(f64, f64) -> f64,
    ) -> (Vec<Op>, Sym) {
        let (ops, at) = trace(|| {
            build(
                Sym::load(Load::Coordinate(0)),
                Sym::load(Load::Coordinate(1)),
            )
        });
        for &a in &samples() {
            for &b in &samples() {
                let (got, want) = (evaluate(&ops, at, a, b), reference(a, b));
                assert!(
                    got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan()),
                    "a = {a:e}, b = {b:e}: rewritten {got:e}, as written {want:e}"
                );
            }
        }
        (ops, at)
    }

    fn live_negations(ops: &[Op], at: Sym) -> usize {
        let mut live = vec![false; ops.len()];
        live[at.0 as usize] = true;
        for i in (0..ops.len()).rev() {
            if live[i] {
                for o in crate::codegen::lower::operands(&ops[i]) {
                    live[o as usize] = true;
                }
            }
        }
        (0..ops.len())
            .filter(|&i| live[i] && matches!(ops[i], Op::Neg(_)))
            .count()
    }

    #[test]
    fn negated_left_operand_of_a_sum_becomes_a_difference() {
        let (ops, at) = check_exact(|a, b| -a + b, |a, b| -a + b);
        assert!(matches!(ops[at.0 as usize], Op::Sub(..)));
        assert_eq!(live_negations(&ops, at), 0);
    }

    #[test]
    fn negations_leave_products_and_are_absorbed_by_the_sum() {
        // (-a) b + a: one subtraction of one product, no negation left
        let (ops, at) = check_exact(|a, b| (-a) * b + a, |a, b| (-a) * b + a);
        assert!(matches!(ops[at.0 as usize], Op::Sub(..)));
        assert_eq!(live_negations(&ops, at), 0);
        let (ops, at) = check_exact(|a, b| b + a * (-b), |a, b| b + a * (-b));
        assert_eq!(live_negations(&ops, at), 0);
        // (-a)(-b) = a b
        let (ops, at) = check_exact(|a, b| (-a) * (-b), |a, b| (-a) * (-b));
        assert!(matches!(ops[at.0 as usize], Op::Mul(..)));
        assert_eq!(live_negations(&ops, at), 0);
        // alone, the negation stays (moved outwards)
        let (ops, at) = check_exact(|a, b| (-a) * b, |a, b| (-a) * b);
        assert!(matches!(ops[at.0 as usize], Op::Neg(..)));
    }

    #[test]
    fn negations_leave_quotients() {
        let (ops, at) = check_exact(|a, b| b - (-a) / b, |a, b| b - (-a) / b);
        assert!(matches!(ops[at.0 as usize], Op::Add(..)));
        assert_eq!(live_negations(&ops, at), 0);
        let (_, _) = check_exact(|a, b| a / (-b), |a, b| a / (-b));
        let (ops, at) = check_exact(|a, b| (-a) / (-b), |a, b| (-a) / (-b));
        assert!(matches!(ops[at.0 as usize], Op::Div(..)));
    }

    /// Generic code (over `Scalar`) traced: the result equals the same code run with `f64`
    /// bit for bit at every sample, and constants fold through every new function.
    fn generic_functions<S: Scalar>(a: S, b: S) -> S {
        let t = a.tan() + b.atan() - (a * 0.25).exp();
        let l = (b.abs() + 1.0).ln();
        let p = (a.abs() + 0.5).powf(b * 0.5);
        // (`max`/`min` are left out: f64's are IEEE's, which ignore a NaN operand)
        (t - l).select_positive(t + l * p - a.atan2(b), p) / 2.0 - a.sqrt().abs()
    }

    #[test]
    fn sym_runs_generic_code_as_f64_does() {
        let (ops, _) = check_exact(generic_functions::<Sym>, generic_functions::<f64>);
        for op in [
            Op::Tan(0),
            Op::Atan(1),
            Op::Exp(0),
            Op::Ln(0),
            Op::Abs(1),
            Op::Powf(0, 0),
        ] {
            assert!(
                ops.iter()
                    .any(|o| std::mem::discriminant(o) == std::mem::discriminant(&op)),
                "{op:?} was not traced"
            );
        }
    }

    #[test]
    fn new_functions_fold_constants_and_identities() {
        let (ops, r) = trace(|| {
            let c = Sym::constant(0.3);
            let x = Sym::load(Load::Coordinate(0));
            (
                [
                    c.tan(),
                    c.atan(),
                    c.exp(),
                    c.ln(),
                    (-c).abs(),
                    c.powf(Sym::constant(2.5)),
                ],
                [
                    x.powf(Sym::one()),
                    x.powf(Sym::zero()),
                    (-x).abs(),
                    x.abs().abs(),
                    x.abs(),
                ],
            )
        });
        let (folded, identities) = r;
        let want = [
            0.3f64.tan(),
            0.3f64.atan(),
            0.3f64.exp(),
            0.3f64.ln(),
            0.3,
            0.3f64.powf(2.5),
        ];
        for (s, w) in folded.iter().zip(want) {
            assert_eq!(s.as_constant_in(&ops), Some(w));
        }
        let [p1, p0, abs_neg, abs_abs, abs] = identities;
        assert_eq!(ops[p1.0 as usize], Op::Load(Load::Coordinate(0)));
        assert_eq!(ops[p0.0 as usize], Op::Constant(1.0));
        assert_eq!(abs_neg, abs);
        assert_eq!(abs_abs, abs);
        assert!(matches!(ops[abs.0 as usize], Op::Abs(_)));
    }

    impl Sym {
        fn as_constant_in(self, ops: &[Op]) -> Option<f64> {
            match ops[self.0 as usize] {
                Op::Constant(c) => Some(c),
                _ => None,
            }
        }
    }
}
