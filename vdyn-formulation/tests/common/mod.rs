//! Test-model builder, a seeded RNG and the small models the solver tests share.
#![allow(dead_code)]

pub mod brute_force;

use vdyn_formulation::model::{
    Body, BodyId, BodyPoint, Force, ForceKind, Input, InputId, IntegratorSettings, Joint, JointId,
    JointKind, Law, Model, RoadSpec, Signal, SignalId, SignalMap,
};
use vdyn_formulation::nalgebra::{Matrix3, Vector3};

pub fn v3(x: f64, y: f64, z: f64) -> Vector3<f64> {
    Vector3::new(x, y, z)
}

pub fn unit(x: f64, y: f64, z: f64) -> Vector3<f64> {
    Vector3::new(x, y, z).normalize()
}

/// URDF-style inertia tensor from `Ixx Iyy Izz Ixy Ixz Iyz`.
pub fn inertia(i: [f64; 6]) -> Matrix3<f64> {
    Matrix3::new(i[0], i[3], i[4], i[3], i[1], i[5], i[4], i[5], i[2])
}

pub struct Builder {
    pub gravity: Vector3<f64>,
    pub integrator: IntegratorSettings,
    inputs: Vec<Input>,
    signals: Vec<Signal>,
    bodies: Vec<Body>,
    joints: Vec<Joint>,
    names: Vec<String>,
    forces: Vec<Force>,
}

impl Builder {
    pub fn new() -> Builder {
        Builder {
            gravity: v3(0.0, 0.0, -9.81),
            integrator: IntegratorSettings::default(),
            inputs: Vec::new(),
            signals: Vec::new(),
            bodies: Vec::new(),
            joints: Vec::new(),
            names: Vec::new(),
            forces: Vec::new(),
        }
    }

    pub fn body(&mut self, name: &str, mass: f64, com: [f64; 3], i: [f64; 6]) -> BodyId {
        self.bodies.push(Body {
            name: name.into(),
            mass,
            com: v3(com[0], com[1], com[2]),
            inertia: inertia(i),
        });
        self.bodies.len() - 1
    }

    pub fn joint(
        &mut self,
        name: &str,
        parent: Option<BodyId>,
        child: BodyId,
        kind: JointKind,
    ) -> JointId {
        let first = self.names.len();
        for k in 0..kind.dofs() {
            self.names.push(format!("{name}_{k}"));
        }
        self.joints.push(Joint {
            name: name.into(),
            parent,
            child,
            kind,
            first_coordinate: first,
        });
        self.joints.len() - 1
    }

    pub fn revolute(
        &mut self,
        name: &str,
        parent: Option<BodyId>,
        child: BodyId,
        origin: Vector3<f64>,
        axis: Vector3<f64>,
    ) -> JointId {
        self.joint(name, parent, child, JointKind::Revolute { origin, axis })
    }

    pub fn prismatic(
        &mut self,
        name: &str,
        parent: Option<BodyId>,
        child: BodyId,
        origin: Vector3<f64>,
        axis: Vector3<f64>,
    ) -> JointId {
        self.joint(name, parent, child, JointKind::Prismatic { origin, axis })
    }

    pub fn input(&mut self, name: &str) -> InputId {
        self.inputs.push(Input {
            name: name.into(),
            unit: "1".into(),
        });
        self.inputs.len() - 1
    }

    pub fn signal(&mut self, name: &str, input: InputId, map: SignalMap) -> SignalId {
        self.signals.push(Signal {
            name: name.into(),
            input,
            map,
        });
        self.signals.len() - 1
    }

    pub fn force(&mut self, name: &str, kind: ForceKind) -> usize {
        self.forces.push(Force {
            name: name.into(),
            kind,
        });
        self.forces.len() - 1
    }

    pub fn coordinate_spring(
        &mut self,
        name: &str,
        coordinate: usize,
        mr: f64,
        k: f64,
        offset: f64,
    ) -> usize {
        self.force(
            name,
            ForceKind::CoordinateSpring {
                coordinate,
                motion_ratio: mr,
                law: Law::Linear { slope: k, offset },
            },
        )
    }

    pub fn coordinate_damper(&mut self, name: &str, coordinate: usize, mr: f64, c: f64) -> usize {
        self.force(
            name,
            ForceKind::CoordinateDamper {
                coordinate,
                motion_ratio: mr,
                law: Law::Linear {
                    slope: c,
                    offset: 0.0,
                },
            },
        )
    }

    #[allow(clippy::too_many_arguments)]
    pub fn point_spring(
        &mut self,
        name: &str,
        a: Option<BodyId>,
        pa: Vector3<f64>,
        b: Option<BodyId>,
        pb: Vector3<f64>,
        k: f64,
        c: f64,
        s0: f64,
    ) -> usize {
        self.force(
            name,
            ForceKind::PointSpringDamper {
                a: BodyPoint { body: a, point: pa },
                b: BodyPoint { body: b, point: pb },
                stiffness: k,
                damping: c,
                free_length: s0,
            },
        )
    }

    pub fn build(self) -> Model {
        Model::new(
            "test",
            self.gravity,
            self.integrator,
            self.inputs,
            self.signals,
            self.bodies,
            self.joints,
            self.names,
            self.forces,
            RoadSpec::default(),
        )
        .expect("a valid test model")
    }
}

/// xorshift64* — a tiny seeded generator so the random states are reproducible.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed.max(1))
    }
    pub fn next_f64(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        (x >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }
    pub fn vector(&mut self, n: usize, amplitude: f64) -> Vec<f64> {
        (0..n)
            .map(|_| self.uniform(-amplitude, amplitude))
            .collect()
    }
}

/// Two links on revolute joints, the second axis skewed, off-diagonal inertias.
pub fn double_pendulum() -> Builder {
    let mut b = Builder::new();
    let l1 = b.body(
        "link1",
        2.0,
        [0.05, 0.0, -0.5],
        [0.2, 0.25, 0.05, 0.01, -0.02, 0.015],
    );
    let l2 = b.body(
        "link2",
        1.3,
        [0.0, 0.1, -0.4],
        [0.1, 0.12, 0.03, -0.01, 0.005, 0.02],
    );
    b.revolute("j1", None, l1, v3(0.0, 0.0, 0.0), v3(0.0, 1.0, 0.0));
    b.revolute("j2", Some(l1), l2, v3(0.1, 0.0, -1.0), unit(0.2, 1.0, 0.1));
    b
}

/// A free root with prismatic and revolute children (one grandchild), offsets everywhere.
pub fn floating_tree() -> Builder {
    let mut b = Builder::new();
    let chassis = b.body(
        "chassis",
        1500.0,
        [-1.1, 0.05, 0.4],
        [500.0, 2100.0, 2300.0, 12.0, -40.0, 7.0],
    );
    let slider = b.body(
        "slider",
        40.0,
        [0.1, -0.05, 0.2],
        [1.2, 1.5, 0.8, 0.1, -0.05, 0.07],
    );
    let arm = b.body(
        "arm",
        12.0,
        [0.3, 0.2, -0.1],
        [0.5, 0.3, 0.6, 0.04, 0.02, -0.03],
    );
    let wheel = b.body(
        "wheel",
        25.0,
        [0.0, 0.02, 0.0],
        [0.9, 1.6, 0.9, 0.0, 0.01, 0.0],
    );
    b.joint(
        "root",
        None,
        chassis,
        vdyn_formulation::model::JointKind::Free,
    );
    b.prismatic(
        "slide",
        Some(chassis),
        slider,
        v3(0.5, -0.2, 0.1),
        unit(0.3, 0.4, 0.866),
    );
    b.revolute(
        "hinge",
        Some(slider),
        arm,
        v3(0.1, 0.3, -0.2),
        unit(1.0, 1.0, 0.0),
    );
    b.revolute(
        "spin",
        Some(chassis),
        wheel,
        v3(-1.0, 0.5, 0.0),
        unit(0.0, 1.0, 0.05),
    );
    b
}

pub const QC_SPRUNG: f64 = 400.0;
pub const QC_UNSPRUNG: f64 = 45.0;
pub const QC_K_SUSPENSION: f64 = 2.2e4;
pub const QC_C_SUSPENSION: f64 = 1.5e3;
pub const QC_K_TYRE: f64 = 2.5e5;

/// Quarter car: ground → wheel (vertical, tyre as a coordinate spring), wheel → body (vertical,
/// suspension spring and damper on the relative coordinate).
pub fn quarter_car() -> Builder {
    let mut b = quarter_car_bodies();
    b.coordinate_spring("tyre_spring", 0, 1.0, QC_K_TYRE, 0.0);
    b.coordinate_spring("spring", 1, 1.0, QC_K_SUSPENSION, 0.0);
    b.coordinate_damper("damper", 1, 1.0, QC_C_SUSPENSION);
    b
}

/// The quarter car's bodies and joints without force elements.
pub fn quarter_car_bodies() -> Builder {
    let mut b = Builder::new();
    let wheel = b.body(
        "wheel",
        QC_UNSPRUNG,
        [0.0, 0.0, 0.0],
        [1.0, 1.5, 1.0, 0.0, 0.0, 0.0],
    );
    let body = b.body(
        "body",
        QC_SPRUNG,
        [0.1, 0.0, 0.3],
        [80.0, 120.0, 90.0, 1.0, 2.0, -0.5],
    );
    b.prismatic("tyre", None, wheel, v3(0.0, 0.0, 0.3), v3(0.0, 0.0, 1.0));
    b.prismatic(
        "suspension",
        Some(wheel),
        body,
        v3(0.0, 0.0, 0.4),
        v3(0.0, 0.0, 1.0),
    );
    b
}

/// Largest entry of `a − b` over the largest entry of `b`.
pub fn relative_error(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let diff = a
        .iter()
        .zip(b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
    diff / scale.max(1e-300)
}

use vdyn_formulation::table::{Axis, Table};

/// A 1-D table sampled from `f` on `start + k step`, `k < len`.
pub fn table_1d(
    var: &str,
    start: f64,
    step: f64,
    len: usize,
    outputs: &[&str],
    f: impl Fn(f64) -> Vec<f64>,
) -> Table {
    let mut values = vec![Vec::with_capacity(len); outputs.len()];
    for k in 0..len {
        let row = f(start + step * k as f64);
        for (o, v) in values.iter_mut().zip(row) {
            o.push(v);
        }
    }
    Table::from_grid(
        vec![Axis {
            name: var.into(),
            start,
            step,
            len,
        }],
        outputs.iter().map(|s| s.to_string()).collect(),
        values,
    )
    .expect("table")
}

/// A 2-D table sampled from `f(x1, x2)` (row-major, second variable fastest).
pub fn table_2d(
    axes: [(&str, f64, f64, usize); 2],
    outputs: &[&str],
    f: impl Fn(f64, f64) -> Vec<f64>,
) -> Table {
    let mut values = vec![Vec::new(); outputs.len()];
    for i in 0..axes[0].3 {
        for j in 0..axes[1].3 {
            let row = f(
                axes[0].1 + axes[0].2 * i as f64,
                axes[1].1 + axes[1].2 * j as f64,
            );
            for (o, v) in values.iter_mut().zip(row) {
                o.push(v);
            }
        }
    }
    Table::from_grid(
        axes.iter()
            .map(|a| Axis {
                name: a.0.into(),
                start: a.1,
                step: a.2,
                len: a.3,
            })
            .collect(),
        outputs.iter().map(|s| s.to_string()).collect(),
        values,
    )
    .expect("table")
}

/// `−∂Q/∂x` by central differences of `q_of(x)`, column by column.
pub fn central_jacobian(
    x: &[f64],
    h: f64,
    mut q_of: impl FnMut(&[f64]) -> Vec<f64>,
) -> DMatrix<f64> {
    let n = x.len();
    let m = q_of(x).len();
    let mut jac = DMatrix::zeros(m, n);
    let mut xs = x.to_vec();
    for k in 0..n {
        xs[k] = x[k] + h;
        let plus = q_of(&xs);
        xs[k] = x[k] - h;
        let minus = q_of(&xs);
        xs[k] = x[k];
        for r in 0..m {
            jac[(r, k)] = -(plus[r] - minus[r]) / (2.0 * h);
        }
    }
    jac
}

use vdyn_formulation::nalgebra::DMatrix;
