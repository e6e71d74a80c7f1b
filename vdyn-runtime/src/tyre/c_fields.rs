//! The numbers of a Magic Formula tyre as the C runtime's `vdyn_mf` holds them
//! (`vdyn-runtime/c/vdyn_runtime.h`): vdyn-gen writes a `vdyn_mf` initialiser from
//! [`MagicFormula::c_fields`], so generated C carries the property file's values without a
//! `.tir` reader. The member names are the lower-case `.tir` keys (the Rust field names), in
//! the order of [`TyreParams`]' groups, after `fittyp` and `mu_road`. Nothing is derived:
//! every quantity `MagicFormula::steady_state` computes from the parameters the C computes
//! the same way at each call, so a member changed at run time (an FMU tunable) takes effect.

use super::params::TyreParams;
use super::steady_state::MagicFormula;

impl MagicFormula {
    /// `(member name, value)` of every member of the C struct `vdyn_mf`, in its declaration
    /// order (tests/c_runtime.rs checks the two agree).
    pub fn c_fields(&self) -> Vec<(&'static str, f64)> {
        let p: &TyreParams = &self.params;
        let mut fields = vec![("fittyp", p.fittyp as f64), ("mu_road", self.mu_road)];
        fields.extend(p.model.fields());
        fields.extend(p.dimension.fields());
        fields.extend(p.operating.fields());
        fields.extend(p.inertia.fields());
        fields.extend(p.vertical.fields());
        fields.extend(p.structural.fields());
        fields.extend(p.contact_patch.fields());
        fields.extend(p.ranges.fields());
        fields.extend(p.scaling.fields());
        fields.extend(p.longitudinal.fields());
        fields.extend(p.overturning.fields());
        fields.extend(p.lateral.fields());
        fields.extend(p.rolling.fields());
        fields.extend(p.aligning.fields());
        fields.extend(p.turn_slip.fields());
        fields
    }
}

impl MagicFormula {
    /// Number of [`MagicFormula::c_values`].
    pub fn c_value_count(&self) -> usize {
        self.c_fields().len() - 1
    }

    /// The numbers of [`MagicFormula::c_fields`] after `fittyp` (which picks the equations:
    /// structure), in that order: a generated module's run-time parameter values of the tyre
    /// (`Plan::parameter_layout`), so a changed property-file number needs no regeneration.
    pub fn c_values(&self) -> Vec<f64> {
        self.c_fields()
            .into_iter()
            .skip(1)
            .map(|(_, v)| v)
            .collect()
    }

    /// Sets the numbers [`MagicFormula::c_values`] lists; `false` (and nothing changed) when
    /// `values` has another length.
    pub fn set_c_values(&mut self, values: &[f64]) -> bool {
        if values.len() != self.c_value_count() {
            return false;
        }
        self.mu_road = values[0];
        let mut rest = values[1..].iter().copied();
        let p = &mut self.params;
        p.model.set_fields(&mut rest);
        p.dimension.set_fields(&mut rest);
        p.operating.set_fields(&mut rest);
        p.inertia.set_fields(&mut rest);
        p.vertical.set_fields(&mut rest);
        p.structural.set_fields(&mut rest);
        p.contact_patch.set_fields(&mut rest);
        p.ranges.set_fields(&mut rest);
        p.scaling.set_fields(&mut rest);
        p.longitudinal.set_fields(&mut rest);
        p.overturning.set_fields(&mut rest);
        p.lateral.set_fields(&mut rest);
        p.rolling.set_fields(&mut rest);
        p.aligning.set_fields(&mut rest);
        p.turn_slip.set_fields(&mut rest);
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tyre::params::{
        Aligning, ContactPatch, Dimensions, Inertia, Lateral, Longitudinal, Model,
        OperatingConditions, Overturning, Ranges, Rolling, Scaling, Structural, TurnSlip, Vertical,
    };

    #[test]
    fn c_values_round_trip_and_a_changed_value_is_set() {
        let text = "[MODEL]\nFITTYP = 61\n[VERTICAL]\nFNOMIN = 4000\n[DIMENSION]\n\
                    UNLOADED_RADIUS = 0.3\n[LONGITUDINAL_COEFFICIENTS]\nPCX1 = 1.6\nPDX1 = 1\n\
                    PKX1 = 20\n[LATERAL_COEFFICIENTS]\nPCY1 = 1.3\nPDY1 = 1\nPKY1 = -20\n\
                    [ALIGNING_COEFFICIENTS]\nQBZ1 = 10\nQCZ1 = 1.1\nQDZ1 = 0.1\n";
        let params = TyreParams::from_str(text, std::path::Path::new("t.tir")).unwrap();
        let tyre = MagicFormula::new(params);
        let mut values = tyre.c_values();
        assert_eq!(values.len(), tyre.c_value_count());
        let mut copy = tyre.clone();
        assert!(copy.set_c_values(&values));
        assert_eq!(copy, tyre);
        let k = tyre
            .c_fields()
            .iter()
            .position(|(m, _)| *m == "pdy1")
            .unwrap()
            - 1;
        values[k] = 0.8;
        assert!(copy.set_c_values(&values));
        assert_eq!(copy.params.lateral.pdy1, 0.8);
        assert!(!copy.set_c_values(&values[1..]));
    }

    #[test]
    fn c_fields_are_the_lower_case_keys_of_every_group_after_fittyp_and_mu_road() {
        let text = "[MODEL]\nFITTYP = 61\n[VERTICAL]\nFNOMIN = 4000\n[DIMENSION]\n\
                    UNLOADED_RADIUS = 0.3\n[LONGITUDINAL_COEFFICIENTS]\nPCX1 = 1.6\nPDX1 = 1\n\
                    PKX1 = 20\n[LATERAL_COEFFICIENTS]\nPCY1 = 1.3\nPDY1 = 1\nPKY1 = -20\n\
                    [ALIGNING_COEFFICIENTS]\nQBZ1 = 10\nQCZ1 = 1.1\nQDZ1 = 0.1\n";
        let params = TyreParams::from_str(text, std::path::Path::new("t.tir")).unwrap();
        let mut tyre = MagicFormula::new(params);
        tyre.mu_road = 0.7;
        let fields = tyre.c_fields();
        let keys: Vec<String> = [
            Model::KEYS,
            Dimensions::KEYS,
            OperatingConditions::KEYS,
            Inertia::KEYS,
            Vertical::KEYS,
            Structural::KEYS,
            ContactPatch::KEYS,
            Ranges::KEYS,
            Scaling::KEYS,
            Longitudinal::KEYS,
            Overturning::KEYS,
            Lateral::KEYS,
            Rolling::KEYS,
            Aligning::KEYS,
            TurnSlip::KEYS,
        ]
        .iter()
        .flat_map(|k| k.iter())
        .map(|(k, _)| k.to_ascii_lowercase())
        .collect();
        assert_eq!(fields.len(), keys.len() + 2);
        assert_eq!(fields[0], ("fittyp", 61.0));
        assert_eq!(fields[1], ("mu_road", 0.7));
        for ((name, _), key) in fields[2..].iter().zip(&keys) {
            assert_eq!(name, key);
        }
        let value = |name: &str| fields.iter().find(|(n, _)| *n == name).unwrap().1;
        assert_eq!(value("fnomin"), 4000.0);
        assert_eq!(value("unloaded_radius"), 0.3);
        assert_eq!(value("pky1"), -20.0);
        assert_eq!(value("lmuy"), 1.0); // a default
    }
}
