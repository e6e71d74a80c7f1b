//! Regular-grid spline tables with analytic first and second derivatives.
//! PLACEHOLDER API: the tables helper replaces this file with the implementation.

use std::path::Path;

/// One regular grid axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    pub name: String,
    pub start: f64,
    pub step: f64,
    pub len: usize,
}

/// Value and derivatives of one output at a point. `d[i] = ∂/∂x_i`, `dd[i][j] = ∂²/∂x_i∂x_j`;
/// entries of variables the table does not have are zero.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct TableValue {
    pub value: f64,
    pub d: [f64; 2],
    pub dd: [[f64; 2]; 2],
}

#[derive(Debug, Clone)]
pub struct Table {
    axes: Vec<Axis>,
    outputs: Vec<String>,
}

#[derive(Debug, thiserror::Error)]
pub enum TableError {
    #[error("{0}")]
    Placeholder(String),
}

impl Table {
    pub fn from_csv(
        _path: &Path,
        _variables: &[&str],
        _outputs: &[&str],
    ) -> Result<Table, TableError> {
        todo!()
    }
    pub fn from_grid(
        axes: Vec<Axis>,
        outputs: Vec<String>,
        _values: Vec<Vec<f64>>,
    ) -> Result<Table, TableError> {
        Ok(Table { axes, outputs })
    }
    pub fn axes(&self) -> &[Axis] {
        &self.axes
    }
    pub fn outputs(&self) -> &[String] {
        &self.outputs
    }
    pub fn eval(&self, _x: &[f64], _out: &mut [TableValue]) -> bool {
        todo!()
    }
    pub fn clamp_count(&self) -> u64 {
        0
    }
}
