//! What a position costs when it starts from the mirror image of the flow a quarter turn
//! earlier (`QuarterTurnMirror`), against a warm position of the sweep:
//! `cargo run --release -p dispmix-flow --example mirror_timing -- [n] [resolution] [positions]`.
//!
//! Solves `positions` consecutive positions 1 ms apart (the first from rest), then the same
//! number a quarter turn later, each from the mirror image of its counterpart (as the flow
//! stage does: the first factorises afresh, the next keep its factors while they serve), and
//! prints the mean wall seconds, iterations and
//! factorisations per position of each kind (each mirrored one split into assembly, symbolic
//! analysis, factorisation, triangular solves, the rest of the linear algebra, mostly the
//! pressure projection, and the time outside the solve), and the largest velocity difference
//! between a mirrored position and a direct solve of it from rest.

use std::time::Instant;

use flow::geometry::MixerGeometry;
use flow::solver::{FlowParams, QuarterTurnMirror, QuasiSteadySolver};
use flow::NoProgress;

fn main() {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|s| s.parse().expect("a number"))
        .collect();
    let n = args.first().copied().unwrap_or(0.4);
    let resolution = args.get(1).copied().unwrap_or(1.0);
    let positions = args.get(2).map_or(4, |&p| p as usize);
    let mesh = MixerGeometry {
        resolution,
        ..Default::default()
    }
    .mesh()
    .expect("mesh");
    let t0 = Instant::now();
    let mirror = QuarterTurnMirror::new(&mesh).expect("a symmetric mixer");
    println!(
        "{} cells, n = {n}: mirror map in {:.2} s",
        mesh.n_cells(),
        t0.elapsed().as_secs_f64()
    );
    let params = FlowParams {
        power_law_index: n,
        ..Default::default()
    };
    let angles = |t: f64| -> Vec<f64> { mesh.zones.iter().map(|z| z.omega * t).collect() };
    let mut solver = QuasiSteadySolver::new(mesh.clone(), params.clone()).expect("params");
    let mut states = Vec::new();
    let (mut wall, mut its, mut facts) = (0.0, 0, 0);
    for k in 0..=positions {
        let t = Instant::now();
        let sol = solver
            .solve_at_time(k as f64 * 1e-3, &NoProgress)
            .expect("solve");
        if k > 0 {
            wall += t.elapsed().as_secs_f64();
            its += sol.info.iterations;
            facts += sol.info.numeric_factorisations;
        }
        states.push(sol.state());
    }
    let p = positions as f64;
    println!(
        "warm positions:     {:.2} s, {:.1} iterations, {:.1} factorisations each",
        wall / p,
        its as f64 / p,
        facts as f64 / p
    );
    let (mut wall, mut its, mut facts) = (0.0, 0, 0);
    let mut last = None;
    for (k, state) in states.iter().enumerate().skip(1) {
        let time = k as f64 * 1e-3 + mirror.quarter;
        let t = Instant::now();
        let sol = solver
            .solve_from(&angles(time), Some(mirror.state(state)), &NoProgress)
            .expect("mirrored solve");
        wall += t.elapsed().as_secs_f64();
        its += sol.info.iterations;
        facts += sol.info.numeric_factorisations;
        let i = &sol.info;
        println!(
            "  mirrored position {k}: {:.2} s, {} iterations, {} factorisations | {:.2} s \
             assembly, {:.2} symbolic, {:.2} factorisation, {:.2} solves, {:.2} other linear \
             (projection), {:.2} outside these",
            t.elapsed().as_secs_f64(),
            i.iterations,
            i.numeric_factorisations,
            i.assemble_seconds,
            i.symbolic_seconds,
            i.factor_seconds,
            i.solve_seconds,
            i.linear_seconds - i.symbolic_seconds - i.factor_seconds - i.solve_seconds,
            t.elapsed().as_secs_f64() - i.assemble_seconds - i.linear_seconds,
        );
        last = Some((time, sol));
    }
    println!(
        "mirrored positions: {:.2} s, {:.1} iterations, {:.1} factorisations each; last: {:.2} s \
         assembly, {:.2} symbolic, {:.2} factorisation, {:.2} solves",
        wall / p,
        its as f64 / p,
        facts as f64 / p,
        last.as_ref().map_or(0.0, |l| l.1.info.assemble_seconds),
        last.as_ref().map_or(0.0, |l| l.1.info.symbolic_seconds),
        last.as_ref().map_or(0.0, |l| l.1.info.factor_seconds),
        last.as_ref().map_or(0.0, |l| l.1.info.solve_seconds),
    );
    let (time, sol) = last.expect("at least one position");
    let mut direct = QuasiSteadySolver::new(mesh.clone(), params).expect("params");
    let reference = direct
        .solve(&angles(time), &NoProgress)
        .expect("direct solve");
    let umax = reference
        .velocity
        .iter()
        .map(|u| u[0].hypot(u[1]))
        .fold(0.0, f64::max);
    let du = sol
        .velocity
        .iter()
        .zip(&reference.velocity)
        .map(|(a, b)| (a[0] - b[0]).hypot(a[1] - b[1]))
        .fold(0.0, f64::max);
    println!(
        "last mirrored position against a solve from rest: {:.1e} of the largest speed",
        du / umax
    );
}
