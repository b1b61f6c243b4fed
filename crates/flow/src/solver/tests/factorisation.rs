//! The symmetric `LDL^T` preconditioner, in double and in single precision, and the exact LU
//! reach the same discrete solution, with mass conserved to round-off, down to n = 0.2.

use crate::progress::NoProgress;
use crate::solver::{Factorisation, FlowParams, QuasiSteadySolver, Solution};

fn solve(n: f64, factorisation: Factorisation) -> Solution {
    let g = super::small_couette();
    let params = FlowParams {
        power_law_index: n,
        tolerance: 1e-8,
        factorisation,
        ..Default::default()
    };
    let mut solver = QuasiSteadySolver::new(g.mesh().unwrap(), params).unwrap();
    // Two positions: the second is warm-started with the first one's factors and a new
    // interface pattern.
    solver.solve(&[0.0, 0.0], &NoProgress).unwrap();
    solver.solve(&[0.0, 0.013], &NoProgress).unwrap()
}

#[test]
#[cfg_attr(debug_assertions, ignore = "heavy: run with --release")]
fn ldlt_and_lu_give_the_same_flow_down_to_n_0_2() {
    for n in [1.0, 0.5, 0.2] {
        let lu = solve(n, Factorisation::Lu);
        let umax = lu
            .velocity
            .iter()
            .map(|u| u[0].hypot(u[1]))
            .fold(0.0, f64::max);
        for kind in [
            Factorisation::SymmetricLdlt,
            Factorisation::SymmetricLdltSingle,
        ] {
            let ldlt = solve(n, kind);
            let diff = ldlt
                .velocity
                .iter()
                .zip(&lu.velocity)
                .map(|(a, b)| (a[0] - b[0]).hypot(a[1] - b[1]))
                .fold(0.0, f64::max)
                / umax;
            println!(
                "n = {n}, {kind:?}: iterations {} / LU {}, max velocity difference {diff:.1e}, mass {:.1e} / {:.1e}",
                ldlt.info.iterations, lu.info.iterations, ldlt.info.mass_imbalance, lu.info.mass_imbalance
            );
            // Both stopped within the tolerance (relative change 1e-8) of the same discrete
            // solution.
            assert!(diff < 1e-6, "n = {n}, {kind:?}: {diff:e}");
            for s in [&ldlt, &lu] {
                assert!(s.info.mass_imbalance < 1e-12, "n = {n}: {:?}", s.info);
                assert!(
                    s.info.interface_imbalance[0] < 1e-12,
                    "n = {n}: {:?}",
                    s.info
                );
            }
        }
    }
}
