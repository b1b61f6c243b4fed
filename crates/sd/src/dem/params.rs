//! Settings of a breakup simulation: the model ([`DemParams`]) and the protocol ([`ShearRamp`]).

use crate::contact::ContactParams;
use crate::error::SdError;
use crate::hydro::Parallelism;

/// Relative size of the trace of [`ShearRamp::gradient`] accepted as incompressible (the same
/// tolerance as the mobility problem).
pub use crate::hydro::mobility_problem::TRACE_TOLERANCE;

/// The model of a DEM run: contact laws, fluid, time step and cost controls. SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DemParams {
    /// Interparticle forces: radius `a`, Hamaker constant, JKR material, springs (default: the
    /// paper's Table 2, [`ContactParams::default`]).
    pub contact: ContactParams,
    /// Viscosity `mu` of the (locally Newtonian) medium, Pa s (default 1e3). In the quasi-static
    /// limit only the stress `mu gdot` and the strain matter (physics.md section 10): `mu` sets
    /// the time scale, hence how much strain one time step `dt` takes, `gdot dt = sigma dt/mu`
    /// (2e-3 at 0.2 MPa with the defaults).
    pub viscosity: f64,
    /// Time step of the explicit Euler integration, s (default 1e-5, the paper's Table 2).
    pub dt: f64,
    /// The grand resistance matrix is recomputed and factorised every this many steps (default
    /// 10, as in Townsend's SD). In between, the far field of the last refresh is turned with
    /// the agglomerate's best-fit rotation, the lubrication is rebuilt exactly every step, and
    /// the system is solved by conjugate gradients preconditioned with the last factorisation
    /// ([`crate::hydro::GrandResistance::follow`]). 1 refreshes and factorises every step.
    pub far_field_refresh: usize,
    /// Relative residual to which the conjugate-gradient solves between refreshes are converged
    /// (default 1e-8; in (0, 0.1]). A solve that does not converge in
    /// [`crate::hydro::grand_resistance::MAX_ITERATIONS`] iterations is redone after a full
    /// refresh.
    pub solve_tolerance: f64,
    /// Centre distance over radius below which a pair gets the lubrication correction
    /// `R_2B,exact - R_2B,inf` (default 4; in (2, 6]).
    pub lubrication_cutoff: f64,
    /// Largest overlap `2a - d` tolerated during the run, over `a` (default 0.02, i.e. 2 nm at
    /// `a = 100 nm`, fifteen JKR equilibrium overlaps): beyond it the time step is too large for
    /// the contact stiffness and the run stops with [`SdError::Diverged`]. In (0, 0.5).
    pub max_overlap: f64,
    /// Surface gap over `a` at or below which two of the *initial* spheres start bonded (default
    /// 1e-6): the input positions touch up to their rounding. During the run bonds form at the
    /// contact model's own tolerance ([`ContactParams::contact_tolerance`]). In [0, 0.01].
    pub initial_contact_gap: f64,
    /// Threads for the hydrodynamics (default sequential; [`Parallelism::Rayon`] uses the
    /// current rayon pool).
    pub parallelism: Parallelism,
}

impl Default for DemParams {
    fn default() -> Self {
        Self {
            contact: ContactParams::default(),
            viscosity: 1e3,
            dt: 1e-5,
            far_field_refresh: 10,
            solve_tolerance: 1e-8,
            lubrication_cutoff: 4.0,
            max_overlap: 0.02,
            initial_contact_gap: 1e-6,
            parallelism: Parallelism::Sequential,
        }
    }
}

fn positive_finite(name: &str, value: f64, unit: &str) -> Result<(), SdError> {
    if value > 0.0 && value.is_finite() {
        Ok(())
    } else {
        Err(SdError::invalid(
            name,
            format!("must be positive and finite ({unit}), got {value}"),
        ))
    }
}

impl DemParams {
    /// The hydrodynamic settings of a run: the lubrication gap floored at the minimum approach
    /// distance `l_0 / a`, overlaps tolerated up to `max_overlap`.
    pub(crate) fn hydro(&self) -> crate::hydro::HydroParams {
        crate::hydro::HydroParams {
            lubrication_cutoff: self.lubrication_cutoff,
            min_gap: self.contact.min_approach / self.contact.radius,
            overlap_tolerance: self.max_overlap,
            parallelism: self.parallelism,
        }
    }

    /// Checks every field, naming the first bad one and its allowed range (contact fields as
    /// `contact.<field>`).
    pub fn validate(&self) -> Result<(), SdError> {
        self.contact.resolve().map_err(SdError::Contact)?;
        positive_finite("viscosity", self.viscosity, "Pa s")?;
        positive_finite("dt", self.dt, "s")?;
        if self.far_field_refresh == 0 {
            return Err(SdError::invalid(
                "far_field_refresh",
                "must be at least 1 (steps between far-field refreshes), got 0",
            ));
        }
        if !(self.solve_tolerance > 0.0 && self.solve_tolerance <= 0.1) {
            return Err(SdError::invalid(
                "solve_tolerance",
                format!(
                    "must be in (0, 0.1] (relative residual), got {}",
                    self.solve_tolerance
                ),
            ));
        }
        crate::hydro::grand_resistance::check_lubrication_cutoff(self.lubrication_cutoff)?;
        if !(self.max_overlap > 0.0 && self.max_overlap < 0.5) {
            return Err(SdError::invalid(
                "max_overlap",
                format!(
                    "must be in (0, 0.5) (overlap over radius), got {}",
                    self.max_overlap
                ),
            ));
        }
        if !(self.initial_contact_gap >= 0.0 && self.initial_contact_gap <= 0.01) {
            return Err(SdError::invalid(
                "initial_contact_gap",
                format!(
                    "must be in [0, 0.01] (gap over radius), got {}",
                    self.initial_contact_gap
                ),
            ));
        }
        Ok(())
    }
}

/// The shear-ramp protocol of the paper (section 3.2): a linear flow of fixed shape whose
/// stress `sigma = mu gdot` rises linearly in time until the first breakup, then is held
/// constant until the fragment distribution is stable.
///
/// The imposed flow is `u_inf(x) = gdot(t) G^ . x`, `G^ = gradient / |gradient|_s` the shape
/// normalised by its generalised shear rate `|G|_s = sqrt(2 E:E)`, `E = (G + G^T)/2`, so that
/// `gdot` is the shear rate for simple shear and `sqrt(2 E:E)` for any flow; `x` is measured
/// from the agglomerate's initial centre of mass. The stress is
///
/// ```text
/// sigma(t) = initial_stress + stress_rate t        before the first breakup (t <= t_b),
/// sigma(t) = sigma(t_b) = sigma_cr                   after it,
/// ```
///
/// and `gdot = sigma/mu`. The first breakup is a split of the bond graph that lasts: `t_b` is the
/// end of the first step after which the graph has more than one component and keeps more than
/// one for the next `confirm_steps` steps (a split that heals within them, when van der Waals
/// pulls the piece back into contact, is not a breakup and the ramp goes on). The run ends when
/// the sorted fragment sizes have not changed for `hold_steps_stable` steps after the first
/// breakup (equilibrium), or at `max_time`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShearRamp {
    /// Shape of the velocity gradient, `gradient[i][j] = du_i/dx_j` (any scale; default simple
    /// shear `u_x = gdot y`: `[[0, 1, 0], [0, 0, 0], [0, 0, 0]]`). Must be finite, traceless
    /// (to [`TRACE_TOLERANCE`] of its norm) and have a strain part (a pure rotation cannot
    /// stress the agglomerate).
    pub gradient: [[f64; 3]; 3],
    /// Stress at `t = 0`, Pa (default 0). Non-negative.
    pub initial_stress: f64,
    /// Slope of the ramp `d sigma/dt`, Pa/s (default 1e6: 0.2 MPa after 0.2 s = 2e4 steps).
    /// Non-negative; zero only with a positive `initial_stress` (a constant stress).
    pub stress_rate: f64,
    /// Steps a split of the bond graph must last (never healing back to one fragment) to count
    /// as the first breakup (default 200 = 2 ms at the default `dt`, a strain of 0.4 at 0.2 MPa
    /// and 1e3 Pa s). 0 counts every split at once.
    pub confirm_steps: usize,
    /// Steps after the first breakup during which the sorted fragment sizes must stay unchanged
    /// for the distribution to count as at equilibrium (default 10_000 = 0.1 s at the default
    /// `dt`, a strain of 20 at 0.2 MPa and 1e3 Pa s). At least 1.
    pub hold_steps_stable: usize,
    /// Longest simulated time, s (default 1.0). Positive.
    pub max_time: f64,
    /// A [`HistoryRow`](super::HistoryRow) is recorded, and the observer called, every this many
    /// steps (default 100); at least 1. Rows are also recorded at the start, at the first
    /// breakup and at the end.
    pub record_every: usize,
    /// A [`Snapshot`](super::Snapshot) of the positions every this many steps (default 0: none
    /// besides the three always taken: the start, right after the first breakup, the end).
    pub snapshot_every: usize,
}

impl Default for ShearRamp {
    fn default() -> Self {
        Self {
            gradient: SIMPLE_SHEAR,
            initial_stress: 0.0,
            stress_rate: 1e6,
            confirm_steps: 200,
            hold_steps_stable: 10_000,
            max_time: 1.0,
            record_every: 100,
            snapshot_every: 0,
        }
    }
}

/// Simple shear `u_x = gdot y`: `du_x/dy = 1`.
pub const SIMPLE_SHEAR: [[f64; 3]; 3] = [[0.0, 1.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]];

impl ShearRamp {
    /// Checks every field, naming the first bad one and its allowed range.
    pub fn validate(&self) -> Result<(), SdError> {
        self.unit_gradient().map(|_| ())?;
        if !(self.initial_stress >= 0.0 && self.initial_stress.is_finite()) {
            return Err(SdError::invalid(
                "initial_stress",
                format!(
                    "must be non-negative and finite (Pa), got {}",
                    self.initial_stress
                ),
            ));
        }
        if !(self.stress_rate >= 0.0 && self.stress_rate.is_finite()) {
            return Err(SdError::invalid(
                "stress_rate",
                format!(
                    "must be non-negative and finite (Pa/s), got {}",
                    self.stress_rate
                ),
            ));
        }
        if self.stress_rate == 0.0 && self.initial_stress == 0.0 {
            return Err(SdError::invalid(
                "stress_rate",
                "must be positive when initial_stress is 0 (no flow at all)",
            ));
        }
        if self.hold_steps_stable == 0 {
            return Err(SdError::invalid(
                "hold_steps_stable",
                "must be at least 1 step, got 0",
            ));
        }
        positive_finite("max_time", self.max_time, "s")?;
        if self.record_every == 0 {
            return Err(SdError::invalid(
                "record_every",
                "must be at least 1 step, got 0",
            ));
        }
        Ok(())
    }

    /// The shape normalised to a unit generalised shear rate, `G / sqrt(2 E:E)`, after checking
    /// that it is finite, traceless and has a strain part.
    pub fn unit_gradient(&self) -> Result<[[f64; 3]; 3], SdError> {
        let g = &self.gradient;
        for (i, row) in g.iter().enumerate() {
            for (j, &v) in row.iter().enumerate() {
                if !v.is_finite() {
                    return Err(SdError::NotFinite {
                        name: format!("gradient[{i}][{j}]"),
                        value: v,
                    });
                }
            }
        }
        let trace = g[0][0] + g[1][1] + g[2][2];
        let norm = g.iter().flatten().map(|v| v * v).sum::<f64>().sqrt();
        if trace.abs() > TRACE_TOLERANCE * norm {
            return Err(SdError::NotTraceless { trace, norm });
        }
        // E:E with E = (G + G^T)/2.
        let ee: f64 = (0..9)
            .map(|k| {
                let (i, j) = (k / 3, k % 3);
                let e = 0.5 * (g[i][j] + g[j][i]);
                e * e
            })
            .sum();
        let rate = (2.0 * ee).sqrt();
        if rate <= 1e-12 * norm || rate == 0.0 {
            return Err(SdError::invalid(
                "gradient",
                "has no strain part (zero, or a pure rotation): it cannot load the agglomerate",
            ));
        }
        Ok(g.map(|row| row.map(|v| v / rate)))
    }

    /// The stress of the ramp at time `t` (s) before any breakup, Pa.
    pub fn stress_at(&self, t: f64) -> f64 {
        self.initial_stress + self.stress_rate * t
    }
}
