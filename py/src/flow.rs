//! `dispmix.flow`: the flow stage solved in memory, and the exact power-law Couette solution.

use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;

use dispmix_cli::case::Case;
use dispmix_cli::stages::flow::{solve, FlowSettings, ResumeFrom};

use crate::vector;

/// The flow of a case: the mesh, the fields of the last step, per-step diagnostics.
#[pyclass(frozen, module = "dispmix._dispmix", name = "FlowResult")]
pub struct PyFlowResult {
    /// The resolved case as JSON (every default filled in).
    #[pyo3(get)]
    case_json: String,
    centres: Vec<[f64; 2]>,
    areas: Vec<f64>,
    zone: Vec<usize>,
    vertices: Vec<[f64; 2]>,
    offsets: Vec<usize>,
    cell_vertices: Vec<usize>,
    velocity: Vec<[f64; 2]>,
    pressure: Vec<f64>,
    viscosity: Vec<f64>,
    shear_rate: Vec<f64>,
    stress: Vec<f64>,
    lambda: Vec<f64>,
    node_positions: Vec<[f64; 2]>,
    node_values: Vec<[f64; 7]>,
    #[pyo3(get)]
    times: Vec<f64>,
    #[pyo3(get)]
    mean_mixing_index_per_step: Vec<f64>,
    #[pyo3(get)]
    iterations: Vec<usize>,
    #[pyo3(get)]
    mass_imbalance: Vec<f64>,
    /// Torque of the fluid on each patch at the last step, N m/m, by patch name.
    #[pyo3(get)]
    patch_torque: Vec<(String, f64)>,
}

fn points<'py>(py: Python<'py>, p: &[[f64; 2]]) -> Bound<'py, PyArray2<f64>> {
    let flat: Vec<f64> = p.iter().flatten().copied().collect();
    numpy::PyArray1::from_vec(py, flat)
        .reshape([p.len(), 2])
        .expect("the length is 2 n")
}

#[pymethods]
impl PyFlowResult {
    /// The resolved case as a dict (every default filled in).
    #[getter]
    fn case<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        py.import("json")?.call_method1("loads", (&self.case_json,))
    }
    /// Cell centroids at the last step's pose, m, shape (n, 2).
    #[getter]
    fn cell_centres<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        points(py, &self.centres)
    }
    /// Cell areas, m^2.
    #[getter]
    fn cell_areas<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.areas)
    }
    /// Zone of each cell (0 the stator).
    #[getter]
    fn cell_zone<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<usize>> {
        PyArray1::from_slice(py, &self.zone)
    }
    /// Vertex positions at the last step's pose, m, shape (v, 2).
    #[getter]
    fn vertices<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        points(py, &self.vertices)
    }
    /// Cell polygons: `cell_vertices[cell_offsets[c]:cell_offsets[c+1]]`.
    #[getter]
    fn cell_offsets<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<usize>> {
        PyArray1::from_slice(py, &self.offsets)
    }
    /// Concatenated counter-clockwise vertex indices of the cells.
    #[getter]
    fn cell_vertices<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<usize>> {
        PyArray1::from_slice(py, &self.cell_vertices)
    }
    /// Cell velocity, m/s, shape (n, 2).
    #[getter]
    fn velocity<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        points(py, &self.velocity)
    }
    /// Cell pressure, Pa.
    #[getter]
    fn pressure<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.pressure)
    }
    /// Cell viscosity, Pa s.
    #[getter]
    fn viscosity<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.viscosity)
    }
    /// Cell shear rate, 1/s.
    #[getter]
    fn shear_rate<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.shear_rate)
    }
    /// Cell shear stress mu * gdot, Pa.
    #[getter]
    fn stress<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.stress)
    }
    /// Cell mixing index lambda.
    #[getter]
    fn mixing_index<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.lambda)
    }
    /// Area-weighted mean mixing index of the last step.
    #[getter]
    fn mean_mixing_index(&self) -> f64 {
        let a: f64 = self.areas.iter().sum();
        self.lambda
            .iter()
            .zip(&self.areas)
            .map(|(l, w)| l * w)
            .sum::<f64>()
            / a
    }
    /// Tracking node positions at the last step's pose, m, shape (m, 2).
    #[getter]
    fn node_positions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        points(py, &self.node_positions)
    }
    /// `u, v, du/dx, du/dy, dv/dx, dv/dy, mu` at the tracking nodes, shape (m, 7).
    #[getter]
    fn node_values<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let flat: Vec<f64> = self.node_values.iter().flatten().copied().collect();
        PyArray1::from_vec(py, flat)
            .reshape([self.node_values.len(), 7])
            .expect("the length is 7 m")
    }

    fn __repr__(&self) -> String {
        format!(
            "FlowResult(cells={}, steps={}, mean_mixing_index={:.4})",
            self.centres.len(),
            self.times.len(),
            self.mean_mixing_index()
        )
    }
}

/// Merges `patch` into `base`, object by object.
fn merge(base: &mut serde_json::Value, patch: serde_json::Value) {
    match (base, patch) {
        (serde_json::Value::Object(b), serde_json::Value::Object(p)) => {
            for (k, v) in p {
                match b.get_mut(&k) {
                    Some(slot) if slot.is_object() && v.is_object() => merge(slot, v),
                    _ => {
                        b.insert(k, v);
                    }
                }
            }
        }
        (b, p) => *b = p,
    }
}

/// Solves the `[flow]` section of a case (JSON with the case file's structure, a TOML path, or
/// the default), with `overrides_json` (keys of `[flow]`) merged over it.
#[pyfunction]
#[pyo3(signature = (case_json=None, case_path=None, overrides_json=None))]
pub fn flow_solve(
    py: Python<'_>,
    case_json: Option<String>,
    case_path: Option<std::path::PathBuf>,
    overrides_json: Option<String>,
) -> PyResult<PyFlowResult> {
    let result = py.detach(|| -> anyhow::Result<PyFlowResult> {
        let mut case = match (case_json, case_path) {
            (Some(json), _) => Case::from_json(&json)?,
            (None, Some(path)) => Case::load(&path)?,
            (None, None) => Case::default(),
        };
        if let Some(over) = overrides_json {
            let patch: serde_json::Value = serde_json::from_str(&over)?;
            let mut value = serde_json::to_value(&case)?;
            merge(&mut value, serde_json::json!({ "flow": patch }));
            case = Case::from_json(&value.to_string())?;
        }
        let settings = FlowSettings::resolve(&case.flow)?;
        let mesh = settings.geometry.mesh().map_err(|e| {
            dispmix_cli::InputError::new(format!("flow.{}: {e}", settings.geometry.name()))
        })?;
        let stored = dispmix_cli::store::flow::StoredMesh::from_mesh(&mesh);
        let mut out = PyFlowResult {
            case_json: serde_json::to_string(&case)?,
            centres: Vec::new(),
            areas: stored.cell_area.clone(),
            zone: stored.cell_zone.clone(),
            vertices: Vec::new(),
            offsets: stored.cell_offsets.clone(),
            cell_vertices: stored.cell_vertices.clone(),
            velocity: Vec::new(),
            pressure: Vec::new(),
            viscosity: Vec::new(),
            shear_rate: Vec::new(),
            stress: Vec::new(),
            lambda: Vec::new(),
            node_positions: Vec::new(),
            node_values: Vec::new(),
            times: Vec::new(),
            mean_mixing_index_per_step: Vec::new(),
            iterations: Vec::new(),
            mass_imbalance: Vec::new(),
            patch_torque: Vec::new(),
        };
        let mut last = None;
        solve(
            &settings,
            mesh.clone(),
            ResumeFrom::default(),
            &::flow::NoProgress,
            |s| {
                out.times.push(s.time);
                out.mean_mixing_index_per_step
                    .push(s.solution.mean_mixing_index());
                out.iterations.push(s.solution.info.iterations);
                out.mass_imbalance.push(s.solution.info.mass_imbalance);
                last = Some(s.solution.clone());
                Ok(())
            },
        )?;
        let sol = last.expect("at least one step is solved");
        out.vertices = stored.posed_vertices(&sol.zone_angles);
        out.centres = sol.cell_centre;
        out.velocity = sol.velocity;
        out.pressure = sol.pressure;
        out.viscosity = sol.viscosity;
        out.shear_rate = sol.shear_rate;
        out.stress = sol.stress;
        out.lambda = sol.mixing_index;
        out.node_positions = sol.nodes.position;
        out.node_values = sol.nodes.values;
        out.patch_torque = mesh
            .patches
            .iter()
            .map(|p| p.name.clone())
            .zip(sol.patch_torque)
            .collect();
        Ok(out)
    });
    result.map_err(crate::cli_err)
}

/// Exact power-law Couette flow: `(u_theta(r), torque per unit length)` for an inner cylinder of
/// radius `r_inner` turning at `omega` inside a resting one of radius `r_outer`.
#[pyfunction]
#[pyo3(signature = (r, *, r_inner, r_outer, omega, n, k))]
pub fn couette_exact<'py>(
    py: Python<'py>,
    r: &Bound<'py, PyAny>,
    r_inner: f64,
    r_outer: f64,
    omega: f64,
    n: f64,
    k: f64,
) -> PyResult<(Bound<'py, PyArray1<f64>>, f64)> {
    let check = |name: &str, v: f64| {
        if !(v.is_finite() && v > 0.0) {
            return Err(crate::invalid(
                name,
                format!("must be finite and > 0, got {v}"),
            ));
        }
        Ok(())
    };
    check("r_inner", r_inner)?;
    check("r_outer", r_outer)?;
    check("n", n)?;
    check("k", k)?;
    if r_outer <= r_inner {
        return Err(crate::invalid(
            "r_outer",
            format!("must exceed r_inner = {r_inner}, got {r_outer}"),
        ));
    }
    if !omega.is_finite() {
        return Err(crate::invalid(
            "omega",
            format!("must be finite, got {omega}"),
        ));
    }
    let r = vector(py, "r", r)?;
    if let Some(x) = r.iter().find(|&&x| !(x >= r_inner && x <= r_outer)) {
        return Err(crate::invalid(
            "r",
            format!("must lie in [r_inner, r_outer] = [{r_inner}, {r_outer}], got {x}"),
        ));
    }
    let torque = ::flow::analytic::couette(r_inner, r_inner, r_outer, omega, n, k).1;
    let u: Vec<f64> = r
        .iter()
        .map(|&x| ::flow::analytic::couette(x, r_inner, r_outer, omega, n, k).0)
        .collect();
    Ok((PyArray1::from_vec(py, u), torque))
}
