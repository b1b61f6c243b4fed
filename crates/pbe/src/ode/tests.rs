//! Tests of the adaptive driver [`solve_adams`] against known solutions.

use super::*;

/// An upper-triangular system `y' = A y` with distinct diagonal and its exact solution
/// `y(t) = sum_k c_k exp(a_kk t) v_k` from the eigenvectors (back substitution).
struct Triangular {
    n: usize,
    /// Row-major, upper triangle.
    a: Vec<f64>,
    /// Eigenvector `k` is `v[k * n ..]`.
    v: Vec<f64>,
    c: Vec<f64>,
}

impl Triangular {
    fn new(n: usize, y0: &[f64]) -> Self {
        let mut a = vec![0.0; n * n];
        for i in 0..n {
            // Rates 0.1 ..= 2, like a fragmentation cascade: class i is fed by the larger ones.
            a[i * n + i] = -(0.1 + 1.9 * i as f64 / (n - 1).max(1) as f64);
            for j in i + 1..n {
                a[i * n + j] = 0.3 / (1 + j - i) as f64;
            }
        }
        let mut v = vec![0.0; n * n];
        for k in 0..n {
            let lam = a[k * n + k];
            v[k * n + k] = 1.0;
            for i in (0..k).rev() {
                let s: f64 = (i + 1..=k).map(|j| a[i * n + j] * v[k * n + j]).sum();
                v[k * n + i] = -s / (a[i * n + i] - lam);
            }
        }
        // Solve V c = y0, V upper triangular with unit diagonal (column k = eigenvector k).
        let mut c = vec![0.0; n];
        for i in (0..n).rev() {
            let s: f64 = (i + 1..n).map(|k| v[k * n + i] * c[k]).sum();
            c[i] = y0[i] - s;
        }
        Triangular { n, a, v, c }
    }

    fn rhs(&self, y: &[f64], out: &mut [f64]) {
        let n = self.n;
        for (i, o) in out.iter_mut().enumerate() {
            *o = (i..n).map(|j| self.a[i * n + j] * y[j]).sum();
        }
    }

    fn exact(&self, t: f64) -> Vec<f64> {
        let n = self.n;
        let mut y = vec![0.0; n];
        for k in 0..n {
            let e = self.c[k] * (self.a[k * n + k] * t).exp();
            for (yi, vi) in y.iter_mut().zip(&self.v[k * n..=k * n + k]) {
                *yi += e * vi;
            }
        }
        y
    }
}

/// Kepler's problem with eccentricity `e`: `q'' = -q / |q|^3` from the pericentre, exact solution
/// from Kepler's equation `E - e sin E = t` (period 2 pi).
fn kepler_exact(e: f64, t: f64) -> [f64; 4] {
    let mut big_e = t;
    for _ in 0..50 {
        big_e -= (big_e - e * big_e.sin() - t) / (1.0 - e * big_e.cos());
    }
    let (s, c) = big_e.sin_cos();
    let b = (1.0 - e * e).sqrt();
    let edot = 1.0 / (1.0 - e * c);
    [c - e, b * s, -s * edot, b * c * edot]
}

fn kepler_rhs(_t: f64, y: &[f64], out: &mut [f64]) -> RhsResult {
    let r2 = y[0] * y[0] + y[1] * y[1];
    let r3 = r2 * r2.sqrt();
    out[0] = y[2];
    out[1] = y[3];
    out[2] = -y[0] / r3;
    out[3] = -y[1] / r3;
    Ok(())
}

/// Largest global error over the outputs in units of the tolerance at the state's scale,
/// `max_k ||y_k - y(t_k)||_inf / (rtol ||y(t_k)||_inf + atol)`. Per-component relative errors of
/// decayed components are not a fair measure: local error control bounds each step's error in the
/// RMS norm, and a component that has decayed by 1e-6 keeps the absolute error it accumulated.
fn error_in_tolerances(
    sol: &OdeSolution,
    exact: impl Fn(f64) -> Vec<f64>,
    rtol: f64,
    atol: f64,
) -> f64 {
    let mut worst: f64 = 0.0;
    for (k, &t) in sol.t.iter().enumerate() {
        let ex = exact(t);
        let scale = ex.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let err = sol
            .y_at(k)
            .iter()
            .zip(&ex)
            .fold(0.0f64, |m, (y, e)| m.max((y - e).abs()));
        worst = worst.max(err / (rtol * scale + atol));
    }
    worst
}

fn linspace(a: f64, b: f64, m: usize) -> Vec<f64> {
    (0..m)
        .map(|k| a + (b - a) * k as f64 / (m - 1) as f64)
        .collect()
}

fn opts(rtol: f64, atol: f64) -> AdamsOptions {
    AdamsOptions {
        rtol,
        atol: Atol::Scalar(atol),
        ..AdamsOptions::default()
    }
}

fn riccati(_t: f64, y: &[f64], out: &mut [f64]) -> RhsResult {
    out[0] = -y[0] * y[0];
    Ok(())
}

fn logistic(_t: f64, y: &[f64], out: &mut [f64]) -> RhsResult {
    out[0] = 2.0 * y[0] * (1.0 - y[0]);
    Ok(())
}

fn logistic_exact(t: f64) -> Vec<f64> {
    // y0 = 0.01, r = 2
    vec![1.0 / (1.0 + 99.0 * (-2.0 * t).exp())]
}

fn rotation(_t: f64, y: &[f64], out: &mut [f64]) -> RhsResult {
    out[0] = y[1];
    out[1] = -y[0];
    Ok(())
}

/// `y' = -1000 (y - cos t)`, `y(0) = 0`.
fn stiff(t: f64, y: &[f64], out: &mut [f64]) -> RhsResult {
    out[0] = -1000.0 * (y[0] - t.cos());
    Ok(())
}

fn stiff_exact(t: f64) -> Vec<f64> {
    let k2 = 1e6;
    vec![(k2 * t.cos() + 1000.0 * t.sin() - k2 * (-1000.0 * t).exp()) / (k2 + 1.0)]
}

#[test]
fn triangular_system_matches_the_eigen_solution() {
    let n = 10;
    let y0: Vec<f64> = (0..n).map(|i| 1.0 / (1 + i) as f64).collect();
    let tri = Triangular::new(n, &y0);
    for rtol in [1e-4, 1e-7, 1e-10] {
        let sol = solve_adams(
            |_t, y: &[f64], out: &mut [f64]| {
                tri.rhs(y, out);
                Ok(())
            },
            0.0,
            &y0,
            &linspace(0.0, 20.0, 41),
            &opts(rtol, 1e-14),
        )
        .unwrap();
        assert!(sol.success());
        let err = error_in_tolerances(&sol, |t| tri.exact(t), rtol, 1e-14);
        println!(
            "triangular rtol {rtol:e}: error {err:.2} tolerances, {:?}",
            sol.stats
        );
        assert!(err < 2.0, "rtol {rtol:e}: {err}");
    }
}

/// Local error control bounds each step's error; the global error is their sum, propagated. On
/// these two problems with 50 to 300 steps it stays below 15 tolerances (16 for both in LSODE).
#[test]
fn nonlinear_problems_match_their_closed_forms() {
    for rtol in [1e-5, 1e-8, 1e-11] {
        let sol = solve_adams(
            riccati,
            0.0,
            &[1.0],
            &linspace(0.0, 10.0, 21),
            &opts(rtol, 1e-14),
        )
        .unwrap();
        let err = error_in_tolerances(&sol, |t| vec![1.0 / (1.0 + t)], rtol, 1e-14);
        println!(
            "y' = -y^2, rtol {rtol:e}: error {err:.2} tolerances, {} steps",
            sol.stats.nsteps
        );
        assert!(err < 30.0, "riccati rtol {rtol:e}: {err}");

        let sol = solve_adams(
            logistic,
            0.0,
            &[0.01],
            &linspace(0.0, 8.0, 33),
            &opts(rtol, 1e-14),
        )
        .unwrap();
        let err = error_in_tolerances(&sol, logistic_exact, rtol, 1e-14);
        println!(
            "logistic, rtol {rtol:e}: error {err:.2} tolerances, {} steps",
            sol.stats.nsteps
        );
        assert!(err < 30.0, "logistic rtol {rtol:e}: {err}");
    }
}

/// Three periods of an orbit of eccentricity 0.5. Energy `|p|^2 / 2 - 1 / |q| = -1/2` and angular
/// momentum `q_1 p_2 - q_2 p_1 = sqrt(1 - e^2)` are conserved to a few tolerances. The position
/// carries the phase error, which grows with time: `DLSODE` (`MF = 10`, same outputs) ends
/// 5.2e-4 and 2.6e-6 off at rtol 1e-6 and 1e-9, i.e. 500 and 2600 tolerances.
#[test]
fn kepler_orbit_and_invariants() {
    let e = 0.5;
    let t_end = 6.0 * std::f64::consts::PI;
    for rtol in [1e-6, 1e-9] {
        let sol = solve_adams(
            kepler_rhs,
            0.0,
            &kepler_exact(e, 0.0),
            &linspace(0.0, t_end, 61),
            &opts(rtol, 1e-14),
        )
        .unwrap();
        assert!(sol.success());
        let err = error_in_tolerances(&sol, |t| kepler_exact(e, t).to_vec(), 0.0, 1.0);
        let (mut energy_err, mut momentum_err): (f64, f64) = (0.0, 0.0);
        for k in 0..sol.t.len() {
            let y = sol.y_at(k);
            let h = 0.5 * (y[2] * y[2] + y[3] * y[3]) - 1.0 / y[0].hypot(y[1]);
            energy_err = energy_err.max((h + 0.5).abs());
            let l = y[0] * y[3] - y[1] * y[2];
            momentum_err = momentum_err.max((l - (1.0 - e * e).sqrt()).abs());
        }
        println!(
            "kepler rtol {rtol:e}: position error {err:.2e}, energy {:.1} and angular momentum \
             {:.1} tolerances, {:?}",
            energy_err / rtol,
            momentum_err / rtol,
            sol.stats
        );
        assert!(
            energy_err < 50.0 * rtol,
            "rtol {rtol:e}: energy error {energy_err:e}"
        );
        assert!(
            momentum_err < 50.0 * rtol,
            "rtol {rtol:e}: momentum error {momentum_err:e}"
        );
        assert!(err < 5000.0 * rtol, "rtol {rtol:e}: {err}");
    }
}

/// `log10(err)` against `log10(rtol)`: least-squares slope.
fn log_slope(rtols: &[f64], errs: &[f64]) -> f64 {
    let x: Vec<f64> = rtols.iter().map(|r| r.log10()).collect();
    let y: Vec<f64> = errs.iter().map(|e| e.log10()).collect();
    let m = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / m, y.iter().sum::<f64>() / m);
    let sxy: f64 = x.iter().zip(&y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}

/// The global error falls in proportion to the tolerance, rtol = 1e-4 .. 1e-10: monotone, with a
/// log-log slope near 1.
#[test]
fn global_error_is_proportional_to_the_tolerance() {
    let rtols: Vec<f64> = (4..=10).map(|k| 10f64.powi(-k)).collect();
    let n = 10;
    let y0: Vec<f64> = (0..n).map(|i| 1.0 / (1 + i) as f64).collect();
    let tri = Triangular::new(n, &y0);
    let t_kepler = linspace(0.0, 6.0 * std::f64::consts::PI, 61);
    let mut table: Vec<(&str, Vec<f64>)> = Vec::new();
    for problem in ["triangular", "riccati", "kepler"] {
        let errs: Vec<f64> = rtols
            .iter()
            .map(|&rtol| {
                let o = opts(rtol, 1e-14);
                // Absolute errors: rtol = 0, atol = 1 in the measure.
                match problem {
                    "triangular" => {
                        let rhs = |_t: f64, y: &[f64], out: &mut [f64]| {
                            tri.rhs(y, out);
                            Ok(())
                        };
                        let sol = solve_adams(rhs, 0.0, &y0, &linspace(0.0, 20.0, 41), &o).unwrap();
                        error_in_tolerances(&sol, |t| tri.exact(t), 0.0, 1.0)
                    }
                    "riccati" => {
                        let sol = solve_adams(riccati, 0.0, &[1.0], &linspace(0.0, 10.0, 21), &o)
                            .unwrap();
                        error_in_tolerances(&sol, |t| vec![1.0 / (1.0 + t)], 0.0, 1.0)
                    }
                    _ => {
                        let sol =
                            solve_adams(kepler_rhs, 0.0, &kepler_exact(0.5, 0.0), &t_kepler, &o)
                                .unwrap();
                        error_in_tolerances(&sol, |t| kepler_exact(0.5, t).to_vec(), 0.0, 1.0)
                    }
                }
            })
            .collect();
        table.push((problem, errs));
    }
    for (problem, errs) in &table {
        let slope = log_slope(&rtols, errs);
        let line: Vec<String> = errs.iter().map(|e| format!("{e:.2e}")).collect();
        println!(
            "{problem:10} errors at rtol 1e-4..1e-10: {} slope {slope:.3}",
            line.join(" ")
        );
        for k in 1..errs.len() {
            assert!(
                errs[k] < errs[k - 1],
                "{problem}: error at rtol {:e} not below that at {:e}",
                rtols[k],
                rtols[k - 1]
            );
        }
        assert!((0.6..=1.4).contains(&slope), "{problem}: slope {slope}");
    }
}

/// The step sequence is LSODE's. `DLSODE` with `MF = 10`, `ITASK = 1` (ODEPACK compiled with
/// gfortran 12), atol 1e-14:
/// - `y' = -y^2`, `y(0) = 1`, outputs every 0.5 to 10: at rtol 1e-10 and 1e-6, 204 and 73 steps,
///   221 and 78 evaluations, largest error 2.244e-10 and 3.103e-6;
/// - the 10-component triangular system of [`Triangular`] from `y = 1`, outputs every 2 to 20,
///   rtol 1e-6, atol 1e-12: 288 steps, 300 evaluations, `y_9(6) = 6.1426058901379887e-6`
///   (exact `exp(-12) = 6.1442e-6`: 225 tolerances off in that component, the same in both).
#[test]
fn step_sequence_matches_dlsode() {
    for (rtol, nst, nfe, err) in [(1e-10, 204, 221, 2.244e-10), (1e-6, 73, 78, 3.103e-6)] {
        let o = AdamsOptions {
            stop_at_last_output: false,
            ..opts(rtol, 1e-14)
        };
        let t_out: Vec<f64> = (1..=20).map(|k| 0.5 * k as f64).collect();
        let sol = solve_adams(riccati, 0.0, &[1.0], &t_out, &o).unwrap();
        let e = error_in_tolerances(&sol, |t| vec![1.0 / (1.0 + t)], 0.0, 1.0);
        println!(
            "rtol {rtol:e}: {} steps, {} evaluations, error {e:.4e}",
            sol.stats.nsteps, sol.stats.nfev
        );
        assert_eq!(sol.stats.nsteps, nst);
        assert_eq!(sol.stats.nfev, nfe);
        assert!((e - err).abs() < 1e-3 * err, "error {e:e} vs {err:e}");
    }
    let y0 = [1.0; 10];
    let tri = Triangular::new(10, &y0);
    let rhs = |_t: f64, y: &[f64], out: &mut [f64]| {
        tri.rhs(y, out);
        Ok(())
    };
    let o = AdamsOptions {
        stop_at_last_output: false,
        ..opts(1e-6, 1e-12)
    };
    let t_out: Vec<f64> = (1..=10).map(|k| 2.0 * k as f64).collect();
    let sol = solve_adams(rhs, 0.0, &y0, &t_out, &o).unwrap();
    let y9 = sol.y_at(2)[9];
    println!(
        "triangular: {} steps, {} evaluations, y_9(6) = {y9:e}",
        sol.stats.nsteps, sol.stats.nfev
    );
    assert_eq!((sol.stats.nsteps, sol.stats.nfev), (288, 300));
    assert!((y9 - 6.142_605_890_137_989e-6).abs() < 1e-9 * y9, "{y9:e}");
}

/// Outputs inside steps come from the step's polynomial: they do not change the steps taken, and
/// many of them agree with the exact solution as well as the step points do.
#[test]
fn dense_output_inside_steps() {
    let o = AdamsOptions {
        first_step: Some(1e-4),
        ..opts(1e-8, 1e-14)
    };
    let a = solve_adams(rotation, 0.0, &[1.0, 0.0], &[0.0, 10.0], &o).unwrap();
    let b = solve_adams(rotation, 0.0, &[1.0, 0.0], &linspace(0.0, 10.0, 2001), &o).unwrap();
    assert_eq!(a.stats, b.stats);
    assert_eq!(a.y_at(1), b.y_at(2000));
    // Far more outputs than steps: most lie strictly inside a step.
    assert!(b.stats.nsteps < 250, "{} steps", b.stats.nsteps);

    let n = 10;
    let y0: Vec<f64> = (0..n).map(|i| 1.0 / (1 + i) as f64).collect();
    let tri = Triangular::new(n, &y0);
    let rhs = |_t: f64, y: &[f64], out: &mut [f64]| {
        tri.rhs(y, out);
        Ok(())
    };
    for rtol in [1e-5, 1e-9] {
        let sol = solve_adams(
            rhs,
            0.0,
            &y0,
            &linspace(0.0, 20.0, 4001),
            &opts(rtol, 1e-14),
        )
        .unwrap();
        let err = error_in_tolerances(&sol, |t| tri.exact(t), rtol, 1e-14);
        println!(
            "dense output, rtol {rtol:e}: {err:.2} tolerances, {} steps",
            sol.stats.nsteps
        );
        assert!(sol.stats.nsteps < 600);
        assert!(err < 2.0, "{err}");
    }
}

#[test]
fn output_at_t0_is_y0_exactly() {
    let y0 = [0.1, -0.3, 1.0 / 3.0];
    let rhs = |_t: f64, y: &[f64], out: &mut [f64]| -> RhsResult {
        for (o, v) in out.iter_mut().zip(y) {
            *o = -v * v + 0.7;
        }
        Ok(())
    };
    let sol = solve_adams(rhs, 1.5, &y0, &[1.5, 1.5, 2.0, 2.5], &opts(1e-6, 1e-10)).unwrap();
    assert_eq!(sol.y_at(0), &y0);
    assert_eq!(sol.y_at(1), &y0);
    assert_eq!(sol.t, vec![1.5, 1.5, 2.0, 2.5]);
    // Only t0: no evaluation at all.
    let sol = solve_adams(rhs, 1.5, &y0, &[1.5], &opts(1e-6, 1e-10)).unwrap();
    assert_eq!(sol.y, y0.to_vec());
    assert_eq!(sol.stats.nfev, 0);
    assert!(sol.success());
}

/// Backward from t = 5 to 0 on `y' = y cos t` (`y = exp(sin t - sin 5)`); and one Kepler period
/// backwards from the pericentre, which is the mirror image of the forward period (`q_2`, `p_1`
/// change sign), so it takes the same steps and makes the same errors up to rounding of `t`.
#[test]
fn backward_integration() {
    let rtol = 1e-9;
    let rhs = |t: f64, y: &[f64], out: &mut [f64]| -> RhsResult {
        out[0] = y[0] * t.cos();
        Ok(())
    };
    let t_out = linspace(5.0, 0.0, 26);
    let sol = solve_adams(rhs, 5.0, &[1.0], &t_out, &opts(rtol, 1e-14)).unwrap();
    assert!(sol.success());
    assert_eq!(sol.t, t_out);
    assert!(sol.stats.last_step < 0.0);
    let err = error_in_tolerances(&sol, |t| vec![(t.sin() - 5f64.sin()).exp()], rtol, 1e-14);
    println!("backward: {err:.2} tolerances, {:?}", sol.stats);
    assert!(err < 30.0, "{err}");

    let period = 2.0 * std::f64::consts::PI;
    let y0 = kepler_exact(0.5, 0.0);
    let o = opts(rtol, 1e-14);
    let fwd = solve_adams(kepler_rhs, 0.0, &y0, &linspace(0.0, period, 11), &o).unwrap();
    let bwd = solve_adams(kepler_rhs, 0.0, &y0, &linspace(0.0, -period, 11), &o).unwrap();
    let e_fwd = error_in_tolerances(&fwd, |t| kepler_exact(0.5, t).to_vec(), 0.0, 1.0);
    let e_bwd = error_in_tolerances(&bwd, |t| kepler_exact(0.5, t).to_vec(), 0.0, 1.0);
    println!(
        "kepler period: forward {e_fwd:.4e} ({} steps), backward {e_bwd:.4e} ({} steps)",
        fwd.stats.nsteps, bwd.stats.nsteps
    );
    assert!(fwd.stats.nsteps.abs_diff(bwd.stats.nsteps) <= 1);
    assert!((e_fwd - e_bwd).abs() < 0.01 * e_fwd);
    for k in 0..11 {
        let (f, b) = (fwd.y_at(k), bwd.y_at(k));
        let mirrored = [b[0], -b[1], -b[2], b[3]];
        for (x, y) in f.iter().zip(mirrored) {
            assert!(
                (x - y).abs() < 1e-3 * e_fwd + 1e-13,
                "output {k}: {x} vs {y}"
            );
        }
    }
}

#[test]
fn bad_input_names_the_argument() {
    let f = |_t: f64, y: &[f64], out: &mut [f64]| -> RhsResult {
        out.copy_from_slice(y);
        Ok(())
    };
    let d = AdamsOptions::default;
    // (argument named, options, t0, y0, t_out)
    type Case = (&'static str, AdamsOptions, f64, Vec<f64>, Vec<f64>);
    let cases: Vec<Case> = vec![
        (
            "rtol",
            AdamsOptions { rtol: -1.0, ..d() },
            0.0,
            vec![1.0],
            vec![1.0],
        ),
        (
            "rtol",
            AdamsOptions {
                rtol: f64::NAN,
                ..d()
            },
            0.0,
            vec![1.0],
            vec![1.0],
        ),
        (
            "rtol",
            AdamsOptions { rtol: 1e-16, ..d() },
            0.0,
            vec![1.0],
            vec![1.0],
        ),
        (
            "rtol",
            AdamsOptions { rtol: 2.0, ..d() },
            0.0,
            vec![1.0],
            vec![1.0],
        ),
        (
            "atol",
            AdamsOptions {
                atol: Atol::Scalar(-1e-9),
                ..d()
            },
            0.0,
            vec![1.0],
            vec![1.0],
        ),
        (
            "atol",
            AdamsOptions {
                atol: Atol::Vector(vec![1e-9]),
                ..d()
            },
            0.0,
            vec![1.0, 2.0],
            vec![1.0],
        ),
        (
            "atol[1]",
            AdamsOptions {
                atol: Atol::Vector(vec![1e-9, f64::NAN]),
                ..d()
            },
            0.0,
            vec![1.0, 2.0],
            vec![1.0],
        ),
        (
            "max_order",
            AdamsOptions {
                max_order: 0,
                ..d()
            },
            0.0,
            vec![1.0],
            vec![1.0],
        ),
        (
            "max_order",
            AdamsOptions {
                max_order: 13,
                ..d()
            },
            0.0,
            vec![1.0],
            vec![1.0],
        ),
        (
            "first_step",
            AdamsOptions {
                first_step: Some(0.0),
                ..d()
            },
            0.0,
            vec![1.0],
            vec![1.0],
        ),
        (
            "first_step",
            AdamsOptions {
                first_step: Some(-1e-3),
                ..d()
            },
            0.0,
            vec![1.0],
            vec![1.0],
        ),
        (
            "max_step",
            AdamsOptions {
                max_step: 0.0,
                ..d()
            },
            0.0,
            vec![1.0],
            vec![1.0],
        ),
        (
            "max_step",
            AdamsOptions {
                max_step: f64::NAN,
                ..d()
            },
            0.0,
            vec![1.0],
            vec![1.0],
        ),
        (
            "min_step",
            AdamsOptions {
                min_step: -1.0,
                ..d()
            },
            0.0,
            vec![1.0],
            vec![1.0],
        ),
        (
            "min_step",
            AdamsOptions {
                min_step: 2.0,
                max_step: 1.0,
                ..d()
            },
            0.0,
            vec![1.0],
            vec![1.0],
        ),
        (
            "max_steps",
            AdamsOptions {
                max_steps: 0,
                ..d()
            },
            0.0,
            vec![1.0],
            vec![1.0],
        ),
        ("t0", d(), f64::INFINITY, vec![1.0], vec![1.0]),
        ("y0", d(), 0.0, vec![], vec![1.0]),
        ("y0[1]", d(), 0.0, vec![1.0, f64::NAN], vec![1.0]),
        ("t_out", d(), 0.0, vec![1.0], vec![]),
        ("t_out[1]", d(), 0.0, vec![1.0], vec![1.0, f64::NAN]),
        ("t_out[2]", d(), 0.0, vec![1.0], vec![1.0, 2.0, 1.5, 3.0]),
        // Outputs on both sides of t0.
        ("t_out[0]", d(), 0.0, vec![1.0], vec![-1.0, 1.0]),
        ("t_out[2]", d(), 0.0, vec![1.0], vec![-1.0, -2.0, 0.5, -3.0]),
    ];
    for (name, o, t0, y0, t_out) in cases {
        match solve_adams(f, t0, &y0, &t_out, &o) {
            Err(e) => {
                assert_eq!(e.argument(), Some(name), "{e}");
                let msg = e.to_string();
                assert!(msg.starts_with(name), "message should name {name}: {msg}");
                println!("{msg}");
            }
            Ok(_) => panic!("{name}: accepted {o:?} t0 = {t0} y0 = {y0:?} t_out = {t_out:?}"),
        }
    }
}

/// Every call of the right-hand side is counted, including the restarts after repeated failures.
#[test]
fn nfev_counts_every_call() {
    for (problem, rtol) in [
        ("kepler", 1e-3),
        ("kepler", 1e-9),
        ("stiff", 1e-5),
        ("logistic", 1e-7),
    ] {
        let mut calls = 0usize;
        let (sol, t_last) = match problem {
            "kepler" => {
                let rhs = |t: f64, y: &[f64], out: &mut [f64]| {
                    calls += 1;
                    kepler_rhs(t, y, out)
                };
                let t_out = linspace(0.0, 20.0, 5);
                (
                    solve_adams(
                        rhs,
                        0.0,
                        &kepler_exact(0.5, 0.0),
                        &t_out,
                        &opts(rtol, 1e-12),
                    ),
                    20.0,
                )
            }
            "stiff" => {
                let rhs = |t: f64, y: &[f64], out: &mut [f64]| {
                    calls += 1;
                    stiff(t, y, out)
                };
                (
                    solve_adams(rhs, 0.0, &[0.0], &[1.0], &opts(rtol, 1e-12)),
                    1.0,
                )
            }
            _ => {
                let rhs = |t: f64, y: &[f64], out: &mut [f64]| {
                    calls += 1;
                    logistic(t, y, out)
                };
                (
                    solve_adams(rhs, 0.0, &[0.01], &[8.0], &opts(rtol, 1e-12)),
                    8.0,
                )
            }
        };
        let sol = sol.unwrap();
        println!("{problem} rtol {rtol:e}: {calls} calls, {:?}", sol.stats);
        assert!(sol.success());
        assert_eq!(*sol.t.last().unwrap(), t_last);
        assert_eq!(sol.stats.nfev, calls, "{problem}");
        assert!(sol.stats.nfev > sol.stats.nsteps);
    }
}

/// `y' = -1000 (y - cos t)` on [0, 10]: the error test would allow steps ~0.1, stability holds
/// them near 1e-3. The answer is still accurate; the flag says why it was expensive. LSODE's
/// scheme is held there by corrector failures (3931 and 2932 of them, 21 835 and 25 740
/// evaluations); after a few hundred steps the stepper switches to the bounded P(EC)^2 scheme of
/// [`super::stiffness`], which finds `|lambda| = 1000` and keeps `h |lambda|` inside its interval
/// (measured: 17 199 and 16 096 evaluations).
#[test]
fn stiff_problem_is_reported_as_stability_limited() {
    for rtol in [1e-3, 1e-6] {
        let sol = solve_adams(
            stiff,
            0.0,
            &[0.0],
            &linspace(0.0, 10.0, 11),
            &opts(rtol, 1e-12),
        )
        .unwrap();
        println!("stiff rtol {rtol:e}: {:?}", sol.stats);
        assert!(sol.success());
        assert!(sol.stats.stability_limited);
        assert!(sol.stats.bounded_steps > sol.stats.nsteps / 2);
        assert!((sol.stats.rho - 1000.0).abs() < 1e-3, "{}", sol.stats.rho);
        assert!(sol.stats.nfev < 20_000);
        // h |lambda| stays of order 1.
        assert!(sol.stats.nsteps > 5000);
        let err = error_in_tolerances(&sol, stiff_exact, rtol, 1e-12);
        assert!(err < 10.0, "{err}");
    }
}

#[test]
fn non_stiff_problems_are_not_stability_limited() {
    for rtol in [1e-3, 1e-6, 1e-9] {
        let sol = solve_adams(
            kepler_rhs,
            0.0,
            &kepler_exact(0.5, 0.0),
            &[20.0],
            &opts(rtol, 1e-12),
        )
        .unwrap();
        assert!(
            !sol.stats.stability_limited,
            "kepler rtol {rtol:e}: {:?}",
            sol.stats
        );
        let sol = solve_adams(riccati, 0.0, &[1.0], &[10.0], &opts(rtol, 1e-12)).unwrap();
        assert!(
            !sol.stats.stability_limited,
            "riccati rtol {rtol:e}: {:?}",
            sol.stats
        );
        let sol = solve_adams(rotation, 0.0, &[1.0, 0.0], &[50.0], &opts(rtol, 1e-12)).unwrap();
        assert!(
            !sol.stats.stability_limited,
            "rotation rtol {rtol:e}: {:?}",
            sol.stats
        );
    }
}

#[test]
fn rhs_error_is_returned_with_its_time() {
    #[derive(Debug)]
    struct Boom;
    impl std::fmt::Display for Boom {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            write!(f, "boom")
        }
    }
    impl std::error::Error for Boom {}
    let rhs = |t: f64, y: &[f64], out: &mut [f64]| -> RhsResult {
        if t > 1.0 {
            return Err(Box::new(Boom));
        }
        out[0] = -y[0];
        Ok(())
    };
    match solve_adams(rhs, 0.0, &[1.0], &[0.5, 2.0], &opts(1e-6, 1e-12)) {
        Err(OdeError::Rhs { t, source }) => {
            assert!(t > 1.0 && t < 2.0, "t = {t}");
            assert_eq!(source.to_string(), "boom");
        }
        other => panic!("{other:?}"),
    }
    let rhs = |t: f64, y: &[f64], out: &mut [f64]| -> RhsResult {
        out[0] = if t > 1.0 { f64::NAN } else { -y[0] };
        Ok(())
    };
    match solve_adams(rhs, 0.0, &[1.0], &[2.0], &opts(1e-6, 1e-12)) {
        Err(OdeError::NonFinite {
            t, what, component, ..
        }) => {
            assert!(t > 1.0 && t < 2.0, "t = {t}");
            assert_eq!((what, component), ("derivative", 0));
        }
        other => panic!("{other:?}"),
    }
    // A non-finite derivative at t0 itself.
    let rhs = |_t: f64, _y: &[f64], out: &mut [f64]| -> RhsResult {
        out[0] = 1.0;
        out[1] = f64::INFINITY;
        Ok(())
    };
    match solve_adams(rhs, 0.0, &[1.0, 1.0], &[2.0], &opts(1e-6, 1e-12)) {
        Err(OdeError::NonFinite { t, component, .. }) => assert_eq!((t, component), (0.0, 1)),
        other => panic!("{other:?}"),
    }
}

/// `y' = y^2`, `y(0) = 1` blows up at t = 1: the run stops there with the outputs before it.
#[test]
fn singularity_stops_with_step_too_small() {
    let rhs = |_t: f64, y: &[f64], out: &mut [f64]| -> RhsResult {
        out[0] = y[0] * y[0];
        Ok(())
    };
    let t_out = [0.5, 0.9, 0.99, 1.5, 2.0];
    let sol = solve_adams(rhs, 0.0, &[1.0], &t_out, &opts(1e-8, 1e-12)).unwrap();
    println!("{:?}: {}", sol.status, sol.message);
    assert_eq!(sol.status, Status::StepTooSmall);
    assert_eq!(sol.t, vec![0.5, 0.9, 0.99]);
    assert_eq!(sol.y.len(), 3);
    // Errors grow like y^2 towards the pole: 100 within 1e-4 relative at rtol 1e-8.
    assert!((sol.y[2] - 100.0).abs() < 1e-2, "{}", sol.y[2]);
    assert!(sol.message.contains("t = 0.9999"), "{}", sol.message);
}

#[test]
fn max_steps_returns_the_outputs_reached() {
    let o = AdamsOptions {
        max_steps: 40,
        ..opts(1e-8, 1e-12)
    };
    let t_out = linspace(0.0, 20.0, 21);
    let sol = solve_adams(kepler_rhs, 0.0, &kepler_exact(0.5, 0.0), &t_out, &o).unwrap();
    assert_eq!(sol.status, Status::MaxStepsReached);
    assert!(!sol.success());
    assert_eq!(sol.stats.nsteps, 40);
    assert!(!sol.t.is_empty() && sol.t.len() < 21);
    assert_eq!(sol.y.len(), sol.t.len() * 4);
    assert_eq!(sol.t[..], t_out[..sol.t.len()]);
    assert!(sol.message.contains("max_steps"), "{}", sol.message);
}

#[test]
fn min_step_stops_a_stiff_run() {
    let o = AdamsOptions {
        min_step: 0.01,
        ..opts(1e-6, 1e-12)
    };
    let sol = solve_adams(stiff, 0.0, &[0.0], &linspace(0.0, 10.0, 11), &o).unwrap();
    println!("{:?}: {}", sol.status, sol.message);
    assert_eq!(sol.status, Status::StepTooSmall);
    assert!(sol.message.contains("min_step"));
}

#[test]
fn rhs_is_never_evaluated_beyond_the_last_output() {
    let t_end = 3.3;
    for stop in [true, false] {
        let mut t_max = f64::NEG_INFINITY;
        let rhs = |t: f64, y: &[f64], out: &mut [f64]| {
            t_max = t_max.max(t);
            kepler_rhs(t, y, out)
        };
        let o = AdamsOptions {
            stop_at_last_output: stop,
            ..opts(1e-6, 1e-12)
        };
        let sol = solve_adams(rhs, 0.0, &kepler_exact(0.5, 0.0), &[1.0, t_end], &o).unwrap();
        let err = error_in_tolerances(&sol, |t| kepler_exact(0.5, t).to_vec(), 1e-6, 1e-12);
        println!("stop {stop}: t_max = {t_max}, {err:.2} tolerances");
        if stop {
            assert_eq!(t_max, t_end);
        } else {
            // Without the stop the solver steps past and interpolates back.
            assert!(t_max > t_end);
        }
        assert!(err < 20.0);
    }
}

#[test]
fn order_and_step_limits_are_respected() {
    for max_order in [1, 2, 5, 12] {
        let o = AdamsOptions {
            max_order,
            ..opts(1e-10, 1e-14)
        };
        let sol = solve_adams(rotation, 0.0, &[1.0, 0.0], &[5.0], &o).unwrap();
        assert!(sol.success());
        assert!(sol.stats.max_order_used <= max_order);
        // A tight tolerance drives the order up to the cap, or to 6 and beyond without one.
        assert!(
            sol.stats.max_order_used >= max_order.min(6),
            "{max_order}: {:?}",
            sol.stats
        );
    }
    let o = AdamsOptions {
        max_step: 0.01,
        ..opts(1e-4, 1e-12)
    };
    let sol = solve_adams(rotation, 0.0, &[1.0, 0.0], &[5.0], &o).unwrap();
    assert!(sol.stats.nsteps >= 500);
    assert!(sol.stats.last_step <= 0.01);
}

#[test]
fn zero_weight_stops_the_run() {
    let rhs = |_t: f64, _y: &[f64], out: &mut [f64]| -> RhsResult {
        out[0] = 1.0;
        out[1] = 1.0;
        Ok(())
    };
    let o = AdamsOptions {
        atol: Atol::Vector(vec![1e-9, 0.0]),
        ..AdamsOptions::default()
    };
    let sol = solve_adams(rhs, 0.0, &[1.0, 0.0], &[0.0, 1.0], &o).unwrap();
    assert_eq!(sol.status, Status::ZeroErrorWeight);
    assert_eq!(sol.t, vec![0.0]);
    assert!(sol.message.contains("component 1"));
    // With a positive atol it runs; y = y0 + t exactly for an order >= 1 method.
    let sol = solve_adams(rhs, 0.0, &[1.0, 0.0], &[0.0, 1.0], &AdamsOptions::default()).unwrap();
    assert!(sol.success());
    assert!((sol.y_at(1)[1] - 1.0).abs() < 1e-14);
}

/// Steps per second on a 100-class fragmentation-like cascade (upper bidiagonal,
/// `y_i' = -k_i y_i + k_{i+1} y_{i+1}`), and the same right-hand side timed alone; best of five.
/// `cargo test --release -p dispmix-pbe --lib ode::tests::timing -- --ignored --nocapture`
#[test]
#[ignore]
fn timing() {
    use std::time::Instant;
    let n = 100;
    let k: Vec<f64> = (0..n).map(|i| 0.01 * (1 + i) as f64).collect();
    let rhs = |_t: f64, y: &[f64], out: &mut [f64]| -> RhsResult {
        for i in 0..n - 1 {
            out[i] = -k[i] * y[i] + k[i + 1] * y[i + 1];
        }
        out[n - 1] = -k[n - 1] * y[n - 1];
        Ok(())
    };
    let y0 = vec![1.0; n];
    let o = AdamsOptions {
        max_step: 1e-3,
        max_steps: 10_000_000,
        ..opts(1e-8, 1e-12)
    };
    let mut best = f64::INFINITY;
    let mut stats = OdeStats::default();
    for _ in 0..5 {
        let start = Instant::now();
        let sol = solve_adams(rhs, 0.0, &y0, &[200.0], &o).unwrap();
        best = best.min(start.elapsed().as_secs_f64());
        stats = sol.stats;
    }
    let mut out = vec![0.0; n];
    let mut rhs_best = f64::INFINITY;
    for _ in 0..5 {
        let start = Instant::now();
        for r in 0..stats.nfev {
            rhs(r as f64, &y0, &mut out).unwrap();
            std::hint::black_box(&mut out);
        }
        rhs_best = rhs_best.min(start.elapsed().as_secs_f64());
    }
    let per_step = best / stats.nsteps as f64;
    println!(
        "n = {n}: {} steps in {best:.3} s = {:.0} steps/s, {:.3} us/step of which RHS {:.3} us \
         ({} evaluations), orders up to {}",
        stats.nsteps,
        1.0 / per_step,
        per_step * 1e6,
        rhs_best / stats.nsteps as f64 * 1e6,
        stats.nfev,
        stats.max_order_used
    );
    for q in [5, 12] {
        let hist = vec![1e-3; (q + 1) * n];
        let mut nord = nordsieck::Nordsieck::from_history(0.0, 1e-3, n, &hist).unwrap();
        let reps = 200_000;
        let start = Instant::now();
        for _ in 0..reps {
            nord.predict(None);
            nord.retract(0.0);
        }
        let dt = start.elapsed().as_secs_f64() / (2 * reps) as f64;
        println!("Taylor shift at q = {q}, n = {n}: {:.3} us", dt * 1e6);
    }
}

/// The numbers do not depend on the number of threads: 49 157 decoupled decays
/// `y_i' = -k_i y_i` (three pieces and a bit of the parallel split of [`super::parallel`]),
/// solved on pools of one and three threads, give the same steps and outputs bit for bit.
#[test]
fn results_do_not_depend_on_the_thread_count() {
    let n = 3 * 16_384 + 5;
    let k: Vec<f64> = (0..n)
        .map(|i| 0.5 + 1.5 * ((i * 7919) % 1000) as f64 / 1000.0)
        .collect();
    let y0 = vec![1.0; n];
    let t_out = [0.5, 1.0, 2.0];
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let rhs = |_t: f64, y: &[f64], out: &mut [f64]| -> RhsResult {
                for ((o, v), ki) in out.iter_mut().zip(y).zip(&k) {
                    *o = -ki * v;
                }
                Ok(())
            };
            solve_adams(rhs, 0.0, &y0, &t_out, &opts(1e-7, 1e-12)).unwrap()
        })
    };
    let (one, three) = (run(1), run(3));
    println!("n = {n}: {:?}", one.stats);
    assert_eq!(one.stats, three.stats);
    assert!(one
        .y
        .iter()
        .zip(&three.y)
        .all(|(a, b)| a.to_bits() == b.to_bits()));
}

/// The split kernels compute what the plain ones do: 49 157 copies of `y' = -y^2` take the
/// steps of the single equation (each component does the same arithmetic, and the RMS norm of
/// equal entries is that entry up to the rounding of the sums) and give its outputs.
#[test]
fn split_kernels_match_the_single_equation() {
    let n = 3 * 16_384 + 5;
    let t_out = linspace(0.0, 10.0, 11);
    let o = opts(1e-8, 1e-14);
    let single = solve_adams(riccati, 0.0, &[1.0], &t_out, &o).unwrap();
    let rhs = |_t: f64, y: &[f64], out: &mut [f64]| -> RhsResult {
        for (o, v) in out.iter_mut().zip(y) {
            *o = -v * v;
        }
        Ok(())
    };
    let many = solve_adams(rhs, 0.0, &vec![1.0; n], &t_out, &o).unwrap();
    println!("single {:?}\nmany {:?}", single.stats, many.stats);
    assert_eq!(many.stats.nsteps, single.stats.nsteps);
    assert_eq!(many.stats.nfev, single.stats.nfev);
    for k in 0..t_out.len() {
        let y = many.y_at(k);
        assert!(
            y.iter().all(|v| v.to_bits() == y[0].to_bits()),
            "output {k}"
        );
        let s = single.y_at(k)[0];
        assert!(
            (y[0] - s).abs() <= 1e-12 * s.abs(),
            "output {k}: {} vs {s}",
            y[0]
        );
    }
}

/// The linear solves of the chord iteration for a dense `J(t, y)`: Gaussian elimination with
/// partial pivoting of `I - gamma J` at each setup.
struct DenseSolver<J: Fn(f64, &[f64], &mut [f64])> {
    n: usize,
    jacobian: J,
    rho: Option<f64>,
    /// The factors of `I - gamma J`, row-major, and the row permutation.
    lu: Vec<f64>,
    pivot: Vec<usize>,
}

impl<J: Fn(f64, &[f64], &mut [f64])> DenseSolver<J> {
    fn new(n: usize, jacobian: J, rho: Option<f64>) -> Self {
        DenseSolver {
            n,
            jacobian,
            rho,
            lu: vec![0.0; n * n],
            pivot: vec![0; n],
        }
    }
}

impl<J: Fn(f64, &[f64], &mut [f64])> LinearSolver for DenseSolver<J> {
    fn setup(&mut self, t: f64, y: &[f64], gamma: f64) -> RhsResult {
        let n = self.n;
        (self.jacobian)(t, y, &mut self.lu);
        for (k, v) in self.lu.iter_mut().enumerate() {
            *v = if k / n == k % n { 1.0 } else { 0.0 } - gamma * *v;
        }
        let a = &mut self.lu;
        for k in 0..n {
            let p = (k..n)
                .max_by(|&i, &j| a[i * n + k].abs().total_cmp(&a[j * n + k].abs()))
                .unwrap();
            if a[p * n + k] == 0.0 {
                return Err("singular iteration matrix".into());
            }
            self.pivot[k] = p;
            for j in 0..n {
                a.swap(k * n + j, p * n + j);
            }
            for i in k + 1..n {
                let m = a[i * n + k] / a[k * n + k];
                a[i * n + k] = m;
                for j in k + 1..n {
                    a[i * n + j] -= m * a[k * n + j];
                }
            }
        }
        Ok(())
    }

    fn solve(&mut self, b: &mut [f64]) -> RhsResult {
        let (n, a) = (self.n, &self.lu);
        for k in 0..n {
            b.swap(k, self.pivot[k]);
        }
        for i in 0..n {
            let s: f64 = (0..i).map(|j| a[i * n + j] * b[j]).sum();
            b[i] -= s;
        }
        for i in (0..n).rev() {
            let s: f64 = (i + 1..n).map(|j| a[i * n + j] * b[j]).sum();
            b[i] = (b[i] - s) / a[i * n + i];
        }
        Ok(())
    }

    fn spectral_radius(&self) -> Option<f64> {
        self.rho
    }
}

/// A full (not triangular) stiff linear system `y' = S D S^-1 y` with eigenvalues -0.5 ..= -1000
/// and its exact solution `S exp(D t) S^-1 y0`.
struct Similar {
    n: usize,
    a: Vec<f64>,
    s: Vec<f64>,
    d: Vec<f64>,
    /// `S^-1 y0`.
    c: Vec<f64>,
}

impl Similar {
    fn new(y0: &[f64]) -> Self {
        let d = vec![-0.5, -1.0, -3.0, -20.0, -200.0, -1000.0];
        let n = d.len();
        let s: Vec<f64> = (0..n * n)
            .map(|k| {
                let (i, j) = (k / n, k % n);
                if i == j {
                    1.0
                } else {
                    0.4 * ((1 + i * 7 + j * 3) as f64).sin()
                }
            })
            .collect();
        // S^-1 y0 with the dense solver at gamma = -1: I - (-1)(S - I) = S.
        let shifted: Vec<f64> = (0..n * n)
            .map(|k| s[k] - if k / n == k % n { 1.0 } else { 0.0 })
            .collect();
        let mut lu = DenseSolver::new(n, |_t, _y, j: &mut [f64]| j.copy_from_slice(&shifted), None);
        lu.setup(0.0, y0, -1.0).unwrap();
        let mut c = y0.to_vec();
        lu.solve(&mut c).unwrap();
        let mut inv = vec![0.0; n * n];
        for col in 0..n {
            let mut e = vec![0.0; n];
            e[col] = 1.0;
            lu.solve(&mut e).unwrap();
            for row in 0..n {
                inv[row * n + col] = e[row];
            }
        }
        let mut a = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                a[i * n + j] = (0..n).map(|k| s[i * n + k] * d[k] * inv[k * n + j]).sum();
            }
        }
        Similar { n, a, s, d, c }
    }

    fn rhs(&self, y: &[f64], out: &mut [f64]) {
        let n = self.n;
        for (i, o) in out.iter_mut().enumerate() {
            *o = (0..n).map(|j| self.a[i * n + j] * y[j]).sum();
        }
    }

    fn exact(&self, t: f64) -> Vec<f64> {
        let n = self.n;
        (0..n)
            .map(|i| {
                (0..n)
                    .map(|k| self.s[i * n + k] * (self.d[k] * t).exp() * self.c[k])
                    .sum()
            })
            .collect()
    }
}

/// The dense solver really inverts `I - gamma J` on the full system.
#[test]
fn dense_solver_inverts_the_iteration_matrix() {
    let sys = Similar::new(&[1.0; 6]);
    let n = sys.n;
    let mut solver = DenseSolver::new(n, |_t, _y, j: &mut [f64]| j.copy_from_slice(&sys.a), None);
    for gamma in [1e-3, 0.7, 50.0] {
        solver.setup(0.0, &[0.0; 6], gamma).unwrap();
        let b: Vec<f64> = (0..n).map(|i| (i as f64 + 0.5).sin()).collect();
        let mut x = b.clone();
        solver.solve(&mut x).unwrap();
        let mut ax = vec![0.0; n];
        sys.rhs(&x, &mut ax);
        let scale = 1.0 + gamma * 1000.0 * x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for i in 0..n {
            let back = x[i] - gamma * ax[i];
            assert!(
                (back - b[i]).abs() < 1e-12 * scale,
                "gamma {gamma}: {back} vs {}",
                b[i]
            );
        }
    }
}

/// With the chord iteration and a dense solve, the stiff full system is integrated to its
/// tolerance in a small multiple of the steps its slow modes need, the global error falls with
/// rtol, and the statistics add up: one solve per corrector evaluation, setups at most one per
/// step. Functional iteration needs `h 1000` of order 1 throughout.
#[test]
fn chord_iteration_on_a_stiff_full_system() {
    let y0 = [1.0, -0.5, 0.25, 2.0, 1.0, -1.0];
    let sys = Similar::new(&y0);
    let t_out = linspace(0.0, 20.0, 21);
    let rhs = |_t: f64, y: &[f64], out: &mut [f64]| {
        sys.rhs(y, out);
        Ok(())
    };
    let rtols = [1e-4, 1e-6, 1e-8, 1e-10];
    let mut errs = Vec::new();
    for &rtol in &rtols {
        let mut solver = DenseSolver::new(
            sys.n,
            |_t, _y, j: &mut [f64]| j.copy_from_slice(&sys.a),
            Some(1000.0),
        );
        let o = opts(rtol, 1e-12);
        let sol = solve_adams_newton(rhs, &mut solver, 0.0, &y0, &t_out, &o).unwrap();
        let functional = solve_adams(rhs, 0.0, &y0, &t_out, &o).unwrap();
        println!(
            "rtol {rtol:e}: chord {:?}\n  functional {:?}",
            sol.stats, functional.stats
        );
        assert!(sol.success(), "{}", sol.message);
        let s = &sol.stats;
        assert!(s.setups >= 1 && s.setups <= s.nsteps + s.nrejected + s.ncorrector_failures);
        assert!(s.solves >= s.nsteps && s.solves < s.nfev);
        assert_eq!(s.rho, 1000.0);
        assert!(s.nsteps * 3 < functional.stats.nsteps, "{} steps", s.nsteps);
        // In tolerances at the scale of the run (the solution decays 50 000-fold): the steps
        // are the error test's, so the global error is the accumulated local errors, as for
        // LSODE; the functional iteration's stability-bounded steps are far more accurate than
        // asked.
        let scale = rtol * 2.0 + 1e-12;
        let err = error_in_tolerances(&sol, |t| sys.exact(t), 0.0, 1.0) / scale;
        let err_functional = error_in_tolerances(&functional, |t| sys.exact(t), 0.0, 1.0) / scale;
        println!("  error {err:.2} tolerances, functional {err_functional:.2}");
        assert!(err < 20.0, "rtol {rtol:e}: {err} tolerances");
        errs.push(error_in_tolerances(&sol, |t| sys.exact(t), 0.0, 1.0));
    }
    println!(
        "chord errors {errs:?}, slope {:.3}",
        log_slope(&rtols, &errs)
    );
    for k in 1..errs.len() {
        assert!(errs[k] < errs[k - 1], "{errs:?}");
    }
    assert!((0.6..=1.4).contains(&log_slope(&rtols, &errs)));
}

/// Nonlinear problems with `J = df/dy` re-evaluated at each setup: the Riccati equation and the
/// stiff `y' = -1000 (y - cos t)` against their closed forms; without a spectral radius the
/// steps are the error test's alone.
#[test]
fn chord_iteration_on_nonlinear_and_stiff_scalar_problems() {
    for rtol in [1e-5, 1e-9] {
        let mut solver =
            DenseSolver::new(1, |_t, y: &[f64], j: &mut [f64]| j[0] = -2.0 * y[0], None);
        let sol = solve_adams_newton(
            riccati,
            &mut solver,
            0.0,
            &[1.0],
            &linspace(0.0, 10.0, 21),
            &opts(rtol, 1e-14),
        )
        .unwrap();
        let err = error_in_tolerances(&sol, |t| vec![1.0 / (1.0 + t)], rtol, 1e-14);
        println!(
            "riccati rtol {rtol:e}: {err:.2} tolerances, {:?}",
            sol.stats
        );
        assert!(sol.success() && err < 10.0, "{err}");
        assert_eq!(sol.stats.rho, 0.0);

        let mut solver = DenseSolver::new(
            1,
            |_t, _y: &[f64], j: &mut [f64]| j[0] = -1000.0,
            Some(1000.0),
        );
        let sol = solve_adams_newton(
            stiff,
            &mut solver,
            0.0,
            &[0.0],
            &linspace(0.0, 10.0, 11),
            &opts(rtol, 1e-12),
        )
        .unwrap();
        let err = error_in_tolerances(&sol, stiff_exact, rtol, 1e-12);
        println!("stiff rtol {rtol:e}: {err:.2} tolerances, {:?}", sol.stats);
        assert!(sol.success() && err < 10.0, "{err}");
        // Functional iteration: h |lambda| of order 1 throughout.
        let functional = solve_adams(
            stiff,
            0.0,
            &[0.0],
            &linspace(0.0, 10.0, 11),
            &opts(rtol, 1e-12),
        )
        .unwrap();
        assert!(
            2 * sol.stats.nsteps < functional.stats.nsteps,
            "{} steps, functional {}",
            sol.stats.nsteps,
            functional.stats.nsteps
        );
        assert!(!sol.stats.stability_limited && sol.stats.bounded_steps == 0);
    }
}
