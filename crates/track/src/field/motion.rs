//! Rigid rotation of a zone about a fixed centre, and what it does to points, vectors and
//! tensors.
//!
//! A zone's nodes are given once, in its *zone frame* (their positions at angle 0). At time t
//! the zone has turned by `theta(t) = theta_0 + omega t` about its centre `c`, so a zone-frame
//! point `xi` sits at the absolute point
//!
//! ```text
//! x = c + R(theta) (xi - c),        R(theta) = [[cos theta, -sin theta], [sin theta, cos theta]]
//! ```
//!
//! A vector field turns with the frame: absolute components `u` are `u' = R^T u` in the zone
//! frame, and a velocity gradient `G = du/dx` is `G' = du'/dxi = R^T G R`.

use crate::error::TrackError;

/// A 2D rotation `R(theta)`, kept as its cosine and sine.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rotation {
    cos: f64,
    sin: f64,
}

impl Rotation {
    /// No rotation.
    pub const IDENTITY: Self = Self { cos: 1.0, sin: 0.0 };

    /// The rotation by `angle` (rad, counter-clockwise).
    pub fn new(angle: f64) -> Self {
        if angle == 0.0 {
            // Exactly the identity, so a stationary zone never perturbs a coordinate.
            return Self::IDENTITY;
        }
        let (sin, cos) = angle.sin_cos();
        Self { cos, sin }
    }

    /// `R^T = R(-theta)`.
    pub fn inverse(self) -> Self {
        Self {
            cos: self.cos,
            sin: -self.sin,
        }
    }

    /// Whether this is exactly the identity.
    pub fn is_identity(self) -> bool {
        self == Self::IDENTITY
    }

    /// `R v`.
    #[inline]
    pub fn vector(self, v: [f64; 2]) -> [f64; 2] {
        let (c, s) = (self.cos, self.sin);
        [c * v[0] - s * v[1], s * v[0] + c * v[1]]
    }

    /// `R G` (`g[i][j]` is row i, column j): turns the first index of `du_i/dx_j`.
    #[inline]
    pub fn left(self, g: [[f64; 2]; 2]) -> [[f64; 2]; 2] {
        let (c, s) = (self.cos, self.sin);
        [
            [c * g[0][0] - s * g[1][0], c * g[0][1] - s * g[1][1]],
            [s * g[0][0] + c * g[1][0], s * g[0][1] + c * g[1][1]],
        ]
    }

    /// `G R^T`: turns the second index of `du_i/dx_j` (each row is a covector).
    #[inline]
    pub fn right_inverse(self, g: [[f64; 2]; 2]) -> [[f64; 2]; 2] {
        [self.vector(g[0]), self.vector(g[1])]
    }

    /// `R G R^T`: a tensor seen from the frame turned by `R` back in the unturned frame.
    #[inline]
    pub fn tensor(self, g: [[f64; 2]; 2]) -> [[f64; 2]; 2] {
        self.left(self.right_inverse(g))
    }
}

/// The rigid motion of a zone: rotation by `theta(t) = angle0 + omega t` about `centre`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidMotion {
    /// Centre of rotation, same unit as the node coordinates (default the origin).
    pub centre: [f64; 2],
    /// Angle at `t = 0`, rad (default 0): the zone frame is the zone at angle 0, so a flow stage
    /// whose rotor starts turned gives its reference node set at angle 0 and `angle0` here.
    pub angle0: f64,
    /// Angular velocity, rad/s, counter-clockwise positive (default 0: a stationary zone).
    pub omega: f64,
}

impl Default for RigidMotion {
    fn default() -> Self {
        Self::STATIONARY
    }
}

impl RigidMotion {
    /// A zone that does not move: the zone frame is the absolute frame.
    pub const STATIONARY: Self = Self {
        centre: [0.0, 0.0],
        angle0: 0.0,
        omega: 0.0,
    };

    /// Rotation about `centre` at `omega` rad/s, at angle `angle0` rad at `t = 0`.
    pub fn rotating(centre: [f64; 2], angle0: f64, omega: f64) -> Self {
        Self {
            centre,
            angle0,
            omega,
        }
    }

    /// `theta(t) = angle0 + omega t`, rad.
    pub fn angle(&self, t: f64) -> f64 {
        self.angle0 + self.omega * t
    }

    /// `R(theta(t))`.
    pub fn rotation(&self, t: f64) -> Rotation {
        Rotation::new(self.angle(t))
    }

    /// The zone-frame point of the absolute point `x` at time `t`: `xi = c + R^T (x - c)`.
    pub fn to_zone(&self, x: [f64; 2], t: f64) -> [f64; 2] {
        self.apply(self.rotation(t).inverse(), x)
    }

    /// [`RigidMotion::to_zone`] with `r = R(theta(t))` already known (the same numbers).
    #[inline]
    pub fn to_zone_with(&self, r: Rotation, x: [f64; 2]) -> [f64; 2] {
        self.apply(r.inverse(), x)
    }

    /// The absolute point of the zone-frame point `xi` at time `t`: `x = c + R (xi - c)`.
    pub fn to_absolute(&self, xi: [f64; 2], t: f64) -> [f64; 2] {
        self.apply(self.rotation(t), xi)
    }

    /// `c + R (p - c)`, exactly `p` for the identity.
    fn apply(&self, r: Rotation, p: [f64; 2]) -> [f64; 2] {
        if r.is_identity() {
            return p;
        }
        let c = self.centre;
        let d = r.vector([p[0] - c[0], p[1] - c[1]]);
        [c[0] + d[0], c[1] + d[1]]
    }

    /// Checks that every number is finite.
    ///
    /// # Errors
    ///
    /// [`TrackError::InvalidMotion`].
    pub fn validate(&self) -> Result<(), TrackError> {
        if [self.centre[0], self.centre[1], self.angle0, self.omega]
            .iter()
            .all(|v| v.is_finite())
        {
            Ok(())
        } else {
            Err(TrackError::InvalidMotion {
                cx: self.centre[0],
                cy: self.centre[1],
                angle0: self.angle0,
                omega: self.omega,
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: [f64; 2], b: [f64; 2], tol: f64) -> bool {
        (a[0] - b[0]).abs() <= tol && (a[1] - b[1]).abs() <= tol
    }

    #[test]
    fn points_round_trip_and_turn_counter_clockwise() {
        let m = RigidMotion::rotating([1.0, -2.0], 0.3, 2.0);
        let t = 0.6; // theta = 1.5
        let xi = [3.0, 0.5];
        let x = m.to_absolute(xi, t);
        assert!(close(m.to_zone(x, t), xi, 1e-14));
        // A quarter turn maps c + (1, 0) to c + (0, 1).
        let q = RigidMotion::rotating([1.0, -2.0], std::f64::consts::FRAC_PI_2, 0.0);
        assert!(close(q.to_absolute([2.0, -2.0], 5.0), [1.0, -1.0], 1e-15));
        // Stationary: exactly the identity, whatever the centre.
        let s = RigidMotion::STATIONARY;
        assert_eq!(s.to_zone([0.1, 0.7], 3.0), [0.1, 0.7]);
    }

    #[test]
    fn tensors_turn_as_r_g_rt() {
        // A gradient G of the linear field u = G x; turned by R it is u(x) = R G R^T x, so
        // check the tensor rule against turning the vector field itself.
        let g = [[0.3, -1.2], [0.7, 0.4]];
        let r = Rotation::new(0.9);
        let rg = r.tensor(g);
        for x in [[1.0, 0.0], [0.0, 1.0], [0.6, -0.2]] {
            // Turned field at x: R u(R^T x).
            let xr = r.inverse().vector(x);
            let u = [
                g[0][0] * xr[0] + g[0][1] * xr[1],
                g[1][0] * xr[0] + g[1][1] * xr[1],
            ];
            let expected = r.vector(u);
            let got = [
                rg[0][0] * x[0] + rg[0][1] * x[1],
                rg[1][0] * x[0] + rg[1][1] * x[1],
            ];
            assert!(close(got, expected, 1e-15), "{got:?} vs {expected:?}");
        }
        // The inverse undoes it.
        let back = r.inverse().tensor(rg);
        for i in 0..2 {
            assert!(close(back[i], g[i], 1e-15));
        }
    }

    #[test]
    fn non_finite_motion_is_rejected() {
        let e = RigidMotion::rotating([0.0, f64::NAN], 0.0, 1.0)
            .validate()
            .unwrap_err();
        assert!(matches!(e, TrackError::InvalidMotion { .. }));
        assert!(RigidMotion::rotating([0.0, 0.0], 0.0, f64::INFINITY)
            .validate()
            .is_err());
        assert!(RigidMotion::STATIONARY.validate().is_ok());
    }
}
