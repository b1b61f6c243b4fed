//! The solver's numbers do not depend on the thread count: every parallel sum (assembly,
//! gradients, residual, Anderson's dot products) runs in a fixed order.

use crate::progress::NoProgress;
use crate::solver::{FlowParams, QuasiSteadySolver, Solution};

/// Three warm-started positions of a power-law Couette flow on `threads` threads.
fn sweep(threads: usize) -> Vec<Solution> {
    let g = super::small_couette();
    let params = FlowParams {
        power_law_index: 0.4,
        tolerance: 1e-9,
        ..Default::default()
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut solver = QuasiSteadySolver::new(g.mesh().unwrap(), params).unwrap();
        [0.0, 0.011, 0.022, 0.033]
            .iter()
            .map(|&a| solver.solve(&[0.0, a], &NoProgress).unwrap())
            .collect()
    })
}

#[test]
fn one_and_two_threads_give_identical_bits() {
    let (one, two) = (sweep(1), sweep(2));
    for (k, (a, b)) in one.iter().zip(&two).enumerate() {
        assert_eq!(a.info.iterations, b.info.iterations, "position {k}");
        let bits = |s: &Solution| -> Vec<u64> {
            s.velocity
                .iter()
                .flat_map(|u| [u[0].to_bits(), u[1].to_bits()])
                .chain(s.pressure.iter().map(|p| p.to_bits()))
                .collect()
        };
        assert!(bits(a) == bits(b), "position {k} differs");
    }
}
