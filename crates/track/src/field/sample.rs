//! What a flow field gives at a point and time, and the trait every field the tracers can be
//! advected through implements.

use super::kinematics;
use super::motion::Rotation;
use crate::error::TrackError;

/// Value columns per node of the flow stage's output, in this order: `u, v, du/dx, du/dy,
/// dv/dx, dv/dy, mu` (velocity m/s, gradient 1/s, viscosity Pa s), absolute-frame components.
pub const COLUMNS: usize = 7;

/// The viscosity's column. It is interpolated in log form (`mu = exp(Q[ln mu])`, see
/// [`crate::shepard::ShepardField::with_log_columns`]): a linear interpolant of a viscosity that
/// drops steeply (shear thinning near a rotor tip) undershoots, and about one sample in 6300 of
/// the paper's mixer came out negative; in log form `mu > 0` always, and `mu = exp(quadratic)`
/// is reproduced exactly. Every node's `mu` must be `> 0`. The stress `mu gdot` uses this `mu`.
pub const VISCOSITY: usize = 6;

/// The flow at one point and time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlowSample {
    /// Velocity `(u, v)`, m/s.
    pub velocity: [f64; 2],
    /// Velocity gradient, `gradient[i][j] = du_i/dx_j`, 1/s.
    pub gradient: [[f64; 2]; 2],
    /// Dynamic viscosity `mu`, Pa s.
    pub viscosity: f64,
}

impl FlowSample {
    /// From the seven node columns (see [`COLUMNS`]).
    pub fn from_columns(c: &[f64; COLUMNS]) -> Self {
        Self {
            velocity: [c[0], c[1]],
            gradient: [[c[2], c[3]], [c[4], c[5]]],
            viscosity: c[6],
        }
    }

    /// The seven node columns (see [`COLUMNS`]).
    pub fn to_columns(&self) -> [f64; COLUMNS] {
        let (u, g) = (self.velocity, self.gradient);
        [
            u[0],
            u[1],
            g[0][0],
            g[0][1],
            g[1][0],
            g[1][1],
            self.viscosity,
        ]
    }

    /// Shear rate `gdot = sqrt(2 e:e)`, 1/s ([`kinematics::shear_rate`]).
    pub fn shear_rate(&self) -> f64 {
        kinematics::shear_rate(self.gradient)
    }

    /// Shear stress `mu gdot`, Pa: the stress an agglomerate feels (paper section 2.1).
    pub fn stress(&self) -> f64 {
        self.viscosity * self.shear_rate()
    }

    /// Mixing index lambda ([`kinematics::mixing_index`]).
    pub fn mixing_index(&self) -> f64 {
        kinematics::mixing_index(self.gradient)
    }

    /// The same flow seen in a frame turned by `r`: `R u`, `R G R^T`, `mu`.
    pub fn rotated(&self, r: Rotation) -> Self {
        if r.is_identity() {
            return *self;
        }
        Self {
            velocity: r.vector(self.velocity),
            gradient: r.tensor(self.gradient),
            viscosity: self.viscosity,
        }
    }

    /// `a + s (b - a)` entry by entry (`(1 - s) a + s b`, exact at `s = 0`).
    pub fn blend(a: &Self, b: &Self, s: f64) -> Self {
        let (ca, cb) = (a.to_columns(), b.to_columns());
        Self::from_columns(&std::array::from_fn(|i| ca[i] + s * (cb[i] - ca[i])))
    }
}

/// A velocity field `u(x, t)` with its gradient and viscosity: what the tracer integrators
/// advance through. Implemented by the interpolated [`super::ZonedField`] and, in tests, by
/// analytic fields, so the integrators are checked independently of the interpolation.
pub trait VelocityField: Sync {
    /// The flow at the absolute point `p` and time `t`.
    ///
    /// # Errors
    ///
    /// Whatever makes the field undefined there (outside its data, outside its time range).
    fn sample(&self, p: [f64; 2], t: f64) -> Result<FlowSample, TrackError>;

    /// The velocity at `p`, `t` (the intermediate stages of a Runge-Kutta step need no more).
    ///
    /// # Errors
    ///
    /// As [`VelocityField::sample`].
    fn velocity(&self, p: [f64; 2], t: f64) -> Result<[f64; 2], TrackError> {
        Ok(self.sample(p, t)?.velocity)
    }
}
