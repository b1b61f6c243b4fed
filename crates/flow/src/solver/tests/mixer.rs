//! The quasi-steady mixer: convergence for the paper's indices, conservation, the tracking
//! nodes, and the half-turn symmetry of two-wing rotors.

use std::f64::consts::PI;

use crate::geometry::MixerGeometry;
use crate::mesh::Mesh;
use crate::progress::NoProgress;
use crate::solver::{FlowParams, NodeLocation, QuasiSteadySolver, Solution};

fn coarse() -> Mesh {
    MixerGeometry {
        resolution: 0.5,
        ..Default::default()
    }
    .mesh()
    .unwrap()
}

fn solve(mesh: &Mesh, n: f64, angles: &[f64]) -> Solution {
    let params = FlowParams {
        power_law_index: n,
        ..Default::default()
    };
    let mut solver = QuasiSteadySolver::new(mesh.clone(), params).unwrap();
    solver.solve(angles, &NoProgress).unwrap()
}

#[test]
#[cfg_attr(debug_assertions, ignore = "heavy: run with --release")]
fn mixer_converges_and_conserves_mass_for_the_paper_indices() {
    let mesh = coarse();
    let n_boundary = mesh
        .faces
        .iter()
        .filter(|f| matches!(f.kind, crate::mesh::FaceKind::Boundary { .. }))
        .count();
    for n in [0.8, 0.4, 0.2] {
        let sol = solve(&mesh, n, &[0.0; 3]);
        let (smax, _) = sol.max_stress();
        println!(
            "n = {n}: {} iterations, {} factorisations, mean lambda {:.3}, max stress {smax:.3e} Pa, mass {:.1e}, interfaces {:.1e} {:.1e}",
            sol.info.iterations,
            sol.info.numeric_factorisations,
            sol.mean_mixing_index(),
            sol.info.mass_imbalance,
            sol.info.interface_imbalance[0],
            sol.info.interface_imbalance[1]
        );
        assert!(sol.info.mass_imbalance < 1e-12);
        assert!(sol.info.interface_imbalance.iter().all(|&e| e < 1e-12));
        // Walls are closed: no net flux through any patch beyond round-off of the wall fluxes.
        let gross: f64 = sol.info.patch_flux.iter().map(|f| f.abs()).sum();
        let scale = 1.2 * 0.38;
        assert!(
            gross < 1e-12 * scale,
            "patch fluxes {:?}",
            sol.info.patch_flux
        );
        assert!(sol.mixing_index.iter().all(|&l| (0.0..=1.0).contains(&l)));
        let lambda = sol.mean_mixing_index();
        assert!(lambda > 0.3 && lambda < 0.7, "mean lambda {lambda}");
        // The largest stress sits in a tip gap: within the clearance of the chamber wall.
        let (_, c) = sol.max_stress();
        let x = sol.cell_centre[c];
        let r = x[0].abs().max(1e-9);
        let from_centre = ((r - 0.43).powi(2) + x[1] * x[1]).sqrt();
        assert!(from_centre > 0.3715 - 0.005, "max stress at {x:?}");
        // One tracking node per interior face or interface segment and per boundary edge.
        let interior = sol
            .nodes
            .location
            .iter()
            .filter(|l| !matches!(l, NodeLocation::Boundary(_)))
            .count();
        assert_eq!(sol.nodes.values.len(), interior + n_boundary);
        assert!(sol
            .nodes
            .values
            .iter()
            .all(|v| v.iter().all(|x| x.is_finite())));
    }
}

#[test]
#[cfg_attr(debug_assertions, ignore = "heavy: run with --release")]
fn half_a_turn_gives_the_same_flow() {
    // Two-wing rotors look the same after half a turn, and the O-grids (even cell counts
    // around) map onto themselves: the stator's cells must see the same flow.
    let mesh = coarse();
    let a = solve(&mesh, 0.4, &[0.0, 0.3, -0.2]);
    let b = solve(&mesh, 0.4, &[0.0, 0.3 + PI, -0.2 - PI]);
    let umax = a
        .velocity
        .iter()
        .map(|u| u[0].hypot(u[1]))
        .fold(0.0, f64::max);
    let mut worst: f64 = 0.0;
    for c in 0..a.cell_zone.len() {
        if a.cell_zone[c] == 0 {
            let d = [
                a.velocity[c][0] - b.velocity[c][0],
                a.velocity[c][1] - b.velocity[c][1],
            ];
            worst = worst.max(d[0].hypot(d[1]) / umax);
        }
    }
    println!("half turn: largest stator velocity difference {worst:.2e} of the top speed");
    assert!(worst < 1e-4);
    let t = |s: &Solution| s.patch_torque[0];
    assert!((t(&a) - t(&b)).abs() < 1e-4 * t(&a).abs());
}

/// The built-in quick preset's sweep: the ~20k-cell mesh, positions 3.6 degrees apart (50 per
/// half-turn, each warm-started from the ones before, with the factors they left). Every
/// position converges within the default 200 iterations with mass at round-off, for each of
/// the paper's indices. In session 5 a refactorisation rule that judged factors after four
/// contraction rates instead of two made this sweep stall at its 39th position in the main job
/// (not reproduced with the solver of session 6, which converges with either rule): a change
/// to the refactorisation rule or the warm start must pass this sweep, not only the fine ones.
#[test]
#[cfg_attr(debug_assertions, ignore = "heavy: run with --release")]
fn the_quick_presets_coarse_sweep_converges_at_every_position() {
    let mesh = MixerGeometry::default().mesh().unwrap();
    for n in [0.2, 0.4, 0.8] {
        let params = FlowParams {
            power_law_index: n,
            ..Default::default()
        };
        let mut solver = QuasiSteadySolver::new(mesh.clone(), params).unwrap();
        let (mut iterations, mut factorisations, mut most) = (0, 0, 0);
        for k in 0..50 {
            let sol = solver
                .solve_at_time(0.02 * k as f64, &NoProgress)
                .unwrap_or_else(|e| panic!("n = {n}, position {k}: {e}"));
            assert!(
                sol.info.mass_imbalance < 1e-12,
                "n = {n}, position {k}: mass imbalance {:e}",
                sol.info.mass_imbalance
            );
            iterations += sol.info.iterations;
            factorisations += sol.info.numeric_factorisations;
            most = most.max(sol.info.iterations);
        }
        println!(
            "n = {n}: {:.1} iterations and {:.1} factorisations per position, at most {most}",
            iterations as f64 / 50.0,
            factorisations as f64 / 50.0
        );
    }
}

/// A closed mixer's pressure is fixed up to a constant: a guess is as good at any pressure
/// level. Started from its own converged solution (whose pressure has zero mean, not the
/// solver's pinned level), with or without a constant added, a position converges at once to
/// the same bits; before the guess was shifted whole, its pinned cell kept a spike that cost
/// every solve from an image 3-30 extra iterations.
#[test]
#[cfg_attr(debug_assertions, ignore = "heavy: run with --release")]
fn a_guess_is_as_good_at_any_pressure_level() {
    let mesh = coarse();
    let params = FlowParams {
        power_law_index: 0.4,
        tolerance: 1e-10,
        ..Default::default()
    };
    let angles = [0.0, 0.1, -0.1];
    let mut solver = QuasiSteadySolver::new(mesh.clone(), params).unwrap();
    let first = solver.solve(&angles, &NoProgress).unwrap();
    let mut again = Vec::new();
    for shift in [0.0, 1234.5] {
        let mut guess = first.state();
        guess.p.iter_mut().for_each(|p| *p += shift);
        solver.reset();
        let sol = solver
            .solve_from(&angles, Some(guess), &NoProgress)
            .unwrap();
        println!(
            "from the solution + {shift} Pa: {} iterations (change {:.1e}); from rest {}",
            sol.info.iterations, sol.info.change, first.info.iterations
        );
        again.push(sol);
    }
    assert!(
        again[0].info.iterations <= 4,
        "{} iterations from the converged flow",
        again[0].info.iterations
    );
    assert_eq!(again[0].info.iterations, again[1].info.iterations);
    let du = again[0]
        .velocity
        .iter()
        .zip(&again[1].velocity)
        .map(|(a, b)| (a[0] - b[0]).hypot(a[1] - b[1]))
        .fold(0.0, f64::max);
    let umax = first
        .velocity
        .iter()
        .map(|u| u[0].hypot(u[1]))
        .fold(0.0, f64::max);
    assert!(
        du <= 1e-12 * umax,
        "velocities differ by {du:e} of {umax:e}"
    );
}

/// The quarter-turn mirror and the reversed point reflection as warm starts: the image of the
/// converged flow at t is a guess for t + a quarter turn (mirror) and for a quarter turn - t
/// (reflection) from which the solver converges in a few iterations, to the flow a solve from
/// rest finds there. Meshes without the symmetry get no map.
#[test]
#[cfg_attr(debug_assertions, ignore = "heavy: run with --release")]
fn the_mirrored_flow_a_quarter_turn_later_is_the_flow_there() {
    use crate::solver::{QuarterTurnMirror, ReversedReflection};
    let mesh = coarse();
    let mirror = QuarterTurnMirror::new(&mesh).expect("the default mixer is symmetric");
    let reflection = ReversedReflection::new(&mesh).expect("the default mixer is symmetric");
    let params = FlowParams {
        power_law_index: 0.4,
        tolerance: 1e-10,
        ..Default::default()
    };
    let t = 0.0123;
    let mut solver = QuasiSteadySolver::new(mesh.clone(), params.clone()).unwrap();
    let now = solver.solve_at_time(t, &NoProgress).unwrap();
    // (At this tolerance a solve from the exact image takes 4 iterations with fresh factors;
    // 11 and 14 while the image's pinned pressure was not shifted to the solver's level.)
    for (what, time, guess, fewer) in [
        ("mirror", t + mirror.quarter, mirror.state(&now.state()), 8),
        (
            "reflection",
            reflection.quarter - t,
            reflection.state(&now.state()),
            8,
        ),
    ] {
        let angles: Vec<f64> = mesh.zones.iter().map(|z| z.omega * time).collect();
        // The factors of t approximate the matrix of t, not its image: the guessed solve
        // factorises afresh.
        solver.reset();
        let image = solver
            .solve_from(&angles, Some(guess), &NoProgress)
            .unwrap();
        let mut cold = QuasiSteadySolver::new(mesh.clone(), params.clone()).unwrap();
        let direct = cold.solve(&angles, &NoProgress).unwrap();
        println!(
            "from the {what} image: {} iterations; from rest: {}",
            image.info.iterations, direct.info.iterations
        );
        assert!(
            fewer * image.info.iterations <= direct.info.iterations,
            "{} iterations from the {what} image, {} from rest",
            image.info.iterations,
            direct.info.iterations
        );
        let umax = direct
            .velocity
            .iter()
            .map(|u| u[0].hypot(u[1]))
            .fold(0.0, f64::max);
        let du = image
            .velocity
            .iter()
            .zip(&direct.velocity)
            .map(|(a, b)| (a[0] - b[0]).hypot(a[1] - b[1]))
            .fold(0.0, f64::max);
        assert!(
            du < 1e-7 * umax,
            "{what}: velocities differ by {du:e} of {umax:e}"
        );
        assert!(image.info.mass_imbalance < 1e-12);
    }
    // No map without the symmetry: tip angles summing to 80 degrees, unequal speeds.
    for g in [
        MixerGeometry {
            resolution: 0.5,
            right_tip_angle: 80f64.to_radians(),
            ..Default::default()
        },
        MixerGeometry {
            resolution: 0.5,
            speed_ratio: 1.1,
            ..Default::default()
        },
    ] {
        let m = g.mesh().unwrap();
        assert!(QuarterTurnMirror::new(&m).is_none());
        assert!(ReversedReflection::new(&m).is_none());
    }
    // Tips at 10 and 80 degrees: mirror images of each other (x -> -x), but not each other's
    // point reflection a quarter turn apart.
    let m = MixerGeometry {
        resolution: 0.5,
        left_tip_angle: 10f64.to_radians(),
        right_tip_angle: 80f64.to_radians(),
        ..Default::default()
    }
    .mesh()
    .unwrap();
    assert!(ReversedReflection::new(&m).is_none());
}
