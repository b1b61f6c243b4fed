//! `dispmix.sd`: Stokesian dynamics of rigid spheres.

use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;

use sd::{solve_mobility as rust_solve_mobility, HydroParams, Parallelism, SdError};

use crate::{invalid, IntegrationError, InvalidArgumentError};

fn sd_err(e: SdError) -> PyErr {
    match e {
        SdError::Diverged { .. } => IntegrationError::new_err(e.to_string()),
        _ => InvalidArgumentError::new_err(e.to_string()),
    }
}

/// Reads an (n, 3) float array, naming the argument.
fn vectors(
    py: Python<'_>,
    name: &str,
    value: &Bound<'_, PyAny>,
    n: Option<usize>,
) -> PyResult<Vec<[f64; 3]>> {
    let np = py.import("numpy")?;
    let arr = np
        .getattr("ascontiguousarray")?
        .call1((value, "float64"))
        .map_err(|e| invalid(name, format!("must be an (n, 3) array of numbers ({e})")))?;
    let a: PyReadonlyArray2<f64> = arr
        .extract()
        .map_err(|_| invalid(name, "must be a two-dimensional (n, 3) array"))?;
    let shape = a.shape();
    if shape[1] != 3 || n.is_some_and(|n| n != shape[0]) {
        let want = n.map_or("n".to_string(), |n| n.to_string());
        return Err(invalid(
            name,
            format!("must have shape ({want}, 3), got {shape:?}"),
        ));
    }
    Ok(a.as_slice()?
        .chunks(3)
        .map(|c| [c[0], c[1], c[2]])
        .collect())
}

/// Result of `dispmix.sd.solve_mobility`.
#[pyclass(frozen, module = "dispmix._dispmix", name = "MobilitySolution")]
pub struct PyMobilitySolution {
    #[pyo3(get)]
    velocities: Py<PyAny>,
    #[pyo3(get)]
    angular_velocities: Py<PyAny>,
    #[pyo3(get)]
    stresslets: Py<PyAny>,
}

/// Solves the FTS mobility problem; see `dispmix.sd.solve_mobility`.
#[pyfunction]
#[pyo3(signature = (positions, radius, forces, torques, grad_u, viscosity, *, lubrication_cutoff = 4.0))]
#[allow(clippy::too_many_arguments)]
pub fn solve_mobility(
    py: Python<'_>,
    positions: &Bound<'_, PyAny>,
    radius: f64,
    forces: &Bound<'_, PyAny>,
    torques: &Bound<'_, PyAny>,
    grad_u: &Bound<'_, PyAny>,
    viscosity: f64,
    lubrication_cutoff: f64,
) -> PyResult<PyMobilitySolution> {
    let x = vectors(py, "positions", positions, None)?;
    let n = x.len();
    let f = vectors(py, "forces", forces, Some(n))?;
    let t = vectors(py, "torques", torques, Some(n))?;
    let g = vectors(py, "grad_u", grad_u, Some(3))?;
    let grad = [g[0], g[1], g[2]];
    let params = HydroParams {
        lubrication_cutoff,
        parallelism: Parallelism::Rayon,
        ..HydroParams::default()
    };
    let sol = py
        .detach(|| rust_solve_mobility(&x, radius, viscosity, &f, &t, &grad, params))
        .map_err(sd_err)?;
    let flat3 = |v: &[[f64; 3]]| -> PyResult<Py<PyAny>> {
        Ok(
            PyArray1::from_vec(py, v.iter().flatten().copied().collect())
                .reshape([v.len(), 3])?
                .into_any()
                .unbind(),
        )
    };
    let s: Vec<f64> = sol
        .stresslets
        .iter()
        .flat_map(|m| m.iter().flatten().copied())
        .collect();
    Ok(PyMobilitySolution {
        velocities: flat3(&sol.velocities)?,
        angular_velocities: flat3(&sol.angular_velocities)?,
        stresslets: PyArray1::from_vec(py, s)
            .reshape([n, 3, 3])?
            .into_any()
            .unbind(),
    })
}

/// A fractal agglomerate by cluster-cluster aggregation; see `dispmix.sd.generate_agglomerate`.
/// Returns `(positions (n, 3) in units of a, bonds (n-1, 2))`.
#[pyfunction]
#[pyo3(signature = (n, *, df = 2.3, kf = None, seed = 0))]
pub fn generate_agglomerate(
    py: Python<'_>,
    n: usize,
    df: f64,
    kf: Option<f64>,
    seed: u64,
) -> PyResult<(Py<PyAny>, Py<PyAny>)> {
    let params = sd::aggregate::AggregateParams {
        df,
        kf: kf.unwrap_or(sd::aggregate::DEFAULT_KF),
        seed,
        ..sd::aggregate::AggregateParams::default()
    };
    let agg = py
        .detach(|| sd::aggregate::generate(n, params))
        .map_err(|e| InvalidArgumentError::new_err(e.to_string()))?;
    let positions = PyArray1::from_vec(py, agg.positions.iter().flatten().copied().collect())
        .reshape([agg.positions.len(), 3])?
        .into_any()
        .unbind();
    let bonds: Vec<u64> = agg
        .bonds
        .iter()
        .flat_map(|&(i, j)| [i as u64, j as u64])
        .collect();
    let bonds = PyArray1::from_vec(py, bonds)
        .reshape([agg.bonds.len(), 2])?
        .into_any()
        .unbind();
    Ok((positions, bonds))
}

/// Result of `dispmix.sd.simulate_breakup`: scalars, the time history as arrays, fragment sizes.
#[pyclass(frozen, module = "dispmix._dispmix", name = "BreakupResult")]
pub struct PyBreakupResult {
    #[pyo3(get)]
    critical_stress: Option<f64>,
    #[pyo3(get)]
    breakup_time: Option<f64>,
    #[pyo3(get)]
    times: Py<PyAny>,
    #[pyo3(get)]
    stress: Py<PyAny>,
    #[pyo3(get)]
    strain: Py<PyAny>,
    #[pyo3(get)]
    rg: Py<PyAny>,
    #[pyo3(get)]
    rg_largest: Py<PyAny>,
    #[pyo3(get)]
    coordination: Py<PyAny>,
    #[pyo3(get)]
    fragments: Py<PyAny>,
    #[pyo3(get)]
    fragments_first: Py<PyAny>,
    #[pyo3(get)]
    fragments_final: Py<PyAny>,
    #[pyo3(get)]
    final_positions: Py<PyAny>,
    #[pyo3(get)]
    steps: usize,
    #[pyo3(get)]
    restructuring_events: usize,
    #[pyo3(get)]
    bonds_broken: usize,
    #[pyo3(get)]
    plastic_slips: u64,
    #[pyo3(get)]
    equilibrium: bool,
}

/// One shear ramp on an agglomerate; see `dispmix.sd.simulate_breakup`.
#[pyfunction]
#[pyo3(signature = (
    positions, *, radius = 1e-7, hamaker = 9.66e-20, viscosity = 1e3, stress_rate = 1e6,
    initial_stress = 0.0, dt = 1e-5, far_field_refresh = 10, hold_steps_stable = 10_000,
    max_time = 1.0, record_every = 100, gradient = None, threads = false
))]
#[allow(clippy::too_many_arguments)]
pub fn simulate_breakup(
    py: Python<'_>,
    positions: &Bound<'_, PyAny>,
    radius: f64,
    hamaker: f64,
    viscosity: f64,
    stress_rate: f64,
    initial_stress: f64,
    dt: f64,
    far_field_refresh: usize,
    hold_steps_stable: usize,
    max_time: f64,
    record_every: usize,
    gradient: Option<&Bound<'_, PyAny>>,
    threads: bool,
) -> PyResult<PyBreakupResult> {
    let x = vectors(py, "positions", positions, None)?;
    let mut ramp = sd::ShearRamp {
        initial_stress,
        stress_rate,
        hold_steps_stable,
        max_time,
        record_every,
        ..sd::ShearRamp::default()
    };
    if let Some(g) = gradient {
        let g = vectors(py, "gradient", g, Some(3))?;
        ramp.gradient = [g[0], g[1], g[2]];
    }
    let mut params = sd::DemParams {
        viscosity,
        dt,
        far_field_refresh,
        parallelism: if threads {
            Parallelism::Rayon
        } else {
            Parallelism::Sequential
        },
        ..sd::DemParams::default()
    };
    params.contact.radius = radius;
    params.contact.hamaker = hamaker;
    let r = py
        .detach(|| {
            sd::simulate_breakup(&x, &params, &ramp, &mut |_: &sd::DemProgress| {
                std::ops::ControlFlow::Continue(())
            })
        })
        .map_err(sd_err)?;
    let column = |f: &dyn Fn(&sd::HistoryRow) -> f64| -> Py<PyAny> {
        PyArray1::from_vec(py, r.history.iter().map(f).collect())
            .into_any()
            .unbind()
    };
    let sizes = |v: &[usize]| -> Py<PyAny> {
        PyArray1::from_vec(py, v.iter().map(|&s| s as u64).collect())
            .into_any()
            .unbind()
    };
    let last = &r.snapshots.last().expect("a final snapshot").positions;
    let final_positions = PyArray1::from_vec(py, last.iter().flatten().copied().collect())
        .reshape([last.len(), 3])?
        .into_any()
        .unbind();
    Ok(PyBreakupResult {
        critical_stress: r.critical_stress,
        breakup_time: r.breakup_time,
        times: column(&|h: &sd::HistoryRow| h.time),
        stress: column(&|h: &sd::HistoryRow| h.stress),
        strain: column(&|h: &sd::HistoryRow| h.strain),
        rg: column(&|h: &sd::HistoryRow| h.rg_over_a),
        rg_largest: column(&|h: &sd::HistoryRow| h.rg_largest_over_a),
        coordination: column(&|h: &sd::HistoryRow| h.coordination),
        fragments: sizes(&r.history.iter().map(|h| h.fragments).collect::<Vec<_>>()),
        fragments_first: sizes(&r.fragments_first),
        fragments_final: sizes(&r.fragments_final),
        final_positions,
        steps: r.steps,
        restructuring_events: r.restructuring_events,
        bonds_broken: r.bonds_broken,
        plastic_slips: r.plastic_slips,
        equilibrium: r.equilibrium,
    })
}
