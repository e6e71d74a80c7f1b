//! The generated outputs kernel == the generic maneuver channels
//! (`vdyn_formulation::outputs::OutputStage::push_row`, accelerations from `M q̈ = Q`
//! at the state, which the generated kernel is given) on the truck: at random states around
//! straight running and along a generic step-steer run, every channel bit for bit (both run
//! `vdyn_formulation::vehicle_outputs::vehicle_channels`, the generic stage with `f64`, the kernel
//! as traced; a difference is the tracer's or the printer's).

use vdyn_formulation::initial_state::settle_at_speed;
use vdyn_formulation::model::Model;
use vdyn_formulation::outputs::{channels, OutputStage};
use vdyn_formulation::vehicle::Vehicle;
use vdyn_formulation::{Data, Dynamics, GenericSimulation, InputSample};
use vdyn_generated::truck as g;

struct Random(u64);

impl Random {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let bits = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11;
        lo + (hi - lo) * (bits as f64 / (1u64 << 53) as f64)
    }
}

fn truck() -> Model {
    let path = format!("{}/../models/truck.yaml", env!("CARGO_MANIFEST_DIR"));
    vdyn_gen::load_model(std::path::Path::new(&path)).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The generic channels at the solver's state in the generated channel order (`push_row`
/// without `t` and `newton_iterations`), evaluated there by the outputs stage.
fn generic_channels(
    model: &Model,
    stage: &mut OutputStage,
    solver: &dyn Dynamics,
    vehicle: &Vehicle,
    cog: &nalgebra::Vector3<f64>,
    inputs: &[InputSample],
) -> Vec<f64> {
    stage
        .evaluate(model, solver, inputs)
        .expect("generic evaluation");
    let mut row = Vec::new();
    stage.push_row(model, vehicle, cog, inputs, 0, &mut row);
    let names: Vec<String> = channels(model, vehicle)
        .into_iter()
        .map(|c| c.name)
        .collect();
    names
        .iter()
        .zip(&row)
        .filter(|(name, _)| *name != "t" && *name != "newton_iterations")
        .map(|(_, v)| *v)
        .collect()
}

/// The generated outputs at the solver's state with the accelerations `qdd`.
fn generated_channels(
    p: &g::Parameters,
    solver: &dyn Dynamics,
    qdd: &[f64],
    inputs: &[InputSample],
) -> [f64; g::NO] {
    let a = |v: &[f64]| -> [f64; g::NQ] { v.try_into().unwrap() };
    let inputs: [InputSample; g::NI] = inputs.try_into().unwrap();
    let mut out = [0.0; g::NO];
    g::outputs(
        p,
        &a(solver.q()),
        &a(solver.qd()),
        &a(qdd),
        &inputs,
        &mut out,
    );
    out
}

/// The first channel where `a` and `b` differ (`NaN` differs from everything), if any.
fn first_difference(a: &[f64], b: &[f64]) -> Option<usize> {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).position(|(x, y)| x != y)
}

#[test]
fn channel_names_and_units_are_the_maneuver_csv_ones_plus_mz() {
    let model = truck();
    let vehicle = Vehicle::from_model(&model).unwrap();
    let mut expected = Vec::new();
    for c in channels(&model, &vehicle) {
        if c.name == "t" || c.name == "newton_iterations" {
            continue;
        }
        expected.push((c.name, c.unit));
    }
    let generated: Vec<(String, String)> = g::OUTPUT_NAMES
        .iter()
        .zip(g::OUTPUT_UNITS)
        .map(|(n, u)| (n.to_string(), u.to_string()))
        .collect();
    assert_eq!(generated, expected);
    assert_eq!(g::output::AY, 6);
    assert_eq!(g::OUTPUT_NAMES[g::output::TYRE_FL_MZ], "tyre_fl_mz");
}

#[test]
fn generated_outputs_equal_the_generic_channels_at_random_states() {
    let model = truck();
    let vehicle = Vehicle::from_model(&model).unwrap();
    let mut data = Data::new(&model).unwrap();
    let zero = vec![InputSample::default(); model.inputs.len()];
    let settled = settle_at_speed(&model, &mut data, &vehicle, 80.0 / 3.6, &zero).unwrap();
    let cog = settled.cog_in_chassis;
    let mut p = g::Parameters::default();
    // a CoG off the design one: the field is a parameter, not folded
    p.cog = [cog.x + 0.1, cog.y - 0.05, cog.z + 0.02];
    let cog = nalgebra::Vector3::from(p.cog);
    let mut random = Random(0x5DEE_CE66_D1CE_4E5B);
    let mut stage = OutputStage::new(&model).unwrap();
    let mut in_contact = 0;
    for _ in 0..40 {
        let mut q = settled.q.clone();
        let mut qd = settled.qd.clone();
        for k in 0..g::NQ {
            q[k] += random.uniform(-0.02, 0.02);
            qd[k] += random.uniform(-0.5, 0.5);
        }
        q[5] = random.uniform(-3.0, 3.0); // any heading
        let inputs: Vec<InputSample> = (0..g::NI)
            .map(|i| InputSample {
                value: random.uniform(-0.5, 0.5) * if i == 0 { 1.0 } else { 500.0 },
                rate: random.uniform(-2.0, 2.0),
                accel: random.uniform(-5.0, 5.0),
            })
            .collect();
        // q̈ from M q̈ = Q at the state (the outputs stage's and the generated kernel's)
        let sim = GenericSimulation::new(model.clone(), 0.0, q.as_slice(), qd.as_slice(), &inputs)
            .unwrap();
        let generic = generic_channels(&model, &mut stage, &sim, &vehicle, &cog, &inputs);
        let generated = generated_channels(&p, &sim, stage.qdd(), &inputs);
        in_contact += stage
            .data()
            .tyres
            .iter()
            .filter(|s| s.output.in_contact)
            .count();
        if let Some(k) = first_difference(&generated, &generic) {
            panic!(
                "channel {k} ({}): generated {:e} generic {:e}",
                g::OUTPUT_NAMES[k],
                generated[k],
                generic[k]
            );
        }
    }
    assert!(
        in_contact > 40 * 3,
        "the states must load the tyres ({in_contact} contacts)"
    );
    eprintln!("outputs at random states: bit for bit, {in_contact}/240 tyres in contact");
}

#[test]
fn generated_outputs_equal_the_generic_channels_along_a_step_steer() {
    let model = truck();
    let vehicle = Vehicle::from_model(&model).unwrap();
    let mut data = Data::new(&model).unwrap();
    let mut inputs = vec![InputSample::default(); model.inputs.len()];
    let settled = settle_at_speed(&model, &mut data, &vehicle, 80.0 / 3.6, &inputs).unwrap();
    let cog = settled.cog_in_chassis;
    let mut p = g::Parameters::default();
    p.cog = [cog.x, cog.y, cog.z];
    let mut sim = GenericSimulation::new(
        model.clone(),
        0.0,
        settled.q.as_slice(),
        settled.qd.as_slice(),
        &inputs,
    )
    .unwrap();
    let mut stage = OutputStage::new(&model).unwrap();
    let steer = vehicle.steering_input.unwrap();
    let mut peak_ay = 0.0_f64;
    for n in 1..=1500 {
        let t = n as f64 * 1e-3;
        // ramp to 1.5 rad at the steering wheel in 0.3 s from t = 0.1 s, then hold
        let (value, rate) = if t < 0.1 {
            (0.0, 0.0)
        } else if t < 0.4 {
            (5.0 * (t - 0.1), 5.0)
        } else {
            (1.5, 0.0)
        };
        inputs[steer] = InputSample {
            value,
            rate,
            accel: 0.0,
        };
        sim.step(&inputs).unwrap();
        if n % 10 != 0 {
            continue;
        }
        let generic = generic_channels(&model, &mut stage, &sim, &vehicle, &cog, &inputs);
        let generated = generated_channels(&p, &sim, stage.qdd(), &inputs);
        peak_ay = peak_ay.max(generated[g::output::AY].abs());
        if let Some(k) = first_difference(&generated, &generic) {
            panic!(
                "t = {t}: channel {}: generated {:e} generic {:e}",
                g::OUTPUT_NAMES[k],
                generated[k],
                generic[k]
            );
        }
    }
    assert!(peak_ay > 2.0, "the run must corner (peak ay {peak_ay})");
    eprintln!("outputs along a step steer: bit for bit, peak ay {peak_ay:.2} m/s^2");
}
