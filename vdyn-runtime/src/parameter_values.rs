//! A generated model's run-time parameter set (DESIGN §5, "structure versus numbers"): every
//! number of the model file the generated code reads at run time — parameter fields, table
//! axes and coefficients, tyre property-file numbers and set-up geometry — as one flat array
//! of `f64` in the order `vdyn_gen::codegen::plan::Plan::parameter_layout` writes once for
//! both printers (Rust `Parameters::from_values`, C `<m>_params_from_values`). A module whose
//! structure fingerprint equals a model's runs that model with the model's values: a changed
//! spring rate, mass, table or `.tir` number needs no regeneration.

use nalgebra::Vector3;

use crate::table::{Axis, Table};
use crate::tyre::MagicFormula;

/// Why a parameter set does not fit a generated module.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ParameterValuesError {
    /// The array has another length than the module's layout (`N_VALUES`).
    #[error("{found} parameter values for a module that reads {expected}")]
    Length { expected: usize, found: usize },
    /// An entry the module folded (exactly zero in the model file it was generated from) is
    /// not zero: the structure differs, regenerate.
    #[error(
        "parameter value {index} is {value}, but the generated module folded it as a \
         structural zero (regenerate the module, or run the generic solver)"
    )]
    StructuralZero { index: usize, value: f64 },
    /// A table's coefficients do not fit its grid (`Table::from_coefficients`).
    #[error("table `{table}`: {reason}")]
    Table { table: &'static str, reason: String },
    /// A tyre's property-file numbers do not fit its Magic Formula.
    #[error("tyre `{tyre}`: the Magic Formula numbers do not fit")]
    Tyre { tyre: &'static str },
}

/// Reads a parameter set in layout order (the generated `Parameters::from_values`).
#[derive(Debug, Clone)]
pub struct ValueReader<'a> {
    values: &'a [f64],
    at: usize,
}

impl<'a> ValueReader<'a> {
    /// A reader of `values`, which must hold exactly `expected` numbers and be zero at every
    /// index of `folded` (the module's structural zeros).
    pub fn new(
        values: &'a [f64],
        expected: usize,
        folded: &[usize],
    ) -> Result<ValueReader<'a>, ParameterValuesError> {
        if values.len() != expected {
            return Err(ParameterValuesError::Length {
                expected,
                found: values.len(),
            });
        }
        for &index in folded {
            let value = values[index];
            // `-0.0 == 0.0`: a negative zero folds as well as a zero
            if value != 0.0 {
                return Err(ParameterValuesError::StructuralZero { index, value });
            }
        }
        Ok(ValueReader { values, at: 0 })
    }

    /// The next `n` numbers (the reader was built with the layout's length: every `take` of
    /// the generated code stays in range).
    pub fn take(&mut self, n: usize) -> &'a [f64] {
        let end = (self.at + n).min(self.values.len());
        let slice = &self.values[self.at..end];
        self.at = end;
        slice
    }

    /// The next number.
    pub fn scalar(&mut self) -> f64 {
        self.take(1).first().copied().unwrap_or(0.0)
    }

    /// The next `N` numbers.
    pub fn array<const N: usize>(&mut self) -> [f64; N] {
        let mut a = [0.0; N];
        for (a, v) in a.iter_mut().zip(self.take(N)) {
            *a = *v;
        }
        a
    }

    /// The next `N × M` numbers, row-major.
    pub fn matrix<const N: usize, const M: usize>(&mut self) -> [[f64; M]; N] {
        let mut a = [[0.0; M]; N];
        for row in &mut a {
            *row = self.array();
        }
        a
    }

    /// The next table: `like`'s grid (variables, lengths, outputs, extrapolation) with the
    /// next numbers as each axis' `start` and `step`, then its coefficients (the layout of
    /// `Plan::parameter_layout`). `name` names the table in errors.
    pub fn table(
        &mut self,
        like: &Table,
        name: &'static str,
    ) -> Result<Table, ParameterValuesError> {
        let axes = like
            .axes()
            .iter()
            .map(|a| Axis {
                name: a.name.clone(),
                start: self.scalar(),
                step: self.scalar(),
                len: a.len,
            })
            .collect();
        let coefficients = self.take(like.coefficients().len()).to_vec();
        Table::from_coefficients(axes, like.outputs().to_vec(), coefficients)
            .map(|t| t.with_extrapolation(like.extrapolation()))
            .map_err(|e| ParameterValuesError::Table {
                table: name,
                reason: e.to_string(),
            })
    }

    /// Sets the next numbers as `tyre`'s Magic Formula numbers (`MagicFormula::c_values`).
    pub fn tyre(
        &mut self,
        tyre: &mut MagicFormula,
        name: &'static str,
    ) -> Result<(), ParameterValuesError> {
        let values = self.take(tyre.c_value_count());
        if tyre.set_c_values(values) {
            Ok(())
        } else {
            Err(ParameterValuesError::Tyre { tyre: name })
        }
    }

    /// The next three numbers as a vector (a tyre's set-up geometry).
    pub fn vector(&mut self) -> Vector3<f64> {
        Vector3::from(self.array::<3>())
    }

    /// How many numbers have been read.
    pub fn position(&self) -> usize {
        self.at
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_reader_checks_the_length_and_the_structural_zeros() {
        let v = [1.0, 0.0, 2.0, 3.0, 4.0];
        assert_eq!(
            ValueReader::new(&v, 4, &[]).unwrap_err(),
            ParameterValuesError::Length {
                expected: 4,
                found: 5
            }
        );
        assert_eq!(
            ValueReader::new(&v, 5, &[2]).unwrap_err(),
            ParameterValuesError::StructuralZero {
                index: 2,
                value: 2.0
            }
        );
        let mut r = ValueReader::new(&v, 5, &[1]).unwrap();
        assert_eq!(r.scalar(), 1.0);
        assert_eq!(r.matrix::<2, 2>(), [[0.0, 2.0], [3.0, 4.0]]);
        assert_eq!(r.position(), 5);
    }
}
