//! Properties of the tyre model beyond the reference grid: the vertical law both ways and
//! its stiffness, slip tangents against the model's own stiffnesses, road friction, every use
//! mode finite (standstill included), symmetry of reversing.

#[path = "../../vdyn-runtime/tests/support/data.rs"]
mod data;
use data::data_path;
use vdyn_formulation::tyre::{MagicFormula, MfVersion, TyreInput, TyreParams, UseMode};

fn tyre(stem: &str) -> MagicFormula {
    let dir = data_path("tyres");
    MagicFormula::new(TyreParams::from_file(&dir.join(format!("{stem}.tir"))).unwrap())
}

fn input(fz: f64, kappa: f64, alpha: f64, gamma: f64, phit: f64, vx: f64) -> TyreInput {
    TyreInput::new(fz, kappa, alpha, gamma, phit, vx)
}

#[test]
fn vertical_force_inverts_deflection_and_has_its_stiffness() {
    let t = tyre("MagicFormula61_Parameters");
    let mode = UseMode::DEFAULT;
    for (fz, kappa, alpha) in [
        (3000.0, 0.0, 0.0),
        (6752.0, 0.1, -0.05),
        (10000.0, -0.2, 0.15),
    ] {
        let out = t.steady_state(&input(fz, kappa, alpha, 0.0, 0.0, 16.7), mode);
        // Fz(rho) of the contact law at the reference's deflection gives the load back.
        let v = t.vertical_force(out.rho, 0.0, out.omega, 0.0, out.fx, out.fy, 0.0);
        assert!((v.fz - fz).abs() < 1e-8 * fz, "{} vs {fz}", v.fz);
        // dFz/drho against a central difference.
        let h = 1e-7;
        let plus = t
            .vertical_force(out.rho + h, 0.0, out.omega, 0.0, out.fx, out.fy, 0.0)
            .fz;
        let minus = t
            .vertical_force(out.rho - h, 0.0, out.omega, 0.0, out.fx, out.fy, 0.0)
            .fz;
        let fd = (plus - minus) / (2.0 * h);
        assert!(
            (v.dfz_drho - fd).abs() < 1e-6 * fd,
            "{} vs {fd}",
            v.dfz_drho
        );
        assert!(v.dfz_drho > 2.5e5 && v.dfz_drho < 4.0e5);
    }
    // No contact, damping, bottoming.
    assert_eq!(
        t.vertical_force(-0.001, 0.0, 40.0, 0.0, 0.0, 0.0, 0.0).fz,
        0.0
    );
    let damped = t.vertical_force(0.02, 0.1, 40.0, 0.0, 0.0, 0.0, 0.0);
    let still = t.vertical_force(0.02, 0.0, 40.0, 0.0, 0.0, 0.0, 0.0);
    assert!((damped.fz - still.fz - 500.0 * 0.1).abs() < 1e-9);
    assert_eq!(damped.dfz_drho_dot, 500.0);
    let p = &t.params;
    let onset = p.dimension.unloaded_radius - p.dimension.rim_radius - p.vertical.bottom_offst;
    let below = t.vertical_force(onset - 1e-6, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let above = t.vertical_force(onset + 1e-3, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    assert!(above.dfz_drho - below.dfz_drho > 0.99 * p.vertical.bottom_stiff);
}

#[test]
fn slip_tangents_equal_slip_stiffnesses_at_zero_slip() {
    for stem in [
        "MagicFormula61_Parameters",
        "MagicFormula52_Parameters",
        "PacejkaBook_Defaults",
    ] {
        let t = tyre(stem);
        let l = &t.params.longitudinal;
        let fz0 = t.params.vertical.fnomin;
        for mode in [111, 211] {
            let mode = UseMode::from_code(mode).unwrap();
            // Fx at alpha = 0: slope at kappa_x = 0, i.e. kappa = -SHx, is Kxk (4.E15).
            let fz = 1.2 * fz0;
            let dfz = 0.2;
            let shx = l.phx1 + l.phx2 * dfz;
            let at = input(fz, -shx, 0.0, 0.0, 0.0, 16.7);
            let out = t.steady_state(&at, mode);
            let tan = t.slip_tangent(&at, mode);
            assert!(
                (tan.dfx_dkappa - out.kxk).abs() < 1e-5 * out.kxk.abs(),
                "{stem}: {} vs {}",
                tan.dfx_dkappa,
                out.kxk
            );
            // Fy at kappa = 0 and gamma = 0: slope at alpha_y = 0 is Kya (4.E25).
            // SHy does not depend on alpha: alpha_y = 0 at alpha = -SHy (4.E20, 4.E27 at gamma = 0).
            let lat = &t.params.lateral;
            let alpha = -(lat.phy1 + lat.phy2 * dfz);
            let at = input(fz, 0.0, alpha, 0.0, 0.0, 16.7);
            let out = t.steady_state(&at, mode);
            let tan = t.slip_tangent(&at, mode);
            assert!(
                (tan.dfy_dalpha - out.kya).abs() < 1e-5 * out.kya.abs(),
                "{stem}: {} vs {}",
                tan.dfy_dalpha,
                out.kya
            );
            assert!(out.kya < 0.0, "ISO-W: cornering stiffness negative");
        }
    }
}

#[test]
fn road_friction_scales_lmux_and_lmuy() {
    let base = tyre("MagicFormula61_Parameters");
    let mut on_ice = base.clone();
    on_ice.mu_road = 0.3;
    let mut scaled = base.clone();
    scaled.params.scaling.lmux *= 0.3;
    scaled.params.scaling.lmuy *= 0.3;
    for (kappa, alpha) in [(0.2, 0.0), (0.0, 0.2), (0.1, -0.1)] {
        let i = input(6000.0, kappa, alpha, 0.02, 0.0, 20.0);
        let a = on_ice.steady_state(&i, UseMode::DEFAULT);
        let b = scaled.steady_state(&i, UseMode::DEFAULT);
        assert_eq!(a, b);
        let full = base.steady_state(&i, UseMode::DEFAULT);
        assert!(a.fx.hypot(a.fy) < 0.45 * full.fx.hypot(full.fy));
    }
}

#[test]
fn every_use_mode_is_finite_including_standstill() {
    for stem in ["MagicFormula61_Parameters", "MagicFormula52_Parameters"] {
        let t = tyre(stem);
        for code in [111, 112, 121, 122, 211, 212, 221, 222] {
            let mode = UseMode::from_code(code).unwrap();
            for vx in [16.7f64, 3.0, 0.5, 0.0, -5.0] {
                for (kappa, alpha, gamma, phit) in [
                    (0.0, 0.0, 0.0, 0.0),
                    (0.1, -0.1, 0.05, 0.05),
                    (-0.3, 0.2, -0.03, -0.1),
                ] {
                    let out = t.steady_state(&input(5000.0, kappa, alpha, gamma, phit, vx), mode);
                    for (name, x) in [
                        ("Fx", out.fx),
                        ("Fy", out.fy),
                        ("Mz", out.mz),
                        ("Mx", out.mx),
                        ("My", out.my),
                        ("Re", out.re),
                        ("rho", out.rho),
                    ] {
                        assert!(x.is_finite(), "{stem} mode {code} vx {vx} ({kappa},{alpha},{gamma},{phit}): {name} = {x}");
                    }
                }
            }
        }
        // Zero load: no force.
        let out = t.steady_state(&input(0.0, 0.1, 0.1, 0.0, 0.0, 10.0), UseMode::DEFAULT);
        assert!(
            out.fx.abs() < 1e-9 && out.fy.abs() < 1e-9 && out.mz.abs() < 1e-9,
            "{out:?}"
        );
    }
}

#[test]
fn limit_checks_clip_inputs_to_the_file_ranges() {
    let t = tyre("MagicFormula61_Parameters");
    let r = t.params.ranges.clone();
    let on = UseMode::from_code(111).unwrap();
    let off = UseMode::from_code(211).unwrap();
    // Slip angle beyond ALPMAX gives the force at ALPMAX with checks on.
    let beyond = t.steady_state(&input(6000.0, 0.0, r.alpmax + 0.3, 0.0, 0.0, 16.7), on);
    let at = t.steady_state(&input(6000.0, 0.0, r.alpmax, 0.0, 0.0, 16.7), on);
    assert_eq!(beyond.fy, at.fy);
    let unclipped = t.steady_state(&input(6000.0, 0.0, r.alpmax + 0.3, 0.0, 0.0, 16.7), off);
    assert_ne!(unclipped.fy, at.fy);
    // Inside the ranges the two agree.
    let i = input(6000.0, 0.05, 0.05, 0.02, 0.0, 16.7);
    assert_eq!(t.steady_state(&i, on).fy, t.steady_state(&i, off).fy);
}

#[test]
fn mirrored_side_slip_mirrors_a_symmetric_tyre() {
    // A symmetric tyre: all asymmetric coefficients of the book file are already zero except
    // shifts; zero them and check Fy(-alpha) = -Fy(alpha), Mz(-alpha) = -Mz(alpha).
    let mut t = tyre("PacejkaBook_Defaults");
    let l = &mut t.params.lateral;
    (
        l.phy1, l.phy2, l.pvy1, l.pvy2, l.rhy1, l.rhy2, l.rvy1, l.rvy2,
    ) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let a = &mut t.params.aligning;
    (a.qhz1, a.qhz2, a.qdz6, a.qdz7, a.ssz1) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (kappa, alpha) in [(0.0, 0.1), (0.1, 0.05), (-0.2, 0.2)] {
        let p = t.steady_state(
            &input(4000.0, kappa, alpha, 0.0, 0.0, 16.7),
            UseMode::DEFAULT,
        );
        let m = t.steady_state(
            &input(4000.0, kappa, -alpha, 0.0, 0.0, 16.7),
            UseMode::DEFAULT,
        );
        assert!((p.fy + m.fy).abs() < 1e-9 * p.fy.abs(), "{} {}", p.fy, m.fy);
        assert!(
            (p.mz + m.mz).abs() < 1e-9 * p.mz.abs().max(1.0),
            "{} {}",
            p.mz,
            m.mz
        );
        assert!((p.fx - m.fx).abs() < 1e-9 * p.fx.abs().max(1.0));
    }
}

#[test]
fn given_wheel_speed_equals_the_iterated_one() {
    for stem in ["MagicFormula61_Parameters", "MagicFormula52_Parameters"] {
        let t = tyre(stem);
        for code in [111, 212] {
            let mode = UseMode::from_code(code).unwrap();
            let free = input(5000.0, 0.08, -0.06, 0.03, 0.02, 25.0);
            let a = t.steady_state(&free, mode);
            let b = t.steady_state(
                &TyreInput {
                    omega: Some(a.omega),
                    ..free
                },
                mode,
            );
            for (x, y) in [
                (a.fx, b.fx),
                (a.fy, b.fy),
                (a.mz, b.mz),
                (a.re, b.re),
                (a.rho, b.rho),
            ] {
                assert!(
                    (x - y).abs() <= 1e-8 * x.abs().max(1.0),
                    "{stem} {code}: {x} vs {y}"
                );
            }
            // The kinematics: Vx(1 + kappa) = omega·Re at the fixed point.
            assert!((a.omega * a.re - 25.0 * 1.08).abs() < 1e-6);
        }
    }
}

#[test]
fn mf62_vertical_law_reduces_to_mf61_and_inverts() {
    let t61 = tyre("MagicFormula61_Parameters");
    let mut t62 = t61.clone();
    t62.params.version = MfVersion::Mf62;
    let mode = UseMode::DEFAULT;
    // Without the 6.2 coefficients the two laws agree.
    for fz in [2000.0, 6752.0, 12000.0] {
        let i = input(fz, 0.05, -0.08, 0.03, 0.0, 16.7);
        let (a, b) = (t61.steady_state(&i, mode), t62.steady_state(&i, mode));
        assert_eq!(a.fx, b.fx);
        assert!((a.rho - b.rho).abs() < 1e-8, "{} vs {}", a.rho, b.rho);
        assert!((a.rl - b.rl).abs() < 1e-8);
        let (va, vb) = (
            t61.vertical_force(a.rho, 0.0, a.omega, 0.03, a.fx, a.fy, 0.0),
            t62.vertical_force(a.rho, 0.0, a.omega, 0.03, a.fx, a.fy, 0.0),
        );
        assert!((va.fz - vb.fz).abs() < 1e-9 * va.fz);
        assert!((va.dfz_drho - vb.dfz_drho).abs() < 1e-5 * va.dfz_drho);
    }
    // With camber deflection and the load-dependent lateral term: load -> deflection -> load.
    let v = &mut t62.params.vertical;
    (v.q_cam1, v.q_cam2, v.q_cam3, v.q_fcy2, v.q_fys1) = (0.5, 0.1, 0.2, 0.5, 0.01);
    for (fz, gamma) in [(3000.0, 0.05), (8000.0, -0.04)] {
        let out = t62.steady_state(&input(fz, 0.0, 0.05, gamma, 0.0, 16.7), mode);
        // vertical_force takes the free-rolling deflection R_omega - Rl
        let r_omega = vdyn_formulation::tyre::vertical::free_radius(&t62.params, out.omega);
        let back_exact =
            t62.vertical_force(r_omega - out.rl, 0.0, out.omega, gamma, out.fx, out.fy, 0.0);
        assert!(
            (back_exact.fz - fz).abs() < 1e-6 * t62.params.vertical.fnomin,
            "{} vs {fz}",
            back_exact.fz
        );
    }
}

#[test]
fn analytic_slip_slopes_match_central_differences() {
    for stem in [
        "MagicFormula61_Parameters",
        "MagicFormula52_Parameters",
        "PacejkaBook_Defaults",
    ] {
        let t = tyre(stem);
        let fz0 = t.params.vertical.fnomin;
        let mut worst = (0.0f64, 0.0f64);
        for code in [111, 121, 211, 221] {
            let mode = UseMode::from_code(code).unwrap();
            for vx in [16.7f64, 0.6, -8.0] {
                for fz in [0.4 * fz0, fz0, 1.6 * fz0] {
                    for kappa in [-0.37, -0.12, -0.013, 0.0, 0.021, 0.09, 0.33] {
                        for alpha in [-0.31, -0.07, 0.0, 0.011, 0.13, 0.27] {
                            for gamma in [0.0, -0.04, 0.06] {
                                if alpha == 0.0 && vx.abs() < t.params.model.vxlow {
                                    continue; // |tan(alpha)| in the low-speed reduction: a kink
                                }
                                let i = input(fz, kappa, alpha, gamma, 0.0, vx);
                                let out = t.steady_state(&i, mode);
                                let fd = t.slip_tangent(&i, mode);
                                let ex = (out.dfx_dkappa - fd.dfx_dkappa).abs();
                                let ey = (out.dfy_dalpha - fd.dfy_dalpha).abs();
                                assert!(
                                    ex <= 1e-7 * (fz + fd.dfx_dkappa.abs()),
                                    "{stem} {code} {i:?}: dFx/dkappa {} vs fd {}",
                                    out.dfx_dkappa,
                                    fd.dfx_dkappa
                                );
                                assert!(
                                    ey <= 1e-7 * (fz + fd.dfy_dalpha.abs()),
                                    "{stem} {code} {i:?}: dFy/dalpha {} vs fd {}",
                                    out.dfy_dalpha,
                                    fd.dfy_dalpha
                                );
                                worst = (worst.0.max(ex / fz), worst.1.max(ey / fz));
                            }
                        }
                    }
                }
            }
        }
        println!("{stem}: worst |analytic - central difference| / Fz: dFx/dkappa {:.2e}, dFy/dalpha {:.2e}", worst.0, worst.1);
    }
}

#[test]
fn forces_alone_equal_the_full_steady_state() {
    for stem in [
        "MagicFormula61_Parameters",
        "MagicFormula52_Parameters",
        "PacejkaBook_Defaults",
    ] {
        let t = tyre(stem);
        for code in [111, 112, 121, 122, 211, 212, 221, 222] {
            let mode = UseMode::from_code(code).unwrap();
            for k in 0..60 {
                let x = k as f64;
                let mut i = input(
                    500.0 + 150.0 * x,
                    0.3 * (0.37 * x).sin(),
                    0.25 * (0.23 * x).cos(),
                    if k % 3 == 0 {
                        0.0
                    } else {
                        0.08 * (0.11 * x).sin()
                    },
                    0.05 * (0.05 * x).sin(),
                    if k % 7 == 0 { 0.5 } else { 3.0 + 0.4 * x },
                );
                if k % 2 == 1 {
                    i.omega = Some(20.0 + 0.9 * x);
                }
                let full = t.steady_state(&i, mode);
                let f = t.forces(&i, mode);
                let pairs = [
                    (f.fx, full.fx),
                    (f.fy, full.fy),
                    (f.mz, full.mz),
                    (f.mx, full.mx),
                    (f.my, full.my),
                    (f.t, full.t),
                    (f.mzr, full.mzr),
                    (f.mux, full.mux),
                    (f.muy, full.muy),
                    (f.kxk, full.kxk),
                    (f.kya, full.kya),
                    (f.omega, full.omega),
                    (f.dfx_dkappa, full.dfx_dkappa),
                    (f.dfy_dalpha, full.dfy_dalpha),
                ];
                for (n, (a, b)) in pairs.iter().enumerate() {
                    assert!(
                        a.to_bits() == b.to_bits(),
                        "{stem} mode {code} point {k} field {n}: {a} vs {b}"
                    );
                }
            }
        }
    }
}

/// A wheel at 20 m/s over the point (x, 0) of a flat road, 25 mm into it, slipping
/// sideways and braking: the 19 arguments of `tyre_call` (identity rotation: the spin axis
/// is y).
fn slipping_wheel(x: f64, r0: f64) -> [f64; vdyn_formulation::tyre_force::TYRE_CALL_ARGUMENTS] {
    let mut wheel = [0.0; vdyn_formulation::tyre_force::TYRE_CALL_ARGUMENTS];
    wheel[0] = 1.0;
    wheel[4] = 1.0;
    wheel[8] = 1.0;
    let z = r0 - 0.025;
    wheel[9..12].copy_from_slice(&[x, 0.0, z]);
    // ṡ = v_O − ω × O with v_O = (20, 1.5, 0), ω = (0, spin, 0)
    let spin = 0.9 * 20.0 / r0;
    wheel[12..15].copy_from_slice(&[20.0 - spin * z, 1.5, spin * x]);
    wheel[15..18].copy_from_slice(&[0.0, spin, 0.0]);
    wheel[18] = spin;
    wheel
}

#[test]
fn a_friction_region_of_the_road_scales_the_tyre_forces_as_the_tyre_road_friction() {
    use vdyn_formulation::model::ContactMethod;
    use vdyn_formulation::nalgebra::Vector3;
    use vdyn_formulation::road::{build, FrictionRegion, RoadConfig};
    use vdyn_formulation::tyre_force::{tyre_call, TyreSetup};
    let base = tyre("MagicFormula61_Parameters");
    let r0 = base.params.dimension.unloaded_radius;
    // x < 0: the fitted surface (mu 1); x > 0: a wet patch (mu 0.4)
    let road = build(&RoadConfig::Flat {
        height0: 0.0,
        slope: 0.0,
        bank: 0.0,
        mu: 1.0,
        regions: vec![FrictionRegion {
            x_min: 0.0,
            x_max: 100.0,
            y_min: -10.0,
            y_max: 10.0,
            mu: 0.4,
        }],
        triangle_size: 0.1,
    })
    .unwrap();
    let setup = TyreSetup {
        mirror: false,
        use_mode: UseMode::DEFAULT,
        contact: ContactMethod::SinglePoint,
        offset: Vector3::zeros(),
        spin_axis: Vector3::y(),
    };
    let mut wet_tyre = base.clone();
    wet_tyre.mu_road = 0.4;
    let dry = tyre_call(&base, &setup, road.as_ref(), &slipping_wheel(-5.0, r0));
    let wet = tyre_call(&base, &setup, road.as_ref(), &slipping_wheel(5.0, r0));
    let wet_by_tyre = tyre_call(&wet_tyre, &setup, road.as_ref(), &slipping_wheel(-5.0, r0));
    // the region's friction is the tyre's road friction: same forces and moments
    for k in 0..6 {
        assert!(
            (wet[k] - wet_by_tyre[k]).abs() <= 1e-9 * (1.0 + wet_by_tyre[k].abs()),
            "output {k}: region {} vs tyre mu_road {}",
            wet[k],
            wet_by_tyre[k]
        );
    }
    // and it takes grip away: the horizontal force drops with the friction
    let horizontal = |o: &[f64]| o[0].hypot(o[1]);
    assert!(horizontal(&dry) > 1000.0, "dry {dry:?}");
    assert!(
        horizontal(&wet) < 0.5 * horizontal(&dry),
        "wet {} vs dry {}",
        horizontal(&wet),
        horizontal(&dry)
    );
    // the vertical load is the road's geometry, not its friction
    assert!((wet[2] - dry[2]).abs() < 1e-9 * dry[2].abs());
}
