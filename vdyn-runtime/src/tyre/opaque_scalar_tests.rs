//! The Magic Formula run over a scalar that behaves as a traced one: coefficients that are
//! not exactly zero, and every input, are *opaque* (`as_constant` is `None`, so no branch can
//! look at them: the code must take selects, and the iterations run to their cap), while the
//! numbers are carried along. The results must be those of the `f64` run bit for bit: the
//! generic code's branches on structure and its selects are the f64 code's branches.
//! (A tracer's view of the Magic Formula, without the tracer: `vdyn-gen` tests the real one.)

use super::{MagicFormula, MfVersion, TyreInput, TyreParams, UseMode};
use crate::scalar::Scalar;
use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};
use std::path::Path;

/// A value and whether it is known when traced (a constant) or only at run time.
#[derive(Debug, Clone, Copy)]
struct Opaque {
    value: f64,
    known: bool,
}

fn known(value: f64) -> Opaque {
    Opaque { value, known: true }
}

fn opaque(value: f64) -> Opaque {
    Opaque {
        value,
        known: false,
    }
}

macro_rules! binary {
    ($tr:ident, $f:ident, $atr:ident, $af:ident, $op:tt) => {
        impl $tr for Opaque {
            type Output = Opaque;
            fn $f(self, o: Opaque) -> Opaque {
                Opaque { value: self.value $op o.value, known: self.known && o.known }
            }
        }
        impl $tr<f64> for Opaque {
            type Output = Opaque;
            fn $f(self, o: f64) -> Opaque {
                Opaque { value: self.value $op o, known: self.known }
            }
        }
        impl $atr for Opaque {
            fn $af(&mut self, o: Opaque) {
                *self = *self $op o;
            }
        }
    };
}
binary!(Add, add, AddAssign, add_assign, +);
binary!(Sub, sub, SubAssign, sub_assign, -);
binary!(Mul, mul, MulAssign, mul_assign, *);
binary!(Div, div, DivAssign, div_assign, /);

impl Neg for Opaque {
    type Output = Opaque;
    fn neg(self) -> Opaque {
        Opaque {
            value: -self.value,
            known: self.known,
        }
    }
}

macro_rules! unary {
    ($($f:ident),*) => {
        $( fn $f(self) -> Opaque { Opaque { value: self.value.$f(), known: self.known } } )*
    };
}

impl Scalar for Opaque {
    fn constant(c: f64) -> Opaque {
        known(c)
    }
    fn as_constant(self) -> Option<f64> {
        self.known.then_some(self.value)
    }
    unary!(sin, cos, tan, atan, sqrt, exp, ln, abs, acos, log10, cbrt);
    fn atan2(self, x: Opaque) -> Opaque {
        Opaque {
            value: self.value.atan2(x.value),
            known: self.known && x.known,
        }
    }
    fn hypot(self, x: Opaque) -> Opaque {
        Opaque {
            value: self.value.hypot(x.value),
            known: self.known && x.known,
        }
    }
    fn powf(self, e: Opaque) -> Opaque {
        Opaque {
            value: self.value.powf(e.value),
            known: self.known && e.known,
        }
    }
    // A traced select: both arms exist; the result is known only if everything is.
    fn select_positive(self, a: Opaque, b: Opaque) -> Opaque {
        Opaque {
            value: if self.value > 0.0 { a.value } else { b.value },
            known: self.known && a.known && b.known,
        }
    }
    fn select_less(self, other: Opaque, a: Opaque, b: Opaque) -> Opaque {
        Opaque {
            value: if self.value < other.value {
                a.value
            } else {
                b.value
            },
            known: self.known && other.known && a.known && b.known,
        }
    }
    fn max(self, o: Opaque) -> Opaque {
        Opaque {
            value: self.value.max(o.value),
            known: self.known && o.known,
        }
    }
    fn min(self, o: Opaque) -> Opaque {
        Opaque {
            value: self.value.min(o.value),
            known: self.known && o.known,
        }
    }
}

fn truck() -> MagicFormula {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/tyres/truck_195_75R16C.tir");
    MagicFormula::new(TyreParams::from_file(&path).unwrap())
}

/// As a tracer would: exact zeros folded, every other coefficient a run-time parameter.
fn traced(tyre: &MagicFormula) -> MagicFormula<Opaque> {
    MagicFormula {
        params: tyre
            .params
            .map_coefficients(|_, v| if v == 0.0 { known(0.0) } else { opaque(v) }),
        mu_road: opaque(tyre.mu_road),
    }
}

fn opaque_input(i: &TyreInput) -> TyreInput<Opaque> {
    TyreInput {
        fz: opaque(i.fz),
        kappa: opaque(i.kappa),
        alpha: opaque(i.alpha),
        gamma: opaque(i.gamma),
        phit: opaque(i.phit),
        vx: opaque(i.vx),
        p: opaque(i.p),
        omega: i.omega.map(opaque),
    }
}

#[test]
fn map_coefficients_keys_every_coefficient_by_its_tir_key() {
    let tyre = truck();
    let copy = tyre.params.map_coefficients(|_, v| v);
    assert_eq!(copy, tyre.params);
    let mut keys = Vec::new();
    let by_key = tyre.params.map_coefficients(|key, v| {
        keys.push(key);
        (key, v)
    });
    assert_eq!(by_key.lateral.pky1, ("PKY1", tyre.params.lateral.pky1));
    assert_eq!(
        by_key.vertical.fnomin,
        ("FNOMIN", tyre.params.vertical.fnomin)
    );
    assert_eq!(by_key.turn_slip.qdrp1.0, "QDRP1");
    assert!(keys.iter().all(|k| TyreParams::dimension_of(k).is_some()));
    let mut unique = keys.clone();
    unique.sort();
    unique.dedup();
    assert_eq!(unique.len(), keys.len(), "one coefficient per key");
}

#[test]
fn the_magic_formula_over_an_opaque_scalar_is_the_f64_one_bit_for_bit() {
    let mut mf62 = truck();
    mf62.params.version = MfVersion::Mf62;
    let v = &mut mf62.params.vertical;
    (v.q_cam1, v.q_cam2, v.q_cam3, v.q_fcy2, v.q_fys1) = (0.5, 0.1, 0.2, 0.5, 0.01);
    let mut mf52 = truck();
    mf52.params.version = MfVersion::Mf52;
    let mut checked = 0;
    for tyre in [truck(), mf62, mf52] {
        let t = traced(&tyre);
        for code in [111, 112, 121, 122, 211, 222] {
            let mode = UseMode::from_code(code).unwrap();
            for fz in [0.0, 300.0, 4000.0, 12000.0] {
                for kappa in [-1.0, -0.05, 0.0, 0.02, 0.4] {
                    for alpha in [-0.3, 0.0, 0.01, 0.2] {
                        for gamma in [-0.05, 0.0, 0.03] {
                            for vx in [-10.0, -0.3, 0.0, 0.5, 20.0] {
                                for omega in [None, Some(vx / 0.35 + 0.1)] {
                                    let mut i = TyreInput::new(fz, kappa, alpha, gamma, 0.4, vx);
                                    i.omega = omega;
                                    let a = tyre.steady_state(&i, mode);
                                    let b = t.steady_state(&opaque_input(&i), mode);
                                    let pairs = [
                                        (a.fx, b.fx.value),
                                        (a.fy, b.fy.value),
                                        (a.mz, b.mz.value),
                                        (a.mx, b.mx.value),
                                        (a.my, b.my.value),
                                        (a.re, b.re.value),
                                        (a.omega, b.omega.value),
                                        (a.rho, b.rho.value),
                                        (a.rl, b.rl.value),
                                        (a.cz, b.cz.value),
                                        (a.sigma_alpha, b.sigma_alpha.value),
                                        (a.contact_length_2a, b.contact_length_2a.value),
                                        (a.contact_width_2b, b.contact_width_2b.value),
                                        (a.dfx_dkappa, b.dfx_dkappa.value),
                                        (a.dfy_dalpha, b.dfy_dalpha.value),
                                    ];
                                    for (k, (x, y)) in pairs.iter().enumerate() {
                                        assert!(
                                            x.to_bits() == y.to_bits()
                                                || (x.is_nan() && y.is_nan()),
                                            "{:?} mode {code} {i:?} output {k}: {x} vs {y}",
                                            tyre.params.version
                                        );
                                    }
                                    assert!(!b.fx.known && !b.mz.known);
                                    let va = tyre
                                        .vertical_force(0.02, 0.3, 40.0, gamma, a.fx, a.fy, 0.0);
                                    let vb = t.vertical_force(
                                        opaque(0.02),
                                        opaque(0.3),
                                        opaque(40.0),
                                        opaque(gamma),
                                        b.fx,
                                        b.fy,
                                        known(0.0),
                                    );
                                    assert_eq!(va.fz.to_bits(), vb.fz.value.to_bits());
                                    assert_eq!(va.dfz_drho.to_bits(), vb.dfz_drho.value.to_bits());
                                    checked += 1;
                                }
                            }
                        }
                    }
                }
            }
        }
    }
    assert_eq!(checked, 3 * 6 * 4 * 5 * 4 * 3 * 5 * 2);
}
