//! `dispmix.track`: modified quadratic Shepard interpolation and first-passage-time breakup
//! frequencies.

use std::sync::Arc;

use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use rayon::prelude::*;

use track::fpt::{breakup_frequency as rust_breakup_frequency, Estimator, FptParams};
use track::shepard::{ShepardField, ShepardGeometry, ShepardParams};
use track::TrackError;

use crate::{invalid, vector, InvalidArgumentError};

fn track_err(e: TrackError) -> PyErr {
    InvalidArgumentError::new_err(e.to_string())
}

/// Modified quadratic Shepard interpolation of scattered 2-D data (QSHEP2D style).
#[pyclass(frozen, module = "dispmix._dispmix", name = "Shepard2D")]
pub struct PyShepard2D {
    field: Arc<ShepardField>,
    /// Whether `values` was 1-D (results drop the column axis).
    flat: bool,
}

fn query_points(
    py: Python<'_>,
    px: &Bound<'_, PyAny>,
    py_: &Bound<'_, PyAny>,
) -> PyResult<Vec<[f64; 2]>> {
    let x = vector(py, "px", px)?;
    let y = vector(py, "py", py_)?;
    if x.len() != y.len() {
        return Err(invalid(
            "py",
            format!("length {} does not match len(px) = {}", y.len(), x.len()),
        ));
    }
    Ok(x.into_iter().zip(y).map(|(a, b)| [a, b]).collect())
}

#[pymethods]
impl PyShepard2D {
    #[new]
    #[pyo3(signature = (x, y, values, *, nq = 13, nw = 19))]
    fn new(
        py: Python<'_>,
        x: &Bound<'_, PyAny>,
        y: &Bound<'_, PyAny>,
        values: &Bound<'_, PyAny>,
        nq: usize,
        nw: usize,
    ) -> PyResult<Self> {
        let xs = vector(py, "x", x)?;
        let ys = vector(py, "y", y)?;
        if xs.len() != ys.len() {
            return Err(invalid(
                "y",
                format!("length {} does not match len(x) = {}", ys.len(), xs.len()),
            ));
        }
        let np = py.import("numpy")?;
        let arr = np.getattr("asarray")?.call1((values, "float64"))?;
        let ndim: usize = arr.getattr("ndim")?.extract()?;
        let (data, columns, flat) = match ndim {
            1 => (vector(py, "values", &arr)?, 1, true),
            2 => {
                let arr = np.getattr("ascontiguousarray")?.call1((arr,))?;
                let a: PyReadonlyArray2<f64> = arr.extract()?;
                (a.as_slice()?.to_vec(), a.shape()[1], false)
            }
            _ => return Err(invalid("values", "must be 1-D (n,) or 2-D (n, columns)")),
        };
        if data.len() != xs.len() * columns {
            return Err(invalid(
                "values",
                format!(
                    "has {} rows but there are {} nodes",
                    data.len() / columns.max(1),
                    xs.len()
                ),
            ));
        }
        let points: Vec<[f64; 2]> = xs.into_iter().zip(ys).map(|(a, b)| [a, b]).collect();
        let params = ShepardParams { nq, nw };
        let field = py
            .detach(|| -> Result<ShepardField, TrackError> {
                let geometry = Arc::new(ShepardGeometry::new(points, params)?);
                ShepardField::new(geometry, data, columns)
            })
            .map_err(track_err)?;
        Ok(Self {
            field: Arc::new(field),
            flat,
        })
    }

    /// Interpolated values at the points `(px[i], py[i])`: shape (m,) for 1-D values, else (m, columns).
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        px: &Bound<'py, PyAny>,
        py_: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let c = self.field.columns();
        let (m, arr) =
            self.at_points(py, px, py_, c, |field, p, out| field.evaluate_into(p, out))?;
        if self.flat {
            Ok(arr.into_any())
        } else {
            Ok(arr.reshape([m, c])?.into_any())
        }
    }

    /// Gradients `(dQ/dx, dQ/dy)`: shape (m, 2) for 1-D values, else (m, columns, 2).
    fn gradient<'py>(
        &self,
        py: Python<'py>,
        px: &Bound<'py, PyAny>,
        py_: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let c = self.field.columns();
        let (m, arr) = self.at_points(py, px, py_, 2 * c, |field, p, out| {
            let mut values = vec![0.0; c];
            let mut grads = vec![[0.0; 2]; c];
            field.evaluate_with_gradient_into(p, &mut values, &mut grads)?;
            for (o, g) in out.chunks_exact_mut(2).zip(&grads) {
                o.copy_from_slice(g);
            }
            Ok(())
        })?;
        if self.flat {
            Ok(arr.reshape([m, 2])?.into_any())
        } else {
            Ok(arr.reshape([m, c, 2])?.into_any())
        }
    }

    /// Number of nodes.
    #[getter]
    fn n(&self) -> usize {
        self.field.geometry().len()
    }

    /// Number of value columns.
    #[getter]
    fn columns(&self) -> usize {
        self.field.columns()
    }
}

impl PyShepard2D {
    /// Runs `each(field, point, out)` for every query point in parallel, with the GIL released,
    /// each writing `width` numbers; returns the point count and the flat results.
    fn at_points<'py>(
        &self,
        py: Python<'py>,
        px: &Bound<'py, PyAny>,
        py_: &Bound<'py, PyAny>,
        width: usize,
        each: impl Fn(&ShepardField, [f64; 2], &mut [f64]) -> Result<(), TrackError> + Sync,
    ) -> PyResult<(usize, Bound<'py, PyArray1<f64>>)> {
        let points = query_points(py, px, py_)?;
        let field = Arc::clone(&self.field);
        let out = py
            .detach(|| -> Result<Vec<f64>, TrackError> {
                let mut out = vec![0.0; points.len() * width];
                out.par_chunks_mut(width)
                    .zip(points.par_iter())
                    .try_for_each(|(o, &p)| each(&field, p, o))?;
                Ok(out)
            })
            .map_err(track_err)?;
        Ok((points.len(), PyArray1::from_vec(py, out)))
    }
}

/// Result of `dispmix.track.breakup_frequency`.
#[pyclass(frozen, module = "dispmix._dispmix", name = "BreakupFrequency")]
pub struct PyBreakupFrequency {
    #[pyo3(get)]
    thresholds: Py<PyAny>,
    #[pyo3(get)]
    frequency: Py<PyAny>,
    #[pyo3(get)]
    low: Py<PyAny>,
    #[pyo3(get)]
    high: Py<PyAny>,
    #[pyo3(get)]
    std_error: Py<PyAny>,
    #[pyo3(get)]
    censored_fraction: Py<PyAny>,
    #[pyo3(get)]
    events: Py<PyAny>,
    #[pyo3(get)]
    estimator: String,
    #[pyo3(get)]
    dt: f64,
}

/// First-passage-time breakup frequency of stress signals; see `dispmix.track.breakup_frequency`.
#[pyfunction]
#[pyo3(signature = (stress, dt, thresholds, *, estimator = "censored", resamples = 200, confidence = 0.95, seed = 2022))]
#[allow(clippy::too_many_arguments)]
pub fn breakup_frequency(
    py: Python<'_>,
    stress: &Bound<'_, PyAny>,
    dt: f64,
    thresholds: &Bound<'_, PyAny>,
    estimator: &str,
    resamples: usize,
    confidence: f64,
    seed: u64,
) -> PyResult<PyBreakupFrequency> {
    let estimator_kind = match estimator {
        "censored" => Estimator::Censored,
        "paper" => Estimator::Paper,
        other => {
            return Err(invalid(
                "estimator",
                format!("must be \"censored\" or \"paper\", got {other:?}"),
            ))
        }
    };
    let thresholds = vector(py, "thresholds", thresholds)?;
    // A 2-D array (trajectories x samples) or a sequence of 1-D signals of any lengths.
    let np = py.import("numpy")?;
    let signals: Vec<Vec<f64>> = match np.getattr("asarray")?.call1((stress, "float64")) {
        Ok(arr) if arr.getattr("ndim")?.extract::<usize>()? == 2 => {
            let arr = np.getattr("ascontiguousarray")?.call1((arr,))?;
            let a: PyReadonlyArray2<f64> = arr.extract()?;
            let cols = a.shape()[1];
            a.as_slice()?
                .chunks(cols.max(1))
                .map(|c| c.to_vec())
                .collect()
        }
        _ => {
            let mut out = Vec::new();
            for (i, item) in stress.try_iter()?.enumerate() {
                out.push(vector(py, &format!("stress[{i}]"), &item?)?);
            }
            out
        }
    };
    let params = FptParams {
        resamples,
        confidence,
        seed,
    };
    let result = py
        .detach(|| rust_breakup_frequency(&signals, dt, &thresholds, params))
        .map_err(track_err)?;
    let est = result.estimate(estimator_kind);
    let arr = |v: &[f64]| -> Py<PyAny> { PyArray1::from_slice(py, v).into_any().unbind() };
    let events: Vec<u64> = result.totals.iter().map(|t| t.events).collect();
    Ok(PyBreakupFrequency {
        thresholds: arr(&result.thresholds),
        frequency: arr(&est.frequency),
        low: arr(&est.low),
        high: arr(&est.high),
        std_error: arr(&est.std_error),
        censored_fraction: arr(&result.censored_fraction),
        events: PyArray1::from_vec(py, events).into_any().unbind(),
        estimator: estimator.to_string(),
        dt,
    })
}

/// Runs the tracking stage; see `dispmix.track.run`. Returns `(tracers, records, put-backs)`, or
/// `None` when the output was already up to date.
#[pyfunction]
#[pyo3(signature = (case_json = None, case_path = None, flow = None, out = "track.h5".to_string()))]
pub fn track_run(
    py: Python<'_>,
    case_json: Option<String>,
    case_path: Option<std::path::PathBuf>,
    flow: Option<std::path::PathBuf>,
    out: String,
) -> PyResult<Option<(usize, usize, u64)>> {
    use dispmix_cli::case::Case;
    py.detach(|| -> anyhow::Result<Option<(usize, usize, u64)>> {
        let case = match (case_json, case_path) {
            (Some(json), _) => Case::from_json(&json)?,
            (None, Some(path)) => Case::load(&path)?,
            (None, None) => Case::default(),
        };
        let bar = indicatif::ProgressBar::hidden();
        let outcome = dispmix_cli::stages::track::stage::run_stage(
            &case,
            flow.as_deref(),
            std::path::Path::new(&out),
            &bar,
        )?;
        Ok(outcome
            .histories
            .map(|h| (h.tracers, h.samples(), h.put_backs())))
    })
    .map_err(crate::cli_err)
}
