//! The typed Magic Formula parameter set, grouped as in the property file. Defaults for absent
//! keys are MF-Tyre's / MFeval 4.3.1's (`readTIR`): scaling factors 1, turn-slip coefficients
//! PDXP1 = 0.4, PKYP1 = 1, PDYP1 = 0.4, PHYP1 = 1, PHYP2 = 0.15, PHYP4 = -4, PECP1 = 0.5,
//! QDTP1 = 10, QCRP1 = 0.2, QCRP2 = 0.1, QBRP1 = 0.1, QDRP1 = 1, Q_FZ2 = 1e-4, Q_RE0 = 1, ...
//!
//! Required keys (an error naming the file and the section's line when absent): FITTYP,
//! FNOMIN, UNLOADED_RADIUS, and the core coefficients of the fitted model (both MF 5.2 and
//! 6.x): PCX1, PDX1, PKX1 (Fx), PCY1, PDY1, PKY1 (Fy), QBZ1, QCZ1, QDZ1 (Mz). A default for
//! those would silently describe another tyre.

use super::tir::{TirDocument, TirValue};
use super::units::{Dimension, UnitSystem};
use super::TyreError;
use crate::scalar::Scalar;
use std::path::Path;

/// Declares one parameter group: a struct of scalar fields (`f64` as read from the file, or
/// the scalar the Magic Formula runs on), its defaults, its keys and their dimensions, and
/// [`map`](Model::map) to build the group in another scalar.
macro_rules! parameter_group {
    ($(#[$meta:meta])* $name:ident {
        $( $(#[$fmeta:meta])* $field:ident : $key:literal = $default:expr, $dim:ident; )*
    }) => {
        $(#[$meta])*
        #[derive(Debug, Clone, PartialEq)]
        pub struct $name<S = f64> {
            $( $(#[$fmeta])* #[doc = $key] pub $field: S, )*
        }
        impl Default for $name {
            fn default() -> Self {
                Self { $( $field: $default, )* }
            }
        }
        impl $name {
            /// The property-file keys of this group and their dimensions.
            pub const KEYS: &'static [(&'static str, Dimension)] = &[ $( ($key, Dimension::$dim), )* ];
            /// `(field name, value)` of every parameter, in declaration order (the members of
            /// the C runtime's `vdyn_mf`; see `MagicFormula::c_fields`).
            pub fn fields(&self) -> impl Iterator<Item = (&'static str, f64)> {
                [ $( (stringify!($field), self.$field), )* ].into_iter()
            }
            /// The group in the scalar `T`: `coefficient(key, value)` gives each field from its
            /// `.tir` key and SI value (see [`TyreParams::map_coefficients`]).
            pub fn map<T>(&self, coefficient: &mut impl FnMut(&'static str, f64) -> T) -> $name<T> {
                $name { $( $field: coefficient($key, self.$field), )* }
            }
            /// Sets every field from `values`, in [`fields`](Self::fields) order (the inverse
            /// of `fields`; a generated module's parameter values). Fields left without a
            /// value keep theirs.
            pub fn set_fields(&mut self, values: &mut impl Iterator<Item = f64>) {
                $( if let Some(v) = values.next() { self.$field = v; } )*
            }
            fn slot(&mut self, key: &str) -> Option<&mut f64> {
                match key {
                    $( $key => Some(&mut self.$field), )*
                    _ => None,
                }
            }
        }
    };
}

parameter_group! {
    /// `[MODEL]` and the numeric keys of `[MDI_HEADER]` (FITTYP is [`TyreParams::version`]).
    Model {
        longvl: "LONGVL" = 16.7, Speed;
        vxlow: "VXLOW" = 1.0, Speed;
        road_increment: "ROAD_INCREMENT" = 0.01, Length;
        road_direction: "ROAD_DIRECTION" = 1.0, None;
        user_sub_id: "USER_SUB_ID" = 815.0, None;
        n_tire_states: "N_TIRE_STATES" = 4.0, None;
        /// ADAMS/TNO use mode of the file (not MFeval's; see `UseMode`).
        use_mode: "USE_MODE" = 124.0, None;
        hmax_local: "HMAX_LOCAL" = 2.5e-4, Time;
        time_switch_integ: "TIME_SWITCH_INTEG" = 0.1, Time;
        switch_integ: "SWITCH_INTEG" = 0.0, None;
        file_version: "FILE_VERSION" = 3.0, None;
    }
}

parameter_group! {
    /// `[DIMENSION]`
    Dimensions {
        unloaded_radius: "UNLOADED_RADIUS" = 0.3135, Length;
        width: "WIDTH" = 0.205, Length;
        aspect_ratio: "ASPECT_RATIO" = 0.6, None;
        rim_radius: "RIM_RADIUS" = 0.1905, Length;
        rim_width: "RIM_WIDTH" = 0.152, Length;
    }
}

parameter_group! {
    /// `[OPERATING_CONDITIONS]`
    OperatingConditions {
        inflpres: "INFLPRES" = 220000.0, Pressure;
        nompres: "NOMPRES" = 220000.0, Pressure;
    }
}

parameter_group! {
    /// `[INERTIA]` (MASS of this section; the `[UNITS]` MASS is a unit name)
    Inertia {
        mass: "MASS" = 9.3, Mass;
        ixx: "IXX" = 0.391, Inertia;
        iyy: "IYY" = 0.736, Inertia;
        belt_mass: "BELT_MASS" = 7.0, Mass;
        belt_ixx: "BELT_IXX" = 0.34, Inertia;
        belt_iyy: "BELT_IYY" = 0.6, Inertia;
        gravity: "GRAVITY" = -9.81, Acceleration;
    }
}

parameter_group! {
    /// `[VERTICAL]`
    Vertical {
        fnomin: "FNOMIN" = 4000.0, Force;
        vertical_stiffness: "VERTICAL_STIFFNESS" = 200000.0, Stiffness;
        vertical_damping: "VERTICAL_DAMPING" = 50.0, Damping;
        mc_contour_a: "MC_CONTOUR_A" = 0.5, None;
        mc_contour_b: "MC_CONTOUR_B" = 0.5, None;
        breff: "BREFF" = 8.4, None;
        dreff: "DREFF" = 0.27, None;
        freff: "FREFF" = 0.07, None;
        q_re0: "Q_RE0" = 1.0, None;
        q_v1: "Q_V1" = 0.0, None;
        q_v2: "Q_V2" = 0.0, None;
        q_fz2: "Q_FZ2" = 1.0e-4, None;
        /// Camber influence on vertical stiffness (MF 6.1 equation manual; 0 in all samples).
        q_fz3: "Q_FZ3" = 0.0, None;
        q_fcx: "Q_FCX" = 0.0, None;
        q_fcy: "Q_FCY" = 0.0, None;
        q_cam: "Q_CAM" = 0.0, None;
        pfz1: "PFZ1" = 0.0, None;
        bottom_offst: "BOTTOM_OFFST" = 0.01, Length;
        bottom_stiff: "BOTTOM_STIFF" = 2.0e6, Stiffness;
        q_fcy2: "Q_FCY2" = 0.0, None;
        q_cam1: "Q_CAM1" = 0.0, None;
        q_cam2: "Q_CAM2" = 0.0, None;
        q_cam3: "Q_CAM3" = 0.0, None;
        q_fys1: "Q_FYS1" = 0.0, None;
        q_fys2: "Q_FYS2" = 0.0, None;
        q_fys3: "Q_FYS3" = 0.0, None;
    }
}

parameter_group! {
    /// `[STRUCTURAL]`
    Structural {
        longitudinal_stiffness: "LONGITUDINAL_STIFFNESS" = 300000.0, Stiffness;
        lateral_stiffness: "LATERAL_STIFFNESS" = 100000.0, Stiffness;
        yaw_stiffness: "YAW_STIFFNESS" = 5000.0, AngularStiffness;
        freq_long: "FREQ_LONG" = 80.0, Frequency;
        freq_lat: "FREQ_LAT" = 40.0, Frequency;
        freq_yaw: "FREQ_YAW" = 50.0, Frequency;
        freq_windup: "FREQ_WINDUP" = 70.0, Frequency;
        damp_long: "DAMP_LONG" = 0.04, None;
        damp_lat: "DAMP_LAT" = 0.04, None;
        damp_yaw: "DAMP_YAW" = 0.04, None;
        damp_windup: "DAMP_WINDUP" = 0.04, None;
        damp_residual: "DAMP_RESIDUAL" = 0.002, None;
        damp_vlow: "DAMP_VLOW" = 0.001, None;
        q_bvx: "Q_BVX" = 0.0, None;
        q_bvt: "Q_BVT" = 0.0, None;
        pcfx1: "PCFX1" = 0.0, None;
        pcfx2: "PCFX2" = 0.0, None;
        pcfx3: "PCFX3" = 0.0, None;
        pcfy1: "PCFY1" = 0.0, None;
        pcfy2: "PCFY2" = 0.0, None;
        pcfy3: "PCFY3" = 0.0, None;
        pcmz1: "PCMZ1" = 0.0, None;
    }
}

parameter_group! {
    /// `[CONTACT_PATCH]` (Q_A1/Q_A2: MF 5.2 contact length)
    ContactPatch {
        q_ra1: "Q_RA1" = 0.5, None;
        q_ra2: "Q_RA2" = 1.0, None;
        q_rb1: "Q_RB1" = 1.0, None;
        q_rb2: "Q_RB2" = -1.0, None;
        ellips_shift: "ELLIPS_SHIFT" = 0.8, None;
        ellips_length: "ELLIPS_LENGTH" = 1.0, None;
        ellips_height: "ELLIPS_HEIGHT" = 1.0, None;
        ellips_order: "ELLIPS_ORDER" = 1.8, None;
        ellips_max_step: "ELLIPS_MAX_STEP" = 0.025, Length;
        ellips_nwidth: "ELLIPS_NWIDTH" = 10.0, None;
        ellips_nlength: "ELLIPS_NLENGTH" = 10.0, None;
        env_c1: "ENV_C1" = 0.0, None;
        env_c2: "ENV_C2" = 0.0, None;
        q_a1: "Q_A1" = 0.0, None;
        q_a2: "Q_A2" = 0.0, None;
    }
}

parameter_group! {
    /// The validity ranges: `[INFLATION_PRESSURE_RANGE]`, `[VERTICAL_FORCE_RANGE]`,
    /// `[LONG_SLIP_RANGE]`, `[SLIP_ANGLE_RANGE]`, `[INCLINATION_ANGLE_RANGE]`.
    Ranges {
        presmin: "PRESMIN" = 10000.0, Pressure;
        presmax: "PRESMAX" = 1.0e6, Pressure;
        fzmin: "FZMIN" = 100.0, Force;
        fzmax: "FZMAX" = 10000.0, Force;
        kpumin: "KPUMIN" = -1.5, None;
        kpumax: "KPUMAX" = 1.5, None;
        alpmin: "ALPMIN" = -1.5, Angle;
        alpmax: "ALPMAX" = 1.5, Angle;
        cammin: "CAMMIN" = -0.175, Angle;
        cammax: "CAMMAX" = 0.175, Angle;
    }
}

parameter_group! {
    /// `[SCALING_COEFFICIENTS]` (all default 1). Road friction enters through
    /// `MagicFormula::mu_road`, which multiplies LMUX and LMUY.
    Scaling {
        lfzo: "LFZO" = 1.0, None;
        lcx: "LCX" = 1.0, None;
        lmux: "LMUX" = 1.0, None;
        lex: "LEX" = 1.0, None;
        lkx: "LKX" = 1.0, None;
        lhx: "LHX" = 1.0, None;
        lvx: "LVX" = 1.0, None;
        lcy: "LCY" = 1.0, None;
        lmuy: "LMUY" = 1.0, None;
        ley: "LEY" = 1.0, None;
        lky: "LKY" = 1.0, None;
        lhy: "LHY" = 1.0, None;
        lvy: "LVY" = 1.0, None;
        ltr: "LTR" = 1.0, None;
        lres: "LRES" = 1.0, None;
        lxal: "LXAL" = 1.0, None;
        lyka: "LYKA" = 1.0, None;
        lvyka: "LVYKA" = 1.0, None;
        ls: "LS" = 1.0, None;
        lkyc: "LKYC" = 1.0, None;
        lkzc: "LKZC" = 1.0, None;
        lvmx: "LVMX" = 1.0, None;
        lmx: "LMX" = 1.0, None;
        lmy: "LMY" = 1.0, None;
        lmp: "LMP" = 1.0, None;
        /// MF 5.2 camber scalings (MFeval does not use them; kept).
        lgax: "LGAX" = 1.0, None;
        lgay: "LGAY" = 1.0, None;
        lgaz: "LGAZ" = 1.0, None;
        lgyr: "LGYR" = 1.0, None;
        /// MF 5.2 relaxation-length scalings.
        lsgkp: "LSGKP" = 1.0, None;
        lsgal: "LSGAL" = 1.0, None;
    }
}

parameter_group! {
    /// `[LONGITUDINAL_COEFFICIENTS]` (PTX1-3: MF 5.2 relaxation length)
    Longitudinal {
        pcx1: "PCX1" = 1.65, None;
        pdx1: "PDX1" = 1.3, None;
        pdx2: "PDX2" = -0.15, None;
        pdx3: "PDX3" = 0.0, None;
        pex1: "PEX1" = 0.0, None;
        pex2: "PEX2" = 0.0, None;
        pex3: "PEX3" = 0.0, None;
        pex4: "PEX4" = 0.0, None;
        pkx1: "PKX1" = 20.0, None;
        pkx2: "PKX2" = 0.0, None;
        pkx3: "PKX3" = 0.0, None;
        phx1: "PHX1" = 0.0, None;
        phx2: "PHX2" = 0.0, None;
        pvx1: "PVX1" = 0.0, None;
        pvx2: "PVX2" = 0.0, None;
        ppx1: "PPX1" = 0.0, None;
        ppx2: "PPX2" = 0.0, None;
        ppx3: "PPX3" = 0.0, None;
        ppx4: "PPX4" = 0.0, None;
        rbx1: "RBX1" = 20.0, None;
        rbx2: "RBX2" = 15.0, None;
        rbx3: "RBX3" = 0.0, None;
        rcx1: "RCX1" = 1.0, None;
        rex1: "REX1" = 0.0, None;
        rex2: "REX2" = 0.0, None;
        rhx1: "RHX1" = 0.0, None;
        ptx1: "PTX1" = 0.0, None;
        ptx2: "PTX2" = 0.0, None;
        ptx3: "PTX3" = 0.0, None;
    }
}

parameter_group! {
    /// `[OVERTURNING_COEFFICIENTS]`
    Overturning {
        qsx1: "QSX1" = 0.0, None;
        qsx2: "QSX2" = 0.0, None;
        qsx3: "QSX3" = 0.0, None;
        qsx4: "QSX4" = 5.0, None;
        qsx5: "QSX5" = 1.0, None;
        qsx6: "QSX6" = 10.0, None;
        qsx7: "QSX7" = 0.0, None;
        qsx8: "QSX8" = 0.0, None;
        qsx9: "QSX9" = 0.4, None;
        qsx10: "QSX10" = 0.0, None;
        qsx11: "QSX11" = 5.0, None;
        qsx12: "QSX12" = 0.0, None;
        qsx13: "QSX13" = 0.0, None;
        qsx14: "QSX14" = 0.0, None;
        ppmx1: "PPMX1" = 0.0, None;
    }
}

parameter_group! {
    /// `[LATERAL_COEFFICIENTS]` (PHY3, PTY1-2: MF 5.2)
    Lateral {
        pcy1: "PCY1" = 1.3, None;
        pdy1: "PDY1" = 1.1, None;
        pdy2: "PDY2" = -0.15, None;
        pdy3: "PDY3" = 0.0, None;
        pey1: "PEY1" = 0.0, None;
        pey2: "PEY2" = 0.0, None;
        pey3: "PEY3" = 0.0, None;
        pey4: "PEY4" = 0.0, None;
        pey5: "PEY5" = 0.0, None;
        pky1: "PKY1" = -20.0, None;
        pky2: "PKY2" = 1.0, None;
        pky3: "PKY3" = 0.0, None;
        pky4: "PKY4" = 2.0, None;
        pky5: "PKY5" = 0.0, None;
        pky6: "PKY6" = -1.0, None;
        pky7: "PKY7" = 0.0, None;
        phy1: "PHY1" = 0.0, None;
        phy2: "PHY2" = 0.0, None;
        phy3: "PHY3" = 0.0, None;
        pvy1: "PVY1" = 0.0, None;
        pvy2: "PVY2" = 0.0, None;
        pvy3: "PVY3" = 0.0, None;
        pvy4: "PVY4" = 0.0, None;
        ppy1: "PPY1" = 0.0, None;
        ppy2: "PPY2" = 0.0, None;
        ppy3: "PPY3" = 0.0, None;
        ppy4: "PPY4" = 0.0, None;
        ppy5: "PPY5" = 0.0, None;
        rby1: "RBY1" = 10.0, None;
        rby2: "RBY2" = 10.0, None;
        rby3: "RBY3" = 0.0, None;
        rby4: "RBY4" = 0.0, None;
        rcy1: "RCY1" = 1.0, None;
        rey1: "REY1" = 0.0, None;
        rey2: "REY2" = 0.0, None;
        rhy1: "RHY1" = 0.0, None;
        rhy2: "RHY2" = 0.0, None;
        rvy1: "RVY1" = 0.0, None;
        rvy2: "RVY2" = 0.0, None;
        rvy3: "RVY3" = 0.0, None;
        rvy4: "RVY4" = 20.0, None;
        rvy5: "RVY5" = 2.0, None;
        rvy6: "RVY6" = 10.0, None;
        pty1: "PTY1" = 0.0, None;
        pty2: "PTY2" = 0.0, None;
    }
}

parameter_group! {
    /// `[ROLLING_COEFFICIENTS]`
    Rolling {
        qsy1: "QSY1" = 0.01, None;
        qsy2: "QSY2" = 0.0, None;
        qsy3: "QSY3" = 4.0e-4, None;
        qsy4: "QSY4" = 4.0e-5, None;
        qsy5: "QSY5" = 0.0, None;
        qsy6: "QSY6" = 0.0, None;
        qsy7: "QSY7" = 0.85, None;
        qsy8: "QSY8" = -0.4, None;
    }
}

parameter_group! {
    /// `[ALIGNING_COEFFICIENTS]`
    Aligning {
        qbz1: "QBZ1" = 10.0, None;
        qbz2: "QBZ2" = 0.0, None;
        qbz3: "QBZ3" = 0.0, None;
        qbz4: "QBZ4" = 0.0, None;
        qbz5: "QBZ5" = 0.0, None;
        qbz9: "QBZ9" = 10.0, None;
        qbz10: "QBZ10" = 0.0, None;
        qcz1: "QCZ1" = 1.1, None;
        qdz1: "QDZ1" = 0.12, None;
        qdz2: "QDZ2" = 0.0, None;
        qdz3: "QDZ3" = 0.0, None;
        qdz4: "QDZ4" = 0.0, None;
        qdz6: "QDZ6" = 0.0, None;
        qdz7: "QDZ7" = 0.0, None;
        qdz8: "QDZ8" = -0.05, None;
        qdz9: "QDZ9" = 0.0, None;
        qdz10: "QDZ10" = 0.0, None;
        qdz11: "QDZ11" = 0.0, None;
        qez1: "QEZ1" = 0.0, None;
        qez2: "QEZ2" = 0.0, None;
        qez3: "QEZ3" = 0.0, None;
        qez4: "QEZ4" = 0.0, None;
        qez5: "QEZ5" = 0.0, None;
        qhz1: "QHZ1" = 0.0, None;
        qhz2: "QHZ2" = 0.0, None;
        qhz3: "QHZ3" = 0.0, None;
        qhz4: "QHZ4" = 0.0, None;
        ppz1: "PPZ1" = 0.0, None;
        ppz2: "PPZ2" = 0.0, None;
        ssz1: "SSZ1" = 0.0, None;
        ssz2: "SSZ2" = 0.0, None;
        ssz3: "SSZ3" = 0.0, None;
        ssz4: "SSZ4" = 0.0, None;
        /// MF 5.2 gyroscopic torque constant and belt mass (kept, not used in steady state).
        qtz1: "QTZ1" = 0.0, None;
        mbelt: "MBELT" = 0.0, Mass;
    }
}

parameter_group! {
    /// `[TURNSLIP_COEFFICIENTS]` (defaults: MF-Tyre / MFeval)
    TurnSlip {
        pdxp1: "PDXP1" = 0.4, None;
        pdxp2: "PDXP2" = 0.0, None;
        pdxp3: "PDXP3" = 0.0, None;
        pkyp1: "PKYP1" = 1.0, None;
        pdyp1: "PDYP1" = 0.4, None;
        pdyp2: "PDYP2" = 0.0, None;
        pdyp3: "PDYP3" = 0.0, None;
        pdyp4: "PDYP4" = 0.0, None;
        phyp1: "PHYP1" = 1.0, None;
        phyp2: "PHYP2" = 0.15, None;
        phyp3: "PHYP3" = 0.0, None;
        phyp4: "PHYP4" = -4.0, None;
        pecp1: "PECP1" = 0.5, None;
        pecp2: "PECP2" = 0.0, None;
        qdtp1: "QDTP1" = 10.0, None;
        qcrp1: "QCRP1" = 0.2, None;
        qcrp2: "QCRP2" = 0.1, None;
        qbrp1: "QBRP1" = 0.1, None;
        qdrp1: "QDRP1" = 1.0, None;
    }
}

/// Magic Formula version, from FITTYP.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MfVersion {
    /// FITTYP 6 or 21.
    Mf52,
    /// FITTYP 61.
    Mf61,
    /// FITTYP 62: evaluated with the MF 6.1 equations (the 6.2 vertical model is not built).
    Mf62,
}

/// A key the parameter set does not know, kept as written.
#[derive(Debug, Clone, PartialEq)]
pub struct UnknownKey {
    pub section: String,
    pub key: String,
    pub value: String,
    pub line: usize,
}

/// Keys whose values are text.
const TEXT_KEYS: &[&str] = &[
    "FILE_TYPE",
    "FILE_FORMAT",
    "TYRESIDE",
    "PROPERTY_FILE_FORMAT",
    "FUNCTION_NAME",
];

/// The full parameter set of one tyre, in SI: as read, `TyreParams` (= `TyreParams<f64>`);
/// the coefficients in the scalar the Magic Formula runs on, `TyreParams<S>`
/// ([`TyreParams::map_coefficients`]).
#[derive(Debug, Clone, PartialEq)]
pub struct TyreParams<S = f64> {
    pub version: MfVersion,
    pub fittyp: i64,
    pub model: Model<S>,
    pub dimension: Dimensions<S>,
    pub operating: OperatingConditions<S>,
    pub inertia: Inertia<S>,
    pub vertical: Vertical<S>,
    pub structural: Structural<S>,
    pub contact_patch: ContactPatch<S>,
    pub ranges: Ranges<S>,
    pub scaling: Scaling<S>,
    pub longitudinal: Longitudinal<S>,
    pub overturning: Overturning<S>,
    pub lateral: Lateral<S>,
    pub rolling: Rolling<S>,
    pub aligning: Aligning<S>,
    pub turn_slip: TurnSlip<S>,
    /// Text-valued keys (FILE_TYPE, TYRESIDE, ...) as written.
    pub text: Vec<(String, String)>,
    /// Table sections (MF 5.2 `[SHAPE]`) as `(section, rows)`.
    pub tables: Vec<(String, Vec<Vec<f64>>)>,
    /// The `[UNITS]` of the file (values above are already SI).
    pub units: UnitSystem,
    unknown: Vec<UnknownKey>,
}

/// (key, section where it belongs) of the required keys.
const REQUIRED: &[(&str, &str)] = &[
    ("FITTYP", "MODEL"),
    ("FNOMIN", "VERTICAL"),
    ("UNLOADED_RADIUS", "DIMENSION"),
    ("PCX1", "LONGITUDINAL_COEFFICIENTS"),
    ("PDX1", "LONGITUDINAL_COEFFICIENTS"),
    ("PKX1", "LONGITUDINAL_COEFFICIENTS"),
    ("PCY1", "LATERAL_COEFFICIENTS"),
    ("PDY1", "LATERAL_COEFFICIENTS"),
    ("PKY1", "LATERAL_COEFFICIENTS"),
    ("QBZ1", "ALIGNING_COEFFICIENTS"),
    ("QCZ1", "ALIGNING_COEFFICIENTS"),
    ("QDZ1", "ALIGNING_COEFFICIENTS"),
];

impl TyreParams {
    /// Read and convert a `.tir` file.
    pub fn from_file(path: &Path) -> Result<TyreParams, TyreError> {
        Self::from_document(&TirDocument::read(path)?)
    }

    /// Parse `.tir` text; `path` only names the file in errors.
    pub fn from_str(text: &str, path: &Path) -> Result<TyreParams, TyreError> {
        Self::from_document(&TirDocument::parse(text, path)?)
    }

    pub fn from_document(doc: &TirDocument) -> Result<TyreParams, TyreError> {
        let path = &doc.path;
        // [UNITS] first: values may precede it in principle.
        let mut units = UnitSystem::default();
        for e in doc.entries.iter().filter(|e| e.section == "UNITS") {
            match units.set(&e.key, &e.raw) {
                Ok(_) => {}
                Err(_) => {
                    return Err(TyreError::UnknownUnit {
                        path: path.clone(),
                        line: e.line,
                        key: e.key.clone(),
                        unit: e.raw.clone(),
                    })
                }
            }
        }
        let mut p = TyreParams {
            version: MfVersion::Mf61,
            fittyp: 0,
            model: Model::default(),
            dimension: Dimensions::default(),
            operating: OperatingConditions::default(),
            inertia: Inertia::default(),
            vertical: Vertical::default(),
            structural: Structural::default(),
            contact_patch: ContactPatch::default(),
            ranges: Ranges::default(),
            scaling: Scaling::default(),
            longitudinal: Longitudinal::default(),
            overturning: Overturning::default(),
            lateral: Lateral::default(),
            rolling: Rolling::default(),
            aligning: Aligning::default(),
            turn_slip: TurnSlip::default(),
            text: Vec::new(),
            tables: doc
                .tables
                .iter()
                .map(|t| (t.section.clone(), t.rows.clone()))
                .collect(),
            units,
            unknown: Vec::new(),
        };
        let mut seen: Vec<&str> = Vec::new();
        let mut fittyp_seen = false;
        for e in &doc.entries {
            if e.section == "UNITS" {
                if !matches!(
                    e.key.as_str(),
                    "LENGTH" | "FORCE" | "ANGLE" | "MASS" | "TIME" | "PRESSURE"
                ) {
                    p.unknown.push(unknown(e));
                }
                continue;
            }
            if TEXT_KEYS.contains(&e.key.as_str()) {
                p.text.push((e.key.clone(), e.raw.clone()));
                continue;
            }
            if e.key == "FITTYP" {
                let TirValue::Number(x) = e.value else {
                    return Err(non_numeric(path, e));
                };
                let code = x as i64;
                p.version = match (code as f64 == x, code) {
                    (true, 6 | 21) => MfVersion::Mf52,
                    (true, 61) => MfVersion::Mf61,
                    (true, 62) => MfVersion::Mf62,
                    _ => {
                        return Err(TyreError::UnknownFittyp {
                            path: path.clone(),
                            line: e.line,
                            value: e.raw.clone(),
                        })
                    }
                };
                p.fittyp = code;
                fittyp_seen = true;
                continue;
            }
            let Some((slot, dim)) = p.slot(&e.key) else {
                p.unknown.push(unknown(e));
                continue;
            };
            let TirValue::Number(x) = e.value else {
                return Err(non_numeric(path, e));
            };
            *slot = x * units.factor(dim);
            if let Some((k, _)) = REQUIRED.iter().find(|(k, _)| *k == e.key) {
                seen.push(k);
            }
        }
        if fittyp_seen {
            seen.push("FITTYP");
        }
        for (key, section) in REQUIRED {
            if !seen.contains(key) {
                let line = doc.section_line(section).unwrap_or(doc.line_count.max(1));
                return Err(TyreError::MissingKey {
                    path: path.clone(),
                    line,
                    key,
                    section,
                });
            }
        }
        Ok(p)
    }

    /// Keys of the file that this parameter set does not know (kept, listed here).
    pub fn unknown_keys(&self) -> &[UnknownKey] {
        &self.unknown
    }

    /// Value of a text key (FILE_TYPE, TYRESIDE, ...), if the file has it.
    pub fn text(&self, key: &str) -> Option<&str> {
        self.text
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }

    /// The parameter set with every coefficient in the scalar `S`: `coefficient(key, value)`
    /// gives each from its `.tir` key (`"PKY1"`) and SI value. `|_, v| v` is a copy; a tracer
    /// gives an exact zero as `S::constant(0.0)` (its terms then fold: the Magic Formula's
    /// branches on structure test `Scalar::is_zero` / `as_constant` of a coefficient) and any
    /// other value as a run-time parameter of the generated code, keyed by the `.tir` key.
    /// Text keys, tables, units and unknown keys are copied.
    pub fn map_coefficients<S>(
        &self,
        mut coefficient: impl FnMut(&'static str, f64) -> S,
    ) -> TyreParams<S> {
        let c = &mut coefficient;
        TyreParams {
            version: self.version,
            fittyp: self.fittyp,
            model: self.model.map(c),
            dimension: self.dimension.map(c),
            operating: self.operating.map(c),
            inertia: self.inertia.map(c),
            vertical: self.vertical.map(c),
            structural: self.structural.map(c),
            contact_patch: self.contact_patch.map(c),
            ranges: self.ranges.map(c),
            scaling: self.scaling.map(c),
            longitudinal: self.longitudinal.map(c),
            overturning: self.overturning.map(c),
            lateral: self.lateral.map(c),
            rolling: self.rolling.map(c),
            aligning: self.aligning.map(c),
            turn_slip: self.turn_slip.map(c),
            text: self.text.clone(),
            tables: self.tables.clone(),
            units: self.units,
            unknown: self.unknown.clone(),
        }
    }

    /// The field for `key` and its dimension.
    fn slot(&mut self, key: &str) -> Option<(&mut f64, Dimension)> {
        let dim = Self::dimension_of(key)?;
        let slot = None
            .or(self.model.slot(key))
            .or(self.dimension.slot(key))
            .or(self.operating.slot(key))
            .or(self.inertia.slot(key))
            .or(self.vertical.slot(key))
            .or(self.structural.slot(key))
            .or(self.contact_patch.slot(key))
            .or(self.ranges.slot(key))
            .or(self.scaling.slot(key))
            .or(self.longitudinal.slot(key))
            .or(self.overturning.slot(key))
            .or(self.lateral.slot(key))
            .or(self.rolling.slot(key))
            .or(self.aligning.slot(key))
            .or(self.turn_slip.slot(key))?;
        Some((slot, dim))
    }

    /// Dimension of a known numeric key.
    pub fn dimension_of(key: &str) -> Option<Dimension> {
        [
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
        .flat_map(|keys| keys.iter())
        .find(|(k, _)| *k == key)
        .map(|(_, d)| *d)
    }
}

impl<S> TyreParams<S> {
    /// MF 5.2 (FITTYP 6 or 21): a branch on structure.
    pub fn is_mf52(&self) -> bool {
        self.version == MfVersion::Mf52
    }
}

fn unknown(e: &super::tir::TirEntry) -> UnknownKey {
    UnknownKey {
        section: e.section.clone(),
        key: e.key.clone(),
        value: e.raw.clone(),
        line: e.line,
    }
}

fn non_numeric(path: &Path, e: &super::tir::TirEntry) -> TyreError {
    TyreError::NonNumeric {
        path: path.to_path_buf(),
        line: e.line,
        key: e.key.clone(),
        value: e.raw.clone(),
    }
}

/// Q_FZ1 from the vertical stiffness at nominal load (paper eq. 4).
pub fn q_fz1<S: Scalar>(p: &TyreParams<S>) -> S {
    let v = &p.vertical;
    ((v.vertical_stiffness * p.dimension.unloaded_radius / v.fnomin).squared() - v.q_fz2 * 4.0)
        .sqrt()
}
