//! The passenger car (`models/car.yaml`) on a static roll rig, on the generic formulation: its
//! roll gradient with and without its anti-roll bars against the hand formula from the spring,
//! bar and tyre rates and the roll-centre and CoG heights, to 2 %; and its design ride height
//! under its static wheel loads.
//!
//! The rig: the tyres are replaced by a vertical post spring (the tyre's vertical rate) and a
//! lateral spring at each contact point (the point of the knuckle below the wheel centre by
//! the design wheel-centre height), both 20 m long so they stay vertical and horizontal; the
//! wheel spins and the chassis' x are held. A steady lateral acceleration `a_y` to the left is,
//! for a static body, the d'Alembert force `−m a_y` on every body: gravity is tilted to
//! `(0, −a_y, −g)`. `settle` then finds the static equilibrium at that quasi-static lateral
//! acceleration; the roll gradient is the chassis roll per g by a central difference over
//! `a_y = ±0.02 g` (linear range: the response is odd in `a_y` and its cubic terms are below
//! 1e-4 of it there).

use std::path::PathBuf;

use vdyn_formulation::model::{BodyPoint, Force, ForceKind, Law, Model};
use vdyn_formulation::nalgebra::{Matrix3, Vector3};
use vdyn_formulation::{evaluate, settle, Data, InputSample, SettleOptions};

const G: f64 = 9.81;
const TYRE_RATE: f64 = 200.0e3; // N/m, VERTICAL_STIFFNESS of models/tyres/car_205_60R15.tir
const LATERAL_RATE: f64 = 1.0e6; // N/m, the rig's lateral restraint at each contact
const RIG_LENGTH: f64 = 20.0; // m, length of the rig's springs

fn car() -> Model {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../models/car.yaml");
    vdyn_model::load_model(&path).expect("models/car.yaml loads")
}

const CORNERS: [(&str, &str, &str); 4] = [
    ("fl", "knuckle_fl", "zbar_fl"),
    ("fr", "knuckle_fr", "zbar_fr"),
    ("rl", "carrier_rl", "zbar_rl"),
    ("rr", "carrier_rr", "zbar_rr"),
];

fn coordinate(model: &Model, name: &str) -> usize {
    model
        .coordinate_index(name)
        .unwrap_or_else(|| panic!("car has coordinate `{name}`"))
}

fn zero_inputs(model: &Model) -> Vec<InputSample> {
    vec![InputSample::constant(0.0); model.inputs.len()]
}

/// Body states at `q` (velocities zero).
fn evaluated(model: &Model, q: &[f64]) -> Data {
    let mut data = Data::new(model).unwrap();
    let nq = model.nq();
    evaluate(
        model,
        &mut data,
        0.0,
        q,
        &vec![0.0; nq],
        &zero_inputs(model),
    )
    .unwrap();
    data
}

/// The contact point of a corner: the knuckle point below its origin (the wheel centre) by
/// the design wheel-centre height `r`, in the ground frame.
fn contact(data: &Data, knuckle: usize, r: f64) -> Vector3<f64> {
    let body = &data.bodies[knuckle];
    body.position + body.rotation * Vector3::new(0.0, 0.0, -r)
}

struct Geometry {
    /// Contact points at design, fl fr rl rr.
    contacts: [Vector3<f64>; 4],
    /// Wheel-centre heights at design (the knuckle origins), fl fr rl rr.
    centre_heights: [f64; 4],
    /// Static wheel loads (N), fl fr rl rr.
    loads: [f64; 4],
}

fn geometry(model: &Model) -> Geometry {
    let nq = model.nq();
    let data = evaluated(model, &vec![0.0; nq]);
    let mut contacts = [Vector3::zeros(); 4];
    let mut centre_heights = [0.0; 4];
    for (k, (_, knuckle, _)) in CORNERS.iter().enumerate() {
        let b = model.body_index(knuckle).unwrap();
        centre_heights[k] = data.bodies[b].position.z;
        contacts[k] = contact(&data, b, centre_heights[k]);
    }
    // Static axle loads from the CoG position over the wheelbase.
    let mass: f64 = model.bodies.iter().map(|b| b.mass).sum();
    let cog_x: f64 = model
        .bodies
        .iter()
        .zip(&data.bodies)
        .map(|(b, s)| b.mass * s.com.x)
        .sum::<f64>()
        / mass;
    let wheelbase = contacts[0].x - contacts[2].x;
    let front = mass * G * (cog_x - contacts[2].x) / wheelbase / 2.0;
    let rear = mass * G * (contacts[0].x - cog_x) / wheelbase / 2.0;
    Geometry {
        contacts,
        centre_heights,
        loads: [front, front, rear, rear],
    }
}

/// The car on the rig, with or without its anti-roll bars.
fn rig(bars: bool) -> (Model, Geometry) {
    let mut model = car();
    let geometry = geometry(&model);
    model.forces.retain(|f| {
        !matches!(f.kind, ForceKind::Tyre(_))
            && (bars || !matches!(f.kind, ForceKind::AntiRollBar(_)))
    });
    for (k, (corner, knuckle, _)) in CORNERS.iter().enumerate() {
        let body = Some(model.body_index(knuckle).unwrap());
        let c = geometry.contacts[k];
        let on_knuckle = BodyPoint {
            body,
            point: Vector3::new(0.0, 0.0, -geometry.centre_heights[k]),
        };
        // Post: compressed by the static load at the design height.
        model.forces.push(Force {
            name: format!("post_{corner}"),
            kind: ForceKind::PointSpringDamper {
                a: BodyPoint {
                    body: None,
                    point: Vector3::new(c.x, c.y, -RIG_LENGTH),
                },
                b: on_knuckle.clone(),
                stiffness: TYRE_RATE,
                damping: 0.0,
                free_length: RIG_LENGTH + geometry.loads[k] / TYRE_RATE,
            },
        });
        model.forces.push(Force {
            name: format!("lateral_{corner}"),
            kind: ForceKind::PointSpringDamper {
                a: BodyPoint {
                    body: None,
                    point: Vector3::new(c.x, c.y + RIG_LENGTH, 0.0),
                },
                b: on_knuckle,
                stiffness: LATERAL_RATE,
                damping: 0.0,
                free_length: RIG_LENGTH,
            },
        });
    }
    (model, geometry)
}

/// Static equilibrium at the lateral acceleration `ay_g` (in g, positive to the left).
fn settled(model: &mut Model, ay_g: f64) -> Vec<f64> {
    model.gravity = Vector3::new(0.0, -ay_g * G, -G);
    let nq = model.nq();
    let free: Vec<bool> = model
        .coordinates
        .iter()
        .map(|c| !(c.name == "x" || c.name.starts_with("phi_")))
        .collect();
    let mut data = Data::new(model).unwrap();
    let s = settle(
        model,
        &mut data,
        &vec![0.0; nq],
        &vec![0.0; nq],
        &zero_inputs(model),
        &free,
        &SettleOptions::default(),
    )
    .expect("the car settles on the rig");
    assert_eq!(data.table_clamps, 0);
    s.q.as_slice().to_vec()
}

/// Roll gradient (deg/g) measured on the rig: chassis roll per g of lateral acceleration,
/// positive when the car leans out of the turn (a_y to the left rolls it to the right:
/// the chassis' Cardan x angle `alpha` is then positive).
fn measured_roll_gradient(bars: bool) -> f64 {
    let (mut model, _) = rig(bars);
    let alpha = coordinate(&model, "alpha");
    let a = 0.02;
    let plus = settled(&mut model, a)[alpha];
    let minus = settled(&mut model, -a)[alpha];
    (plus - minus).to_degrees() / (2.0 * a)
}

/// The hand formula (Milliken & Milliken, RCVD ch. 18 "lateral load transfer"; Gillespie
/// ch. 8 "roll gradient"), from the numbers of the model. Per axle i (f, r): track t_i;
/// wheel rate k_w,i = k_spring mr² (the springs act on z̄, the wheel-centre travel, which the
/// contact point follows 1:1 at design); bar rate k_b,i with r_b = mr_b / L_b (its roll
/// stiffness is k_b r_b² t², models/README.md); tyre rate k_t:
///   K_s,i = k_w,i t_i²/2 + k_b,i r_b,i² t_i²     suspension roll stiffness (N m/rad)
///   K_t,i = k_t t_i²/2                            tyre roll stiffness
/// From the model's own macro tables at design (central differences): the kinematic roll
/// centre h_i = (t_i/2) ∂y_c/∂z̄ (the contact point's lateral motion per unit travel: the
/// line from the contact point through the front-view instant centre crosses the centre
/// plane at that height) and the camber rate κ_i = ∂a_x/∂z̄ of the left knuckle. Sprung mass
/// m_s, COM at height h_s, a_s behind the front axle: it loads the front axle with the share
/// s_f = (L − a_s)/L, the rear with s_r = a_s/L (F_s,i = m_s a_y s_i, W_s,i = m_s g s_i).
/// Unsprung corners m_u,i with their COM at the wheel-centre height r_i.
///
/// Unknowns (a steady lateral acceleration a_y, every body loaded by −m a_y): the chassis
/// roll φ and each axle's suspension roll φ_s,i (wheel travels ±(t_i/2) φ_s,i); the tyres
/// roll axle i by φ_t,i = φ − φ_s,i. The load transfer ΔF_i t_i = K_t,i φ_t,i.
/// (B_i) axle i, virtual work of one corner's travel (spring and bar against the contact
///     forces, the unsprung inertia and the weights; left minus right):
///       K_t,i φ_t,i = K_s,i φ_s,i + h_i (F_s,i + W_s,i φ) + m_u,i r_i κ_i t_i (a_y + g φ)
///     elastic + geometric transfer through the roll centre (the lateral force of the
///     sprung share, and its weight's lever once the chassis has rolled) + the unsprung
///     masses' lateral force and weight acting on the travel through the camber rate;
/// (G) the whole car, moments about the ground centreline: the sprung COM has moved
///     h_s φ − Σ s_i h_i φ_s,i sideways over the contacts (it rolls about the roll centres,
///     which stay over the contacts), an unsprung COM r_i (φ − κ_i (t_i/2) φ_s,i):
///       Σ K_t,i φ_t,i = a_y (m_s h_s + Σ 2 m_u,i r_i)
///                       + g [m_s (h_s φ − Σ s_i h_i φ_s,i) + Σ 2 m_u,i r_i (φ − κ_i (t_i/2) φ_s,i)]
/// Three linear equations in (φ, φ_s,f, φ_s,r). With rigid tyres and light unsprung masses
/// they reduce to Gillespie's φ/a_y = m_s h1 / (K_s,f + K_s,r − m_s g h1), h1 = h_s minus the
/// roll axis' height under the COM. Left out (below 1e-3 of the result): the knuckles'
/// 40 mm inboard COM offsets, the roll axis' inclination (0.8°), the rig springs' tilt.
fn formula_roll_gradient(bars: bool) -> f64 {
    let model = car();
    let geo = geometry(&model);
    let nq = model.nq();
    let zero = evaluated(&model, &vec![0.0; nq]);
    let chassis = model.body_index("chassis").unwrap();
    let m_s = model.bodies[chassis].mass;
    let com = zero.bodies[chassis].com;
    let (x_f, x_r) = (geo.contacts[0].x, geo.contacts[2].x);
    let wheelbase = x_f - x_r;
    let a_s = x_f - com.x;
    struct Axle {
        k_s: f64,
        k_t: f64,
        t: f64,
        roll_centre: f64,
        camber_rate: f64,
        share: f64,
        m_u: f64,
        r: f64,
    }
    let mut axles = Vec::new();
    for (axle, (left, right)) in [(0usize, 1usize), (2, 3)].into_iter().enumerate() {
        let (_, knuckle, zbar) = CORNERS[left];
        let t = geo.contacts[left].y - geo.contacts[right].y;
        let zi = coordinate(&model, zbar);
        let zr = coordinate(&model, CORNERS[right].2);
        // Wheel rate: the linear coordinate springs on the left travel, k mr².
        let wheel_rate: f64 = model
            .forces
            .iter()
            .filter_map(|f| match &f.kind {
                ForceKind::CoordinateSpring {
                    coordinate,
                    motion_ratio,
                    law: Law::Linear { slope, .. },
                } if *coordinate == zi => Some(slope * motion_ratio * motion_ratio),
                _ => None,
            })
            .sum();
        let bar_roll: f64 = model
            .forces
            .iter()
            .filter_map(|f| match &f.kind {
                ForceKind::AntiRollBar(b) if bars && b.coordinates == [zi, zr] => {
                    let r = b.motion_ratios[0] / b.lever_arms[0];
                    assert_eq!(r, b.motion_ratios[1] / b.lever_arms[1], "a symmetric bar");
                    Some(b.stiffness * r * r * t * t)
                }
                _ => None,
            })
            .sum::<f64>()
            + 0.0; // an empty sum is −0
        let k_s = wheel_rate * t * t / 2.0 + bar_roll;
        let k_t = TYRE_RATE * t * t / 2.0;
        // Roll centre and camber rate from the macro table (left corner).
        let b = model.body_index(knuckle).unwrap();
        let h = 1.0e-4;
        let mut q = vec![0.0; nq];
        q[zi] = h;
        let up = evaluated(&model, &q);
        q[zi] = -h;
        let down = evaluated(&model, &q);
        let r = geo.centre_heights[left];
        let dy = (contact(&up, b, r).y - contact(&down, b, r).y) / (2.0 * h);
        // a_x of the knuckle from its rotation (Cardan x-y-z: R[2][1] = −sin a_x cos a_y ... ;
        // at design a_y, a_z ≈ 0, so a_x ≈ atan2(R21, R22))
        let ax = |d: &Data| d.bodies[b].rotation[(2, 1)].atan2(d.bodies[b].rotation[(2, 2)]);
        let camber_rate = (ax(&up) - ax(&down)) / (2.0 * h);
        let wheel = if axle == 0 { "wheel_fl" } else { "wheel_rl" };
        let m_u: f64 = [knuckle, wheel]
            .iter()
            .map(|n| model.bodies[model.body_index(n).unwrap()].mass)
            .sum();
        let share = if axle == 0 {
            (wheelbase - a_s) / wheelbase
        } else {
            a_s / wheelbase
        };
        println!(
            "axle {axle}: t {t:.4} m, wheel rate {wheel_rate:.1} N/m, K_s {k_s:.0} N m/rad \
             (bar {bar_roll:.0}), K_t {k_t:.0}, roll centre {:.4} m, camber rate {camber_rate:.4} \
             rad/m",
            t / 2.0 * dy
        );
        axles.push(Axle {
            k_s,
            k_t,
            t,
            roll_centre: t / 2.0 * dy,
            camber_rate,
            share,
            m_u,
            r,
        });
    }
    // Per unit a_y (m/s²): rows (G), (B_f), (B_r) in x = (φ, φ_s,f, φ_s,r).
    let mut m = Matrix3::zeros();
    let mut rhs = Vector3::zeros();
    m[(0, 0)] = -G * m_s * com.z;
    rhs[0] = m_s * com.z;
    for (i, a) in axles.iter().enumerate() {
        let j = 1 + i;
        // (G): K_t (φ − φ_s) + g m_s s h φ_s − g 2 m_u r φ + g 2 m_u r κ (t/2) φ_s
        m[(0, 0)] += a.k_t - G * 2.0 * a.m_u * a.r;
        m[(0, j)] += -a.k_t
            + G * m_s * a.share * a.roll_centre
            + G * 2.0 * a.m_u * a.r * a.camber_rate * a.t / 2.0;
        rhs[0] += 2.0 * a.m_u * a.r;
        // (B_i): K_t (φ − φ_s) − K_s φ_s − h W_s φ − m_u r κ t g φ = h m_s s + m_u r κ t
        let unsprung = a.m_u * a.r * a.camber_rate * a.t;
        m[(j, 0)] = a.k_t - a.roll_centre * m_s * G * a.share - unsprung * G;
        m[(j, j)] = -a.k_t - a.k_s;
        rhs[j] = a.roll_centre * m_s * a.share + unsprung;
    }
    let x = m.lu().solve(&rhs).expect("the roll equations are regular");
    // φ per m/s² → deg/g
    x[0].to_degrees() * G
}

#[test]
fn roll_gradient_with_and_without_bars_matches_the_hand_formula() {
    let mut results = Vec::new();
    for bars in [true, false] {
        let measured = measured_roll_gradient(bars);
        let formula = formula_roll_gradient(bars);
        let error = (measured - formula) / formula;
        println!(
            "bars {bars}: roll gradient measured {measured:.4} deg/g, formula {formula:.4} deg/g, \
             error {:.3} %",
            100.0 * error
        );
        assert!(
            error.abs() < 0.02,
            "bars {bars}: roll gradient {measured} deg/g against the formula's {formula} deg/g"
        );
        results.push(measured);
    }
    // The bars matter: the check above distinguishes them (4 against 7 deg/g by design,
    // models/README.md).
    assert!(results[0] < 0.7 * results[1], "{results:?}");
    assert!(
        (3.0..5.0).contains(&results[0]),
        "the car's roll gradient {} deg/g is outside the 3-5 deg/g of its class",
        results[0]
    );
}

#[test]
fn car_settles_at_its_design_ride_height_on_its_static_loads() {
    // If the spring preloads are right (models/README.md), the car stands on posts carrying
    // its static wheel loads at the design height: every z̄ and the chassis' z at 0.
    let (mut model, _) = rig(true);
    let q = settled(&mut model, 0.0);
    for name in ["z", "zbar_fl", "zbar_fr", "zbar_rl", "zbar_rr"] {
        let v = q[coordinate(&model, name)];
        assert!(
            v.abs() < 0.5e-3,
            "{name} = {v} m: more than 0.5 mm from the design height"
        );
    }
    for name in ["alpha", "beta"] {
        let v = q[coordinate(&model, name)];
        assert!(v.abs() < 1e-4, "{name} = {v} rad: not level");
    }
}
