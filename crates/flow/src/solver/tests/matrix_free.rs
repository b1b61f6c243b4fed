//! The matrix-free residual of the Picard iterations without a factorisation is the residual
//! `b - K x` of the assembled matrix, bit for bit: on the mixer (closed, pinned pressure, window
//! pattern with blocks no link writes), a power-law Couette flow with a sliding interface (with
//! and without the transient inertia terms) and an open channel (pressure boundaries).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::geometry::{ChannelGeometry, MixerGeometry};
use crate::mesh::{Mesh, Point};
use crate::progress::NoProgress;
use crate::solver::assemble::{natural_scaling, Assembly, Lagged, State, System};
use crate::solver::linear::{residual, DirectSolver};
use crate::solver::stokes::{solve_pose, PoseOperators};
use crate::solver::window::PatternWindow;
use crate::solver::FlowParams;

/// `state` with every velocity component moved by up to `du` m/s and every pressure by up to
/// `dp` Pa, at random.
fn perturbed(state: &State, du: f64, dp: f64, rng: &mut ChaCha8Rng) -> State {
    State {
        u: state
            .u
            .iter()
            .map(|u| {
                [
                    u[0] + du * rng.random_range(-1.0..1.0),
                    u[1] + du * rng.random_range(-1.0..1.0),
                ]
            })
            .collect(),
        p: state
            .p
            .iter()
            .map(|p| p + dp * rng.random_range(-1.0..1.0))
            .collect(),
    }
}

/// Lags `state`, assembles, and compares the residual of the scaled unknowns of `at` (and the
/// right-hand side and deferred fluxes) with the matrix-free ones; returns the largest
/// difference of a residual over the largest gross row size `|b_i| + sum_j |K_ij x_j|`.
fn compare(
    ops: &PoseOperators,
    params: &FlowParams,
    state: &State,
    at: &State,
    inertia: Option<(f64, &[Point])>,
) -> f64 {
    let links = &ops.links;
    let n = links.n_cells();
    let pin = links.closed.then_some(0);
    let mut lagged = Lagged::default();
    ops.lag(params, state, &mut lagged);
    if let Some((coefficient, _)) = inertia {
        for (a, v) in lagged.a_diag.iter_mut().zip(&links.volume) {
            *a += coefficient * v;
        }
    }
    let scaling = natural_scaling(links, params, &lagged);
    let ps = scaling.mu / scaling.h;
    let x: Vec<f64> = (0..n)
        .flat_map(|c| [at.u[c][0], at.u[c][1], at.p[c] / ps])
        .collect();
    let assembly = Assembly {
        links,
        pattern: &ops.pattern,
        stencil: &ops.stencil,
        params,
        lagged: &lagged,
        force: [3.0e3, -1.0e3],
        inertia,
        pin,
        scaling,
    };
    let mut assembled = System::default();
    assembly.matrix(&mut assembled);
    let mut r_assembled = vec![0.0; 3 * n];
    residual(
        &ops.pattern,
        &assembled.values,
        &x,
        &assembled.rhs,
        &mut r_assembled,
    );
    let mut free = System::default();
    let mut r_free = vec![f64::NAN; 3 * n];
    assembly.residual(&x, &mut free, &mut r_free);
    assert!(free.values.is_empty(), "the matrix-free path wrote values");
    let mut gross: Vec<f64> = assembled.rhs.iter().map(|b| b.abs()).collect();
    for (col, xc) in x.iter().enumerate() {
        let range = ops.pattern.col_ptr[col]..ops.pattern.col_ptr[col + 1];
        for (&row, &v) in ops.pattern.row_idx[range.clone()]
            .iter()
            .zip(&assembled.values[range])
        {
            gross[row] += (v * xc).abs();
        }
    }
    let scale = gross.iter().copied().fold(0.0, f64::max);
    let size = r_assembled.iter().fold(0.0f64, |m, r| m.max(r.abs()));
    let worst = r_assembled
        .iter()
        .zip(&r_free)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    // A residual of round-off size would compare little.
    assert!(
        size > 1e-3 * scale,
        "residual {size:.3e} of gross {scale:.3e}"
    );
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert!(
        bits(&r_free) == bits(&r_assembled),
        "residuals differ by {:.3e} of the gross row size",
        worst / scale
    );
    assert!(
        bits(&free.rhs) == bits(&assembled.rhs),
        "right-hand sides differ"
    );
    assert!(bits(&free.d_alpha) == bits(&assembled.d_alpha));
    assert!(bits(&free.explicit_flux) == bits(&assembled.explicit_flux));
    assert!(bits(&free.d_alpha_boundary) == bits(&assembled.d_alpha_boundary));
    assert!(bits(&free.explicit_boundary_flux) == bits(&assembled.explicit_boundary_flux));
    worst / scale
}

/// The operators of `mesh` at `angles`, through a pattern window as the solvers build them.
fn operators(mesh: &Mesh, angles: &[f64]) -> PoseOperators {
    PatternWindow::default().operators(mesh, &mesh.pose(angles))
}

#[test]
fn matrix_free_residual_is_the_assembled_one_on_the_mixer() {
    let mesh = MixerGeometry {
        resolution: 1.0,
        ..Default::default()
    }
    .mesh()
    .unwrap();
    let ops = operators(&mesh, &[0.0, 0.3, -0.2]);
    assert!(ops.links.closed);
    let params = FlowParams {
        power_law_index: 0.4,
        ..Default::default()
    };
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let rest = State::zeros(mesh.n_cells());
    let state = perturbed(&rest, 1.0, 1e5, &mut rng);
    let at = perturbed(&state, 0.1, 1e4, &mut rng);
    let e = compare(&ops, &params, &state, &at, None);
    println!("mixer, {} cells: {e:.1e}", mesh.n_cells());
}

#[test]
fn matrix_free_residual_is_the_assembled_one_in_couette_flow() {
    // A few Picard iterations into a power-law Couette flow with the rotor turned, then moved
    // off it at random.
    let mesh = super::small_couette().mesh().unwrap();
    let params = FlowParams {
        power_law_index: 0.4,
        tolerance: 1e-2,
        ..Default::default()
    };
    let ops = operators(&mesh, &[0.0, 0.37]);
    assert!(!ops.links.segment_counts.is_empty());
    let mut solver = DirectSolver::default();
    let rest = State::zeros(mesh.n_cells());
    let sol = solve_pose(
        &ops,
        &mut solver,
        &params,
        [0.0, 0.0],
        None,
        rest,
        0,
        &NoProgress,
    )
    .unwrap();
    assert!(sol.info.iterations >= 2);
    let umax = sol
        .state
        .u
        .iter()
        .map(|u| u[0].hypot(u[1]))
        .fold(0.0, f64::max);
    let pmax = sol.state.p.iter().fold(0.0f64, |m, p| m.max(p.abs()));
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let state = perturbed(&sol.state, 0.01 * umax, 0.01 * pmax, &mut rng);
    let at = perturbed(&state, 0.01 * umax, 0.01 * pmax, &mut rng);
    let e = compare(&ops, &params, &state, &at, None);
    println!("Couette, {} cells: {e:.1e}", mesh.n_cells());
    // With the inertia terms of a transient step.
    let source: Vec<Point> = (0..mesh.n_cells())
        .map(|_| [rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)])
        .collect();
    let e = compare(&ops, &params, &state, &at, Some((1.3e6, &source)));
    println!("Couette with inertia: {e:.1e}");
}

#[test]
fn matrix_free_residual_is_the_assembled_one_in_an_open_channel() {
    let geo = ChannelGeometry {
        skew: 0.2,
        ..Default::default()
    };
    let mesh = geo.mesh().unwrap();
    let ops = operators(&mesh, &[0.0]);
    assert!(!ops.links.closed);
    let params = FlowParams {
        power_law_index: 0.6,
        ..Default::default()
    };
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let rest = State::zeros(mesh.n_cells());
    let state = perturbed(&rest, 0.1, 1e4, &mut rng);
    let at = perturbed(&state, 0.01, 1e3, &mut rng);
    let e = compare(&ops, &params, &state, &at, None);
    println!("channel, {} cells: {e:.1e}", mesh.n_cells());
}
