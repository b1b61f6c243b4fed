//! How good is the warm start of a quasi-steady sweep? Solves the mixer at six positions 1 ms
//! apart (tolerance 1e-8) and compares each converged velocity with the guesses a sweep could
//! start from: the previous position's solution, and its linear and quadratic extrapolations
//! from the positions before (per cell index; rotor cells move with their rotor).
//! `cargo run --release -p dispmix-flow --example warm_start_error -- [resolution]`.
//!
//! For each guess it prints how many cells are off by more than 1e-3 ... 1e-6 of the largest
//! speed, the largest error per zone, and where the worst cell is (its distance from the nearer
//! rotor centre).

use flow::geometry::MixerGeometry;
use flow::mesh::Point;
use flow::solver::{FlowParams, QuasiSteadySolver, Solution};
use flow::NoProgress;

/// Error summary of the guess `guess` for the converged `sol`.
fn summary(sol: &Solution, guess: &[Point], umax: f64, centres: &[Point]) -> String {
    let error: Vec<f64> = guess
        .iter()
        .zip(&sol.velocity)
        .map(|(g, u)| (g[0] - u[0]).hypot(g[1] - u[1]) / umax)
        .collect();
    let mut counts = [0usize; 4];
    for e in &error {
        for (q, t) in [1e-3, 1e-4, 1e-5, 1e-6].iter().enumerate() {
            if e > t {
                counts[q] += 1;
            }
        }
    }
    let n_zones = sol.cell_zone.iter().max().map_or(0, |z| z + 1);
    let mut per_zone = vec![0.0f64; n_zones];
    for (e, &z) in error.iter().zip(&sol.cell_zone) {
        per_zone[z] = per_zone[z].max(*e);
    }
    let worst = (0..error.len())
        .max_by(|&a, &b| error[a].total_cmp(&error[b]))
        .unwrap_or(0);
    let x = sol.cell_centre[worst];
    let r = centres
        .iter()
        .map(|c| (x[0] - c[0]).hypot(x[1] - c[1]))
        .fold(f64::INFINITY, f64::min);
    let zones: Vec<String> = per_zone.iter().map(|v| format!("{v:.1e}")).collect();
    format!(
        "cells above 1e-3, 1e-4, 1e-5, 1e-6: {counts:?}; max per zone {zones:?}; worst cell {worst} \
         (zone {}) at ({:.3}, {:.3}), {r:.4} m from a rotor centre",
        sol.cell_zone[worst], x[0], x[1]
    )
}

fn main() {
    let resolution: f64 = std::env::args()
        .nth(1)
        .map(|s| s.parse().expect("resolution"))
        .unwrap_or(1.0);
    let mesh = MixerGeometry {
        resolution,
        ..Default::default()
    }
    .mesh()
    .expect("mesh");
    let centres: Vec<Point> = mesh.zones.iter().skip(1).map(|z| z.centre).collect();
    let params = FlowParams {
        tolerance: 1e-8,
        ..Default::default()
    };
    let mut qs = QuasiSteadySolver::new(mesh, params).expect("params");
    let sols: Vec<Solution> = (0..6)
        .map(|k| {
            qs.solve_at_time(k as f64 * 1e-3, &NoProgress)
                .expect("solve")
        })
        .collect();
    let umax = sols[0]
        .velocity
        .iter()
        .map(|u| u[0].hypot(u[1]))
        .fold(0.0, f64::max);
    let combine = |k: usize, weights: &[f64]| -> Vec<Point> {
        (0..sols[k].velocity.len())
            .map(|c| {
                let mut g = [0.0; 2];
                for (back, w) in weights.iter().enumerate() {
                    let u = sols[k - 1 - back].velocity[c];
                    g = [g[0] + w * u[0], g[1] + w * u[1]];
                }
                g
            })
            .collect()
    };
    for (k, sol) in sols.iter().enumerate().skip(3) {
        println!("position {k}");
        for (name, weights) in [
            ("previous ", &[1.0][..]),
            ("linear   ", &[2.0, -1.0][..]),
            ("quadratic", &[3.0, -3.0, 1.0][..]),
        ] {
            println!(
                "  {name} {}",
                summary(sol, &combine(k, weights), umax, &centres)
            );
        }
    }
}
