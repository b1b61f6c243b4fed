//! The values half of the interpolant: several value columns on one [`ShepardGeometry`], and the
//! nodal coefficients of each column, computed on demand from the geometry's fit operators.

use std::sync::Arc;

use rayon::prelude::*;

use super::arena::CoefficientArena;
use super::geometry::{first_error, ShepardGeometry};
use super::givens::NCOEF;
use super::params::ShepardParams;
use crate::error::TrackError;

/// Nodes per parallel task when values are copied into storage order: large enough that a task
/// costs far more than its scheduling, small enough to split 10^5 nodes over a few cores.
const GATHER_CHUNK: usize = 8192;

/// A modified quadratic Shepard interpolant of `columns` value columns on shared nodes.
///
/// Values are node-major: `values[k * columns + c]` is column `c` at node `k` (for the flow stage:
/// u, v, du/dx, du/dy, dv/dx, dv/dy, mu per node). For new values on the same nodes (the next
/// time step) use [`ShepardField::with_values`] or, reusing this field's memory,
/// [`ShepardField::set_values`]: the geometry, its neighbour searches and its least-squares
/// factorisations are shared, only the cheap operator products are redone.
///
/// `Send + Sync`: evaluate from many threads at once; nodal coefficients are filled in on first
/// use (once per node and step, in a flat arena reused by every step: `arena.rs`), identically
/// whichever thread gets there first.
#[derive(Debug)]
pub struct ShepardField {
    geometry: Arc<ShepardGeometry>,
    columns: usize,
    /// Node-major in the geometry's stored (Z-order) numbering; `ln` of the data in log columns.
    values: Vec<f64>,
    /// Per column: interpolated in log form.
    log: Vec<bool>,
    /// The next step's values, checked and in storage order, until [`ShepardField::commit_staged`]
    /// swaps them in (empty until the first [`ShepardField::stage_values`]).
    staged: Vec<f64>,
    coefficients: CoefficientArena,
}

impl ShepardField {
    /// An interpolant of node-major `values` (`geometry.len() * columns` entries) on `geometry`.
    ///
    /// # Errors
    ///
    /// [`TrackError::NoColumns`], [`TrackError::ValueLength`], [`TrackError::NonFiniteValue`].
    pub fn new(
        geometry: Arc<ShepardGeometry>,
        values: Vec<f64>,
        columns: usize,
    ) -> Result<Self, TrackError> {
        Self::with_log_columns(geometry, values, columns, &[])
    }

    /// As [`ShepardField::new`], with the columns `log_columns` interpolated in log form: the
    /// interpolant of `ln f` is built from the nodes' `ln f_k`, and a query returns
    /// `exp(Q_ln(p))` with the gradient `exp(Q_ln) grad Q_ln`. For data that must stay positive
    /// (a viscosity): the result is positive wherever the linear form would undershoot below zero
    /// near a steep drop, and `f = exp(quadratic)` is reproduced to rounding. Every value of a
    /// log column must be `> 0`.
    ///
    /// # Errors
    ///
    /// Those of [`ShepardField::new`], [`TrackError::LogColumn`] (an index `>= columns`),
    /// [`TrackError::NonPositiveLogValue`].
    pub fn with_log_columns(
        geometry: Arc<ShepardGeometry>,
        values: Vec<f64>,
        columns: usize,
        log_columns: &[usize],
    ) -> Result<Self, TrackError> {
        if columns == 0 {
            return Err(TrackError::NoColumns);
        }
        let mut log = vec![false; columns];
        for &c in log_columns {
            if c >= columns {
                return Err(TrackError::LogColumn { column: c, columns });
            }
            log[c] = true;
        }
        check_values(&geometry, &values, columns, &log)?;
        let mut stored = vec![0.0; values.len()];
        gather(geometry.order(), &values, columns, &log, &mut stored);
        let coefficients = CoefficientArena::new(geometry.len(), columns);
        Ok(Self {
            geometry,
            columns,
            values: stored,
            log,
            staged: Vec::new(),
            coefficients,
        })
    }

    /// Builds the geometry from `points` and the interpolant of `values` on it in one go.
    ///
    /// # Errors
    ///
    /// Those of [`ShepardGeometry::new`] and [`ShepardField::new`].
    pub fn build(
        points: Vec<[f64; 2]>,
        values: Vec<f64>,
        columns: usize,
        params: ShepardParams,
    ) -> Result<Self, TrackError> {
        Self::new(
            Arc::new(ShepardGeometry::new(points, params)?),
            values,
            columns,
        )
    }

    /// A new interpolant on the same geometry (the same `columns`, the same log columns), for
    /// new values.
    ///
    /// # Errors
    ///
    /// As [`ShepardField::with_log_columns`].
    pub fn with_values(&self, values: Vec<f64>) -> Result<Self, TrackError> {
        Self::with_log_columns(
            Arc::clone(&self.geometry),
            values,
            self.columns,
            &self.log_columns(),
        )
    }

    /// The columns interpolated in log form.
    pub fn log_columns(&self) -> Vec<usize> {
        (0..self.columns).filter(|&c| self.log[c]).collect()
    }

    /// Whether column `c` is interpolated in log form.
    #[inline]
    pub(crate) fn is_log(&self, c: usize) -> bool {
        self.log[c]
    }

    /// Replaces the values in place (same geometry, same `columns`): the next time step without a
    /// new coefficient cache, and without a new value array after the first call (the values are
    /// checked and copied into a spare buffer in one pass, which is then swapped in). Every cached
    /// nodal coefficient is invalidated (in O(1): the arena's epoch advances), to be recomputed on
    /// first use from the new values; the results are identical to those of
    /// [`ShepardField::with_values`].
    ///
    /// # Errors
    ///
    /// [`TrackError::ValueLength`], [`TrackError::NonFiniteValue`],
    /// [`TrackError::NonPositiveLogValue`]; the field is then unchanged.
    pub fn set_values(&mut self, values: &[f64]) -> Result<(), TrackError> {
        self.stage_values(values)?;
        self.commit_staged();
        Ok(())
    }

    /// The checks of [`ShepardField::set_values`] alone, so that a caller replacing several
    /// fields at once can check them all before changing any.
    ///
    /// # Errors
    ///
    /// [`TrackError::ValueLength`], [`TrackError::NonFiniteValue`],
    /// [`TrackError::NonPositiveLogValue`].
    pub fn check_values(&self, values: &[f64]) -> Result<(), TrackError> {
        check_values(&self.geometry, values, self.columns, &self.log)
    }

    /// The first half of [`ShepardField::set_values`]: checks `values` and copies them into a
    /// spare buffer in storage order (`ln` in log columns), in one pass over them, without
    /// changing what the field evaluates. [`ShepardField::commit_staged`] then makes them
    /// current; a caller replacing several fields stages them all first.
    ///
    /// # Errors
    ///
    /// As [`ShepardField::check_values`] (the same error for the same values).
    pub(crate) fn stage_values(&mut self, values: &[f64]) -> Result<(), TrackError> {
        let expected = self.geometry.len() * self.columns;
        if values.len() != expected {
            return Err(TrackError::ValueLength {
                len: values.len(),
                nodes: self.geometry.len(),
                columns: self.columns,
                expected,
            });
        }
        if self.staged.len() != expected {
            self.staged = vec![0.0; expected];
        }
        let bad = gather_checked(
            self.geometry.order(),
            values,
            self.columns,
            &self.log,
            &mut self.staged,
        );
        match bad {
            Some(i) => Err(bad_value(values, i, self.columns)),
            None => Ok(()),
        }
    }

    /// Makes the values of the last successful [`ShepardField::stage_values`] current: every
    /// cached nodal coefficient is invalidated (in O(1): the arena's epoch advances), to be
    /// recomputed on first use; the results are identical to those of
    /// [`ShepardField::with_values`].
    pub(crate) fn commit_staged(&mut self) {
        std::mem::swap(&mut self.values, &mut self.staged);
        self.coefficients.invalidate();
    }

    /// The shared geometry.
    pub fn geometry(&self) -> &Arc<ShepardGeometry> {
        &self.geometry
    }

    /// Number of value columns.
    pub fn columns(&self) -> usize {
        self.columns
    }

    /// The value of column `c` at node `k` (the caller's numbering); for a log column
    /// `exp(ln f_k)`, which may differ from `f_k` in the last bit.
    pub fn node_value(&self, k: usize, c: usize) -> f64 {
        let v = self.value(self.geometry.stored_index(k), c);
        if self.log[c] {
            v.exp()
        } else {
            v
        }
    }

    /// Computes the nodal coefficients of every node now (in parallel).
    ///
    /// # Errors
    ///
    /// The error of the lowest-index node whose fit is singular.
    pub fn prepare_all(&self) -> Result<(), TrackError> {
        first_error(
            (0..self.geometry.len())
                .into_par_iter()
                .map(|k| self.coefficients(self.geometry.stored_index(k)).err()),
        )
    }

    /// The stored value of column `c` at stored node `k` (`ln f` in a log column).
    #[inline]
    pub(crate) fn value(&self, k: usize, c: usize) -> f64 {
        self.values[k * self.columns + c]
    }

    /// The coefficients `a1..a5` of `Q_k`, stored node `k`, for every column (`[c]` for column
    /// c), by their arena slot: on first use in this step the geometry's operator is applied to
    /// the data. Read them with [`ShepardField::record`].
    pub(crate) fn coefficients(&self, k: usize) -> Result<u32, TrackError> {
        self.coefficients.get_or_compute(
            k,
            || self.geometry.fit(k),
            |fit, out| fit.coefficients_rows(&self.values, self.columns, k, out),
        )
    }

    /// The coefficients in arena slot `slot`, as [`ShepardField::coefficients`] returned it.
    #[inline]
    pub(crate) fn record(&self, slot: u32) -> &[[f64; NCOEF]] {
        self.coefficients.record(slot)
    }
}

/// Checks that `values` holds `geometry.len() * columns` finite numbers, positive in the `log`
/// columns; a bad one is reported by the caller's node index (the lowest, whatever the thread
/// count).
fn check_values(
    geometry: &ShepardGeometry,
    values: &[f64],
    columns: usize,
    log: &[bool],
) -> Result<(), TrackError> {
    let expected = geometry.len() * columns;
    if values.len() != expected {
        return Err(TrackError::ValueLength {
            len: values.len(),
            nodes: geometry.len(),
            columns,
            expected,
        });
    }
    // Chunks checked with a tight loop each: a per-element parallel search costs more than the
    // check itself on millions of values.
    let chunk = GATHER_CHUNK * columns;
    let any_log = log.iter().any(|&l| l);
    let bad_log = |row: &[f64]| row.iter().zip(log).any(|(x, &l)| l && *x <= 0.0);
    let bad = values
        .par_chunks(chunk)
        .enumerate()
        .find_map_first(|(c, v)| {
            let fine = v.iter().all(|x| x.is_finite())
                && !(any_log && v.chunks_exact(columns).any(bad_log));
            if fine {
                return None;
            }
            v.iter()
                .enumerate()
                .position(|(i, x)| !x.is_finite() || (log[i % columns] && *x <= 0.0))
                .map(|i| c * chunk + i)
        });
    match bad {
        Some(i) => Err(bad_value(values, i, columns)),
        None => Ok(()),
    }
}

/// The error for the bad value `values[i]` (node-major, `columns` per node).
fn bad_value(values: &[f64], i: usize, columns: usize) -> TrackError {
    let (node, column, value) = (i / columns, i % columns, values[i]);
    if value.is_finite() {
        TrackError::NonPositiveLogValue {
            node,
            column,
            value,
        }
    } else {
        TrackError::NonFiniteValue {
            node,
            column,
            value,
        }
    }
}

/// [`gather`] and the checks of [`check_values`] in one pass: `None` if every value is finite
/// (and positive in the `log` columns), else the lowest caller-order flat index of a bad one
/// (`out` is then partly written).
fn gather_checked(
    order: &[u32],
    values: &[f64],
    columns: usize,
    log: &[bool],
    out: &mut [f64],
) -> Option<usize> {
    let log_columns: Vec<usize> = (0..columns).filter(|&c| log[c]).collect();
    out.par_chunks_mut(GATHER_CHUNK * columns)
        .zip(order.par_chunks(GATHER_CHUNK))
        .filter_map(|(out, order)| {
            let mut bad: Option<usize> = None;
            for (row, &k) in out.chunks_exact_mut(columns).zip(order) {
                let k = k as usize;
                let src = &values[k * columns..(k + 1) * columns];
                row.copy_from_slice(src);
                let mut fine = src.iter().all(|x| x.is_finite());
                for &c in &log_columns {
                    fine &= row[c] > 0.0;
                    row[c] = row[c].ln();
                }
                if !fine {
                    let first = (0..columns)
                        .find(|&c| !src[c].is_finite() || (log[c] && src[c] <= 0.0))
                        .expect("a bad value in the row");
                    let i = k * columns + first;
                    bad = Some(bad.map_or(i, |b| b.min(i)));
                }
            }
            bad
        })
        .min()
}

/// Copies caller-ordered node-major `values` into storage order, taking `ln` in the `log`
/// columns: `out` row `i` is the row of caller node `order[i]`.
fn gather(order: &[u32], values: &[f64], columns: usize, log: &[bool], out: &mut [f64]) {
    let log_columns: Vec<usize> = (0..columns).filter(|&c| log[c]).collect();
    out.par_chunks_mut(GATHER_CHUNK * columns)
        .zip(order.par_chunks(GATHER_CHUNK))
        .for_each(|(out, order)| {
            for (row, &k) in out.chunks_exact_mut(columns).zip(order) {
                let k = k as usize;
                row.copy_from_slice(&values[k * columns..(k + 1) * columns]);
                for &c in &log_columns {
                    row[c] = row[c].ln();
                }
            }
        });
}
