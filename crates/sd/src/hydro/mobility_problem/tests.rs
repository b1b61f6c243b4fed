use super::*;
use crate::hydro::grand_resistance::Parallelism;
use crate::hydro::resistance_functions::TwoSphereResistance;
use crate::hydro::two_sphere::{pair_resistance, PAIR_DIM};
use faer::linalg::solvers::Solve;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

const A: f64 = 100e-9;
const MU: f64 = 1.0e3;

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

fn rel(a: &[f64], b: &[f64]) -> f64 {
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    norm(&d) / norm(b).max(f64::MIN_POSITIVE)
}

fn flat3(v: &[[f64; 3]]) -> Vec<f64> {
    v.iter().flatten().copied().collect()
}

fn flat33(v: &[[[f64; 3]; 3]]) -> Vec<f64> {
    v.iter().flatten().flatten().copied().collect()
}

/// A traceless gradient mixing shear, elongation and rotation (1/s).
fn mixed_gradient() -> [[f64; 3]; 3] {
    [[0.3, 1.0, -0.2], [0.1, -0.5, 0.4], [0.6, -0.3, 0.2]]
}

fn unit(v: [f64; 3]) -> [f64; 3] {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    [v[0] / n, v[1] / n, v[2] / n]
}

#[test]
fn single_sphere_follows_the_flow() {
    let g = mixed_gradient();
    let x0 = [1.0e-6, -2.0e-6, 0.5e-6];
    let sol = solve_mobility(
        &[x0],
        A,
        MU,
        &[[0.0; 3]],
        &[[0.0; 3]],
        &g,
        HydroParams::default(),
    )
    .expect("solve");
    // Translates with the fluid: U = grad_u . x0.
    let u_inf: Vec<f64> = (0..3)
        .map(|i| g[i][0] * x0[0] + g[i][1] * x0[1] + g[i][2] * x0[2])
        .collect();
    assert!(
        rel(&sol.velocities[0], &u_inf) < 1e-12,
        "{:?}",
        sol.velocities[0]
    );
    // Rotates at half the vorticity.
    let half_vorticity = [
        0.5 * (g[2][1] - g[1][2]),
        0.5 * (g[0][2] - g[2][0]),
        0.5 * (g[1][0] - g[0][1]),
    ];
    assert!(rel(&sol.angular_velocities[0], &half_vorticity) < 1e-12);
    // Stresslet (20/3) pi mu a^3 E.
    let mut want = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            want[i][j] = 20.0 / 3.0 * PI * MU * A.powi(3) * 0.5 * (g[i][j] + g[j][i]);
        }
    }
    assert!(rel(&flat33(&sol.stresslets), &flat33(&[want])) < 1e-12);
}

#[test]
fn forced_sphere_obeys_stokes_law() {
    let f = [2.0e-9, -1.0e-9, 0.5e-9];
    let t = [1.0e-16, 0.0, -3.0e-16];
    let sol = solve_mobility(
        &[[0.0; 3]],
        A,
        MU,
        &[f],
        &[t],
        &[[0.0; 3]; 3],
        HydroParams::default(),
    )
    .expect("solve");
    let u: Vec<f64> = f.iter().map(|x| x / (6.0 * PI * MU * A)).collect();
    let w: Vec<f64> = t.iter().map(|x| x / (8.0 * PI * MU * A.powi(3))).collect();
    assert!(rel(&sol.velocities[0], &u) < 1e-12);
    assert!(rel(&sol.angular_velocities[0], &w) < 1e-12);
    assert!(norm(&flat33(&sol.stresslets)) == 0.0);
}

/// The exact two-sphere motion from the resistance functions directly (units of a and mu):
/// returns (U - U_inf, Omega - Omega_inf) for both spheres and the stresslet components.
fn exact_pair_motion(s: f64, d: [f64; 3], ft: &[f64; 12], e: &[f64; 5]) -> ([f64; 12], [f64; 10]) {
    let r = pair_resistance(&TwoSphereResistance::shared().evaluate(s), d);
    let rfu = faer::Mat::from_fn(12, 12, |i, j| r[i][j]);
    let mut rhs = faer::Mat::from_fn(12, 1, |i, _| ft[i]);
    for i in 0..12 {
        for l in 12..PAIR_DIM {
            rhs[(i, 0)] += r[i][l] * e[(l - 12) % 5];
        }
    }
    let x = rfu.llt(faer::Side::Lower).expect("SPD").solve(&rhs);
    let mut xo = [0.0; 12];
    for i in 0..12 {
        xo[i] = x[(i, 0)];
    }
    let mut so = [0.0; 10];
    for (k, so_k) in so.iter_mut().enumerate() {
        let row = 12 + k;
        *so_k = (0..12).map(|j| -r[row][j] * xo[j]).sum::<f64>()
            + (12..PAIR_DIM)
                .map(|l| r[row][l] * e[(l - 12) % 5])
                .sum::<f64>();
    }
    (xo, so)
}

#[test]
fn two_spheres_reproduce_the_exact_two_sphere_motion() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let g = mixed_gradient();
    let (e, omega_inf) = decompose_gradient(&g).expect("traceless");
    let cases = [
        (2.00165, 4.0),
        (2.00001, 4.0),
        (2.01, 4.0),
        (2.1, 4.0),
        (2.5, 4.0),
        (3.0, 4.0),
        (3.9, 4.0),
        (4.5, 6.0),
        (5.8, 6.0),
    ];
    for (s, cutoff) in cases {
        let d = unit([
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        ]);
        let centre = [0.3, -0.2, 0.1];
        let x1 = [
            centre[0] - 0.5 * s * d[0],
            centre[1] - 0.5 * s * d[1],
            centre[2] - 0.5 * s * d[2],
        ];
        let x2 = [
            centre[0] + 0.5 * s * d[0],
            centre[1] + 0.5 * s * d[1],
            centre[2] + 0.5 * s * d[2],
        ];
        let mut ft = [0.0; 12];
        for v in ft.iter_mut() {
            *v = rng.random_range(-1.0..1.0);
        }
        let params = HydroParams {
            lubrication_cutoff: cutoff,
            ..HydroParams::default()
        };
        let positions = [x1, x2].map(|p| p.map(|c| c * A));
        let forces = [
            [ft[0], ft[1], ft[2]].map(|f| f * MU * A * A),
            [ft[6], ft[7], ft[8]].map(|f| f * MU * A * A),
        ];
        let torques = [
            [ft[3], ft[4], ft[5]].map(|t| t * MU * A.powi(3)),
            [ft[9], ft[10], ft[11]].map(|t| t * MU * A.powi(3)),
        ];
        let sol = solve_mobility(&positions, A, MU, &forces, &torques, &g, params).expect("solve");
        let (x, sc) = exact_pair_motion(s, d, &ft, &e);
        let mut u_want = Vec::new();
        let mut w_want = Vec::new();
        for (alpha, p) in [x1, x2].iter().enumerate() {
            for c in 0..3 {
                let u_inf = g[c][0] * p[0] + g[c][1] * p[1] + g[c][2] * p[2];
                u_want.push(A * (u_inf + x[6 * alpha + c]));
                w_want.push(omega_inf[c] + x[6 * alpha + 3 + c]);
            }
        }
        let s_want: Vec<f64> = (0..2)
            .flat_map(|alpha| {
                let mut comp = [0.0; 5];
                comp.copy_from_slice(&sc[5 * alpha..5 * alpha + 5]);
                from_components(&comp)
                    .into_iter()
                    .flatten()
                    .map(|v| v * MU * A.powi(3))
                    .collect::<Vec<_>>()
            })
            .collect();
        let eu = rel(&flat3(&sol.velocities), &u_want);
        let ew = rel(&flat3(&sol.angular_velocities), &w_want);
        let es = rel(&flat33(&sol.stresslets), &s_want);
        println!("s' = {s}: rel. error U {eu:.1e}, Omega {ew:.1e}, S {es:.1e}");
        // What is left is the table's interpolation (1e-11) and rounding in M_inf^-1.
        assert!(eu < 1e-8 && ew < 1e-8 && es < 1e-8, "s' = {s}");
    }
}

/// A random agglomerate-like cluster in radii: each new sphere touches (gap `gap`) a random
/// earlier one, in a random direction, without overlapping the others.
fn random_cluster(n: usize, gap: f64, rng: &mut ChaCha8Rng) -> Vec<[f64; 3]> {
    let mut x = vec![[0.0; 3]];
    while x.len() < n {
        let k = rng.random_range(0..x.len());
        let d = unit([
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        ]);
        let r = 2.0 + gap;
        let p = [x[k][0] + r * d[0], x[k][1] + r * d[1], x[k][2] + r * d[2]];
        let clear = x.iter().all(|q| {
            let dd = (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2);
            dd.sqrt() >= 2.0 + gap * 0.999
        });
        if clear {
            x.push(p);
        }
    }
    x
}

#[test]
fn grand_resistance_is_symmetric_positive_definite_for_clusters() {
    let l0 = 0.00165;
    let mut rng = ChaCha8Rng::seed_from_u64(2022);
    for n in [12, 24, 48] {
        for _ in 0..2 {
            let x = random_cluster(n, l0, &mut rng);
            let params = HydroParams {
                min_gap: l0,
                ..HydroParams::default()
            };
            let mut gr = GrandResistance::new(n, params).expect("engine");
            let info = gr.update(&x, true).expect("factorisation of R_FU");
            assert!(
                (info.min_gap - l0).abs() < 1e-12,
                "contacts at l0: {}",
                info.min_gap
            );
            let dim = 11 * n;
            let r = gr.dense_matrix();
            let scale = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for i in 0..dim {
                for j in 0..i {
                    assert!(
                        (r[i * dim + j] - r[j * dim + i]).abs() <= 1e-12 * scale,
                        "N = {n}: R not symmetric at ({i}, {j})"
                    );
                }
            }
            let m = faer::Mat::from_fn(dim, dim, |i, j| r[j * dim + i]);
            let eig = m
                .self_adjoint_eigenvalues(faer::Side::Lower)
                .expect("eigenvalues");
            let (lo, hi) = (eig[0], eig[dim - 1]);
            println!(
                "N = {n}: {} lubricated pairs, eigenvalues of R in [{lo:.3e}, {hi:.3e}]",
                info.lubricated_pairs
            );
            assert!(lo > 0.0, "N = {n}: R has eigenvalue {lo:e}");
            assert!(
                m.llt(faer::Side::Lower).is_ok(),
                "N = {n}: Cholesky of R fails"
            );
        }
    }
}

/// Rigid-body motion (V, w about `c`) of a force- and torque-free cluster in the linear flow,
/// from a full resistance matrix in units of a and mu (column-major, `11N`, split layout).
pub(crate) fn rigid_body_motion(r: &[f64], x: &[[f64; 3]], g: &[[f64; 3]; 3]) -> [f64; 6] {
    let n = x.len();
    let dim = 11 * n;
    let (e, omega_inf) = decompose_gradient(g).expect("traceless");
    let mut c = [0.0; 3];
    for p in x {
        for k in 0..3 {
            c[k] += p[k] / n as f64;
        }
    }
    // Pi: (V, w) -> (U, Omega) of every sphere.
    let pi = faer::Mat::from_fn(6 * n, 6, |row, col| {
        let (alpha, comp) = (row / 6, row % 6);
        let rr = [x[alpha][0] - c[0], x[alpha][1] - c[1], x[alpha][2] - c[2]];
        if comp < 3 {
            if col < 3 {
                f64::from(comp == col)
            } else {
                // (w x r)_comp = eps_comp,k,l w_k r_l
                let k = col - 3;
                match (comp, k) {
                    (0, 1) => rr[2],
                    (0, 2) => -rr[1],
                    (1, 0) => -rr[2],
                    (1, 2) => rr[0],
                    (2, 0) => rr[1],
                    (2, 1) => -rr[0],
                    _ => 0.0,
                }
            }
        } else {
            f64::from(col >= 3 && comp - 3 == col - 3)
        }
    });
    let rfu = faer::Mat::from_fn(6 * n, 6 * n, |i, j| r[j * dim + i]);
    // Forcing: R_FU (U_inf, Omega_inf) + R_FE E for every sphere.
    let mut b = faer::Mat::zeros(6 * n, 1);
    for i in 0..6 * n {
        let mut acc = 0.0;
        for j in 0..6 * n {
            let (beta, comp) = (j / 6, j % 6);
            let inf = if comp < 3 {
                g[comp][0] * x[beta][0] + g[comp][1] * x[beta][1] + g[comp][2] * x[beta][2]
            } else {
                omega_inf[comp - 3]
            };
            acc += rfu[(i, j)] * inf;
        }
        for j in 0..5 * n {
            acc += r[(6 * n + j) * dim + i] * e[j % 5];
        }
        b[(i, 0)] = acc;
    }
    let lhs = pi.transpose() * &rfu * &pi;
    let rhs = pi.transpose() * &b;
    let sol = lhs.llt(faer::Side::Lower).expect("SPD").solve(&rhs);
    [0, 1, 2, 3, 4, 5].map(|k| sol[(k, 0)])
}

#[test]
fn rigid_doublet_in_shear_rotates_as_an_axisymmetric_body() {
    // Two spheres at the contact gap l0, held rigidly together, axis in the shear plane at angle
    // phi from the flow direction, in u = gdot y e_x. An axisymmetric body obeys Jeffery's
    // equation (Bretherton 1962): w_z = -gdot (re^2 sin^2 phi + cos^2 phi) / (re^2 + 1).
    let gdot = 1.0;
    let g = [[0.0, gdot, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]];
    let s = 2.00165;
    let params = HydroParams {
        min_gap: 1e-4,
        ..HydroParams::default()
    };
    let rf = TwoSphereResistance::shared();
    let spin = |phi: f64, use_exact: bool| {
        let d = [phi.cos(), phi.sin(), 0.0];
        let x = vec![
            [-0.5 * s * d[0], -0.5 * s * d[1], 0.0],
            [0.5 * s * d[0], 0.5 * s * d[1], 0.0],
        ];
        let r = if use_exact {
            // For two spheres the pair ordering is the engine's split layout.
            let p = pair_resistance(&rf.evaluate(s), d);
            let mut out = vec![0.0; PAIR_DIM * PAIR_DIM];
            for (i, row) in p.iter().enumerate() {
                for (j, &v) in row.iter().enumerate() {
                    out[j * PAIR_DIM + i] = v;
                }
            }
            out
        } else {
            let mut gr = GrandResistance::new(2, params).expect("engine");
            gr.update(&x, true).expect("update");
            gr.dense_matrix()
        };
        rigid_body_motion(&r, &x, &g)
    };
    let w0 = spin(0.0, false)[5];
    let w90 = spin(0.5 * PI, false)[5];
    let re2 = w90 / w0;
    println!(
        "rigid doublet at gap {:.5}: w_z(0) = {w0:.6}, w_z(90 deg) = {w90:.6}, effective aspect ratio {:.4}",
        s - 2.0,
        re2.sqrt()
    );
    assert!(
        w0 < 0.0 && w90 < w0,
        "the doublet turns fastest across the flow"
    );
    for phi in [0.2, PI / 6.0, PI / 4.0, PI / 3.0, 1.3, 2.0] {
        let sd = spin(phi, false);
        let exact = spin(phi, true);
        let jeffery = -gdot * (re2 * phi.sin().powi(2) + phi.cos().powi(2)) / (re2 + 1.0);
        assert!(
            (sd[5] - exact[5]).abs() < 1e-9,
            "phi = {phi}: SD {} vs exact {}",
            sd[5],
            exact[5]
        );
        assert!(
            (sd[5] - jeffery).abs() < 1e-9,
            "phi = {phi}: w_z {} vs Jeffery {jeffery}",
            sd[5]
        );
        // No spin out of the plane and no drift of the centre (it sits at the origin).
        assert!(sd[3].abs() < 1e-12 && sd[4].abs() < 1e-12);
        assert!(sd[0].abs() < 1e-12 && sd[1].abs() < 1e-12 && sd[2].abs() < 1e-12);
    }
}

#[test]
fn bad_input_gives_clear_errors() {
    let ok = HydroParams::default();
    let z = [[0.0; 3]; 2];
    let g0 = [[0.0; 3]; 3];
    // Overlap: names the pair and the gap.
    let err = solve_mobility(
        &[[0.0, 0.0, 0.0], [1.9 * A, 0.0, 0.0]],
        A,
        MU,
        &z,
        &z,
        &g0,
        ok,
    )
    .unwrap_err();
    let msg = err.to_string();
    assert!(matches!(err, SdError::Overlap { i: 0, j: 1, .. }), "{msg}");
    assert!(
        msg.contains("spheres 0 and 1") && msg.contains("-1.0000e-8 m (-1.0000e-1 radii)"),
        "{msg}"
    );
    // NaN.
    let err = solve_mobility(
        &[[f64::NAN, 0.0, 0.0]],
        A,
        MU,
        &[[0.0; 3]],
        &[[0.0; 3]],
        &g0,
        ok,
    )
    .unwrap_err();
    assert!(matches!(err, SdError::NotFinite { .. }), "{err}");
    let err = solve_mobility(
        &[[0.0; 3]],
        A,
        MU,
        &[[0.0, f64::NAN, 0.0]],
        &[[0.0; 3]],
        &g0,
        ok,
    )
    .unwrap_err();
    assert!(err.to_string().contains("forces[0][1]"), "{err}");
    // Radius and viscosity.
    for a in [0.0, -1.0, f64::NAN] {
        let err =
            solve_mobility(&[[0.0; 3]], a, MU, &[[0.0; 3]], &[[0.0; 3]], &g0, ok).unwrap_err();
        assert!(err.to_string().starts_with("radius"), "{err}");
    }
    assert!(solve_mobility(&[[0.0; 3]], A, 0.0, &[[0.0; 3]], &[[0.0; 3]], &g0, ok).is_err());
    // Compressible gradient.
    let mut g = mixed_gradient();
    g[0][0] += 0.01;
    let err = solve_mobility(&[[0.0; 3]], A, MU, &[[0.0; 3]], &[[0.0; 3]], &g, ok).unwrap_err();
    assert!(matches!(err, SdError::NotTraceless { .. }), "{err}");
    // Length mismatch.
    let apart = [[0.0; 3], [5.0 * A, 0.0, 0.0]];
    let err = solve_mobility(&apart, A, MU, &[[0.0; 3]], &[[0.0; 3]; 2], &g0, ok)
        .map(|_| ())
        .unwrap_err();
    assert!(
        matches!(err, SdError::LengthMismatch { name: "forces", .. }),
        "{err}"
    );
    // A far-field mobility that is not positive definite: spheres overlapping by most of a
    // radius (allowed by the tolerance) make M_inf indefinite, and the Cholesky pivot is named.
    let deep = HydroParams {
        overlap_tolerance: 0.95,
        parallelism: Parallelism::Sequential,
        ..HydroParams::default()
    };
    let err = solve_mobility(
        &[[0.0, 0.0, 0.0], [1.1 * A, 0.0, 0.0]],
        A,
        MU,
        &z,
        &z,
        &g0,
        deep,
    )
    .unwrap_err();
    assert!(
        matches!(err, SdError::NotPositiveDefinite { dim: 22, .. }),
        "{err}"
    );
    // Bad parameters.
    let bad = HydroParams {
        lubrication_cutoff: 7.0,
        ..HydroParams::default()
    };
    assert!(
        solve_mobility(&[[0.0; 3]], A, MU, &[[0.0; 3]], &[[0.0; 3]], &g0, bad)
            .unwrap_err()
            .to_string()
            .starts_with("lubrication_cutoff")
    );
}

#[test]
fn parallel_and_sequential_give_the_same_motion() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let x = random_cluster(24, 0.00165, &mut rng);
    let positions: Vec<[f64; 3]> = x.iter().map(|p| p.map(|c| c * A)).collect();
    let forces: Vec<[f64; 3]> = (0..24).map(|k| [1e-12 * k as f64, -2e-12, 3e-12]).collect();
    let torques = vec![[0.0, 1e-19, 0.0]; 24];
    let g = mixed_gradient();
    let mut out = Vec::new();
    for par in [Parallelism::Sequential, Parallelism::Rayon] {
        let params = HydroParams {
            parallelism: par,
            min_gap: 0.00165,
            ..HydroParams::default()
        };
        out.push(solve_mobility(&positions, A, MU, &forces, &torques, &g, params).expect("solve"));
    }
    assert!(rel(&flat3(&out[0].velocities), &flat3(&out[1].velocities)) < 1e-12);
    assert!(rel(&flat33(&out[0].stresslets), &flat33(&out[1].stresslets)) < 1e-12);
}
