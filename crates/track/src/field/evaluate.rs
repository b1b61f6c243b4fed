//! Evaluation of the zoned field at a point and time.
//!
//! For the absolute point `x` at time `t`:
//!
//! 1. the owning zone z is the first whose region contains `xi = c + R(theta(t))^T (x - c)`;
//! 2. each kept step n (time `t_n`) gives, from zone z's interpolant `Q_n` at `xi`,
//!
//!    ```text
//!    u_n = R(D) Q_u(xi),   G_n = R(D) Q_G(xi) R(D)^T,   mu_n = Q_mu(xi),   D = omega (t - t_n),
//!    ```
//!
//!    i.e. step n's values turned into the zone frame (`R(theta(t_n))^T`) and back out at time t
//!    (`R(theta(t))`). With [`super::GradientSource::Differentiated`],
//!    `G_n = R(D) J(xi) R(theta(t))^T`, `J` the Shepard gradient of `Q_u` with respect to `xi`;
//! 3. in time, linearly: `f = f_a + s (f_b - f_a)`, `s = (t - t_a) / (t_b - t_a)`, between the
//!    two kept steps `t_a <= t <= t_b`. At `t = t_a` or `t = t_b` only that step is evaluated
//!    (an explicit Euler step, which reads the field at the stored times, costs one
//!    interpolation). Blending the zone-frame components (not the absolute ones) makes a field
//!    that turns with its zone, such as solid-body rotation, exact at every intermediate time.
//!
//! Linear interpolation in time is first-order accurate in the flow step between steps and
//! second-order in the field's value: with it a Runge-Kutta integrator keeps its order in the
//! tracer step only as long as the tracer step is finer than the flow step's time resolution;
//! the paper's explicit Euler reads the field only at the stored times.

use super::sample::{FlowSample, VelocityField, COLUMNS};
use super::zoned::{GradientSource, Step, ZonedField};
use crate::error::TrackError;

impl VelocityField for ZonedField {
    /// # Errors
    ///
    /// [`TrackError::NoFlowStep`], [`TrackError::TimeOutsideWindow`],
    /// [`TrackError::NonFiniteQuery`], [`TrackError::OutsideZones`], and the interpolant's
    /// errors (a point outside every weight radius of its zone's nodes, a singular nodal fit)
    /// inside [`TrackError::InZone`].
    fn sample(&self, p: [f64; 2], t: f64) -> Result<FlowSample, TrackError> {
        let (Some(first), Some(last)) = (self.steps.first(), self.steps.last()) else {
            return Err(TrackError::NoFlowStep);
        };
        if !(t >= first.time && t <= last.time) {
            return Err(TrackError::TimeOutsideWindow {
                time: t,
                start: first.time,
                end: last.time,
            });
        }
        if !(p[0].is_finite() && p[1].is_finite()) {
            return Err(TrackError::NonFiniteQuery { x: p[0], y: p[1] });
        }
        let (z, xi) = self.zone_at(p, t).ok_or(TrackError::OutsideZones {
            x: p[0],
            y: p[1],
            time: t,
        })?;
        let at = |step: &Step| {
            self.step_sample(step, z, xi, t)
                .map_err(|e| TrackError::InZone {
                    zone: z,
                    x: p[0],
                    y: p[1],
                    source: Box::new(e),
                })
        };
        if t == last.time {
            return at(last);
        }
        if t == first.time {
            return at(first);
        }
        let s = (t - first.time) / (last.time - first.time);
        Ok(FlowSample::blend(&at(first)?, &at(last)?, s))
    }
}

impl ZonedField {
    /// Step `step`'s flow in zone `z` at the zone-frame point `xi`, carried to time `t`.
    fn step_sample(
        &self,
        step: &Step,
        z: usize,
        xi: [f64; 2],
        t: f64,
    ) -> Result<FlowSample, TrackError> {
        let field = &step.fields[z];
        let turn = self.turn(z, step.time, t);
        let mut c = [0.0; COLUMNS];
        match self.gradient {
            GradientSource::Columns => {
                field.evaluate_into(xi, &mut c)?;
                Ok(FlowSample::from_columns(&c).rotated(turn))
            }
            GradientSource::Differentiated => {
                let mut g = [[0.0; 2]; COLUMNS];
                field.evaluate_with_gradient_into(xi, &mut c, &mut g)?;
                // Rows of J are grad Q_u and grad Q_v in the zone frame; d xi / d x = R(theta)^T.
                let theta = self.rotation(z, t);
                Ok(FlowSample {
                    velocity: turn.vector([c[0], c[1]]),
                    gradient: turn.left(theta.right_inverse([g[0], g[1]])),
                    viscosity: c[6],
                })
            }
        }
    }
}
