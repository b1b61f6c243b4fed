//! Flow parameters: rheology, iteration control.

use crate::error::{check_count, check_positive, FlowError};

/// Which sparse factorisation preconditions the coupled velocity-pressure system (see
/// [`linear`](super::linear)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Factorisation {
    /// `LDL^T` of the symmetric part of the sign-flipped matrix, AMD ordering: an approximate
    /// inverse with several times less fill than the LU.
    SymmetricLdlt,
    /// The same `LDL^T` computed and applied in single precision (`f32`): half the memory
    /// traffic of the triangular solves that dominate an iteration, and a faster factorisation.
    /// Only the preconditioner is single: residuals, iterates and the mass projection stay in
    /// `f64`, so the converged solution is the same to the solver tolerance. The default.
    #[default]
    SymmetricLdltSingle,
    /// Sparse LU with partial pivoting of the matrix itself (COLAMD ordering): exact, costlier.
    Lu,
}

/// Power-law fluid and solver settings.
#[derive(Debug, Clone, PartialEq)]
pub struct FlowParams {
    /// Consistency `k` of `mu = k gdot^(n-1)`, Pa s^n (default 5.8e4, the paper's Table 1).
    pub consistency: f64,
    /// Power-law index `n`, in (0, 2] (default 0.4).
    pub power_law_index: f64,
    /// Regularising shear rate of the viscosity law, 1/s (default 1e-2): caps
    /// `mu <= k gdot_min^(n-1)` where the fluid is at rest (stagnation points); see
    /// [`FlowParams::viscosity`].
    pub shear_rate_min: f64,
    /// Shear rate above which the viscosity stops falling, 1/s (default 1e5).
    pub shear_rate_max: f64,
    /// Density, kg/m^3 (default 1000); enters only the transient mode.
    pub density: f64,
    /// Relative change of velocity and pressure between two Picard iterations below which the
    /// solve has converged (default 1e-6; the discretisation error is 1e-3 or more).
    pub tolerance: f64,
    /// Most Picard iterations per solve (default 200).
    pub max_iterations: usize,
    /// Depth of the Anderson acceleration of the Picard iteration; 0 is plain Picard (default 5).
    pub anderson_depth: usize,
    /// Scale of the Rhie-Chow pressure stabilisation (default 1).
    pub stabilisation: f64,
    /// Cap `psi` on the deferred non-orthogonal correction, `|k| <= psi |s|`: faces up to
    /// `atan(psi)` of non-orthogonality are fully corrected, worse ones partly, which keeps the
    /// deferred iteration contractive on the thin, oblique cells of the tip gap and its sliding
    /// interface (OpenFOAM's "limited" schemes play the same role). Default 1 (45 degrees).
    pub non_orthogonal_limit: f64,
    /// The LU factors are renewed when the relative change shrinks by less than this factor per
    /// iteration (default 0.95), or earlier when a new factorisation is expected to save time
    /// (see [`FlowParams::factor_cost`]); 0 refactorises every iteration (plain Picard).
    pub refactor_ratio: f64,
    /// Cost of a numeric factorisation in units of one iteration with the current factors, for
    /// the refactorisation decision (default 15). A factorisation takes as long as 4-6
    /// iterations at 20k-181k cells, but the savings the model expects from fresh factors are
    /// optimistic: with the envelope rates of session 9, 15 gave the least work at 181k cells
    /// for n = 0.2, 0.4 and 0.8 (10 refactorises more at n = 0.2, 20 iterates more at n = 0.4;
    /// see docs/flow-performance.md). A fixed model rather than measured wall-clock times, so that
    /// the iteration path, hence every number, is the same from run to run and whatever the
    /// machine's load.
    pub factor_cost: f64,
    /// The factorisation that preconditions the linear solves (default
    /// [`Factorisation::SymmetricLdltSingle`]).
    pub factorisation: Factorisation,
}

impl Default for FlowParams {
    fn default() -> Self {
        Self {
            consistency: 5.8e4,
            power_law_index: 0.4,
            shear_rate_min: 1e-2,
            shear_rate_max: 1e5,
            density: 1000.0,
            tolerance: 1e-6,
            max_iterations: 200,
            anderson_depth: 5,
            stabilisation: 1.0,
            non_orthogonal_limit: 1.0,
            refactor_ratio: 0.95,
            factor_cost: 15.0,
            factorisation: Factorisation::SymmetricLdltSingle,
        }
    }
}

impl FlowParams {
    /// Checks every field, naming the first bad one and its range.
    pub fn validate(&self) -> Result<(), FlowError> {
        check_positive("consistency", self.consistency)?;
        let n = self.power_law_index;
        if !(n.is_finite() && n > 0.0 && n <= 2.0) {
            return Err(FlowError::invalid(
                "power_law_index",
                format!("must lie in (0, 2], got {n}"),
            ));
        }
        check_positive("shear_rate_min", self.shear_rate_min)?;
        check_positive("shear_rate_max", self.shear_rate_max)?;
        if self.shear_rate_max <= self.shear_rate_min {
            return Err(FlowError::invalid(
                "shear_rate_max",
                format!(
                    "must exceed shear_rate_min = {}, got {}",
                    self.shear_rate_min, self.shear_rate_max
                ),
            ));
        }
        check_positive("density", self.density)?;
        check_positive("tolerance", self.tolerance)?;
        check_count("max_iterations", self.max_iterations, 1)?;
        if self.anderson_depth > 20 {
            return Err(FlowError::invalid(
                "anderson_depth",
                format!("must lie in 0..=20, got {}", self.anderson_depth),
            ));
        }
        check_positive("stabilisation", self.stabilisation)?;
        if !(self.refactor_ratio >= 0.0 && self.refactor_ratio <= 1.0) {
            return Err(FlowError::invalid(
                "refactor_ratio",
                format!("must lie in [0, 1], got {}", self.refactor_ratio),
            ));
        }
        if !(self.factor_cost >= 0.0 && self.factor_cost.is_finite()) {
            return Err(FlowError::invalid(
                "factor_cost",
                format!("must be finite and >= 0, got {}", self.factor_cost),
            ));
        }
        if !(self.non_orthogonal_limit >= 0.0 && self.non_orthogonal_limit.is_finite()) {
            return Err(FlowError::invalid(
                "non_orthogonal_limit",
                format!("must be finite and >= 0, got {}", self.non_orthogonal_limit),
            ));
        }
        Ok(())
    }

    /// Viscosity `mu = k (gdot^2 + gdot_min^2)^((n-1)/2)` with `gdot <= gdot_max`, Pa s: the
    /// power law for `gdot >> gdot_min` (relative deviation `(1-n) gdot_min^2 / (2 gdot^2)`),
    /// bounded by `k gdot_min^(n-1)` at rest. The smooth bound, rather than a clamp, keeps the
    /// Picard map differentiable where the flow stagnates, which the Anderson acceleration needs.
    #[inline]
    pub fn viscosity(&self, shear_rate: f64) -> f64 {
        if self.power_law_index == 1.0 {
            return self.consistency;
        }
        let g = shear_rate.min(self.shear_rate_max);
        let g2 = g * g + self.shear_rate_min * self.shear_rate_min;
        self.consistency * g2.powf(0.5 * (self.power_law_index - 1.0))
    }
}

/// Shear rate `gdot = sqrt(2 e:e)` of the velocity gradient `g[i][j] = du_i/dx_j`, with
/// `e = (g + g^T) / 2`, 1/s.
#[inline]
pub fn shear_rate(g: &[[f64; 2]; 2]) -> f64 {
    let exy = 0.5 * (g[0][1] + g[1][0]);
    (2.0 * (g[0][0] * g[0][0] + g[1][1] * g[1][1] + 2.0 * exy * exy)).sqrt()
}

/// Mixing index `lambda = |E| / (|E| + |W|)` with `|E| = sqrt(E:E)` and `|W| = sqrt(W:W)` the
/// rate-of-strain and vorticity tensors of `g` (Cheng & Manas-Zloczower 1990; the paper's eq. 10):
/// 0 for rotation, 1/2 for simple shear, 1 for elongation. 0.5 where the flow is at rest.
#[inline]
pub fn mixing_index(g: &[[f64; 2]; 2]) -> f64 {
    let exy = 0.5 * (g[0][1] + g[1][0]);
    let wxy = 0.5 * (g[0][1] - g[1][0]);
    let e = (g[0][0] * g[0][0] + g[1][1] * g[1][1] + 2.0 * exy * exy).sqrt();
    let w = (2.0 * wxy * wxy).sqrt();
    if e + w == 0.0 {
        0.5
    } else {
        e / (e + w)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mixing_index_of_the_canonical_flows() {
        assert_eq!(mixing_index(&[[0.0, 1.0], [-1.0, 0.0]]), 0.0);
        assert!((mixing_index(&[[0.0, 2.0], [0.0, 0.0]]) - 0.5).abs() < 1e-15);
        assert!((mixing_index(&[[1.0, 0.0], [0.0, -1.0]]) - 1.0).abs() < 1e-15);
        // Simple shear du/dy = gdot has shear rate gdot.
        assert!((shear_rate(&[[0.0, 3.0], [0.0, 0.0]]) - 3.0).abs() < 1e-15);
        // Planar elongation u = (e x, -e y) has gdot = 2 e.
        assert!((shear_rate(&[[1.5, 0.0], [0.0, -1.5]]) - 3.0).abs() < 1e-15);
    }

    #[test]
    fn viscosity_is_bounded_and_validation_names_fields() {
        let p = FlowParams {
            power_law_index: 0.2,
            ..Default::default()
        };
        let cap = 5.8e4 * p.shear_rate_min.powf(-0.8);
        assert!((p.viscosity(0.0) / cap - 1.0).abs() < 1e-12);
        assert!(p.viscosity(0.0) > p.viscosity(1e-3) && p.viscosity(1e-3) > p.viscosity(10.0));
        let rel = (p.viscosity(10.0) / (5.8e4 * 10f64.powf(-0.8)) - 1.0).abs();
        assert!(rel < 1e-6, "{rel}");
        assert_eq!(p.viscosity(1e6), p.viscosity(p.shear_rate_max));
        let bad = FlowParams {
            power_law_index: 0.0,
            ..Default::default()
        };
        let e = bad.validate().unwrap_err().to_string();
        assert!(e.contains("power_law_index") && e.contains("(0, 2]"), "{e}");
    }
}
