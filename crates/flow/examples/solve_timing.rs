//! Time of one application of the preconditioner's factors (the triangular solves of a Picard
//! iteration) on the mixer meshes, ours beside faer's in one run:
//! `cargo run --release -p dispmix-flow --example solve_timing -- [resolutions...]`.
//!
//! For each mesh the coupled system of the reference pose is assembled at a uniform viscosity
//! and factorised as `SymmetricLdltSingle` (our `f32` factorisation and two-thread solve) and as
//! `SymmetricLdlt` (faer's `f64` factorisation and solve, the reference). The applications
//! alternate between the two (`REPEATS` of each, default 20), so both see the same machine
//! load. Prints the median wall-clock milliseconds per application, the time of one numeric
//! factorisation (the second, after the symbolic analysis), and the largest difference of the
//! two solutions relative to the largest entry (the `f32` rounding of the preconditioner).

use std::time::Instant;

use flow::geometry::MixerGeometry;
use flow::solver::assemble::{assemble, natural_scaling, Lagged, State, System};
use flow::solver::linear::DirectSolver;
use flow::solver::links::Links;
use flow::solver::stokes::PoseOperators;
use flow::solver::{Factorisation, FlowParams};

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|s| s.parse().expect("resolution"))
        .collect();
    let resolutions = if args.is_empty() {
        vec![1.0, 1.5, 2.12, 3.0]
    } else {
        args
    };
    let repeats: usize = std::env::var("REPEATS")
        .ok()
        .map(|v| v.parse().expect("a count"))
        .unwrap_or(20);
    let kinds = [
        Factorisation::SymmetricLdltSingle,
        Factorisation::SymmetricLdlt,
    ];
    println!("threads {}", rayon::current_num_threads());
    println!("  cells | ms per application: ours (f32), faer (f64) | factorisation s: ours, faer | largest difference");
    for res in resolutions {
        let mesh = MixerGeometry {
            resolution: res,
            ..Default::default()
        }
        .mesh()
        .expect("mesh");
        let n = mesh.n_cells();
        let params = FlowParams::default();
        let pose = mesh.pose(&vec![0.0; mesh.zones.len()]);
        let ops = PoseOperators::new(Links::new(&mesh, &pose));
        let mut lagged = Lagged::default();
        ops.lag(&params, &State::zeros(n), &mut lagged);
        let scaling = natural_scaling(&ops.links, &params, &lagged);
        let mut sys = System::default();
        assemble(
            &ops.links,
            &ops.pattern,
            &ops.stencil,
            &params,
            &lagged,
            [0.0, 0.0],
            None,
            Some(0),
            scaling,
            &mut sys,
        );
        let mut solvers: Vec<(DirectSolver, f64)> = kinds
            .iter()
            .map(|&kind| {
                let mut s = DirectSolver::new(kind);
                // The first factorisation includes the symbolic analysis: time the second.
                s.factorize(&ops.pattern, &sys.values, scaling, 1)
                    .expect("factorise");
                let t = Instant::now();
                s.factorize(&ops.pattern, &sys.values, scaling, 2)
                    .expect("factorise");
                (s, t.elapsed().as_secs_f64())
            })
            .collect();
        let rhs: Vec<f64> = (0..3 * n)
            .map(|i| ((i * 7919) % 1013) as f64 / 506.5 - 1.0)
            .collect();
        let mut times = vec![Vec::new(); kinds.len()];
        let mut out = vec![Vec::new(); kinds.len()];
        for _ in 0..repeats {
            for (k, (s, _)) in solvers.iter_mut().enumerate() {
                let mut x = rhs.clone();
                let t = Instant::now();
                s.solve_in_place(&mut x);
                times[k].push(t.elapsed().as_secs_f64() * 1e3);
                out[k] = x;
            }
        }
        let scale = out[1].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let diff = out[0]
            .iter()
            .zip(&out[1])
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        println!(
            "{n:7} | {:8.1} {:8.1} | {:6.3} {:6.3} | {:.1e}",
            median(&mut times[0]),
            median(&mut times[1]),
            solvers[0].1,
            solvers[1].1,
            diff / scale
        );
    }
}
