//! Regular-grid interpolation tables of one or two variables with analytic first and second
//! partial derivatives (DESIGN §3, macro-joints; seed §II-D).
//!
//! Each output is a natural cubic spline (1-D) or the tensor product of natural cubic splines
//! (bicubic, 2-D), fitted once at load and stored as per-cell power-basis coefficients, so an
//! evaluation is O(1): the cell index comes from `(x - start) / step`. The interpolant is C² in
//! each variable; its derivatives are those of the polynomial, never finite differences, so the
//! joint Jacobians `P̄, Ω̄` built from them are smooth and consistent. Linear (and, in 2-D,
//! bilinear) data are reproduced to round-off, derivatives included; second differences at the
//! data's own round-off level are taken as zero (`spline::ROUND_OFF_ULPS`), so the pure second
//! derivatives of linear data are exactly zero. Cubic data are reproduced in the interior: the
//! natural end condition's error decays by `2 - √3 ≈ 0.27` per node away from each end.
//!
//! **Outside the range** (DESIGN §3, [`Extrapolation`]): by default a table continues linearly
//! from its boundary value and boundary slope (C¹ extrapolation): in the edge cell's local
//! coordinate the cubic basis `u^p` of every variable beyond its range is replaced by its
//! tangent line at the edge, `e^p + p e^(p-1) (u - e)` (`e` = 0 or 1), so value and first
//! derivatives are continuous across the boundary and the second derivative with respect to
//! that variable is zero beyond it (a 2-D table beyond both ranges is bilinear in the corner).
//! A macro-joint thus keeps the Jacobian columns it has at the edge and `M` its rank. Per table
//! the model may ask instead for `clamp` (the value at the nearest in-range point, zero
//! derivatives with respect to the clamped variables: the behaviour before issue 11) or `error`
//! (extrapolate as `linear` so the numbers stay finite, and record the first point outside,
//! [`Table::range_violation`], which the step turns into `SolverError::TableRange`).
//! Every evaluation outside the range increments a counter the caller reads with
//! [`Table::range_exits`]. A point beyond an end by less than `1e-9` of a step is taken as in
//! range (round-off in the caller's coordinate must not count as an exit).
//!
//! **Partial evaluation** ([`Table::eval_parts`], `parts.rs`): generated code asks only for the
//! outputs and parts its plan reads; each number it gets is bit-identical to [`Table::eval`]'s.
//!
//! **Files** (`from_csv`): CSV with a header row whose columns are the variables then the
//! outputs, in that order; `#` lines are comments (a provenance line at the top is good
//! practice); rows lie on a complete regular grid in nested order, first variable slowest.
//! A macro-joint table's columns are its coordinates, then its rheonomic signal if it has one,
//! then `x, y, z, ax, ay, az` ([`MACRO_TABLE_OUTPUTS`]).

mod csv_format;
mod error;
mod parts;
mod spline;

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};

pub use error::TableError;

use crate::error::SolverError;
pub use parts::{part_bit, varying_parts, ALL_PARTS};

/// The names of a macro table's output columns, in order: origin and Cardan x-y-z angles of a
/// macro-joint's child frame in its parent frame (`model::MacroJoint`).
pub const MACRO_TABLE_OUTPUTS: [&str; 6] = ["x", "y", "z", "ax", "ay", "az"];

/// A point beyond an end of an axis by less than this fraction of a step is in range.
const CLAMP_TOLERANCE: f64 = 1e-9;

/// What a table does at a point outside its range (model option `extrapolate`, DESIGN §3).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash)]
pub enum Extrapolation {
    /// Continue linearly from the boundary value and slope (C¹; zero second derivative).
    #[default]
    Linear,
    /// Hold the value at the nearest in-range point, zero derivatives across the edge. Refused
    /// on macro-joint tables by the loader: zero Jacobian columns make `M` singular.
    Clamp,
    /// As `Linear`, and record the first point outside: the step stops with
    /// `SolverError::TableRange`.
    Error,
}

impl Extrapolation {
    /// The model-file spelling.
    pub fn name(self) -> &'static str {
        match self {
            Extrapolation::Linear => "linear",
            Extrapolation::Clamp => "clamp",
            Extrapolation::Error => "error",
        }
    }

    /// The C runtime's `VDYN_TABLE_*` code (vdyn_runtime.h).
    pub fn c_code(self) -> i32 {
        match self {
            Extrapolation::Linear => 0,
            Extrapolation::Clamp => 1,
            Extrapolation::Error => 2,
        }
    }
}

/// The first point outside the range a table with [`Extrapolation::Error`] was evaluated at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RangeViolation {
    /// The index of the variable outside its range.
    pub variable: usize,
    /// Its value.
    pub value: f64,
}

/// One regular grid axis: values `start + k step`, `k = 0 .. len`.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    pub name: String,
    pub start: f64,
    pub step: f64,
    pub len: usize,
}

impl Axis {
    /// The last grid value.
    pub fn end(&self) -> f64 {
        self.start + self.step * (self.len - 1) as f64
    }
}

/// Value and derivatives of one output at a point. `d[i] = ∂/∂x_i`, `dd[i][j] = ∂²/∂x_i∂x_j`
/// (symmetric); entries of variables the table does not have are zero.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct TableValue {
    pub value: f64,
    pub d: [f64; 2],
    pub dd: [[f64; 2]; 2],
}

impl TableValue {
    const NAN: TableValue = TableValue {
        value: f64::NAN,
        d: [f64::NAN; 2],
        dd: [[f64::NAN; 2]; 2],
    };
}

/// A spline table of 1 or 2 variables and any number of outputs.
#[derive(Debug)]
pub struct Table {
    axes: Vec<Axis>,
    outputs: Vec<String>,
    /// Per-cell polynomial coefficients in the cell's local coordinates `u ∈ [0, 1]²`, laid out
    /// `[cell][output][coefficient]` (cells row-major, last axis fastest) so one evaluation of
    /// all outputs reads one contiguous block: 4 coefficients `u^p` in 1-D, 16 `u₁^p u₂^q`
    /// (index `4 p + q`) in 2-D.
    coefficients: Vec<f64>,
    /// The file the table was read from, for reports.
    source: Option<PathBuf>,
    /// What the table does outside its range.
    extrapolation: Extrapolation,
    /// Evaluations outside the range since load.
    clamped: AtomicU64,
    /// `Error` mode: 1 + the variable of the first point outside (0: none), and its value's
    /// bits in `violation_value`.
    violation_variable: AtomicUsize,
    violation_value: AtomicU64,
    /// Per variable, the lowest and highest value an evaluation outside the range reached
    /// (f64 bits; NaN: none on that side), for the lint that names the range reached.
    reached_low: [AtomicU64; 2],
    reached_high: [AtomicU64; 2],
}

/// No value reached outside the range on that side: NaN's bits.
const NONE_REACHED: u64 = 0x7ff8_0000_0000_0000;

fn none_reached() -> [AtomicU64; 2] {
    [AtomicU64::new(NONE_REACHED), AtomicU64::new(NONE_REACHED)]
}

fn copy_reached(from: &[AtomicU64; 2]) -> [AtomicU64; 2] {
    [
        AtomicU64::new(from[0].load(Ordering::Relaxed)),
        AtomicU64::new(from[1].load(Ordering::Relaxed)),
    ]
}

/// A table's evaluations outside its range during a run, for reports and lints: which
/// variable left the range, how far, and how often.
#[derive(Debug, Clone, PartialEq)]
pub struct TableExcursion {
    /// The element the table belongs to (macro-joint, force or signal).
    pub table: String,
    /// The variable that left the range (the axis name, the table's column header).
    pub variable: String,
    /// The table's range of that variable.
    pub range: (f64, f64),
    /// The lowest and highest values reached (the range's bound on a side not left).
    pub reached: (f64, f64),
    /// Evaluations outside the range.
    pub exits: u64,
    /// What the table did there (`linear`, `clamp`, `error`).
    pub extrapolation: Extrapolation,
}

/// A clone starts with the original's counter and violation and counts on its own from then.
impl Clone for Table {
    fn clone(&self) -> Self {
        Table {
            axes: self.axes.clone(),
            outputs: self.outputs.clone(),
            coefficients: self.coefficients.clone(),
            source: self.source.clone(),
            extrapolation: self.extrapolation,
            clamped: AtomicU64::new(self.range_exits()),
            violation_variable: AtomicUsize::new(self.violation_variable.load(Ordering::Relaxed)),
            violation_value: AtomicU64::new(self.violation_value.load(Ordering::Relaxed)),
            reached_low: copy_reached(&self.reached_low),
            reached_high: copy_reached(&self.reached_high),
        }
    }
}

/// Where a coordinate falls on an axis: the cell, the local coordinate in it (beyond `[0, 1]`
/// outside the range, exactly the edge when clamped), and the edge it is beyond, if any.
#[derive(Debug, Clone, Copy)]
struct Location {
    cell: usize,
    u: f64,
    outside: Option<Edge>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Edge {
    Low,
    High,
}

fn locate(axis: &Axis, x: f64, clamp: bool) -> Location {
    let last_cell = axis.len - 2;
    let s = (x - axis.start) / axis.step;
    // An infinite point has no tangent-line value: unless clamped it is treated as NaN.
    let s = if s.is_infinite() && !clamp {
        f64::NAN
    } else {
        s
    };
    if s < -CLAMP_TOLERANCE {
        Location {
            cell: 0,
            u: if clamp { 0.0 } else { s },
            outside: Some(Edge::Low),
        }
    } else if s > (axis.len - 1) as f64 + CLAMP_TOLERANCE {
        Location {
            cell: last_cell,
            u: if clamp { 1.0 } else { s - last_cell as f64 },
            outside: Some(Edge::High),
        }
    } else {
        // A NaN `s` gives cell 0 (saturating cast) and a NaN `u`, so NaN values follow.
        let cell = (s.floor().max(0.0) as usize).min(last_cell);
        Location {
            cell,
            u: s - cell as f64,
            outside: None,
        }
    }
}

/// `[u^p]`, `[d/du u^p]`, `[d²/du² u^p]` for `p = 0..4` in range or clamped; beyond an edge
/// `e` (linear extrapolation) the tangent lines `e^p + p e^(p-1) (u - e)`, their slopes and
/// zero: at `e = 0` `[1, u, 0, 0]`, at `e = 1` `[1, u, 2u - 1, 3u - 2]`.
fn powers(at: &Location, clamp: bool) -> ([f64; 4], [f64; 4], [f64; 4]) {
    let u = at.u;
    match at.outside {
        Some(Edge::Low) if !clamp => ([1.0, u, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0; 4]),
        Some(Edge::High) if !clamp => (
            [1.0, u, 2.0 * u - 1.0, 3.0 * u - 2.0],
            [0.0, 1.0, 2.0, 3.0],
            [0.0; 4],
        ),
        _ => (
            [1.0, u, u * u, u * u * u],
            [0.0, 1.0, 2.0 * u, 3.0 * u * u],
            [0.0, 0.0, 2.0, 6.0 * u],
        ),
    }
}

/// The derivative scale `1/h` of an axis: zero across a clamped edge.
fn slope_scale(axis: &Axis, at: &Location, clamp: bool) -> f64 {
    if clamp && at.outside.is_some() {
        0.0
    } else {
        1.0 / axis.step
    }
}

impl Table {
    /// Reads a table file (format in the module documentation). `variables` are the grid
    /// variables (1 or 2), `outputs` the interpolated columns; the header must name exactly
    /// these, in this order.
    pub fn from_csv(
        path: &Path,
        variables: &[&str],
        outputs: &[&str],
    ) -> Result<Table, TableError> {
        let grid = csv_format::read(path, variables, outputs)?;
        let outputs = outputs.iter().map(|s| s.to_string()).collect();
        let mut table = Table::from_grid(grid.axes, outputs, grid.values)?;
        table.source = Some(path.to_path_buf());
        Ok(table)
    }

    /// Fits the splines to gridded data: `values[k]` is output `k`, row-major over the grid
    /// (last axis fastest), `axes` 1 or 2 with at least 2 points each.
    pub fn from_grid(
        axes: Vec<Axis>,
        outputs: Vec<String>,
        values: Vec<Vec<f64>>,
    ) -> Result<Table, TableError> {
        check_axes(&axes)?;
        if outputs.is_empty() || outputs.len() != values.len() {
            return Err(TableError::Shape(format!(
                "{} output name(s) for {} value array(s); a table needs at least 1 output",
                outputs.len(),
                values.len()
            )));
        }
        let points: usize = axes.iter().map(|a| a.len).product();
        for (name, v) in outputs.iter().zip(&values) {
            if v.len() != points {
                return Err(TableError::Shape(format!(
                    "output `{name}` has {} values, the grid has {points} points",
                    v.len()
                )));
            }
            if let Some(k) = v.iter().position(|x| !x.is_finite()) {
                return Err(TableError::Shape(format!(
                    "output `{name}`: value {} at grid point {k} is not finite",
                    v[k]
                )));
            }
        }
        let n_outputs = outputs.len();
        let coefficients = if let [a1, a2] = axes.as_slice() {
            let per_output: Vec<Vec<[f64; 16]>> = values
                .iter()
                .map(|v| spline::cells_2d(v, a1.len, a2.len))
                .collect();
            interleave(&per_output, n_outputs)
        } else {
            let per_output: Vec<Vec<[f64; 4]>> =
                values.iter().map(|v| spline::cells_1d(v)).collect();
            interleave(&per_output, n_outputs)
        };
        Ok(Table {
            axes,
            outputs,
            coefficients,
            source: None,
            extrapolation: Extrapolation::Linear,
            clamped: AtomicU64::new(0),
            violation_variable: AtomicUsize::new(0),
            violation_value: AtomicU64::new(0),
            reached_low: none_reached(),
            reached_high: none_reached(),
        })
    }

    /// The fitted spline coefficients, `[cell][output][coefficient]` (cells row-major, last
    /// axis fastest; 4 per cell and output in 1-D, 16 in 2-D): with the axes and output
    /// names, everything [`Table::from_coefficients`] needs to rebuild this table exactly
    /// (generated models embed them: no file is read at run time).
    pub fn coefficients(&self) -> &[f64] {
        &self.coefficients
    }

    /// A table from coefficients laid out as [`Table::coefficients`] returns them.
    pub fn from_coefficients(
        axes: Vec<Axis>,
        outputs: Vec<String>,
        coefficients: Vec<f64>,
    ) -> Result<Table, TableError> {
        check_axes(&axes)?;
        let cells: usize = axes.iter().map(|a| a.len - 1).product();
        let per_cell = if axes.len() == 2 { 16 } else { 4 };
        let expected = cells * per_cell * outputs.len();
        if outputs.is_empty() || coefficients.len() != expected {
            return Err(TableError::Shape(format!(
                "{} coefficients for {} output(s) over {cells} cell(s), expected {expected}",
                coefficients.len(),
                outputs.len()
            )));
        }
        if coefficients.iter().any(|c| !c.is_finite()) {
            return Err(TableError::Shape("a coefficient is not finite".into()));
        }
        Ok(Table {
            axes,
            outputs,
            coefficients,
            source: None,
            extrapolation: Extrapolation::Linear,
            clamped: AtomicU64::new(0),
            violation_variable: AtomicUsize::new(0),
            violation_value: AtomicU64::new(0),
            reached_low: none_reached(),
            reached_high: none_reached(),
        })
    }

    pub fn axes(&self) -> &[Axis] {
        &self.axes
    }

    pub fn outputs(&self) -> &[String] {
        &self.outputs
    }

    /// Number of variables (1 or 2).
    pub fn n_vars(&self) -> usize {
        self.axes.len()
    }

    /// The index of the output named `name`.
    pub fn output_index(&self, name: &str) -> Option<usize> {
        self.outputs.iter().position(|o| o == name)
    }

    /// The file the table was read from (`None` for `from_grid`).
    pub fn source(&self) -> Option<&Path> {
        self.source.as_deref()
    }

    /// `(min, max)` of variable `var`; `(NaN, NaN)` if the table has no such variable.
    pub fn range(&self, var: usize) -> (f64, f64) {
        self.axes
            .get(var)
            .map_or((f64::NAN, f64::NAN), |a| (a.start, a.end()))
    }

    /// This table with another behaviour outside its range.
    pub fn with_extrapolation(mut self, extrapolation: Extrapolation) -> Table {
        self.extrapolation = extrapolation;
        self
    }

    pub fn extrapolation(&self) -> Extrapolation {
        self.extrapolation
    }

    /// How many evaluations had a variable outside its range since load or the last
    /// [`Table::reset_clamp_count`] (whatever the [`Extrapolation`]).
    pub fn range_exits(&self) -> u64 {
        self.clamped.load(Ordering::Relaxed)
    }

    /// [`Table::range_exits`] (the name from when tables always clamped).
    pub fn clamp_count(&self) -> u64 {
        self.range_exits()
    }

    /// Resets the counter of [`Table::range_exits`] and the recorded [`Table::range_violation`].
    pub fn reset_clamp_count(&self) {
        self.clamped.store(0, Ordering::Relaxed);
        self.violation_variable.store(0, Ordering::Relaxed);
        for r in self.reached_low.iter().chain(&self.reached_high) {
            r.store(NONE_REACHED, Ordering::Relaxed);
        }
    }

    /// The variables that left the range since load or the last [`Table::reset_clamp_count`],
    /// with the values reached, for `element`'s table (the first variable outside of each
    /// evaluation is recorded); empty when none did.
    pub fn excursions(&self, element: &str) -> Vec<TableExcursion> {
        let exits = self.range_exits();
        let mut out = Vec::new();
        for (k, axis) in self.axes.iter().enumerate().take(2) {
            let low = f64::from_bits(self.reached_low[k].load(Ordering::Relaxed));
            let high = f64::from_bits(self.reached_high[k].load(Ordering::Relaxed));
            if low.is_nan() && high.is_nan() {
                continue;
            }
            let (min, max) = (axis.start, axis.end());
            out.push(TableExcursion {
                table: element.to_string(),
                variable: axis.name.clone(),
                range: (min, max),
                reached: (
                    if low.is_nan() { min } else { low },
                    if high.is_nan() { max } else { high },
                ),
                exits,
                extrapolation: self.extrapolation,
            });
        }
        out
    }

    /// With [`Extrapolation::Error`]: the first point outside the range since load or the last
    /// reset; `None` in the other modes.
    pub fn range_violation(&self) -> Option<RangeViolation> {
        match self.violation_variable.load(Ordering::Relaxed) {
            0 => None,
            k => Some(RangeViolation {
                variable: k - 1,
                value: f64::from_bits(self.violation_value.load(Ordering::Relaxed)),
            }),
        }
    }

    /// With [`Extrapolation::Error`] and a recorded [`Table::range_violation`]: the step's
    /// error, naming the table by its element and the variable by its axis.
    pub fn range_error(&self, element: &str, t: f64) -> Option<SolverError> {
        let violation = self.range_violation()?;
        let (min, max) = self.range(violation.variable);
        Some(SolverError::TableRange {
            table: element.to_string(),
            variable: self
                .axes
                .get(violation.variable)
                .map_or_else(String::new, |a| a.name.clone()),
            value: violation.value,
            min,
            max,
            t,
        })
    }

    /// Counts an evaluation outside the range; in `Error` mode records the first such point.
    fn count_exit(&self, variable: usize, value: f64) {
        self.clamped.fetch_add(1, Ordering::Relaxed);
        if let Some(axis) = self.axes.get(variable).filter(|_| variable < 2) {
            // Below the range: the lowest value so far; above: the highest. The "none"
            // marker is NaN, so the first value replaces it.
            let (slot, further): (&AtomicU64, fn(f64, f64) -> bool) = if value < axis.start {
                (&self.reached_low[variable], |new, old| {
                    old.is_nan() || new < old
                })
            } else {
                (&self.reached_high[variable], |new, old| {
                    old.is_nan() || new > old
                })
            };
            let _ = slot.fetch_update(Ordering::Relaxed, Ordering::Relaxed, |old| {
                further(value, f64::from_bits(old)).then_some(value.to_bits())
            });
        }
        if self.extrapolation == Extrapolation::Error
            && self
                .violation_variable
                .compare_exchange(0, variable + 1, Ordering::Relaxed, Ordering::Relaxed)
                .is_ok()
        {
            self.violation_value
                .store(value.to_bits(), Ordering::Relaxed);
        }
    }

    /// Evaluates every output at `x` (one entry per variable) into `out[k]` for
    /// `k < min(out.len(), outputs().len())`; returns true if `x` was outside the range
    /// (counted). Does not allocate. A missing or NaN entry of `x` gives NaN values (not
    /// counted), so does an infinite one unless the table clamps (then it is clamped).
    pub fn eval(&self, x: &[f64], out: &mut [TableValue]) -> bool {
        self.eval_from(0, x, out)
    }

    /// Output `k` at `x` (see [`Table::eval`]); NaN values if there is no output `k`.
    pub fn eval_output(&self, k: usize, x: &[f64]) -> TableValue {
        let mut one = [TableValue::NAN];
        self.eval_from(k, x, &mut one);
        one[0]
    }

    /// Outputs `first..` at `x` into `out` (as many as fit); counts an evaluation outside the range.
    fn eval_from(&self, first: usize, x: &[f64], out: &mut [TableValue]) -> bool {
        let n_outputs = self.outputs.len();
        let first = first.min(n_outputs);
        let coordinate = |i: usize| x.get(i).copied().unwrap_or(f64::NAN);
        let clamp = self.extrapolation == Extrapolation::Clamp;
        let clamped = if let [axis] = self.axes.as_slice() {
            let at = locate(axis, coordinate(0), clamp);
            let (p, dp, ddp) = powers(&at, clamp);
            let scale = slope_scale(axis, &at, clamp);
            let block =
                &self.coefficients[(at.cell * n_outputs + first) * 4..][..(n_outputs - first) * 4];
            for (c, o) in block.chunks_exact(4).zip(out.iter_mut()) {
                let dot = |w: &[f64; 4]| w.iter().zip(c).map(|(w, c)| w * c).sum::<f64>();
                *o = TableValue {
                    value: dot(&p),
                    d: [dot(&dp) * scale, 0.0],
                    dd: [[dot(&ddp) * scale * scale, 0.0], [0.0, 0.0]],
                };
            }
            at.outside.map(|_| 0)
        } else if let [axis1, axis2] = self.axes.as_slice() {
            let at1 = locate(axis1, coordinate(0), clamp);
            let at2 = locate(axis2, coordinate(1), clamp);
            let (p1, dp1, ddp1) = powers(&at1, clamp);
            let (p2, dp2, ddp2) = powers(&at2, clamp);
            let scale1 = slope_scale(axis1, &at1, clamp);
            let scale2 = slope_scale(axis2, &at2, clamp);
            let cell = at1.cell * (axis2.len - 1) + at2.cell;
            let block =
                &self.coefficients[(cell * n_outputs + first) * 16..][..(n_outputs - first) * 16];
            for (c, o) in block.chunks_exact(16).zip(out.iter_mut()) {
                // c · [u₂^q], c · [d/du₂ u₂^q], c · [d²/du₂² u₂^q]: 4-vectors over p.
                let mut row = [[0.0; 4]; 3];
                for p in 0..4 {
                    for q in 0..4 {
                        let cpq = c[4 * p + q];
                        row[0][p] += cpq * p2[q];
                        row[1][p] += cpq * dp2[q];
                        row[2][p] += cpq * ddp2[q];
                    }
                }
                let dot =
                    |w: &[f64; 4], r: &[f64; 4]| w.iter().zip(r).map(|(w, r)| w * r).sum::<f64>();
                let d12 = dot(&dp1, &row[1]) * scale1 * scale2;
                *o = TableValue {
                    value: dot(&p1, &row[0]),
                    d: [dot(&dp1, &row[0]) * scale1, dot(&p1, &row[1]) * scale2],
                    dd: [
                        [dot(&ddp1, &row[0]) * scale1 * scale1, d12],
                        [d12, dot(&p1, &row[2]) * scale2 * scale2],
                    ],
                };
            }
            at1.outside.map(|_| 0).or(at2.outside.map(|_| 1))
        } else {
            None
        };
        if let Some(variable) = clamped {
            self.count_exit(variable, coordinate(variable));
        }
        clamped.is_some()
    }
}

/// 1 or 2 axes, each with at least 2 finite points and a positive step.
fn check_axes(axes: &[Axis]) -> Result<(), TableError> {
    if axes.is_empty() || axes.len() > 2 {
        return Err(TableError::Shape(format!(
            "a table has 1 or 2 axes, got {}",
            axes.len()
        )));
    }
    for axis in axes {
        if axis.len < 2 {
            return Err(TableError::Shape(format!(
                "axis `{}` has {} point(s); a table needs at least 2 per axis",
                axis.name, axis.len
            )));
        }
        let finite = axis.start.is_finite() && axis.step.is_finite() && axis.end().is_finite();
        if !(finite && axis.step > 0.0) {
            return Err(TableError::Shape(format!(
                "axis `{}`: start {} and step {} must be finite and the step positive",
                axis.name, axis.start, axis.step
            )));
        }
    }
    Ok(())
}

/// `[cell][output][coefficient]` from per-output `[cell][coefficient]` arrays.
fn interleave<const N: usize>(per_output: &[Vec<[f64; N]>], n_outputs: usize) -> Vec<f64> {
    let n_cells = per_output.first().map_or(0, |v| v.len());
    let mut out = Vec::with_capacity(n_cells * n_outputs * N);
    for cell in 0..n_cells {
        for output in per_output {
            out.extend_from_slice(&output[cell]);
        }
    }
    out
}

#[cfg(test)]
mod tests;
