//! Validation of the truck on its tyres (models/truck.yaml) against closed-form vehicle models
//! built from the model's own parameters: the coast-down ODE (rolling resistance from the
//! tyre module, drag from the aero element), the linear single-track yaw-rate gain (cornering
//! stiffness from the tyre module at the static loads), and the seed's step-steer cases
//! (Parra et al. 2020, Tables 3–5) with the Newton iteration counts of every maneuver.
//!
//! Run in release: `cargo test --release -p vdyn-maneuver --test vehicle_validation -- --nocapture`.

use std::path::PathBuf;

use vdyn_formulation::model::{ForceKind, JointKind, Model, TyreElement};
use vdyn_formulation::signal::{signal_sample, InputSample};
use vdyn_formulation::tyre::{MagicFormula, TyreInput, TyreOutput, TyreParams};
use vdyn_maneuver::{
    self as maneuver, CoastDown, Maneuver, ManeuverRun, RampSteer, SineSweep, StepSteer, Vehicle,
};

fn truck() -> Model {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../models/truck.yaml");
    vdyn_model::load_model(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// A tyre element of the model with its Magic Formula and its settled load.
struct TyreAtRest<'a> {
    name: &'a str,
    element: &'a TyreElement,
    formula: MagicFormula,
    /// Normal load at the settled initial state of a run, N.
    fz: f64,
}

impl TyreAtRest<'_> {
    /// Free rolling, no slip angle, no camber, at forward speed `vx`.
    fn free_rolling(&self, vx: f64) -> TyreOutput {
        self.formula.steady_state(
            &TyreInput::new(self.fz, 0.0, 0.0, 0.0, 0.0, vx),
            self.element.use_mode,
        )
    }
}

/// The model's tyres with the loads of `run` at `t = 0` (its settled state).
fn tyres_at_rest<'a>(model: &'a Model, run: &ManeuverRun) -> Vec<TyreAtRest<'a>> {
    let mut tyres = Vec::new();
    for f in &model.forces {
        let ForceKind::Tyre(element) = &f.kind else {
            continue;
        };
        let params =
            TyreParams::from_file(&element.tir).unwrap_or_else(|e| panic!("{}: {e}", f.name));
        let fz = run.column(&format!("{}_fz", f.name)).unwrap()[0].abs();
        tyres.push(TyreAtRest {
            name: &f.name,
            element,
            formula: MagicFormula::new(params),
            fz,
        });
    }
    assert_eq!(tyres.len(), 6, "the truck has 2 front and 4 rear tyres");
    tyres
}

fn newton_iterations(run: &ManeuverRun) -> (f64, f64) {
    let it = &run.column("newton_iterations").unwrap()[1..];
    let mean = it.iter().sum::<f64>() / it.len() as f64;
    (mean, it.iter().fold(0.0, |m: f64, x| m.max(*x)))
}

#[test]
fn coast_down_matches_the_road_load_ode_from_the_models_parameters() {
    let model = truck();
    let v0 = 100.0 / 3.6;
    let run = maneuver::run(&model, &Maneuver::CoastDown(CoastDown::new(v0).unwrap()))
        .unwrap_or_else(|e| panic!("{e}"));
    let (t, vx) = (run.column("t").unwrap(), run.column("vx").unwrap());
    let tyres = tyres_at_rest(&model, &run);

    // Drag from the model's aero element: F = ½ ρ cd A v² (no wind, straight running).
    let drag: f64 = model
        .forces
        .iter()
        .filter_map(|f| match f.kind {
            ForceKind::Aero {
                cd,
                area,
                air_density,
                ..
            } => Some(0.5 * air_density * cd * area),
            _ => None,
        })
        .sum();
    assert!(drag > 0.0);

    // Wheel spin balance in free rolling (ISO-W, contact point R_l below the centre):
    //   I ω̇ = −R_l Fx + My,   ω = v / R_e   ⇒   Fx = My/R_l − I v̇ /(R_e R_l),
    // and the vehicle m v̇ = Σ Fx − ½ ρ cd A v², so
    //   m_eff v̇ = −(F_roll + ½ ρ cd A v²),  m_eff = m + Σ_wheels I_spin /(R_e R_l),
    //   F_roll = Σ_tyres −My(Fz, v)/R_l   (MF 6.1 A48: My = −R0 Fz0 QSY1 (Fz/Fz0)^QSY7 here).
    // I_spin from the wheel bodies about their spin axes; R_e, R_l, My from the tyre module at
    // each tyre's settled load (a dual wheel: the mean over its tyres).
    let mass: f64 = model.bodies.iter().map(|b| b.mass).sum();
    let mut spin_terms = Vec::new();
    for w in 0..model.bodies.len() {
        let on_wheel: Vec<&TyreAtRest> = tyres.iter().filter(|r| r.element.wheel == w).collect();
        if on_wheel.is_empty() {
            continue;
        }
        let JointKind::Revolute { axis, .. } = model.joints[on_wheel[0].element.spin_joint].kind
        else {
            panic!("spin joint of {} is not revolute", on_wheel[0].name);
        };
        let inertia = (axis.transpose() * model.bodies[w].inertia * axis)[(0, 0)];
        let out: Vec<TyreOutput> = on_wheel.iter().map(|r| r.free_rolling(v0)).collect();
        let re = out.iter().map(|o| o.re).sum::<f64>() / out.len() as f64;
        let rl = out.iter().map(|o| o.rl).sum::<f64>() / out.len() as f64;
        spin_terms.push((inertia, re, rl));
    }
    assert_eq!(spin_terms.len(), 4);
    let mass_eff = mass
        + spin_terms
            .iter()
            .map(|(i, re, rl)| i / (re * rl))
            .sum::<f64>();
    let mass_eff_re2 = mass
        + spin_terms
            .iter()
            .map(|(i, re, _)| i / (re * re))
            .sum::<f64>();
    let rolling = |v: f64| -> f64 {
        tyres
            .iter()
            .map(|r| {
                let o = r.free_rolling(v);
                -o.my / o.rl
            })
            .sum()
    };
    let c_rr = tyres[0].formula.params.rolling.qsy1;
    let weight: f64 = tyres.iter().map(|r| r.fz).sum();
    println!(
        "coast-down model: m {mass:.2} kg, m_eff {mass_eff:.2} kg (m + ΣI/(R_e R_l); with R_e²: {mass_eff_re2:.2}; run's {:.2}), \
         F_roll {:.3} N (QSY1 m g = {:.3} N, Σ Fz {weight:.1} N), ½ρcdA {drag:.5}",
        run.mass_eff,
        rolling(v0),
        c_rr * weight
    );

    // RK4 on the output grid (the run's own t samples, dt = 1 ms).
    let accel = |v: f64| -(rolling(v) + drag * v * v) / mass_eff;
    let mut v = vx[0];
    let (mut worst, mut worst_t) = (0.0_f64, 0.0);
    for k in 1..t.len() {
        let h = t[k] - t[k - 1];
        let k1 = accel(v);
        let k2 = accel(v + 0.5 * h * k1);
        let k3 = accel(v + 0.5 * h * k2);
        let k4 = accel(v + h * k3);
        v += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        let e = (vx[k] - v).abs() / v;
        if e > worst {
            (worst, worst_t) = (e, t[k]);
        }
    }
    let (mean_it, max_it) = newton_iterations(&run);
    println!(
        "coast-down 100 -> {:.2} km/h in {:.3} s ({}): max |v_sim - v_ode|/v_ode = {:.4} % at t = {worst_t:.2} s; \
         final v_sim {:.4}, v_ode {:.4} m/s; Newton iterations/step mean {mean_it:.3}, max {max_it}",
        vx[vx.len() - 1] * 3.6,
        t[t.len() - 1],
        run.stop_reason,
        100.0 * worst,
        vx[vx.len() - 1],
        v,
    );
    assert!(vx[vx.len() - 1] < 5.0 / 3.6, "{}", run.stop_reason);
    assert!(worst <= 0.01, "max relative speed error {worst}");
}

/// The overall steering ratio on centre, dSWA/dδ: the mean slope of the knuckles' steer
/// signals at SWA = 0 (the model's steer tables).
fn steering_ratio_on_centre(model: &Model) -> f64 {
    let vehicle = Vehicle::from_model(model).unwrap();
    let unit_rate = InputSample {
        value: 0.0,
        rate: 1.0,
        accel: 0.0,
    };
    let slope = vehicle
        .steered
        .iter()
        .map(|k| {
            signal_sample(&model.signals[k.signal].map, &unit_rate)
                .0
                .rate
        })
        .sum::<f64>()
        / vehicle.steered.len() as f64;
    1.0 / slope
}

// ---------------------------------------------------------------------------------------------
// Steady turning against the linear single-track model (issue 3 check "small step steer").
//
// The run: from settled straight running at speed v, the steering-wheel angle steps (400 °/s)
// to a small SWA and is held for 6 s with the speed held by the PI drive-torque controller; the
// steady values are the means over the last second. The SWA is chosen so that a_y ≈ 0.5 m/s².
//
// The single-track model (vdyn_maneuver::metrics::SingleTrack, formulas in its module comment):
//   r/SWA = v / (L + K_us v²/g) / i_s,   i_s the steering ratio on centre (steer tables),
//   naive K_us = W_f/C_f − W_r/C_r with the static axle loads W_f = m g b/L, W_r = m g a/L
//   (mass and CoG of the model's bodies, a and b to the mean contact-point x of each axle) and
//   C_f, C_r = Σ |Kya| of the axle's tyres at their static loads W_axle/n (tyre module).
// The extended reference adds Gillespie's terms (Fundamentals of Vehicle Dynamics, ch. 6),
// each from the model's data; "measured" are only the body motions the terms are driven by
// (chassis roll, suspension coordinates, tyre loads and longitudinal slips, all per a_y):
//   aligning torque  p_axle = Σ ∂Mz/∂α / Σ C (tyre module at the static loads), in the yaw
//                    balance as M = −p C α (Gillespie: W p (C_f + C_r)/(L C_f C_r));
//   roll/bump steer  δ_axle = mean of the wheels' yaw az(z̄, δ) − SWA/i_s from the macro-joint
//                    tables at the measured coordinates (rear: az(z̄_ra, ᾱ_ra), the −0.1 °/°
//                    roll steer; front: bump steer under roll); Gillespie (ε_f − ε_r) dφ/da_y;
//   camber thrust    γ_i = φ + ax_i(coordinates) from the tables (small angles; checked against
//                    the tyre element's inclination), G = Σ [Fy(α=0, γ_i) − Fy(α=0, 0)] from
//                    the tyre module (Gillespie (C_γf/C_f) dγ_f/da_y − (C_γr/C_r) dγ_r/da_y);
//   load transfer    the operating-point stiffness Σ −[Fy(α_i) − Fy(0)]/α_i at each tyre's
//                    measured Fz, κ, γ, α instead of Σ|Kya| at the static loads (Gillespie's
//                    lateral-load-transfer term from the curvature of Kya(Fz); also the aero
//                    pitch moment's load shift and combined slip under the drive force), and
//                    the tyres' zero-slip offsets (ply steer, conicity: PHY/PVY, QDZ6/7) that
//                    no longer cancel between left and right under load transfer;
//   longitudinal     the yaw moment −Σ y_i Fx_i and the side component Σ Fx_i sin δ_i of the
//                    tyres' longitudinal forces (rolling resistance under load transfer);
//   steering         none: the steer is a rheonomic signal (no compliance).

/// A model's tyres, grouped by axle, with what the analysis needs of each.
struct AxleTyre {
    slot: usize,
    front: bool,
    mode: vdyn_formulation::tyre::UseMode,
}

/// ISO-W contact-frame Fx, Fy, Mz of tyre `slot` as the element evaluates it (mirror image for
/// a tyre whose side differs from its file's), at load `fz`, slips `kappa`, `alpha`,
/// inclination `gamma` (the element's signs, not mirrored), speed `vx`.
fn tyre_forces_at(
    data: &vdyn_formulation::Data,
    t: &AxleTyre,
    fz: f64,
    kappa: f64,
    alpha: f64,
    gamma: f64,
    vx: f64,
) -> (f64, f64, f64) {
    let slot = &data.tyres[t.slot];
    let m = if slot.mirror { -1.0 } else { 1.0 };
    let out = slot.tyre.steady_state(
        &TyreInput::new(fz, kappa, m * alpha, m * gamma, 0.0, vx),
        t.mode,
    );
    (out.fx, m * out.fy, m * out.mz)
}

/// The steady state of a small step steer and everything the single-track analysis needs.
struct SteadyTurn {
    swa: f64,
    yaw_rate: f64,
    ay: f64,
    /// Relative change of the mean yaw rate between the last two seconds (steadiness).
    drift: f64,
    /// Final state evaluated; `straight` is the settled straight-running evaluation.
    data: vdyn_formulation::Data,
    straight: vdyn_formulation::Data,
    q: Vec<f64>,
    q_straight: Vec<f64>,
    cog: vdyn_formulation::nalgebra::Vector3<f64>,
}

fn steady_turn(model: &Model, v: f64, swa: f64) -> SteadyTurn {
    use vdyn_formulation::outputs::OutputStage;
    use vdyn_formulation::{evaluate, Data, Dynamics, GenericSimulation};
    let vehicle = Vehicle::from_model(model).unwrap();
    let mut data = Data::new(model).unwrap();
    let mut inputs = vec![InputSample::default(); model.inputs.len()];
    let initial = maneuver::settle_at_speed(model, &mut data, &vehicle, v, &inputs).unwrap();
    let cog = initial.cog_in_chassis;
    let (q0, qd0) = (initial.q.as_slice(), initial.qd.as_slice());
    evaluate(model, &mut data, 0.0, q0, qd0, &inputs).unwrap();
    let straight = data.clone();
    // drive feed-forward as maneuver::run: −Q_x through the driven radius plus the wheels'
    // spin resistance
    let driven_radius = vehicle
        .driven_wheels
        .iter()
        .map(|&i| initial.rolling_radius[i])
        .sum::<f64>()
        / vehicle.driven_wheels.len() as f64;
    let cx = vehicle.chassis_coordinates[0];
    let feed_forward = driven_radius * (-data.forces[cx])
        + vehicle
            .wheels
            .iter()
            .zip(&initial.rolling_radius)
            .map(|(w, r)| -data.forces[w.spin_coordinate] * driven_radius / r)
            .sum::<f64>();
    let g = model.gravity.norm();
    let mut controller =
        maneuver::SpeedController::new(v, vehicle.mass, driven_radius, g, feed_forward);
    let steering = StepSteer::new(v, swa, 400f64.to_radians()).unwrap();
    let swa_input = vehicle.steering_input.unwrap();
    let set = |inputs: &mut [InputSample], t: f64, torque: f64| {
        inputs[swa_input] = steering.steering(t);
        for &i in &vehicle.drive_inputs {
            inputs[i] = InputSample::constant(torque / vehicle.drive_inputs.len() as f64);
        }
    };
    set(&mut inputs, 0.0, feed_forward);
    let mut sim = GenericSimulation::new(
        model.clone(),
        0.0,
        initial.q.as_slice(),
        initial.qd.as_slice(),
        &inputs,
    )
    .unwrap();
    // outputs at the accepted state (a step leaves its workspace at the last iterate)
    let mut outputs = OutputStage::new(model).unwrap();
    outputs.evaluate(model, &sim, &inputs).unwrap();
    let dt = model.integrator.dt;
    let steps = (6.0 / dt).round() as usize;
    let (mut r4, mut r5, mut ay5, mut n5) = (0.0, 0.0, 0.0, 0.0);
    for n in 1..=steps {
        let t = n as f64 * dt;
        let motion = outputs.motion(model, &vehicle, &cog);
        let torque = controller.torque(motion.velocity.x, dt);
        set(&mut inputs, t, torque);
        let report = sim.step(&inputs).unwrap();
        assert!(report.converged, "step at {t} s: {report:?}");
        outputs.evaluate(model, &sim, &inputs).unwrap();
        let m = outputs.motion(model, &vehicle, &cog);
        if n > steps - 2000 && n <= steps - 1000 {
            r4 += m.yaw_rate;
        } else if n > steps - 1000 {
            r5 += m.yaw_rate;
            ay5 += m.acceleration.y;
            n5 += 1.0;
        }
    }
    let data = outputs.data().clone();
    SteadyTurn {
        swa,
        yaw_rate: r5 / n5,
        ay: ay5 / n5,
        drift: (r5 - r4) / r5,
        data,
        straight,
        q: sim.q().to_vec(),
        q_straight: initial.q.as_slice().to_vec(),
        cog,
    }
}

/// What [`analyse_turn`] found at one speed.
struct TurnAnalysis {
    sim: f64,
    naive: f64,
    extended: f64,
    ay: f64,
    terms: vdyn_maneuver::metrics::UndersteerTerms,
    /// The parts of the zero-slip forces and the stiffness change, rad per g.
    camber: f64,
    offsets: f64,
    longitudinal_side_force: f64,
    stiffness_parts: [f64; 3],
    /// Largest |γ tables − γ tyre element| relative to the largest |γ|.
    camber_check: f64,
}

/// Runs the small step steer at `kmh` on `model` and builds the naive and extended
/// single-track references from the model's data (formulas above).
fn analyse_turn(model: &Model, kmh: f64) -> TurnAnalysis {
    use vdyn_formulation::nalgebra::Vector3;
    use vdyn_maneuver::metrics::{SingleTrack, TurnEffects};
    let v = kmh / 3.6;
    let g = model.gravity.norm();
    let vehicle = Vehicle::from_model(model).unwrap();
    let ratio = steering_ratio_on_centre(model);
    let tyres: Vec<AxleTyre> = {
        let data = vdyn_formulation::Data::new(model).unwrap();
        data.tyres
            .iter()
            .enumerate()
            .map(|(slot, s)| {
                let ForceKind::Tyre(e) = &model.forces[s.force].kind else {
                    unreachable!()
                };
                AxleTyre {
                    slot,
                    front: model
                        .parent_body(e.wheel)
                        .is_some_and(|p| vehicle.steered.iter().any(|k| k.body == p)),
                    mode: e.use_mode,
                }
            })
            .collect()
    };
    let n_front = tyres.iter().filter(|t| t.front).count() as f64;
    let n_rear = tyres.len() as f64 - n_front;

    // Geometry at the settled straight state: CoG and the axles' mean contact-point x.
    let (straight, straight_cog) = {
        let mut data = vdyn_formulation::Data::new(model).unwrap();
        let inputs = vec![InputSample::default(); model.inputs.len()];
        let initial = maneuver::settle_at_speed(model, &mut data, &vehicle, v, &inputs).unwrap();
        let (q0, qd0) = (initial.q.as_slice(), initial.qd.as_slice());
        vdyn_formulation::evaluate(model, &mut data, 0.0, q0, qd0, &inputs).unwrap();
        (data, initial.cog_in_chassis)
    };
    let straight = &straight;
    let mass: f64 = model.bodies.iter().map(|b| b.mass).sum();
    let to_vehicle = |d: &vdyn_formulation::Data, p: &Vector3<f64>, cog: &Vector3<f64>| {
        let c = &d.bodies[vehicle.chassis];
        let yaw = c.rotation[(1, 0)].atan2(c.rotation[(0, 0)]);
        vdyn_formulation::math::rot_z(yaw).transpose() * (p - c.point_position(cog))
    };
    let axle_x = |front: bool| {
        tyres
            .iter()
            .filter(|t| t.front == front)
            .map(|t| {
                to_vehicle(
                    straight,
                    &straight.tyres[t.slot].output.contact_point,
                    &straight_cog,
                )
                .x
            })
            .sum::<f64>()
            / if front { n_front } else { n_rear }
    };
    let (a, b) = (axle_x(true), -axle_x(false));
    let w = mass * g / (a + b);
    let (w_front, w_rear) = (w * b, w * a);
    let static_load = |t: &AxleTyre| {
        if t.front {
            w_front / n_front
        } else {
            w_rear / n_rear
        }
    };
    // Σ |Kya| at the static loads (naive); ∂Fy/∂α and ∂Mz/∂α there (central differences)
    let h = 1e-5;
    let (mut c_front, mut c_rear, mut kza_front, mut kza_rear) = (0.0, 0.0, 0.0, 0.0);
    for t in &tyres {
        let fz = static_load(t);
        let slot = &straight.tyres[t.slot];
        let kya = slot
            .tyre
            .steady_state(&TyreInput::new(fz, 0.0, 0.0, 0.0, 0.0, v), t.mode)
            .kya;
        let (_, _, mz_p) = tyre_forces_at(straight, t, fz, 0.0, h, 0.0, v);
        let (_, _, mz_m) = tyre_forces_at(straight, t, fz, 0.0, -h, 0.0, v);
        let kza = (mz_p - mz_m) / (2.0 * h);
        if t.front {
            c_front += -kya;
            kza_front += kza;
        } else {
            c_rear += -kya;
            kza_rear += kza;
        }
    }
    let single = SingleTrack::new(mass, a, b, c_front, c_rear, g).unwrap();
    let naive_k = single.tyre_understeer_gradient();
    let naive = single.yaw_rate_gain(v, naive_k) / ratio;

    // The turn: SWA for a_y ≈ 0.5 m/s² (a probe at the naive SWA, then scaled).
    let target_ay = 0.5;
    let swa0 = target_ay / (v * naive);
    let first = steady_turn(model, v, swa0);
    let turn = steady_turn(model, v, swa0 * target_ay / first.ay);
    assert!(
        turn.drift.abs() < 2e-3,
        "{kmh} km/h: yaw rate still changing {:.2e}",
        turn.drift
    );
    let sim = turn.yaw_rate / turn.swa;
    let ay = turn.ay;
    let d = &turn.data;

    // Kinematics from the macro-joint tables at the measured coordinates.
    let chassis_roll = |d: &vdyn_formulation::Data| {
        vdyn_formulation::math::iso8855_angles(&d.bodies[vehicle.chassis].rotation).x
    };
    let roll = chassis_roll(d);
    // (toe az, camber ax) of the wheel's carrier frame in the chassis frame
    let carrier = |t: &AxleTyre, q: &[f64], data: &vdyn_formulation::Data| -> (f64, f64) {
        let ForceKind::Tyre(e) = &model.forces[data.tyres[t.slot].force].kind else {
            unreachable!()
        };
        let body = model.parent_body(e.wheel).unwrap();
        let joint = &model.joints[model.parent_joint[body]];
        let JointKind::Macro(m) = &joint.kind else {
            panic!("carrier of tyre {} is not a macro-joint", t.slot)
        };
        let mut x: Vec<f64> = joint.coordinates().map(|c| q[c]).collect();
        if let Some(s) = m.rheonomic {
            x.push(data.signals[s].value);
        }
        let ax = m.table.output_index("ax").unwrap();
        let az = m.table.output_index("az").unwrap();
        let toe = m.table.eval_output(az, &x).value;
        (toe, m.table.eval_output(ax, &x).value)
    };
    let roll_straight = chassis_roll(&turn.straight);
    let mut gamma_err: f64 = 0.0;
    let mut gamma_max: f64 = 0.0;
    let mut effects = TurnEffects::default();
    effects.front.pneumatic_trail = kza_front / c_front;
    effects.rear.pneumatic_trail = kza_rear / c_rear;
    let (mut camber_f, mut camber_r, mut offset_f, mut offset_r, mut side_fx_f) =
        (0.0, 0.0, 0.0, 0.0, 0.0);
    let mut stiffness = [[0.0; 3]; 2]; // [axle][aero/speed loads, load transfer, κ·γ·α]
    let mut c_operating = [0.0; 2];
    let mut yaw_fx = 0.0;
    let mut yaw_fx_rear = 0.0;
    let delta_mean = turn.swa / ratio;
    let (mut toe_f, mut toe_r) = (0.0, 0.0);
    for t in &tyres {
        let axle = usize::from(!t.front);
        let o = &d.tyres[t.slot].output;
        let o0 = &turn.straight.tyres[t.slot].output;
        let (toe, camber) = carrier(t, &turn.q, d);
        let (toe0, camber0) = carrier(t, &turn.q_straight, &turn.straight);
        // wheel yaw relative to the vehicle: the carrier's az (spin about its own y keeps it)
        let gamma_tables = roll + camber;
        let gamma_tables0 = roll_straight + camber0;
        gamma_err = gamma_err.max((gamma_tables - o.gamma).abs());
        gamma_max = gamma_max.max(o.gamma.abs());
        if t.front {
            toe_f += (toe - toe0 - delta_mean) / n_front;
        } else {
            toe_r += (toe - toe0) / n_rear;
        }
        let fz_static = static_load(t);
        // cornering stiffness: static (Kya at the static load) → loads at speed → loads in
        // the turn → measured κ, γ, α (secant)
        let kya = |fz: f64| {
            -d.tyres[t.slot]
                .tyre
                .steady_state(&TyreInput::new(fz, 0.0, 0.0, 0.0, 0.0, v), t.mode)
                .kya
        };
        let c_static = kya(fz_static);
        let c_speed = kya(o0.fz);
        let c_turn = kya(o.fz);
        let (_, fy_a, _) = tyre_forces_at(d, t, o.fz, o.kappa, o.alpha, gamma_tables, v);
        let (_, fy_0, _) = tyre_forces_at(d, t, o.fz, o.kappa, 0.0, gamma_tables, v);
        // the ISO-W slip of a left-turn front tyre is negative; the force positive: C > 0
        let c_secant = -(fy_a - fy_0) / o.alpha;
        stiffness[axle][0] += c_speed - c_static;
        stiffness[axle][1] += c_turn - c_speed;
        stiffness[axle][2] += c_secant - c_turn;
        c_operating[axle] += c_secant;
        // zero-slip lateral force: camber (tables' γ) and the rest (offsets under load
        // transfer, κ-induced), relative to straight running; in vehicle axes (cos δ ≈ 1)
        let (_, fy_camber, mz_camber) = tyre_forces_at(d, t, o.fz, o.kappa, 0.0, gamma_tables, v);
        let (_, fy_flat, _) = tyre_forces_at(d, t, o.fz, o.kappa, 0.0, gamma_tables0, v);
        let (_, fy_straight, mz_straight) =
            tyre_forces_at(d, t, o0.fz, o0.kappa, 0.0, gamma_tables0, v);
        let pos = to_vehicle(d, &o.contact_point, &turn.cog);
        // longitudinal force in vehicle axes (the wheel's yaw `toe` relative to the chassis)
        let (fx_x, fx_y) = (o.fx * toe.cos(), o.fx * toe.sin());
        let pos0 = to_vehicle(&turn.straight, &o0.contact_point, &turn.cog);
        let yaw_of_fx = (pos.x * fx_y - pos.y * fx_x) - (-pos0.y * o0.fx);
        yaw_fx += yaw_of_fx;
        if !t.front {
            yaw_fx_rear += yaw_of_fx;
        }
        if t.front {
            camber_f += fy_camber - fy_flat;
            offset_f += fy_flat - fy_straight;
            side_fx_f += fx_y;
            effects.front.moment += mz_camber - mz_straight;
        } else {
            camber_r += fy_camber - fy_flat;
            offset_r += fy_flat - fy_straight;
            effects.rear.moment += mz_camber - mz_straight;
        }
    }
    effects.front.cornering_stiffness_change = c_operating[0] - c_front;
    effects.rear.cornering_stiffness_change = c_operating[1] - c_rear;
    effects.front.steer = toe_f / ay;
    effects.rear.steer = toe_r / ay;
    effects.front.force = (camber_f + offset_f + side_fx_f) / ay;
    effects.rear.force = (camber_r + offset_r) / ay;
    effects.front.moment /= ay;
    effects.rear.moment /= ay;
    effects.yaw_moment = yaw_fx / ay;
    let terms = single.understeer(&effects).unwrap();
    let extended_k = terms.total();
    let extended = single.yaw_rate_gain(v, extended_k) / ratio;
    // the parts of the zero-slip force terms (linear: they add up to force_front + force_rear)
    let base = {
        let mut e = effects;
        e.front.force = 0.0;
        e.rear.force = 0.0;
        e
    };
    let part = |f: f64, r: f64| single.force_term(&base, f / ay, r / ay).unwrap();
    let stiffness_parts = {
        // share the operating-point term out in proportion to each step's effect on K
        let mut parts = [0.0; 3];
        let mut e = TurnEffects::default();
        e.front.pneumatic_trail = effects.front.pneumatic_trail;
        e.rear.pneumatic_trail = effects.rear.pneumatic_trail;
        let mut previous = single.understeer_gradient(&e).unwrap();
        for (k, p) in parts.iter_mut().enumerate() {
            e.front.cornering_stiffness_change += stiffness[0][k];
            e.rear.cornering_stiffness_change += stiffness[1][k];
            let now = single.understeer_gradient(&e).unwrap();
            *p = now - previous;
            previous = now;
        }
        parts
    };
    let deg = |x: f64| x.to_degrees();
    // the understeer gradient the run shows: r/SWA = v/(L + K v²/g)/ratio solved for K
    let sim_k = (v / (sim * ratio) - (a + b)) * g / (v * v);
    println!(
        "{kmh:4.0} km/h: SWA {:.3} deg, a_y {ay:.4} m/s^2, r/SWA sim {sim:.5}, naive {naive:.5} ({:+.2} %), extended {extended:.5} ({:+.2} %); \
         a {a:.4} m, b {b:.4} m, W_f {w_front:.1} N, W_r {w_rear:.1} N, C_f {c_front:.0}, C_r {c_rear:.0} N/rad, ratio {ratio:.4}",
        deg(turn.swa),
        100.0 * (sim / naive - 1.0),
        100.0 * (sim / extended - 1.0),
    );
    println!(
        "      K_us [deg/g]: naive (tyre) {:.4}, aligning torque {:.4} (p_f {:.4} m, p_r {:.4} m), operating-point C {:.4} (loads at speed {:.4}, load transfer {:.4}, κ/γ/α {:.4}), \
         steer front {:.4}, rear (roll steer) {:.4}, camber front {:.4}, rear {:.4}, offsets under load transfer {:.4}, Fx side force {:.4}, zero-slip moments {:.4}, Fx yaw moment {:.4} (of which the rear duals' {:.1} %); total {:.4} (sim {:.4}); \
         roll {:.4} deg/g; γ tables vs tyre element {:.2e} rad (|γ| ≤ {:.2e})",
        deg(terms.tyre),
        deg(terms.aligning_torque),
        effects.front.pneumatic_trail,
        effects.rear.pneumatic_trail,
        deg(terms.cornering_stiffness),
        deg(stiffness_parts[0]),
        deg(stiffness_parts[1]),
        deg(stiffness_parts[2]),
        deg(terms.steer_front),
        deg(terms.steer_rear),
        deg(part(camber_f, 0.0)),
        deg(part(0.0, camber_r)),
        deg(part(offset_f, offset_r)),
        deg(part(side_fx_f, 0.0)),
        deg(terms.moment),
        deg(terms.yaw_moment),
        100.0 * yaw_fx_rear / yaw_fx,
        deg(extended_k),
        deg(sim_k),
        deg((roll - roll_straight) / ay * g),
        gamma_err,
        gamma_max,
    );
    TurnAnalysis {
        sim,
        naive,
        extended,
        ay,
        terms,
        camber: part(camber_f, camber_r),
        offsets: part(offset_f, offset_r),
        longitudinal_side_force: part(side_fx_f, 0.0),
        stiffness_parts,
        camber_check: gamma_err / gamma_max.max(1e-12),
    }
}

#[test]
fn small_step_steer_against_the_extended_single_track_model() {
    // The truck as it is: its gain agrees with the single-track model whose understeer
    // gradient is the naive tyre term plus Gillespie's terms from the model's own data.
    let model = truck();
    for kmh in [50.0, 80.0, 100.0] {
        let r = analyse_turn(&model, kmh);
        let sum = r.terms.tyre
            + r.terms.aligning_torque
            + r.stiffness_parts.iter().sum::<f64>()
            + r.terms.steer_front
            + r.terms.steer_rear
            + r.camber
            + r.offsets
            + r.longitudinal_side_force
            + r.terms.moment
            + r.terms.yaw_moment;
        assert!((sum - r.terms.total()).abs() < 1e-12, "terms add up");
        assert!((r.ay - 0.5).abs() < 0.02, "{kmh} km/h: a_y {}", r.ay);
        assert!(
            r.camber_check < 0.02,
            "{kmh} km/h: camber from the tables {}",
            r.camber_check
        );
        // (the issue asks for 5 %; the reference explains the run to 0.2 %)
        assert!(
            (r.sim / r.extended - 1.0).abs() < 0.01,
            "{kmh} km/h: r/SWA {} vs extended single-track {}",
            r.sim,
            r.extended
        );
        // the naive model misses (the truck understeers more): the terms explain it
        assert!(r.sim < r.naive);
    }
}

/// The truck without what the naive single-track model leaves out: kinematically neutral
/// suspension tables (front: the wheel centre moves straight up with z̄ and steers about its
/// own vertical axis, no camber, toe or track change; rear: the axle rolls about its roll
/// centre as before but without roll steer or fore-aft shift), tyres without aligning moments
/// (LTR = LRES = LKZC = 0: no pneumatic trail, no residual or camber torque), without camber
/// thrust (LKYC = 0) and without the zero-slip offsets (LHY = LVY = 0: ply steer and conicity,
/// which do not cancel between left and right under load transfer), and without aerodynamic
/// drag (cd = 0: the tyre loads at speed are the static ones). The tyre file is written to a
/// temporary directory (these scaling factors are the .tir's own).
fn plain_truck() -> Model {
    use vdyn_formulation::table::Table;
    let mut model = truck();
    for joint in &mut model.joints {
        let JointKind::Macro(m) = &mut joint.kind else {
            continue;
        };
        let axes = m.table.axes().to_vec();
        let outputs = m.table.outputs().to_vec();
        let index = |name: &str| m.table.output_index(name).unwrap();
        let (ix, iy, iz) = (index("x"), index("y"), index("z"));
        let origin: Vec<f64> = [ix, iy, iz]
            .iter()
            .map(|&k| m.table.eval_output(k, &[0.0, 0.0]).value)
            .collect();
        let steered = m.rheonomic.is_some();
        let mut values = vec![Vec::new(); outputs.len()];
        for i in 0..axes[0].len {
            for j in 0..axes[1].len {
                let x = [
                    axes[0].start + i as f64 * axes[0].step,
                    axes[1].start + j as f64 * axes[1].step,
                ];
                for (k, name) in outputs.iter().enumerate() {
                    let value = match (steered, name.as_str()) {
                        // front knuckle: x, y fixed, z = z0 + z̄, az = δ
                        (true, "x") => origin[0],
                        (true, "y") => origin[1],
                        (true, "z") => origin[2] + x[0],
                        (true, "az") => x[1],
                        // rear axle: roll about the roll centre (y, z, ax of the table)
                        (false, "x") => origin[0],
                        (false, "y" | "z" | "ax") => m.table.eval_output(k, &x).value,
                        _ => 0.0,
                    };
                    values[k].push(value);
                }
            }
        }
        m.table = Table::from_grid(axes, outputs, values).unwrap();
    }
    let dir = std::env::temp_dir().join(format!("vdyn-plain-truck-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut tir_path = None;
    for f in &mut model.forces {
        match &mut f.kind {
            ForceKind::Aero { cd, .. } => *cd = 0.0,
            ForceKind::Tyre(e) => {
                let path = tir_path.get_or_insert_with(|| {
                    let text = std::fs::read_to_string(&e.tir).unwrap();
                    let plain: String = text
                        .lines()
                        .map(|line| {
                            let key = line.split('=').next().unwrap_or("").trim();
                            if ["LTR", "LRES", "LKZC", "LKYC", "LHY", "LVY"].contains(&key) {
                                format!("{key:<25}=    0    $ vdyn plain truck (single-track test)")
                            } else {
                                line.to_string()
                            }
                        })
                        .collect::<Vec<_>>()
                        .join("\n");
                    let path = dir.join("plain_truck.tir");
                    std::fs::write(&path, plain).unwrap();
                    path
                });
                e.tir = path.clone();
            }
            _ => {}
        }
    }
    model
}

#[test]
fn small_step_steer_of_the_plain_truck_against_the_naive_single_track_model() {
    // The check as worded: r/δ = v / (L (1 + K_us v²/(g L))) with
    // K_us = W_f/C_f − W_r/C_r (static axle loads, Σ|Kya| at those loads), on the truck
    // without the effects that formula leaves out (plain_truck).
    let model = plain_truck();
    {
        let data = vdyn_formulation::Data::new(&model).unwrap();
        let p = &data.tyres[0].tyre.params.scaling;
        assert_eq!([p.ltr, p.lres, p.lkzc, p.lkyc, p.lhy, p.lvy], [0.0; 6]);
    }
    for kmh in [50.0, 80.0, 100.0] {
        let r = analyse_turn(&model, kmh);
        assert!((r.ay - 0.5).abs() < 0.02, "{kmh} km/h: a_y {}", r.ay);
        // what remains of the extended terms is small: no trail, no steer, no camber
        assert!(r.terms.aligning_torque.abs() < 1e-9);
        assert!(r.terms.steer_rear.abs() < 1e-3 * r.terms.tyre.abs());
        // (the wheels still lean with the body: γ reaches the Magic Formula through PKY3,
        // PDY3, PEY3-5 besides LKYC; that is below 1 % of the tyre term)
        assert!(r.camber.abs() < 1e-2 * r.terms.tyre.abs());
        assert!(
            (r.sim / r.naive - 1.0).abs() < 0.05,
            "{kmh} km/h: r/SWA {} vs naive single-track {}",
            r.sim,
            r.naive
        );
        // and what it misses is attributed
        assert!((r.sim / r.extended - 1.0).abs() < 0.01);
    }
}

#[test]
fn seed_step_steer_cases_and_newton_iterations_of_every_maneuver() {
    let model = truck();
    // Parra et al. 2020, Tables 3–5: step steers at 50, 80 and 100 km/h, these SWA (deg).
    let cases: [(f64, [f64; 3]); 3] = [
        (50.0, [21.0, 41.0, 67.0]),
        (80.0, [12.0, 22.0, 32.0]),
        (100.0, [15.0, 23.0, 35.0]),
    ];
    println!("step steer (400 deg/s) | r/SWA [1/s] | r [rad/s] | ay [m/s^2] | yaw: t_resp, t_peak [s], overshoot | ay: t_resp, t_peak [s], overshoot | Newton mean, max | unconverged");
    for (kmh, swas) in cases {
        for swa_deg in swas {
            let v = kmh / 3.6;
            let step = StepSteer::new(v, swa_deg.to_radians(), 400f64.to_radians()).unwrap();
            let run = maneuver::run(&model, &Maneuver::StepSteer(step))
                .unwrap_or_else(|e| panic!("{kmh} km/h {swa_deg} deg: {e}"));
            let m = maneuver::step_steer::metrics(&run, v).unwrap().metrics;
            let (yaw, ay) = (&m.yaw_rate, &m.lateral_acceleration);
            let (mean_it, max_it) = newton_iterations(&run);
            let peak = |t: Option<f64>| t.map_or("-".to_string(), |t| format!("{t:.3}"));
            println!(
                "{kmh:4.0} km/h {swa_deg:3.0} deg | {:.4} | {:.4} | {:.3} | {:.3}, {}, {:.1} % | {:.3}, {}, {:.1} % | {mean_it:.3}, {max_it} | {}",
                yaw.steady_state / swa_deg.to_radians(),
                yaw.steady_state,
                ay.steady_state,
                yaw.response_time,
                peak(yaw.peak_response_time),
                100.0 * yaw.overshoot,
                ay.response_time,
                peak(ay.peak_response_time),
                100.0 * ay.overshoot,
                run.unconverged_steps,
            );
            for x in [
                yaw.steady_state,
                ay.steady_state,
                yaw.overshoot,
                ay.overshoot,
            ] {
                assert!(x.is_finite(), "{kmh} km/h {swa_deg} deg");
            }
            assert!(yaw.gain > 0.0 && ay.gain > 0.0, "{kmh} km/h {swa_deg} deg");
            // The yaw-rate response time is bounded; the lateral acceleration of the chassis
            // point (kinematic, from q̈, at the CoG height) includes the roll acceleration of the
            // step's onset and reaches 90 % within milliseconds: only its sign is checked.
            assert!(
                (0.05..=1.5).contains(&yaw.response_time),
                "{kmh} km/h {swa_deg} deg: yaw-rate response time {}",
                yaw.response_time
            );
            assert!(ay.response_time > 0.0, "{kmh} km/h {swa_deg} deg");
            // steady turning: a_y = v r to 2 % (the speed is held by the PI controller)
            assert!(
                (ay.steady_state - v * yaw.steady_state).abs() < 0.02 * ay.steady_state,
                "{kmh} km/h {swa_deg} deg"
            );
        }
    }

    // Newton iterations per step of the other maneuvers (ramp: first 20 s at 4 deg/s).
    let mut ramp = RampSteer::new(50.0 / 3.6, 4f64.to_radians()).unwrap();
    ramp.max_duration = 20.0;
    let runs = [
        (
            "coast-down 100 km/h, first 30 s",
            Maneuver::CoastDown({
                let mut c = CoastDown::new(100.0 / 3.6).unwrap();
                c.max_duration = 30.0;
                c
            }),
        ),
        (
            "step-steer 80 km/h 22 deg",
            Maneuver::StepSteer(
                StepSteer::new(80.0 / 3.6, 22f64.to_radians(), 400f64.to_radians()).unwrap(),
            ),
        ),
        (
            "ramp-steer 50 km/h 4 deg/s, 20 s",
            Maneuver::RampSteer(ramp),
        ),
        (
            "sine-sweep 80 km/h 20 deg 0.2-2 Hz, 10 s",
            Maneuver::SineSweep(
                SineSweep::new(80.0 / 3.6, 20f64.to_radians(), 0.2, 2.0, 10.0).unwrap(),
            ),
        ),
    ];
    for (name, m) in runs {
        let run = maneuver::run(&model, &m).unwrap_or_else(|e| panic!("{name}: {e}"));
        let (mean_it, max_it) = newton_iterations(&run);
        println!(
            "{name}: {} steps, Newton iterations/step mean {mean_it:.3}, max {max_it} (run max {}), unconverged {}, table clamps {}; {}",
            run.steps, run.max_newton_iterations, run.unconverged_steps, run.table_clamps, run.stop_reason
        );
        assert!(max_it as usize == run.max_newton_iterations && mean_it >= 1.0);
    }
}

/// The truck with first-order slip relaxation on every tyre (models/truck.yaml keeps it off:
/// the generated truck module refuses relaxation states, vdyn-gen codegen/lower.rs).
fn relaxed_truck() -> Model {
    let mut model = truck();
    for f in &mut model.forces {
        if let ForceKind::Tyre(e) = &mut f.kind {
            e.relaxation = true;
        }
    }
    model
}

#[test]
fn relaxed_truck_at_standstill_for_10_s() {
    use vdyn_formulation::{step, Data, State};
    let model = relaxed_truck();
    let vehicle = Vehicle::from_model(&model).unwrap();
    let mut data = Data::new(&model).unwrap();
    let inputs = vec![InputSample::default(); model.inputs.len()];
    let initial = maneuver::settle_at_speed(&model, &mut data, &vehicle, 0.0, &inputs).unwrap();
    let mut state = State::initial(
        &model,
        &mut data,
        0.0,
        initial.q.as_slice(),
        initial.qd.as_slice(),
        &inputs,
    )
    .unwrap();
    let q0 = state.q.clone();
    let (mut worst_drift, mut max_iterations) = (0.0_f64, 0);
    for _ in 0..10_000 {
        let report = step(&model, &mut data, &mut state, &inputs).unwrap();
        assert!(report.converged, "{report:?}");
        max_iterations = max_iterations.max(report.iterations);
        assert!(state.q.iter().chain(state.qd.iter()).all(|x| x.is_finite()));
        let [cx, cy, ..] = vehicle.chassis_coordinates;
        worst_drift = worst_drift.max((state.q[cx] - q0[cx]).hypot(state.q[cy] - q0[cy]));
    }
    let relaxed: Vec<String> = data
        .tyres
        .iter()
        .map(|t| {
            t.relaxation
                .map(|r| format!("({:.2e}, {:.2e})", r.u, r.v))
                .unwrap()
        })
        .collect();
    println!(
        "relaxed truck at rest 10 s: largest horizontal drift of the chassis {worst_drift:.3e} m, Newton iterations max {max_iterations}, contact deflections (u, v) [m] {}",
        relaxed.join(" ")
    );
    assert!(worst_drift < 1e-4, "{worst_drift}");
}

/// Start from rest and brake to a stop (below): top speed, final speed, largest per-step Fx
/// change relative to the peak |Fx| and its time, Fx sign changes after the stop.
struct StartStop {
    top: f64,
    final_speed: f64,
    jump: f64,
    at: f64,
    reversals: usize,
}

fn start_and_stop(model: &Model, label: &str) -> StartStop {
    // From rest: 600 N m on each rear hub for 3 s (ramped in over 0.3 s), then every wheel
    // braked with −900 tanh(Ω/0.5 rad/s) N m (ramped in over 0.3 s; Ω from the last step) to
    // a stop and 3 s at rest. Per step, every tyre's Fx changes by less than 1 % of the
    // largest |Fx| of the run; after the stop no tyre's Fx changes sign (above 0.1 % of it).
    use vdyn_formulation::{step, Data, State};
    let vehicle = Vehicle::from_model(model).unwrap();
    let mut data = Data::new(model).unwrap();
    let mut inputs = vec![InputSample::default(); model.inputs.len()];
    let initial = maneuver::settle_at_speed(model, &mut data, &vehicle, 0.0, &inputs).unwrap();
    let mut state = State::initial(
        model,
        &mut data,
        0.0,
        initial.q.as_slice(),
        initial.qd.as_slice(),
        &inputs,
    )
    .unwrap();
    let input = |name: &str| model.inputs.iter().position(|i| i.name == name).unwrap();
    let drive = [input("drive_torque_rl"), input("drive_torque_rr")];
    let brakes: Vec<(usize, usize)> = vehicle
        .wheels
        .iter()
        .map(|w| {
            let side = model.bodies[w.body].name.trim_start_matches("wheel_");
            (input(&format!("brake_torque_{side}")), w.spin_coordinate)
        })
        .collect();
    let dt = model.integrator.dt;
    let cx = vehicle.chassis_coordinates[0];
    let (mut speed, mut fx): (Vec<f64>, Vec<Vec<f64>>) = (Vec::new(), Vec::new());
    let mut max_iterations = 0;
    for n in 1..=9000 {
        let t = n as f64 * dt;
        // C¹ ramps over 0.3 s (a brake apply time), so that the inputs are smooth
        let ramp = |t0: f64| {
            let u = ((t - t0) / 0.3).clamp(0.0, 1.0);
            0.5 * (1.0 - (std::f64::consts::PI * u).cos())
        };
        for &i in &drive {
            inputs[i] = InputSample::constant(600.0 * (ramp(0.0) - ramp(3.0)));
        }
        for &(i, spin) in &brakes {
            inputs[i] = InputSample::constant(-900.0 * ramp(3.0) * (state.qd[spin] / 0.5).tanh());
        }
        let report =
            step(model, &mut data, &mut state, &inputs).unwrap_or_else(|e| panic!("t = {t}: {e}"));
        assert!(report.converged, "t = {t}: {report:?}");
        max_iterations = max_iterations.max(report.iterations);
        speed.push(state.qd[cx]);
        fx.push(data.tyres.iter().map(|s| s.output.fx).collect());
    }
    let top = speed.iter().fold(0.0_f64, |m, v| m.max(*v));
    let peak = fx.iter().flatten().fold(0.0_f64, |m, f| m.max(f.abs()));
    let (mut jump, mut at) = (0.0_f64, 0);
    for (n, w) in fx.windows(2).enumerate() {
        for (a, b) in w[0].iter().zip(&w[1]) {
            if (b - a).abs() > jump {
                (jump, at) = ((b - a).abs(), n + 1);
            }
        }
    }
    let stop = 3000 + speed[3000..].iter().position(|v| *v < 1e-3).unwrap();
    let reversals: usize = (0..fx[0].len())
        .map(|k| {
            fx[stop..]
                .windows(2)
                .filter(|w| {
                    w[0][k].signum() != w[1][k].signum()
                        && w[0][k].abs().max(w[1][k].abs()) > 1e-3 * peak
                })
                .count()
        })
        .sum();
    let final_speed = *speed.last().unwrap();
    println!(
        "{label} start/stop: top speed {top:.3} m/s, stopped at {:.3} s, final speed {final_speed:.2e} m/s, largest per-step Fx change {:.4} of the peak {peak:.0} N (at {:.3} s), Fx sign changes after the stop {reversals}, Newton iterations max {max_iterations}",
        stop as f64 * dt,
        jump / peak,
        at as f64 * dt,
    );
    StartStop {
        top,
        final_speed,
        jump: jump / peak,
        at: at as f64 * dt,
        reversals,
    }
}

#[test]
fn relaxed_truck_starts_from_rest_and_brakes_to_a_stop_smoothly() {
    let relaxed = start_and_stop(&relaxed_truck(), "relaxed truck");
    assert!(relaxed.top > 2.5);
    assert!(relaxed.final_speed.abs() < 1e-3);
    assert!(relaxed.jump < 0.01, "{} at {} s", relaxed.jump, relaxed.at);
    assert_eq!(relaxed.reversals, 0);
    // the same without the low-speed damping (DAMP_VLOW = 0 in a copy of the .tir): the
    // largest step is the brake law's own (its tanh near Ω = 0), but Fx chatters at rest
    let mut undamped = relaxed_truck();
    let dir = std::env::temp_dir().join(format!("vdyn-undamped-truck-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for f in &mut undamped.forces {
        if let ForceKind::Tyre(e) = &mut f.kind {
            let text = std::fs::read_to_string(&e.tir).unwrap();
            let path = dir.join("undamped.tir");
            let edited: Vec<String> = text
                .lines()
                .map(|l| {
                    if l.split('=').next().unwrap_or("").trim() == "DAMP_VLOW" {
                        "DAMP_VLOW                =    0".to_string()
                    } else {
                        l.to_string()
                    }
                })
                .collect();
            std::fs::write(&path, edited.join("\n")).unwrap();
            e.tir = path;
        }
    }
    let undamped = start_and_stop(&undamped, "relaxed truck, DAMP_VLOW = 0");
    assert!(undamped.reversals > 0);
}

#[test]
fn relaxed_truck_small_step_steer_against_the_extended_single_track_model() {
    // With slip relaxation the steady state is the same (the transient slips relax to the
    // steady ones): the step steer at 80 km/h meets the extended reference as the truck does.
    let r = analyse_turn(&relaxed_truck(), 80.0);
    assert!((r.ay - 0.5).abs() < 0.02, "a_y {}", r.ay);
    assert!(
        (r.sim / r.extended - 1.0).abs() < 0.05,
        "r/SWA {} vs extended single-track {}",
        r.sim,
        r.extended
    );
}
