//! Tests of the DEM time loop and the shear-ramp protocol.

use super::state::DemState;
use super::*;
use crate::aggregate::{generate, AggregateParams};
use crate::hydro::mobility_problem::tests::rigid_body_motion;
use crate::hydro::GrandResistance;

fn never(_: &DemProgress) -> ControlFlow<()> {
    ControlFlow::Continue(())
}

/// Angle of the line of centres of spheres 0 and 1 in the x-y plane, and its length.
fn line(x: &[[f64; 3]]) -> (f64, f64) {
    let r = [x[1][0] - x[0][0], x[1][1] - x[0][1], x[1][2] - x[0][2]];
    (
        r[1].atan2(r[0]),
        (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt(),
    )
}

/// The JKR equilibrium overlap of the contact model, over the radius.
fn equilibrium_overlap_in_a(params: &DemParams) -> f64 {
    let m = params.contact.resolve().unwrap();
    m.jkr().equilibrium_overlap() / m.radius()
}

#[test]
fn bonded_doublet_in_shear_turns_as_a_rigid_body() {
    // Low stress (100 Pa), so that no spring reaches its limit; mu = 10 Pa s keeps the steps
    // few (strain 1e-4 per step) and explicit Euler stable (k_n dt / zeta = 0.7).
    let params = DemParams {
        viscosity: 10.0,
        far_field_refresh: 1,
        ..DemParams::default()
    };
    let gdot = 100.0 / params.viscosity;
    let g = [[0.0, gdot, 0.0], [0.0; 3], [0.0; 3]];
    let hydro = params.hydro();
    let delta0 = equilibrium_overlap_in_a(&params);
    for phi0 in [0.0f64, 0.7] {
        let (c, s) = (phi0.cos(), phi0.sin());
        let x0 = [[-c, -s, 0.0], [c, s, 0.0]];
        let mut state = DemState::new(&x0, &params).unwrap();
        let mut worst = 0.0f64;
        let mut worst_spin = 0.0f64;
        let mut worst_length = 0.0f64;
        for step in 1..=600 {
            let counts = state.step(&g).unwrap();
            assert_eq!((counts.broken, counts.formed, counts.slips), (0, 0, 0));
            if step < 300 || step % 100 != 0 {
                continue;
            }
            // The rigid-body motion of this doublet, force- and torque-free, from the grand
            // resistance matrix at the same positions (units of a, mu = 1).
            let mut gr = GrandResistance::new(2, hydro).unwrap();
            gr.update(&state.x, true).unwrap();
            let rigid = rigid_body_motion(&gr.dense_matrix(), &state.x, &g);
            let (u, w) = state.velocities();
            let (_, len) = line(&state.x);
            let r = [state.x[1][0] - state.x[0][0], state.x[1][1] - state.x[0][1]];
            let dr = [u[1][0] - u[0][0], u[1][1] - u[0][1]];
            let w_line = (r[0] * dr[1] - r[1] * dr[0]) / (len * len);
            worst = worst.max((w_line - rigid[5]).abs() / rigid[5].abs());
            for wk in w {
                worst_spin = worst_spin.max((wk[2] - rigid[5]).abs() / rigid[5].abs());
            }
            worst_length = worst_length.max((len - (2.0 - delta0)).abs());
        }
        println!(
            "doublet from phi = {phi0}: rotation rate of the line {worst:.2e}, spins {worst_spin:.2e} \
             (relative to the rigid body), bond length off by {worst_length:.2e} a"
        );
        // A free pair would spin each sphere at about -gdot/2 against the rigid -gdot/(1 + re^2)
        // at phi = 0: a 100 % difference. The springs hold it rigid to their compliance.
        assert!(worst < 3e-3, "line rate off by {worst}");
        assert!(worst_spin < 3e-3, "spin off by {worst_spin}");
        assert!(worst_length < 1e-5, "bond length off by {worst_length}");
    }
}

fn small_agglomerate(n: usize, seed: u64) -> Vec<[f64; 3]> {
    generate(
        n,
        AggregateParams {
            seed,
            ..AggregateParams::default()
        },
    )
    .unwrap()
    .positions
}

#[test]
fn bad_input_gives_clear_errors() {
    let p = DemParams::default();
    let ramp = ShearRamp::default();
    let run = |x: &[[f64; 3]], p: &DemParams, r: &ShearRamp| {
        simulate_breakup(x, p, r, &mut never).unwrap_err()
    };
    let pair = [[0.0, 0.0, 0.0], [2.0, 0.0, 0.0]];
    // Overlapping spheres: named, with the gap in radii and metres.
    let e = run(&[[0.0; 3], [1.9, 0.0, 0.0]], &p, &ramp);
    assert!(matches!(e, SdError::Overlap { i: 0, j: 1, .. }), "{e}");
    assert!(e.to_string().contains("overlap"), "{e}");
    // NaN position.
    let e = run(&[[0.0; 3], [f64::NAN, 0.0, 0.0]], &p, &ramp);
    assert!(e.to_string().contains("positions[1][0]"), "{e}");
    // Radius <= 0.
    let mut bad = p;
    bad.contact.radius = 0.0;
    let e = run(&pair, &bad, &ramp);
    assert!(e.to_string().starts_with("contact.radius"), "{e}");
    // Non-traceless gradient.
    let r = ShearRamp {
        gradient: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 0.0]],
        ..ramp
    };
    assert!(matches!(run(&pair, &p, &r), SdError::NotTraceless { .. }));
    // A pure rotation has no strain.
    let r = ShearRamp {
        gradient: [[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 0.0]],
        ..ramp
    };
    assert!(run(&pair, &p, &r).to_string().starts_with("gradient"));
    // One sphere.
    assert!(run(&pair[..1], &p, &ramp)
        .to_string()
        .starts_with("positions"));
    // Every bad field of the settings is named.
    let name = |e: SdError| match e {
        SdError::InvalidArgument { name, .. } => name,
        e => panic!("{e:?}"),
    };
    for (bad, field) in [
        (
            DemParams {
                viscosity: 0.0,
                ..p
            },
            "viscosity",
        ),
        (DemParams { dt: f64::NAN, ..p }, "dt"),
        (
            DemParams {
                far_field_refresh: 0,
                ..p
            },
            "far_field_refresh",
        ),
        (
            DemParams {
                lubrication_cutoff: 2.0,
                ..p
            },
            "lubrication_cutoff",
        ),
        (
            DemParams {
                max_overlap: 0.5,
                ..p
            },
            "max_overlap",
        ),
        (
            DemParams {
                initial_contact_gap: -1.0,
                ..p
            },
            "initial_contact_gap",
        ),
    ] {
        assert_eq!(name(bad.validate().unwrap_err()), field);
    }
    for (bad, field) in [
        (
            ShearRamp {
                initial_stress: -1.0,
                ..ramp
            },
            "initial_stress",
        ),
        (
            ShearRamp {
                stress_rate: f64::INFINITY,
                ..ramp
            },
            "stress_rate",
        ),
        (
            ShearRamp {
                stress_rate: 0.0,
                ..ramp
            },
            "stress_rate",
        ),
        (
            ShearRamp {
                hold_steps_stable: 0,
                ..ramp
            },
            "hold_steps_stable",
        ),
        (
            ShearRamp {
                max_time: 0.0,
                ..ramp
            },
            "max_time",
        ),
        (
            ShearRamp {
                record_every: 0,
                ..ramp
            },
            "record_every",
        ),
    ] {
        assert_eq!(name(bad.validate().unwrap_err()), field);
    }
}

#[test]
fn ramp_records_history_and_the_observer_can_stop_it() {
    let x = small_agglomerate(12, 1);
    let ramp = ShearRamp {
        max_time: 0.05,
        record_every: 25,
        snapshot_every: 100,
        ..ShearRamp::default()
    };
    let mut calls = 0;
    let r = simulate_breakup(&x, &DemParams::default(), &ramp, &mut |p: &DemProgress| {
        calls += 1;
        assert_eq!(p.step, 25 * calls);
        // The stress of the step that ended at p.time (the flow at its start).
        assert!((p.stress - 1e6 * (p.time - 1e-5)).abs() < 1e-6 * p.stress);
        if calls == 8 {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    })
    .unwrap();
    assert!(r.stopped_early && !r.equilibrium);
    assert_eq!(r.steps, 200);
    // Rows at the start and every 25 steps; snapshots at the start, step 100 and the end.
    assert_eq!(r.history.len(), 9);
    assert_eq!(r.snapshots.len(), 3);
    let first = &r.history[0];
    assert_eq!((first.fragments, first.largest_fragment), (1, 12));
    // The generated tree: 11 bonds, coordination 2 (N - 1)/N.
    assert!((first.coordination - 22.0 / 12.0).abs() < 1e-12);
    let rg = crate::aggregate::radius_of_gyration(&x);
    assert!((first.rg_over_a - rg).abs() < 1e-12 && (first.rg_largest_over_a - rg).abs() < 1e-12);
    // Strain = int gdot dt = rate t^2 / (2 mu) on the ramp.
    let last = r.history.last().unwrap();
    let strain = 1e6 * last.time * last.time / (2.0 * 1e3);
    assert!(
        (last.strain - strain).abs() < 1e-2 * strain,
        "{} vs {strain}",
        last.strain
    );
    assert_eq!(r.snapshots[1].fragment_of.len(), 12);
    assert_eq!(r.snapshots[1].positions.len(), 12);
}

/// sigma_cr of one small agglomerate for a ramp slope (run stopped right after the breakup).
fn critical_stress(x: &[[f64; 3]], params: &DemParams, rate: f64) -> f64 {
    let ramp = ShearRamp {
        stress_rate: rate,
        hold_steps_stable: 1,
        max_time: 4e6 / rate,
        record_every: 1000,
        ..ShearRamp::default()
    };
    let r = simulate_breakup(x, params, &ramp, &mut never).unwrap();
    r.critical_stress.expect("breaks before max_time")
}

/// Angular velocity `w_z` of the rigid, force- and torque-free doublet at contact with its axis
/// at `phi` from the flow, in `u_x = y` (units of a and mu).
fn rigid_doublet_spin(params: &DemParams, phi: f64) -> f64 {
    let half = 1.0 - 0.5 * equilibrium_overlap_in_a(params);
    let x = [
        [-half * phi.cos(), -half * phi.sin(), 0.0],
        [half * phi.cos(), half * phi.sin(), 0.0],
    ];
    let hydro = params.hydro();
    let mut gr = GrandResistance::new(2, hydro).unwrap();
    gr.update(&x, true).unwrap();
    rigid_body_motion(&gr.dense_matrix(), &x, &crate::dem::SIMPLE_SHEAR)[5]
}

#[test]
#[cfg_attr(debug_assertions, ignore)]
fn critical_stress_converges_as_the_ramp_slope_halves() {
    // A bonded doublet along the flow turns in the shear on a Jeffery orbit and breaks at the
    // first tension peak (axis along the extension, every half turn) where the flow pulls
    // harder than the contact holds. So sigma_cr lies between the quasi-static threshold
    // sigma* and sigma* + r T/2, T = 2 pi mu / (sigma sqrt(w_0 w_90)) the period of the orbit
    // at that stress: the spread over slopes is bounded by a bound that halves with the slope.
    // (Larger agglomerates restructure all along the ramp, so their sigma_cr depends on the
    // strain and hence on the slope over a wider range: docs/dem.md.)
    let x = [[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]];
    let params = DemParams::default();
    let (w0, w90) = (
        rigid_doublet_spin(&params, 0.0),
        rigid_doublet_spin(&params, std::f64::consts::FRAC_PI_2),
    );
    let rates = [8e5, 4e5, 2e5, 1e5, 5e4];
    let s: Vec<f64> = rates
        .iter()
        .map(|&r| critical_stress(&x, &params, r))
        .collect();
    let half_turn =
        |sigma: f64| std::f64::consts::PI * params.viscosity / (sigma * (w0 * w90).sqrt());
    let bounds: Vec<f64> = rates
        .iter()
        .zip(&s)
        .map(|(r, &sk)| r * half_turn(sk))
        .collect();
    let finest = s[s.len() - 1];
    println!(
        "doublet (w_0 = {w0:.4}, w_90 = {w90:.4} per unit shear rate), ramp slopes {rates:?} \
         Pa/s: sigma_cr {s:?} Pa; overshoot bounds r T/2 {bounds:?} Pa"
    );
    for k in 0..s.len() {
        // Both lie in [sigma*, sigma* + r_k T_k/2] (the finest has the smallest bound).
        assert!(
            (s[k] - finest).abs() <= bounds[k],
            "slope {}: sigma_cr {} vs {finest}, bound {}",
            rates[k],
            s[k],
            bounds[k]
        );
    }
    // At the finest slope the bound, hence the slope dependence, is a few per cent.
    assert!(bounds[s.len() - 1] < 0.03 * finest, "{bounds:?}");
}

#[test]
#[cfg_attr(debug_assertions, ignore)]
fn far_field_reuse_error_is_small_against_a_refresh_every_step() {
    // A stretch of ramp at stresses where the contacts slip (restructuring), N = 24: the
    // default scheme (a full refresh every K steps; in between the far field turned with the
    // agglomerate, the lubrication exact, conjugate gradients preconditioned by the last
    // factorisation) against a full refresh and factorisation every step.
    let x = small_agglomerate(24, 3);
    let ramp = ShearRamp {
        initial_stress: 5e4,
        stress_rate: 1e6,
        max_time: 3000.0 * 1e-5,
        ..ShearRamp::default()
    };
    let end = |k: usize| {
        let p = DemParams {
            far_field_refresh: k,
            ..DemParams::default()
        };
        let r = simulate_breakup(&x, &p, &ramp, &mut never).unwrap();
        (r.snapshots.last().unwrap().positions.clone(), r)
    };
    let (x1, r1) = end(1);
    assert_eq!(r1.far_field_refreshes, 3000);
    let c0 = crate::aggregate::centre_of_mass(&x);
    let moved = x1
        .iter()
        .zip(&x)
        .map(|(p, q)| {
            (0..3)
                .map(|c| (p[c] - (q[c] - c0[c])).powi(2))
                .sum::<f64>()
                .sqrt()
        })
        .fold(0.0, f64::max);
    for (k, bound) in [(10, 1e-3), (20, 2e-3)] {
        let (xk, rk) = end(k);
        // Refreshes on schedule; a solve that fails to converge would add one.
        assert_eq!(rk.far_field_refreshes, 3000 / k, "K = {k}");
        let err = x1
            .iter()
            .zip(&xk)
            .map(|(p, q)| (0..3).map(|c| (p[c] - q[c]).powi(2)).sum::<f64>().sqrt())
            .fold(0.0, f64::max);
        println!(
            "refresh every {k} steps vs every step over 3000 steps: largest position difference \
             {err:.3e} a, largest displacement {moved:.3e} a, ratio {:.3e}; slips {} vs {}; \
             fragments {:?} vs {:?}",
            err / moved,
            r1.plastic_slips,
            rk.plastic_slips,
            r1.fragments_final,
            rk.fragments_final
        );
        assert_eq!(r1.fragments_final, rk.fragments_final, "K = {k}");
        assert!(err < bound * moved, "K = {k}: {err} vs {moved}");
    }
}

#[test]
#[cfg_attr(debug_assertions, ignore)]
fn breakup_matches_a_refresh_every_step() {
    // Through a breakup and a hold: the default scheme (refresh every 10 steps, the rotating
    // frame in between) and a full refresh every step break at the same stress to 1e-3 and into
    // the same fragments (measured: 131 760 vs 131 780 Pa on N = 12, 88 320 vs 88 360 Pa on
    // N = 24, i.e. two and four steps apart).
    for (n, seed, s0) in [(12usize, 0u64, 1.2e5), (24, 3, 5e4)] {
        let x = small_agglomerate(n, seed);
        let ramp = ShearRamp {
            initial_stress: s0,
            stress_rate: 1e6,
            hold_steps_stable: 2000,
            max_time: 0.3,
            ..ShearRamp::default()
        };
        let run = |k: usize| {
            let p = DemParams {
                far_field_refresh: k,
                ..DemParams::default()
            };
            simulate_breakup(&x, &p, &ramp, &mut never).unwrap()
        };
        let (r1, r10) = (run(1), run(10));
        let (s1, s10) = (r1.critical_stress.unwrap(), r10.critical_stress.unwrap());
        println!(
            "N = {n}: sigma_cr {s1} (every step) vs {s10} (every 10), fragments {:?} -> {:?} vs \
             {:?} -> {:?}",
            r1.fragments_first, r1.fragments_final, r10.fragments_first, r10.fragments_final
        );
        assert!((s1 - s10).abs() <= 1e-3 * s1, "N = {n}: {s1} vs {s10}");
        assert_eq!(r1.fragments_first, r10.fragments_first, "N = {n}");
        assert_eq!(r1.fragments_final, r10.fragments_final, "N = {n}");
        assert!(r1.equilibrium && r10.equilibrium, "N = {n}");
    }
}
