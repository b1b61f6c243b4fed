//! Evaluation of the modified quadratic Shepard interpolant and of its analytic gradient.
//!
//! ```text
//! Q(p) = sum_k W_k(p) Q_k(p) / sum_k W_k(p),     W_k = ((R_k - d_k)_+ / (R_k d_k))^2,
//! grad Q = [ sum_k W_k grad Q_k + sum_k grad W_k (Q_k - Q) ] / sum_k W_k,
//! grad W_k = -2 (1/d_k - 1/R_k) (p - x_k) / d_k^3
//! ```
//!
//! (Renka 1988, QS2VAL and QS2GRD; the gradient is the quotient rule written so that the large
//! `grad W_k` of a nearby node multiplies the small `Q_k - Q`). Only nodes with `d_k < R_k`
//! contribute. Both `W_k` and `grad W_k` vanish at `d_k = R_k`, so Q is C1 across every radius.
//!
//! Numerics: all weights are multiplied by `d_min^2` (the nearest contributor's squared
//! distance), which cancels in both quotients and keeps them finite as `p` approaches a node; and
//! `Q_k - Q` is formed as `(Q_k - Q_r) - sum_j W_j (Q_j - Q_r) / sum_j W_j` about the nearest node
//! r, so no large terms cancel. At a node exactly (`d_k = 0`) `Q = f_k` and `grad Q = grad Q_k(x_k)
//! = (a4, a5)`, the limits of the formulas.

use std::cell::RefCell;

use rayon::prelude::*;

use super::field::ShepardField;
use crate::error::TrackError;

/// Values and gradients of every column at one point.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// `Q` per column.
    pub values: Vec<f64>,
    /// `(dQ/dx, dQ/dy)` per column.
    pub gradients: Vec<[f64; 2]>,
}

/// One node's share at the query point.
struct Share {
    node: usize,
    /// Arena slot of the node's coefficients.
    slot: u32,
    dx: f64,
    dy: f64,
    weight: f64,
    weight_gradient: [f64; 2],
}

/// The working lists of one evaluation, kept per thread so that a query allocates nothing once
/// a thread has served its first (a tracking step makes thousands of queries per thread).
#[derive(Default)]
struct Scratch {
    near: Vec<(u32, f64)>,
    shares: Vec<Share>,
    q: Vec<f64>,
}

thread_local! {
    static SCRATCH: RefCell<Scratch> = RefCell::new(Scratch::default());
}

impl ShepardField {
    /// `Q(p)` of every column into `values` (length [`ShepardField::columns`]).
    ///
    /// # Errors
    ///
    /// [`TrackError::NonFiniteQuery`], [`TrackError::OutsideSupport`] (no weight radius contains
    /// `p`), [`TrackError::SingularFit`] (a contributing node's fit is degenerate).
    ///
    /// # Panics
    ///
    /// If `values.len() != self.columns()`.
    pub fn evaluate_into(&self, p: [f64; 2], values: &mut [f64]) -> Result<(), TrackError> {
        self.evaluate_core(p, values, None)
    }

    /// `Q(p)` and `grad Q(p)` of every column, into `values` and `gradients` (each of length
    /// [`ShepardField::columns`]).
    ///
    /// # Errors
    ///
    /// As [`ShepardField::evaluate_into`].
    ///
    /// # Panics
    ///
    /// If a buffer length differs from `self.columns()`.
    pub fn evaluate_with_gradient_into(
        &self,
        p: [f64; 2],
        values: &mut [f64],
        gradients: &mut [[f64; 2]],
    ) -> Result<(), TrackError> {
        self.evaluate_core(p, values, Some(gradients))
    }

    /// `Q(p)` of every column.
    ///
    /// # Errors
    ///
    /// As [`ShepardField::evaluate_into`].
    pub fn evaluate(&self, p: [f64; 2]) -> Result<Vec<f64>, TrackError> {
        let mut values = vec![0.0; self.columns()];
        self.evaluate_into(p, &mut values)?;
        Ok(values)
    }

    /// `Q(p)` and `grad Q(p)` of every column.
    ///
    /// # Errors
    ///
    /// As [`ShepardField::evaluate_into`].
    pub fn evaluate_with_gradient(&self, p: [f64; 2]) -> Result<Sample, TrackError> {
        let mut sample = Sample {
            values: vec![0.0; self.columns()],
            gradients: vec![[0.0; 2]; self.columns()],
        };
        self.evaluate_with_gradient_into(p, &mut sample.values, &mut sample.gradients)?;
        Ok(sample)
    }

    /// Values and gradients at many points, in parallel (rayon), in the order of `points`. The
    /// numbers do not depend on the number of threads.
    ///
    /// # Errors
    ///
    /// The error of the first failing point.
    pub fn evaluate_many(&self, points: &[[f64; 2]]) -> Result<Vec<Sample>, TrackError> {
        points
            .par_iter()
            .map(|&p| self.evaluate_with_gradient(p))
            .collect::<Vec<_>>()
            .into_iter()
            .collect()
    }

    fn evaluate_core(
        &self,
        p: [f64; 2],
        values: &mut [f64],
        gradients: Option<&mut [[f64; 2]]>,
    ) -> Result<(), TrackError> {
        let columns = self.columns();
        assert_eq!(values.len(), columns, "values buffer length");
        if let Some(g) = &gradients {
            assert_eq!(g.len(), columns, "gradients buffer length");
        }
        if !(p[0].is_finite() && p[1].is_finite()) {
            return Err(TrackError::NonFiniteQuery { x: p[0], y: p[1] });
        }
        SCRATCH.with(|cell| match cell.try_borrow_mut() {
            Ok(mut scratch) => self.evaluate_with(p, values, gradients, &mut scratch),
            // Re-entered on this thread (a nested rayon task while a lazy fit runs): fresh lists.
            Err(_) => self.evaluate_with(p, values, gradients, &mut Scratch::default()),
        })
    }

    fn evaluate_with(
        &self,
        p: [f64; 2],
        values: &mut [f64],
        mut gradients: Option<&mut [[f64; 2]]>,
        scratch: &mut Scratch,
    ) -> Result<(), TrackError> {
        let columns = self.columns();
        let geometry = self.geometry();
        let Scratch { near, shares, q } = scratch;
        geometry.containing(p, near);
        // Nearest contributor, lowest index among equals (`near` is by index).
        let Some(&(nearest, dmin2)) = near.iter().min_by(|a, b| a.1.total_cmp(&b.1)) else {
            return Err(TrackError::OutsideSupport { x: p[0], y: p[1] });
        };
        let nearest = nearest as usize;

        if dmin2 == 0.0 {
            let a = self.record(self.coefficients(nearest)?);
            for (c, v) in values.iter_mut().enumerate() {
                *v = self.value(nearest, c);
            }
            if let Some(g) = gradients.as_deref_mut() {
                for (g, a) in g.iter_mut().zip(a) {
                    *g = [a[3], a[4]];
                }
            }
            self.undo_log(values, gradients);
            return Ok(());
        }

        let dmin = dmin2.sqrt();
        shares.clear();
        let mut reference = 0;
        for &(k, d2) in near.iter() {
            let k = k as usize;
            if k == nearest {
                reference = shares.len();
            }
            let x = geometry.stored_points()[k];
            let (dx, dy) = (p[0] - x[0], p[1] - x[1]);
            let d = d2.sqrt();
            let r = geometry.radius_sq(k).sqrt();
            // W_k and grad W_k times dmin^2.
            let t = dmin / d - dmin / r;
            let g = -2.0 * t * (dmin / d) / d2;
            // Computed here (lazily, once per node and step), read below by slot.
            let slot = self.coefficients(k)?;
            shares.push(Share {
                node: k,
                slot,
                dx,
                dy,
                weight: t * t,
                weight_gradient: [g * dx, g * dy],
            });
        }
        let sw: f64 = shares.iter().map(|s| s.weight).sum();

        q.clear();
        q.resize(shares.len(), 0.0);
        for c in 0..columns {
            for (qj, s) in q.iter_mut().zip(shares.iter()) {
                let a = &self.record(s.slot)[c];
                *qj = self.value(s.node, c)
                    + s.dx * (a[0] * s.dx + a[1] * s.dy + a[3])
                    + s.dy * (a[2] * s.dy + a[4]);
            }
            let qr = q[reference];
            let delta: f64 = shares
                .iter()
                .zip(q.iter())
                .map(|(s, &qj)| s.weight * (qj - qr))
                .sum::<f64>()
                / sw;
            values[c] = qr + delta;
            if let Some(g) = gradients.as_deref_mut() {
                let (mut gx, mut gy) = (0.0, 0.0);
                for (s, &qj) in shares.iter().zip(q.iter()) {
                    let a = &self.record(s.slot)[c];
                    let qx = 2.0 * a[0] * s.dx + a[1] * s.dy + a[3];
                    let qy = a[1] * s.dx + 2.0 * a[2] * s.dy + a[4];
                    let diff = (qj - qr) - delta;
                    gx += s.weight * qx + s.weight_gradient[0] * diff;
                    gy += s.weight * qy + s.weight_gradient[1] * diff;
                }
                g[c] = [gx / sw, gy / sw];
            }
        }
        self.undo_log(values, gradients);
        Ok(())
    }

    /// Log columns back to the data: `f = exp(Q_ln)`, `grad f = f grad Q_ln`.
    fn undo_log(&self, values: &mut [f64], gradients: Option<&mut [[f64; 2]]>) {
        let mut gradients = gradients;
        for (c, v) in values.iter_mut().enumerate() {
            if self.is_log(c) {
                *v = v.exp();
                if let Some(g) = gradients.as_deref_mut() {
                    g[c] = [*v * g[c][0], *v * g[c][1]];
                }
            }
        }
    }
}
