//! Student's t and Fisher's F distributions, through the regularised incomplete beta function:
//! the quantiles behind the confidence intervals of [`super::fit_power_law`] and the p-value of
//! the collapse test in [`super::fr_collapse`].
//!
//! - `ln Gamma` by the Lanczos approximation (g = 7, nine terms; relative error about 1e-15 for
//!   positive arguments).
//! - `I_x(a, b)` by its continued fraction (Abramowitz & Stegun 26.5.8), evaluated with the
//!   modified Lentz method, on the side `x < (a + 1)/(a + b + 2)` where it converges fast and by
//!   the symmetry `I_x(a, b) = 1 - I_{1-x}(b, a)` otherwise.
//! - Student's t with `nu` degrees of freedom: `P(T <= t) = 1 - I_{nu/(nu+t^2)}(nu/2, 1/2) / 2`
//!   for `t >= 0` (A&S 26.7.1 with 26.5.27).
//! - Fisher's F with `(d1, d2)` degrees of freedom: `P(F > f) = I_{d2/(d2 + d1 f)}(d2/2, d1/2)`
//!   (A&S 26.6.2).

use crate::error::SdError;

/// Lanczos coefficients for g = 7, n = 9.
const LANCZOS: [f64; 9] = [
    0.999_999_999_999_809_9,
    676.520_368_121_885_1,
    -1_259.139_216_722_402_8,
    771.323_428_777_653_1,
    -176.615_029_162_140_6,
    12.507_343_278_686_905,
    -0.138_571_095_265_720_12,
    9.984_369_578_019_572e-6,
    1.505_632_735_149_311_6e-7,
];

/// `ln Gamma(x)` for `x > 0`.
pub fn ln_gamma(x: f64) -> f64 {
    if x < 0.5 {
        // Reflection: Gamma(x) Gamma(1 - x) = pi / sin(pi x).
        let pi = std::f64::consts::PI;
        return (pi / (pi * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let t = x + 7.5;
    let mut sum = LANCZOS[0];
    for (k, c) in LANCZOS.iter().enumerate().skip(1) {
        sum += c / (x + k as f64);
    }
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + sum.ln()
}

/// The continued fraction of `I_x(a, b)` (A&S 26.5.8), modified Lentz.
fn beta_continued_fraction(x: f64, a: f64, b: f64) -> f64 {
    const TINY: f64 = 1e-300;
    let mut c = 1.0;
    let mut d = 1.0 - (a + b) * x / (a + 1.0);
    if d.abs() < TINY {
        d = TINY;
    }
    d = 1.0 / d;
    let mut h = d;
    for m in 1..=10_000 {
        let m = m as f64;
        // Even step d_{2m}, then odd step d_{2m+1}.
        for coef in [
            m * (b - m) * x / ((a + 2.0 * m - 1.0) * (a + 2.0 * m)),
            -(a + m) * (a + b + m) * x / ((a + 2.0 * m) * (a + 2.0 * m + 1.0)),
        ] {
            d = 1.0 + coef * d;
            if d.abs() < TINY {
                d = TINY;
            }
            c = 1.0 + coef / c;
            if c.abs() < TINY {
                c = TINY;
            }
            d = 1.0 / d;
            h *= d * c;
        }
        if (d * c - 1.0).abs() < 1e-16 {
            break;
        }
    }
    h
}

/// The regularised incomplete beta function `I_x(a, b)`, `a, b > 0`, `x` in `[0, 1]`.
pub fn incomplete_beta(x: f64, a: f64, b: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let ln_front = ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * (1.0 - x).ln();
    let front = ln_front.exp();
    if x < (a + 1.0) / (a + b + 2.0) {
        front * beta_continued_fraction(x, a, b) / a
    } else {
        1.0 - front * beta_continued_fraction(1.0 - x, b, a) / b
    }
}

/// `P(T <= t)` for Student's t with `nu > 0` degrees of freedom.
pub fn student_t_cdf(t: f64, nu: f64) -> f64 {
    let tail = 0.5 * incomplete_beta(nu / (nu + t * t), 0.5 * nu, 0.5);
    if t >= 0.0 {
        1.0 - tail
    } else {
        tail
    }
}

/// The quantile `t` with `P(T <= t) = p` of Student's t with `nu > 0` degrees of freedom,
/// `p` in `(0, 1)`. Bisection on the monotone cdf to rounding (about 1e-13 relative).
pub fn student_t_quantile(p: f64, nu: f64) -> Result<f64, SdError> {
    if !(p > 0.0 && p < 1.0) {
        return Err(SdError::invalid(
            "p",
            format!("probability must be in (0, 1), got {p}"),
        ));
    }
    if !(nu > 0.0 && nu.is_finite()) {
        return Err(SdError::invalid(
            "nu",
            format!("degrees of freedom must be positive and finite, got {nu}"),
        ));
    }
    if p < 0.5 {
        return Ok(-student_t_quantile(1.0 - p, nu)?);
    }
    // Bracket [0, hi], then bisect.
    let mut hi = 1.0;
    while student_t_cdf(hi, nu) < p {
        hi *= 2.0;
        if hi > 1e300 {
            return Ok(f64::INFINITY);
        }
    }
    let mut lo = 0.0;
    for _ in 0..2_000 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if student_t_cdf(mid, nu) < p {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(0.5 * (lo + hi))
}

/// `P(F > f)` for Fisher's F with `(d1, d2)` degrees of freedom, `f >= 0`.
pub fn f_survival(f: f64, d1: f64, d2: f64) -> f64 {
    if f <= 0.0 {
        return 1.0;
    }
    if f.is_infinite() {
        return 0.0;
    }
    incomplete_beta(d2 / (d2 + d1 * f), 0.5 * d2, 0.5 * d1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ln_gamma_matches_factorials_and_half_integers() {
        let mut fact = 1.0f64;
        for n in 1..30 {
            // Gamma(n + 1) = n!
            fact *= n as f64;
            let rel = (ln_gamma(n as f64 + 1.0) - fact.ln()).abs() / fact.ln().max(1.0);
            assert!(rel < 1e-13, "n = {n}: {rel}");
        }
        let sqrt_pi = std::f64::consts::PI.sqrt();
        assert!((ln_gamma(0.5) - sqrt_pi.ln()).abs() < 1e-14);
        assert!((ln_gamma(1.5) - (0.5 * sqrt_pi).ln()).abs() < 1e-14);
    }

    /// `I_x(a, 1) = x^a` and `I_x(1, b) = 1 - (1 - x)^b` exactly.
    #[test]
    fn incomplete_beta_matches_closed_forms() {
        for &x in &[1e-6, 0.1, 0.37, 0.5, 0.8, 0.999] {
            for &a in &[0.5, 1.0, 2.5, 7.0, 30.0] {
                let got = incomplete_beta(x, a, 1.0);
                assert!((got - x.powf(a)).abs() < 1e-13, "x {x} a {a}: {got}");
                let got = incomplete_beta(x, 1.0, a);
                let want = 1.0 - (1.0 - x).powf(a);
                assert!((got - want).abs() < 1e-13, "x {x} b {a}: {got}");
            }
        }
    }

    /// nu = 1 (Cauchy) and nu = 2 have closed-form cdf and quantile.
    #[test]
    fn t_distribution_matches_closed_forms() {
        let pi = std::f64::consts::PI;
        for &t in &[-30.0f64, -2.0, -0.3, 0.0, 0.7, 1.0, 5.0, 100.0] {
            let cauchy = 0.5 + t.atan() / pi;
            assert!((student_t_cdf(t, 1.0) - cauchy).abs() < 1e-14, "t {t}");
            let nu2 = 0.5 + t / (2.0 * (2.0 + t * t).sqrt());
            assert!((student_t_cdf(t, 2.0) - nu2).abs() < 1e-14, "t {t}");
        }
        for &p in &[0.01, 0.2, 0.5, 0.9, 0.975, 0.999] {
            let cauchy = (pi * (p - 0.5)).tan();
            let got = student_t_quantile(p, 1.0).unwrap();
            assert!(
                (got - cauchy).abs() < 1e-10 * cauchy.abs().max(1.0),
                "p {p}"
            );
            let nu2 = (2.0 * p - 1.0) * (2.0 / (4.0 * p * (1.0 - p))).sqrt();
            let got = student_t_quantile(p, 2.0).unwrap();
            assert!((got - nu2).abs() < 1e-10 * nu2.abs().max(1.0), "p {p}");
        }
    }

    /// Tabulated two-sided 95 % points, and the normal limit 1.959964 for large nu.
    #[test]
    fn t_quantiles_match_tables() {
        for (nu, want) in [
            (3.0, 3.182_446_305_284_263),
            (10.0, 2.228_138_851_986_273),
            (30.0, 2.042_272_456_301_238),
            (1e7, 1.959_964_1),
        ] {
            let got = student_t_quantile(0.975, nu).unwrap();
            assert!((got - want).abs() < 1e-6, "nu {nu}: {got} vs {want}");
        }
        assert!(student_t_quantile(1.0, 3.0).is_err());
        assert!(student_t_quantile(0.5, 0.0).is_err());
    }

    /// F(1, d2) is the square of t(d2): P(F > t^2) = 2 P(T > t).
    #[test]
    fn f_survival_is_consistent_with_t() {
        for &d2 in &[1.0, 4.0, 17.0] {
            for &t in &[0.3, 1.0, 2.5] {
                let two_sided = 2.0 * (1.0 - student_t_cdf(t, d2));
                assert!((f_survival(t * t, 1.0, d2) - two_sided).abs() < 1e-13);
            }
        }
        assert_eq!(f_survival(0.0, 2.0, 3.0), 1.0);
        assert_eq!(f_survival(f64::INFINITY, 2.0, 3.0), 0.0);
    }
}
