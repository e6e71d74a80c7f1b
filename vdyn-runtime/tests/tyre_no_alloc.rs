//! The evaluation runs inside the real-time step: it must not allocate. A counting global
//! allocator checks `steady_state`, `slip_tangent` and `vertical_force` in every use mode.

use vdyn_runtime::tyre::{MagicFormula, TyreInput, TyreParams, UseMode};

#[path = "support/counting_allocator.rs"]
mod counting_allocator;
use counting_allocator::allocations;
#[path = "support/data.rs"]
mod data;
use data::data_path;

#[test]
fn evaluation_does_not_allocate() {
    let dir = data_path("tyres");
    let tyres: Vec<MagicFormula> = ["MagicFormula61_Parameters", "MagicFormula52_Parameters"]
        .iter()
        .map(|s| MagicFormula::new(TyreParams::from_file(&dir.join(format!("{s}.tir"))).unwrap()))
        .collect();
    let modes: Vec<UseMode> = [111, 112, 121, 122, 211, 212, 221, 222]
        .iter()
        .map(|&c| UseMode::from_code(c).unwrap())
        .collect();
    let mut sum = 0.0;
    let before = allocations();
    for tyre in &tyres {
        for &mode in &modes {
            for k in 0..20 {
                let kappa = -0.3 + 0.03 * k as f64;
                let input = TyreInput {
                    omega: if k % 2 == 0 { None } else { Some(50.0) },
                    ..TyreInput::new(5000.0, kappa, 0.1 - 0.01 * k as f64, 0.02, 0.01, 15.0)
                };
                let out = tyre.steady_state(&input, mode);
                let tangent = tyre.slip_tangent(&input, mode);
                let vertical =
                    tyre.vertical_force(0.015, 0.1, out.omega, 0.02, out.fx, out.fy, 0.0);
                sum += out.fx + out.mz + tangent.dfy_dalpha + vertical.fz;
            }
        }
    }
    let after = allocations();
    assert!(sum.is_finite());
    assert_eq!(after - before, 0, "the tyre evaluation allocated");
}
