//! Partial evaluation of a table: only the outputs and parts (value, `∂/∂x_i`, `∂²/∂x_i∂x_j`)
//! a caller reads. Generated code knows them from its plan (the table outputs that survive
//! dead-code elimination) and calls [`Table::eval_parts`]; the generic solver keeps
//! [`Table::eval`].
//!
//! Every number computed here is computed by exactly the floating-point operations of
//! [`Table::eval`], in the same order (the same cell location, powers, rows and dot products),
//! so it is bit-identical to the full evaluation's; the work for numbers nobody reads is
//! skipped: the dot products of unread parts and, in 2-D, the row `c · [d²/du₂² u₂^q]`
//! (16 multiply-adds) unless `∂²/∂x₁²` is read. (Skipping the other rows too was measured
//! slower in C: the conditional loop is no longer unrolled; callgrind, truck outputs kernel.)

use super::{locate, powers, slope_scale, Extrapolation, Table, TableValue};

/// Bit of part `part` in a part mask: `part` 0 the value, `1 + i` the first derivative
/// `∂/∂x_i`, `3 + 2 i + j` the second derivative `∂²/∂x_i∂x_j` (the numbering of
/// generated code's table outputs).
pub const fn part_bit(part: u8) -> u8 {
    1 << part
}

/// Every part of an output: value, `∂` (2), `∂²` (4).
pub const ALL_PARTS: u8 = 0x7f;

const VALUE: u8 = part_bit(0);
const D0: u8 = part_bit(1);
const D1: u8 = part_bit(2);
const DD00: u8 = part_bit(3);
const DD01: u8 = part_bit(4);
const DD10: u8 = part_bit(5);
const DD11: u8 = part_bit(6);

/// The parts of a table of `n_vars` variables that can be non-zero: in 1-D the value, `∂/∂x₀`
/// and `∂²/∂x₀²` (the others are the constant 0).
pub const fn varying_parts(n_vars: usize) -> u8 {
    if n_vars == 1 {
        VALUE | D0 | DD00
    } else {
        ALL_PARTS
    }
}

impl Table {
    /// Evaluates, at `x`, part `p` of output `k` where bit `p` of `parts[k]` is set (bits as
    /// [`part_bit`]), for `k < min(parts.len(), out.len(), outputs().len())`, into `out[k]`;
    /// every other number of `out` is left as it was. Each computed number equals the one
    /// [`Table::eval`] computes bit for bit. Returns true if `x` was outside the range and counts it,
    /// as [`Table::eval`] does (even if no part is asked for). Does not allocate.
    pub fn eval_parts(&self, x: &[f64], parts: &[u8], out: &mut [TableValue]) -> bool {
        let n_outputs = self.outputs.len();
        let coordinate = |i: usize| x.get(i).copied().unwrap_or(f64::NAN);
        let clamp = self.extrapolation == Extrapolation::Clamp;
        let clamped = if let [axis] = self.axes.as_slice() {
            let at = locate(axis, coordinate(0), clamp);
            let (p, dp, ddp) = powers(&at, clamp);
            let scale = slope_scale(axis, &at, clamp);
            let block = &self.coefficients[at.cell * n_outputs * 4..][..n_outputs * 4];
            for ((c, o), &mask) in block.chunks_exact(4).zip(out.iter_mut()).zip(parts) {
                let dot = |w: &[f64; 4]| w.iter().zip(c).map(|(w, c)| w * c).sum::<f64>();
                if mask & VALUE != 0 {
                    o.value = dot(&p);
                }
                if mask & D0 != 0 {
                    o.d[0] = dot(&dp) * scale;
                }
                if mask & D1 != 0 {
                    o.d[1] = 0.0;
                }
                if mask & DD00 != 0 {
                    o.dd[0][0] = dot(&ddp) * scale * scale;
                }
                if mask & DD01 != 0 {
                    o.dd[0][1] = 0.0;
                }
                if mask & DD10 != 0 {
                    o.dd[1][0] = 0.0;
                }
                if mask & DD11 != 0 {
                    o.dd[1][1] = 0.0;
                }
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
            let block = &self.coefficients[cell * n_outputs * 16..][..n_outputs * 16];
            for ((c, o), &mask) in block.chunks_exact(16).zip(out.iter_mut()).zip(parts) {
                // The rows of `Table::eval` over p: `c · [u₂^q]` (value, ∂/∂x₀, ∂²/∂x₀²) and
                // `c · [d/du₂ u₂^q]` (∂/∂x₁, ∂²/∂x₀∂x₁) in one pass over `c`, as there (cheaper
                // than skipping either: the loop stays branch-free), `c · [d²/du₂² u₂^q]` only
                // for ∂²/∂x₁².
                let mut row = [[0.0; 4]; 3];
                for p in 0..4 {
                    for q in 0..4 {
                        let cpq = c[4 * p + q];
                        row[0][p] += cpq * p2[q];
                        row[1][p] += cpq * dp2[q];
                    }
                }
                if mask & DD11 != 0 {
                    for p in 0..4 {
                        for q in 0..4 {
                            row[2][p] += c[4 * p + q] * ddp2[q];
                        }
                    }
                }
                let dot =
                    |w: &[f64; 4], r: &[f64; 4]| w.iter().zip(r).map(|(w, r)| w * r).sum::<f64>();
                if mask & VALUE != 0 {
                    o.value = dot(&p1, &row[0]);
                }
                if mask & D0 != 0 {
                    o.d[0] = dot(&dp1, &row[0]) * scale1;
                }
                if mask & DD00 != 0 {
                    o.dd[0][0] = dot(&ddp1, &row[0]) * scale1 * scale1;
                }
                if mask & D1 != 0 {
                    o.d[1] = dot(&p1, &row[1]) * scale2;
                }
                if mask & (DD01 | DD10) != 0 {
                    let d12 = dot(&dp1, &row[1]) * scale1 * scale2;
                    if mask & DD01 != 0 {
                        o.dd[0][1] = d12;
                    }
                    if mask & DD10 != 0 {
                        o.dd[1][0] = d12;
                    }
                }
                if mask & DD11 != 0 {
                    o.dd[1][1] = dot(&p1, &row[2]) * scale2 * scale2;
                }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::table::Axis;

    /// Deterministic pseudo-random numbers (SplitMix64).
    struct Random(u64);

    impl Random {
        fn next_u64(&mut self) -> u64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^ (z >> 31)
        }
        fn uniform(&mut self, a: f64, b: f64) -> f64 {
            a + (b - a) * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
        }
        fn below(&mut self, n: usize) -> usize {
            (self.next_u64() % n as u64) as usize
        }
    }

    fn random_table(random: &mut Random, vars: usize, outputs: usize) -> Table {
        let axes: Vec<Axis> = (0..vars)
            .map(|i| Axis {
                name: format!("x{i}"),
                start: random.uniform(-5.0, 5.0),
                step: random.uniform(0.01, 2.0),
                len: 2 + random.below(12),
            })
            .collect();
        let points: usize = axes.iter().map(|a| a.len).product();
        let values = (0..outputs)
            .map(|_| {
                let scale = 10f64.powf(random.uniform(-3.0, 4.0));
                (0..points)
                    .map(|_| scale * random.uniform(-1.0, 1.0))
                    .collect()
            })
            .collect();
        let names = (0..outputs).map(|k| format!("y{k}")).collect();
        // Every behaviour outside the range: the point set reaches 20 % beyond it.
        let extrapolation = [
            Extrapolation::Linear,
            Extrapolation::Clamp,
            Extrapolation::Error,
        ][random.below(3)];
        Table::from_grid(axes, names, values)
            .expect("a valid grid")
            .with_extrapolation(extrapolation)
    }

    /// A point over the table's range and 20 % beyond it; now and then a grid end exactly,
    /// a NaN or an infinity.
    fn random_point(random: &mut Random, table: &Table) -> [f64; 2] {
        let mut x = [0.0; 2];
        for (i, xi) in x.iter_mut().enumerate().take(table.n_vars()) {
            let (a, b) = table.range(i);
            *xi = match random.below(20) {
                0 => a,
                1 => b,
                2 => f64::NAN,
                3 => f64::INFINITY,
                _ => a + (b - a) * random.uniform(-0.2, 1.2),
            };
        }
        x
    }

    /// The 7 numbers of a value by part index.
    fn parts_of(v: &TableValue) -> [f64; 7] {
        [
            v.value, v.d[0], v.d[1], v.dd[0][0], v.dd[0][1], v.dd[1][0], v.dd[1][1],
        ]
    }

    /// Random tables of 1 and 2 variables with 1 to 6 outputs, random part masks (each output
    /// its own, the empty and the full mask included) at random points: every asked-for number
    /// has the bits of `eval`'s, every other is left untouched (a sentinel), and clamping is
    /// reported and counted alike.
    #[test]
    fn partial_evaluation_equals_the_full_one_bit_for_bit_on_the_parts_asked_for() {
        let mut random = Random(11);
        let sentinel = TableValue {
            value: 1234.5,
            d: [-7.25, 3.5],
            dd: [[0.125, -9.0], [42.0, -0.5]],
        };
        let mut checked = 0usize;
        for case in 0..120 {
            let vars = 1 + case % 2;
            let outputs = 1 + random.below(6);
            let table = random_table(&mut random, vars, outputs);
            let full_table = table.clone();
            let mut full = vec![TableValue::default(); outputs];
            let mut partial = vec![sentinel; outputs];
            for _ in 0..200 {
                let x = random_point(&mut random, &table);
                let x = &x[..vars];
                let masks: Vec<u8> = (0..outputs)
                    .map(|_| match random.below(8) {
                        0 => 0,
                        1 => ALL_PARTS,
                        _ => (random.next_u64() & u64::from(ALL_PARTS)) as u8,
                    })
                    .collect();
                partial.fill(sentinel);
                let clamped_full = full_table.eval(x, &mut full);
                let clamped_partial = table.eval_parts(x, &masks, &mut partial);
                assert_eq!(clamped_full, clamped_partial, "clamp flag at {x:?}");
                for k in 0..outputs {
                    let (f, p, s) = (
                        parts_of(&full[k]),
                        parts_of(&partial[k]),
                        parts_of(&sentinel),
                    );
                    for part in 0..7u8 {
                        let expected = if masks[k] & part_bit(part) != 0 {
                            checked += 1;
                            f[usize::from(part)]
                        } else {
                            s[usize::from(part)]
                        };
                        let got = p[usize::from(part)];
                        assert_eq!(
                            got.to_bits(),
                            expected.to_bits(),
                            "case {case} ({vars}-D, {outputs} outputs), output {k}, part {part}, \
                             mask {:#04x}, at {x:?}: {got:e} vs {expected:e}",
                            masks[k]
                        );
                    }
                }
            }
            assert_eq!(table.clamp_count(), full_table.clamp_count(), "case {case}");
        }
        assert!(checked > 200_000, "only {checked} numbers compared");
    }

    /// Fewer masks or outputs than the table has: only the outputs both cover are written.
    #[test]
    fn partial_evaluation_writes_only_the_outputs_it_has_masks_and_room_for() {
        let mut random = Random(5);
        let table = random_table(&mut random, 2, 4);
        let x = [table.range(0).0, table.range(1).1];
        let mut full = [TableValue::default(); 4];
        table.eval(&x, &mut full);
        let mut partial = [TableValue::NAN; 4];
        table.eval_parts(&x, &[ALL_PARTS, part_bit(2)], &mut partial);
        assert_eq!(partial[0], full[0]);
        assert_eq!(partial[1].d[1].to_bits(), full[1].d[1].to_bits());
        assert!(partial[1].value.is_nan() && partial[2].value.is_nan());
        assert!(parts_of(&partial[3]).iter().all(|v| v.is_nan()));
        let mut short = [TableValue::NAN; 1];
        table.eval_parts(&x, &[ALL_PARTS; 4], &mut short);
        assert_eq!(short[0], full[0]);
    }

    #[test]
    fn varying_parts_are_the_non_constant_ones() {
        assert_eq!(varying_parts(1), 0b000_1011);
        assert_eq!(varying_parts(2), ALL_PARTS);
        assert_eq!(part_bit(3 + 2 + 1), 0x40);
    }
}
