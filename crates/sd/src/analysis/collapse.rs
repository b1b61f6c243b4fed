//! The collapse of `Fr = sigma_cr / (A_H / a^3)` onto one curve of `Rg/a` (paper eq. 11, Fig. 8).

use super::power_law::{check_points, fit_power_law, PowerLawFit};
use super::student_t::f_survival;
use crate::error::SdError;

/// Critical stresses of one Hamaker constant.
#[derive(Clone, Debug, PartialEq)]
pub struct HamakerGroup {
    /// Hamaker constant `A_H`, J.
    pub hamaker: f64,
    /// `(Rg/a, sigma_cr in Pa)` of every run that broke.
    pub points: Vec<(f64, f64)>,
}

/// How well `Fr(Rg/a)` of all Hamaker constants falls on one power law.
#[derive(Clone, Debug, PartialEq)]
pub struct FrCollapse {
    /// `Fr = C_Fr (Rg/a)^q` fitted to every point of every group.
    pub pooled: PowerLawFit,
    /// Per group, in the order given: the factor `exp(mean log-residual)` by which the group's
    /// `Fr` lies above the pooled curve (1 for a perfect collapse; `NaN` for an empty group).
    pub group_offsets: Vec<f64>,
    /// Residual standard deviation in `ln Fr` of the pooled fit.
    pub rms_pooled: f64,
    /// Residual standard deviation in `ln Fr` with a separate line per group (`NaN` when the
    /// separate fits have no residual degree of freedom).
    pub rms_separate: f64,
    /// Extra-sum-of-squares F statistic of "one line for all groups" against "one line per
    /// group": `((SSE_pooled - SSE_sep) / (2G - 2)) / (SSE_sep / (m - 2G))`. `None` with one
    /// group or no residual degree of freedom.
    pub f_statistic: Option<f64>,
    /// `P(F > f_statistic)`: a small value says the groups do not collapse onto one curve
    /// (given normal log-residuals).
    pub p_value: Option<f64>,
    /// Groups with at least two distinct `Rg/a`, those fitted separately.
    pub groups_fitted: usize,
}

/// `Fr = sigma_cr a^3 / A_H` for each point of a group (`radius` a in m).
pub fn fragmentation_numbers(group: &HamakerGroup, radius: f64) -> Vec<(f64, f64)> {
    let scale = radius.powi(3) / group.hamaker;
    group.points.iter().map(|&(r, s)| (r, s * scale)).collect()
}

/// Fits `Fr = C_Fr (Rg/a)^q` through every group at once (`radius` a in m) and measures the
/// collapse: the offset of each group from the common curve, the residual scatter pooled and
/// per group, and the F test of one curve against one per group.
pub fn fr_collapse(
    groups: &[HamakerGroup],
    radius: f64,
    confidence: f64,
) -> Result<FrCollapse, SdError> {
    if !(radius > 0.0 && radius.is_finite()) {
        return Err(SdError::invalid(
            "radius",
            format!("must be positive and finite, got {radius}"),
        ));
    }
    for (g, group) in groups.iter().enumerate() {
        if !(group.hamaker > 0.0 && group.hamaker.is_finite()) {
            return Err(SdError::invalid(
                format!("groups[{g}].hamaker"),
                format!("must be positive and finite, got {}", group.hamaker),
            ));
        }
        check_points(&format!("groups[{g}].points"), &group.points)?;
    }
    let per_group: Vec<Vec<(f64, f64)>> = groups
        .iter()
        .map(|g| fragmentation_numbers(g, radius))
        .collect();
    let all: Vec<(f64, f64)> = per_group.iter().flatten().copied().collect();
    let pooled = fit_power_law(&all, confidence)?;
    let residual = |&(x, y): &(f64, f64)| y.ln() - pooled.prefactor.ln() - pooled.exponent * x.ln();
    let group_offsets = per_group
        .iter()
        .map(|pts| {
            let mean = pts.iter().map(residual).sum::<f64>() / pts.len() as f64;
            mean.exp()
        })
        .collect();
    // Separate lines: groups with two distinct radii get their own; a group with one radius
    // (or one point) is fitted exactly by its mean and costs one parameter.
    let (mut sse_sep, mut params_sep, mut fitted) = (0.0, 0usize, 0usize);
    for pts in per_group.iter().filter(|p| !p.is_empty()) {
        match fit_power_law(pts, confidence) {
            Ok(f) => {
                sse_sep += f.sse;
                params_sep += 2;
                fitted += 1;
            }
            Err(_) => {
                let mean = pts.iter().map(|p| p.1.ln()).sum::<f64>() / pts.len() as f64;
                sse_sep += pts.iter().map(|p| (p.1.ln() - mean).powi(2)).sum::<f64>();
                params_sep += 1;
            }
        }
    }
    let m = all.len();
    let rms_pooled = if m > 2 {
        (pooled.sse / (m - 2) as f64).sqrt()
    } else {
        f64::NAN
    };
    let (rms_separate, f_statistic, p_value) = if m > params_sep && params_sep > 2 {
        let dof_sep = (m - params_sep) as f64;
        let extra = (params_sep - 2) as f64;
        // Sums of squares at the level of rounding in ln Fr count as zero.
        let max_log = all.iter().map(|p| p.1.ln().abs()).fold(0.0, f64::max);
        let rounding = m as f64 * (1e-12 * (1.0 + max_log)).powi(2);
        let f = if sse_sep > rounding {
            ((pooled.sse - sse_sep).max(0.0) / extra) / (sse_sep / dof_sep)
        } else if pooled.sse > rounding {
            f64::INFINITY
        } else {
            0.0
        };
        (
            (sse_sep / dof_sep).sqrt(),
            Some(f),
            Some(f_survival(f, extra, dof_sep)),
        )
    } else {
        (f64::NAN, None, None)
    };
    Ok(FrCollapse {
        pooled,
        group_offsets,
        rms_pooled,
        rms_separate,
        f_statistic,
        p_value,
        groups_fitted: fitted,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const A: f64 = 100e-9;
    const HAMAKER: [f64; 3] = [0.966e-20, 9.66e-20, 22.8e-20];

    fn group(hamaker: f64, fr: impl Fn(f64) -> f64) -> HamakerGroup {
        let scale = hamaker / A.powi(3);
        HamakerGroup {
            hamaker,
            points: [2.3, 3.4, 5.0, 7.3, 10.6]
                .iter()
                .flat_map(|&x| [(x, x * 1.01)])
                .flat_map(|(x1, x2)| [(x1, scale * fr(x1)), (x2, scale * fr(x2))])
                .collect(),
        }
    }

    /// sigma_cr proportional to A_H: a perfect collapse, the law recovered exactly.
    #[test]
    fn exact_scaling_collapses_perfectly() {
        let groups: Vec<_> = HAMAKER
            .iter()
            .map(|&h| group(h, |x| 9.57e3 * x.powf(-0.875)))
            .collect();
        let c = fr_collapse(&groups, A, 0.95).unwrap();
        assert!((c.pooled.exponent + 0.875).abs() < 1e-12, "{c:?}");
        assert!((c.pooled.prefactor / 9.57e3 - 1.0).abs() < 1e-12);
        for off in &c.group_offsets {
            assert!((off - 1.0).abs() < 1e-12);
        }
        assert!(c.rms_pooled < 1e-12);
        assert_eq!(c.groups_fitted, 3);
        assert_eq!(c.f_statistic, Some(0.0));
        assert_eq!(c.p_value, Some(1.0));
    }

    /// A group whose Fr is twice the others' shows an offset and a failed F test.
    #[test]
    fn a_shifted_group_is_detected() {
        let wiggle = |x: f64| 1.0 + 0.02 * (7.0 * x).sin();
        let groups = vec![
            group(HAMAKER[0], |x| 2.0 * 9.57e3 * x.powf(-0.875) * wiggle(x)),
            group(HAMAKER[1], |x| 9.57e3 * x.powf(-0.875) * wiggle(x + 1.0)),
            group(HAMAKER[2], |x| 9.57e3 * x.powf(-0.875) * wiggle(x + 2.0)),
        ];
        let c = fr_collapse(&groups, A, 0.95).unwrap();
        let ratio = c.group_offsets[0] / c.group_offsets[1];
        assert!((ratio - 2.0).abs() < 0.05, "{c:?}");
        assert!(c.rms_pooled > 10.0 * c.rms_separate);
        assert!(c.p_value.unwrap() < 1e-6, "{c:?}");
    }

    #[test]
    fn bad_groups_are_named() {
        let mut g = group(HAMAKER[0], |x| x);
        g.hamaker = -1.0;
        let err = fr_collapse(&[g], A, 0.95).unwrap_err().to_string();
        assert!(err.starts_with("groups[0].hamaker"), "{err}");
        let mut g = group(HAMAKER[0], |x| x);
        g.points[3].1 = f64::NAN;
        let err = fr_collapse(&[g], A, 0.95).unwrap_err().to_string();
        assert!(err.starts_with("groups[0].points[3]"), "{err}");
        assert!(fr_collapse(&[group(1e-20, |x| x)], 0.0, 0.95).is_err());
    }
}
