//! What the formulation reads besides the model's structure (Pinocchio's `Model::cast`, as an
//! accessor): the model's *numbers* (masses, COMs, inertias, joint origins, gravity, signal
//! gains, force-element constants) and its *tables* (macro-joint, force-law and signal maps).
//!
//! The structure (joint kinds, axes, the tree, which element acts where) stays plain `f64`
//! model data, so a traced evaluation folds it. The numbers come through [`Context`]: the
//! generic solver's [`ModelValues`] returns the model's `f64`s and evaluates the runtime
//! tables (counting evaluations outside their range, DESIGN §3); the compiler's
//! context returns parameter loads and emits table calls into the plan. One function of the
//! formulation therefore serves both, read in the same order.

use std::cell::Cell;

use crate::model::{JointKind, Model, SignalMap};
use crate::scalar::Scalar;
use crate::spatial::{Mat3, Vec3};
use crate::table::{Table, TableValue};

pub use vdyn_runtime::sample::{InputSample, Sample};

/// The outputs of one table evaluation: value and analytic partials over the table variables.
pub trait TableOutputs<S> {
    fn value(&self, output: usize) -> S;
    /// `∂/∂x_i` of an output.
    fn d(&self, output: usize, i: usize) -> S;
    /// `∂²/∂x_i∂x_j` of an output.
    fn dd(&self, output: usize, i: usize, j: usize) -> S;
}

/// A scalar constant of a force element, named by its key: the generated parameter struct
/// calls it `{element}_{key}`. Each element's formulation file declares its keys and lists its
/// constants (`forces::ElementConstant`, the one list the f64 context, the plan's parameters
/// and the FMU's tunables are read from); the formulation reads them by key.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct ForceConstant(pub &'static str);

impl ForceConstant {
    pub fn key(self) -> &'static str {
        self.0
    }
}

/// The numbers and tables of a model, as scalars `S`, read by the formulation in order.
pub trait Context<S: Scalar> {
    type Table: TableOutputs<S>;

    /// Input `input`'s value, rate or acceleration (`order` 0, 1, 2).
    fn input(&self, input: usize, order: u8) -> S;
    /// Gravity component `k` (global).
    fn gravity(&self, k: usize) -> S;
    fn mass(&self, body: usize) -> S;
    /// COM coordinate `k` in the body frame.
    fn com(&self, body: usize, k: usize) -> S;
    /// Inertia entry `(r, c)` about the COM, body axes.
    fn inertia(&self, body: usize, r: usize, c: usize) -> S;
    /// Origin coordinate `k` of a revolute or prismatic joint in its parent frame.
    fn joint_origin(&self, joint: usize, k: usize) -> S;
    /// The gain of a signal with a gain map (zero for a table map).
    fn signal_gain(&self, signal: usize) -> S;
    /// A scalar constant of force element `force`.
    fn force_constant(&self, force: usize, constant: ForceConstant) -> S;

    /// The macro-joint table of `joint` at `x` (its coordinates, then its signal).
    fn joint_table(&self, joint: usize, x: &[S]) -> Self::Table;
    /// The table map of `signal` at its input.
    fn signal_table(&self, signal: usize, x: S) -> Self::Table;
    /// The table law of force element `force` at `x`.
    fn force_table(&self, force: usize, x: S) -> Self::Table;

    /// Marks the start of a stage of the evaluation (`category`, `item`): the traced context
    /// attributes the operations from here on to it (the op-count report); `f64` ignores it.
    fn stage(&self, _category: &str, _item: &str) {}

    /// COM of `body` in its frame.
    fn com_vector(&self, body: usize) -> Vec3<S> {
        Vec3([0, 1, 2].map(|k| self.com(body, k)))
    }

    /// Inertia tensor of `body` about its COM, body axes.
    fn inertia_matrix(&self, body: usize) -> Mat3<S> {
        Mat3([0, 1, 2].map(|r| [0, 1, 2].map(|c| self.inertia(body, r, c))))
    }
}

/// The generic solver's context: the model's own numbers, the runtime tables evaluated, their
/// evaluations outside the range counted.
pub struct ModelValues<'a> {
    pub model: &'a Model,
    /// One sample per `Model::inputs` (empty where the formulation reads no inputs).
    pub inputs: &'a [InputSample],
    /// Table evaluations outside their range (extrapolated or clamped, DESIGN §3).
    pub clamps: Cell<u64>,
}

impl<'a> ModelValues<'a> {
    pub fn new(model: &'a Model, inputs: &'a [InputSample]) -> ModelValues<'a> {
        ModelValues {
            model,
            inputs,
            clamps: Cell::new(0),
        }
    }

    fn eval(&self, table: &Table, x: &[f64]) -> [TableValue; 6] {
        let mut out = [TableValue::default(); 6];
        let n = table.outputs().len().min(6);
        let clamped = table.eval(x, &mut out[..n]);
        self.clamps.set(self.clamps.get() + u64::from(clamped));
        out
    }
}

impl TableOutputs<f64> for [TableValue; 6] {
    fn value(&self, output: usize) -> f64 {
        self[output].value
    }

    fn d(&self, output: usize, i: usize) -> f64 {
        self[output].d[i]
    }

    fn dd(&self, output: usize, i: usize, j: usize) -> f64 {
        self[output].dd[i][j]
    }
}

impl Context<f64> for ModelValues<'_> {
    type Table = [TableValue; 6];

    fn input(&self, input: usize, order: u8) -> f64 {
        let s = &self.inputs[input];
        match order {
            0 => s.value,
            1 => s.rate,
            _ => s.accel,
        }
    }

    fn gravity(&self, k: usize) -> f64 {
        self.model.gravity[k]
    }

    fn mass(&self, body: usize) -> f64 {
        self.model.bodies[body].mass
    }

    fn com(&self, body: usize, k: usize) -> f64 {
        self.model.bodies[body].com[k]
    }

    fn inertia(&self, body: usize, r: usize, c: usize) -> f64 {
        self.model.bodies[body].inertia[(r, c)]
    }

    fn joint_origin(&self, joint: usize, k: usize) -> f64 {
        match &self.model.joints[joint].kind {
            JointKind::Revolute { origin, .. } | JointKind::Prismatic { origin, .. } => origin[k],
            _ => 0.0,
        }
    }

    fn signal_gain(&self, signal: usize) -> f64 {
        match &self.model.signals[signal].map {
            SignalMap::Gain(g) => *g,
            SignalMap::Table(_) => 0.0,
        }
    }

    fn force_constant(&self, force: usize, constant: ForceConstant) -> f64 {
        self.model.forces[force]
            .kind
            .constant(constant)
            .unwrap_or(0.0)
    }

    fn joint_table(&self, joint: usize, x: &[f64]) -> [TableValue; 6] {
        match &self.model.joints[joint].kind {
            JointKind::Macro(m) => self.eval(&m.table, x),
            _ => [TableValue::default(); 6],
        }
    }

    fn signal_table(&self, signal: usize, x: f64) -> [TableValue; 6] {
        match &self.model.signals[signal].map {
            SignalMap::Table(t) => self.eval(t, &[x]),
            SignalMap::Gain(_) => [TableValue::default(); 6],
        }
    }

    fn force_table(&self, force: usize, x: f64) -> [TableValue; 6] {
        match self.model.forces[force].kind.law_table() {
            Some(t) => self.eval(t, &[x]),
            None => [TableValue::default(); 6],
        }
    }
}
