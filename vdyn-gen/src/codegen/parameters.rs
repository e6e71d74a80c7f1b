//! The parameter struct of a generated model: every number of the model file that is a
//! *parameter* (masses, COMs, inertias, gravity, joint origins, force-element constants) is a
//! load from it, so a sweep over them needs no regeneration. What is *topology* is folded at
//! generation time: the tree, joint kinds and axes, which force elements act where, and every
//! parameter entry that is exactly zero in the model file (a zero offset or product of
//! inertia is a structural zero; changing it in the struct has no effect: regenerate). The
//! plan's `structure_fingerprint` hashes what is folded, `parameter_layout` lists the numbers
//! the generated code reads at run time (DESIGN §5, structure versus numbers).

use super::plan::{Load, ParameterField, PlanRoad, PlanTable, PlanTyre, TyreFile};
use super::tracer::Sym;

#[derive(Debug, Default)]
pub struct Parameters {
    pub fields: Vec<ParameterField>,
    /// Tables, embedded by their fitted coefficients.
    pub tables: Vec<PlanTable>,
    /// Tyre elements, their embedded property files and the road.
    pub tyres: Vec<PlanTyre>,
    pub tyre_files: Vec<TyreFile>,
    pub road: Option<PlanRoad>,
}

/// A registered field.
#[derive(Debug, Clone, Copy)]
pub struct FieldId(usize);

impl Parameters {
    pub fn add(&mut self, name: &str, doc: &str, shape: &[usize], values: Vec<f64>) -> FieldId {
        debug_assert_eq!(shape.iter().product::<usize>(), values.len());
        self.fields.push(ParameterField {
            name: name.to_string(),
            doc: doc.to_string(),
            shape: shape.to_vec(),
            values,
        });
        FieldId(self.fields.len() - 1)
    }

    /// Registers a table; returns its index.
    pub fn add_table(
        &mut self,
        name: &str,
        element: &str,
        doc: &str,
        table: &vdyn_formulation::table::Table,
    ) -> usize {
        self.tables.push(PlanTable {
            name: name.to_string(),
            element: element.to_string(),
            extrapolation: table.extrapolation(),
            doc: doc.to_string(),
            axes: table
                .axes()
                .iter()
                .map(|a| (a.name.clone(), a.start, a.step, a.len))
                .collect(),
            outputs: table.outputs().to_vec(),
            coefficients: table.coefficients().to_vec(),
        });
        self.tables.len() - 1
    }

    /// Entry `flat` (row-major) of a field: a load, or the structural zero.
    pub fn get(&self, field: FieldId, flat: usize) -> Sym {
        let value = self.fields[field.0].values[flat];
        if value == 0.0 {
            Sym::zero()
        } else {
            Sym::load(Load::Parameter {
                field: field.0,
                flat,
            })
        }
    }
}

impl Parameters {
    /// Entry `flat` of a field as a load even when it is zero: a parameter a user is meant to
    /// set (the CoG point of the outputs, which is zero in `y` on a symmetric vehicle).
    pub fn load(&self, field: FieldId, flat: usize) -> Sym {
        Sym::load(Load::Parameter {
            field: field.0,
            flat,
        })
    }
}

/// A Rust/C identifier from a model name (`spring-FL 2` → `spring_fl_2`).
pub fn identifier(name: &str) -> String {
    let mut s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() || s.starts_with(|c: char| c.is_ascii_digit()) {
        s.insert(0, '_');
    }
    s
}
