//! Least-squares power law `y = C x^q` in log-log, with Student-t confidence intervals.

use super::student_t::student_t_quantile;
use crate::error::SdError;

/// A closed interval `[low, high]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    /// Lower end.
    pub low: f64,
    /// Upper end.
    pub high: f64,
}

impl Interval {
    /// Whether `v` lies in the interval (ends included).
    pub fn contains(&self, v: f64) -> bool {
        self.low <= v && v <= self.high
    }
}

/// The fit of `y = C x^q` by ordinary least squares of `ln y = ln C + q ln x`.
#[derive(Clone, Debug, PartialEq)]
pub struct PowerLawFit {
    /// Exponent `q`.
    pub exponent: f64,
    /// Prefactor `C`, in the units of `y` (for `x` dimensionless).
    pub prefactor: f64,
    /// Confidence interval of `q`: `q +- t_{m-2} se(q)`. `None` with two points (no residual
    /// degree of freedom).
    pub exponent_interval: Option<Interval>,
    /// Confidence interval of `C`: `exp(ln C +- t_{m-2} se(ln C))` (asymmetric about `C`).
    pub prefactor_interval: Option<Interval>,
    /// Confidence level of both intervals (e.g. 0.95).
    pub confidence: f64,
    /// Standard error of `q` (`None` with two points).
    pub exponent_std_error: Option<f64>,
    /// Standard error of `ln C`.
    pub log_prefactor_std_error: Option<f64>,
    /// Residual standard deviation in `ln y`, `sqrt(SSE / (m - 2))` (`None` with two points).
    pub log_residual_std: Option<f64>,
    /// Sum of squared residuals in `ln y`.
    pub sse: f64,
    /// Coefficient of determination in log-log (1 for an exact power law; 1 when `y` is
    /// constant and fitted exactly).
    pub r_squared: f64,
    /// Points fitted `m`.
    pub points: usize,
}

impl PowerLawFit {
    /// `C x^q`.
    pub fn eval(&self, x: f64) -> f64 {
        self.prefactor * x.powf(self.exponent)
    }
}

/// Checks that every point is positive and finite, naming the first that is not.
pub(crate) fn check_points(name: &str, points: &[(f64, f64)]) -> Result<(), SdError> {
    for (k, &(x, y)) in points.iter().enumerate() {
        if !(x > 0.0 && x.is_finite() && y > 0.0 && y.is_finite()) {
            return Err(SdError::invalid(
                format!("{name}[{k}]"),
                format!("needs x > 0 and y > 0, both finite, got ({x}, {y})"),
            ));
        }
    }
    Ok(())
}

/// Fits `y = C x^q` to `points` `(x, y)` by least squares in `ln y` against `ln x`:
///
/// ```text
/// q = S_xy / S_xx,   ln C = mean(ln y) - q mean(ln x),   s^2 = SSE / (m - 2),
/// se(q) = s / sqrt(S_xx),   se(ln C) = s sqrt(1/m + mean(ln x)^2 / S_xx)
/// ```
///
/// and the intervals `q +- t se(q)`, `exp(ln C +- t se(ln C))` with `t` the
/// `(1 + confidence)/2` quantile of Student's t with `m - 2` degrees of freedom: exact coverage
/// when the log-residuals are independent, normal and of equal variance.
///
/// Needs at least two distinct `x`, every `x` and `y` positive and finite, `confidence` in
/// `(0, 1)`.
pub fn fit_power_law(points: &[(f64, f64)], confidence: f64) -> Result<PowerLawFit, SdError> {
    check_points("points", points)?;
    if !(confidence > 0.0 && confidence < 1.0) {
        return Err(SdError::invalid(
            "confidence",
            format!("must be in (0, 1), got {confidence}"),
        ));
    }
    if points.len() < 2 {
        return Err(SdError::invalid(
            "points",
            format!("need at least two points, got {}", points.len()),
        ));
    }
    let m = points.len() as f64;
    let (xbar, ybar) = points.iter().fold((0.0, 0.0), |(sx, sy), &(x, y)| {
        (sx + x.ln() / m, sy + y.ln() / m)
    });
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for &(x, y) in points {
        let (dx, dy) = (x.ln() - xbar, y.ln() - ybar);
        sxx += dx * dx;
        sxy += dx * dy;
        syy += dy * dy;
    }
    // Relative to the spread of ln x, so that x values equal to rounding count as one.
    if sxx <= 1e-24 * m * (1.0 + xbar * xbar) {
        return Err(SdError::invalid(
            "points",
            "all x are equal: the exponent is undetermined",
        ));
    }
    let q = sxy / sxx;
    let ln_c = ybar - q * xbar;
    let sse: f64 = points
        .iter()
        .map(|&(x, y)| {
            let r = y.ln() - ln_c - q * x.ln();
            r * r
        })
        .sum();
    let r_squared = if syy > 0.0 { 1.0 - sse / syy } else { 1.0 };
    let dof = points.len() - 2;
    let (mut ei, mut ci, mut se_q, mut se_c, mut s_res) = (None, None, None, None, None);
    if dof > 0 {
        let s = (sse / dof as f64).sqrt();
        let sq = s / sxx.sqrt();
        let sc = s * (1.0 / m + xbar * xbar / sxx).sqrt();
        let t = student_t_quantile(0.5 * (1.0 + confidence), dof as f64)?;
        ei = Some(Interval {
            low: q - t * sq,
            high: q + t * sq,
        });
        ci = Some(Interval {
            low: (ln_c - t * sc).exp(),
            high: (ln_c + t * sc).exp(),
        });
        (se_q, se_c, s_res) = (Some(sq), Some(sc), Some(s));
    }
    Ok(PowerLawFit {
        exponent: q,
        prefactor: ln_c.exp(),
        exponent_interval: ei,
        prefactor_interval: ci,
        confidence,
        exponent_std_error: se_q,
        log_prefactor_std_error: se_c,
        log_residual_std: s_res,
        sse,
        r_squared,
        points: points.len(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// The Rg/a values of the paper's sizes with the default fractal law.
    fn radii() -> Vec<f64> {
        [12.0, 24.0, 48.0, 96.0, 192.0, 384.0]
            .iter()
            .map(|n: &f64| (n / 1.68).powf(1.0 / 2.3))
            .collect()
    }

    #[test]
    fn recovers_noise_free_power_laws_exactly() {
        for (c, q) in [(2.0e5, -0.875), (3.3e4, -1.0), (1.0, 0.5), (7.0e-3, 2.0)] {
            let pts: Vec<(f64, f64)> = radii().iter().map(|&x| (x, c * x.powf(q))).collect();
            let fit = fit_power_law(&pts, 0.95).unwrap();
            assert!((fit.exponent - q).abs() < 1e-12, "{fit:?}");
            assert!((fit.prefactor / c - 1.0).abs() < 1e-12, "{fit:?}");
            assert!((fit.r_squared - 1.0).abs() < 1e-12);
            let iv = fit.exponent_interval.unwrap();
            assert!(iv.high - iv.low < 1e-10, "{iv:?}");
            assert!((fit.eval(3.0) / (c * 3f64.powf(q)) - 1.0).abs() < 1e-12);
        }
        // Two points: exact line, no interval.
        let fit = fit_power_law(&[(2.0, 8.0), (4.0, 2.0)], 0.95).unwrap();
        assert!((fit.exponent + 2.0).abs() < 1e-14 && (fit.prefactor - 32.0).abs() < 1e-12);
        assert!(fit.exponent_interval.is_none() && fit.prefactor_interval.is_none());
    }

    /// A standard normal variate by Box-Muller.
    fn normal(rng: &mut ChaCha8Rng) -> f64 {
        let u1: f64 = 1.0 - rng.random::<f64>();
        let u2: f64 = rng.random::<f64>();
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }

    /// Over 1000 seeded noisy data sets (six sizes, two structures each, 15 % log-normal
    /// scatter) the 95 % intervals of q and C cover the true values in 95 % of trials, within
    /// three binomial standard deviations (0.7 % each).
    #[test]
    fn intervals_cover_the_true_values_at_their_level() {
        let (c, q, noise) = (2.0e5, -0.875, 0.15);
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let trials = 1000;
        let (mut cover_q, mut cover_c) = (0, 0);
        for _ in 0..trials {
            let pts: Vec<(f64, f64)> = radii()
                .iter()
                .flat_map(|&x| [x, x])
                .map(|x| (x, c * x.powf(q) * (noise * normal(&mut rng)).exp()))
                .collect();
            let fit = fit_power_law(&pts, 0.95).unwrap();
            cover_q += fit.exponent_interval.unwrap().contains(q) as usize;
            cover_c += fit.prefactor_interval.unwrap().contains(c) as usize;
        }
        for (name, k) in [("q", cover_q), ("C", cover_c)] {
            let f = k as f64 / trials as f64;
            assert!((0.929..=0.971).contains(&f), "coverage of {name}: {f}");
        }
    }

    /// With three points, the t quantile (12.7 for one degree of freedom) and not the normal one
    /// must set the width: a normal-quantile interval would cover far less than 95 %.
    #[test]
    fn small_samples_use_the_t_quantile() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let mut covered = 0;
        for _ in 0..1000 {
            let pts: Vec<(f64, f64)> = [1.0, 2.0, 4.0]
                .iter()
                .map(|&x: &f64| (x, x.powf(1.5) * (0.2 * normal(&mut rng)).exp()))
                .collect();
            let fit = fit_power_law(&pts, 0.95).unwrap();
            covered += fit.exponent_interval.unwrap().contains(1.5) as usize;
        }
        let f = covered as f64 / 1000.0;
        assert!((0.929..=0.971).contains(&f), "coverage {f}");
    }

    #[test]
    fn bad_input_names_the_point() {
        let err = fit_power_law(&[(1.0, 1.0), (2.0, -1.0), (3.0, 1.0)], 0.95).unwrap_err();
        assert!(err.to_string().starts_with("points[1]"), "{err}");
        assert!(fit_power_law(&[(2.0, 1.0), (2.0, 3.0)], 0.95).is_err());
        assert!(fit_power_law(&[(2.0, 1.0)], 0.95).is_err());
        let err = fit_power_law(&[(1.0, 1.0), (2.0, 3.0)], 1.0).unwrap_err();
        assert!(err.to_string().starts_with("confidence"), "{err}");
    }
}
