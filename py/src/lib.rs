//! Python bindings of dispmix: `dispmix._dispmix`, wrapped by the pure-Python package `dispmix`.
//!
//! Every Rust error becomes one exception class under `dispmix.DispmixError`; bad arguments raise
//! `dispmix.InvalidArgumentError` naming the argument.

use std::cell::RefCell;

mod flow;
mod sd;
mod track;

use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use pbe::ode::{solve_adams as rust_solve_adams, AdamsOptions, Atol, OdeError, Status};
use pbe::{Kernel, KernelTable, Method, PbeError, PbeProblem};

create_exception!(
    _dispmix,
    DispmixError,
    PyException,
    "Base class of every dispmix error."
);
create_exception!(
    _dispmix,
    InvalidArgumentError,
    DispmixError,
    "An argument is out of its allowed range; the message names it."
);
create_exception!(
    _dispmix,
    IntegrationError,
    DispmixError,
    "A time integration could not proceed (a non-finite state, or the right-hand side failed)."
);

fn pbe_err(e: PbeError) -> PyErr {
    match e {
        PbeError::InvalidArgument { .. } => InvalidArgumentError::new_err(e.to_string()),
        PbeError::Ode(o) => ode_err(o),
    }
}

fn ode_err(e: OdeError) -> PyErr {
    match e {
        OdeError::Rhs { .. } | OdeError::NonFinite { .. } => {
            IntegrationError::new_err(e.to_string())
        }
        other => InvalidArgumentError::new_err(other.to_string()),
    }
}

pub(crate) fn invalid(name: &str, message: impl std::fmt::Display) -> PyErr {
    InvalidArgumentError::new_err(format!("{name}: {message}"))
}

/// Converts any array-like to a contiguous 1-D float64 vector, naming the argument on failure.
pub(crate) fn vector(py: Python<'_>, name: &str, value: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    let np = py.import("numpy")?;
    let kwargs = PyDict::new(py);
    kwargs.set_item("dtype", "float64")?;
    let arr = np
        .getattr("ascontiguousarray")?
        .call((value,), Some(&kwargs))
        .map_err(|e| invalid(name, format!("must be an array of numbers ({e})")))?;
    let arr: PyReadonlyArray1<f64> = arr
        .extract()
        .map_err(|_| invalid(name, "must be one-dimensional"))?;
    Ok(arr.as_slice()?.to_vec())
}

/// Result of `dispmix.pbe.solve`.
#[pyclass(frozen, module = "dispmix._dispmix", name = "PbeResult")]
struct PyPbeResult {
    #[pyo3(get)]
    t: Py<PyAny>,
    #[pyo3(get)]
    n: Py<PyAny>,
    #[pyo3(get)]
    number: Py<PyAny>,
    #[pyo3(get)]
    mass: Py<PyAny>,
    #[pyo3(get)]
    mean_size: Py<PyAny>,
    #[pyo3(get)]
    mass_mean_size: Py<PyAny>,
    #[pyo3(get)]
    fine_mass_fraction: Py<PyAny>,
    #[pyo3(get)]
    nfev: usize,
    #[pyo3(get)]
    nsteps: usize,
    #[pyo3(get)]
    nrejected: usize,
    #[pyo3(get)]
    stability_limited: bool,
    #[pyo3(get)]
    max_mass_error: f64,
    #[pyo3(get)]
    success: bool,
    #[pyo3(get)]
    message: String,
    #[pyo3(get)]
    method: String,
}

#[pymethods]
impl PyPbeResult {
    fn __repr__(&self) -> String {
        format!(
            "PbeResult(method={:?}, success={}, nsteps={}, nfev={}, max_mass_error={:.2e})",
            self.method, self.success, self.nsteps, self.nfev, self.max_mass_error
        )
    }
}

fn parse_kernel(py: Python<'_>, kernel: &Bound<'_, PyAny>, classes: usize) -> PyResult<Kernel> {
    if let Ok(name) = kernel.extract::<String>() {
        return Kernel::from_name(&name).map_err(pbe_err);
    }
    let np = py.import("numpy")?;
    let kwargs = PyDict::new(py);
    kwargs.set_item("dtype", "float64")?;
    let arr = np
        .getattr("ascontiguousarray")?
        .call((kernel,), Some(&kwargs))
        .map_err(|_| {
            invalid(
                "kernel",
                "must be \"ternary\", \"binary-uniform\" or a 2-D array",
            )
        })?;
    let arr: PyReadonlyArray2<f64> = arr.extract().map_err(|_| {
        invalid(
            "kernel",
            "must be \"ternary\", \"binary-uniform\" or a 2-D array beta[p-1, q-1]",
        )
    })?;
    let shape = arr.shape();
    if shape != [classes, classes] {
        return Err(invalid(
            "kernel",
            format!("table shape {shape:?} does not match ({classes}, {classes}) from n0"),
        ));
    }
    let table = KernelTable::new(classes, arr.as_slice()?.to_vec()).map_err(pbe_err)?;
    Ok(Kernel::Table(table))
}

/// Solves the fragmentation population balance; see `dispmix.pbe.solve`.
#[pyfunction]
#[pyo3(signature = (n0, rates, t_eval, *, kernel = None, method = "adams", rtol = 1e-8, atol = 1e-12, max_steps = 5_000_000))]
#[allow(clippy::too_many_arguments)]
fn pbe_solve(
    py: Python<'_>,
    n0: &Bound<'_, PyAny>,
    rates: &Bound<'_, PyAny>,
    t_eval: &Bound<'_, PyAny>,
    kernel: Option<&Bound<'_, PyAny>>,
    method: &str,
    rtol: f64,
    atol: f64,
    max_steps: usize,
) -> PyResult<PyPbeResult> {
    let n0 = vector(py, "n0", n0)?;
    let rates = vector(py, "rates", rates)?;
    let t_eval = vector(py, "t_eval", t_eval)?;
    if n0.len() != rates.len() {
        return Err(invalid(
            "rates",
            format!(
                "length {} does not match len(n0) = {}",
                rates.len(),
                n0.len()
            ),
        ));
    }
    let kernel = match kernel {
        None => Kernel::Ternary,
        Some(k) => parse_kernel(py, k, n0.len())?,
    };
    let method = match method {
        "adams" => Method::Adams {
            rtol,
            atol,
            max_order: 12,
            max_steps,
        },
        "exact" => Method::Exact,
        other => {
            return Err(invalid(
                "method",
                format!("must be \"adams\" or \"exact\", got {other:?}"),
            ))
        }
    };
    let problem = PbeProblem { n0, rates, kernel };
    let sol = py
        .detach(|| pbe::solve(&problem, &t_eval, &method))
        .map_err(pbe_err)?;
    let classes = sol.classes;
    let rows = sol.t.len();
    let col = |f: fn(&pbe::Moments) -> f64| -> Py<PyAny> {
        PyArray1::from_vec(py, sol.moments.iter().map(f).collect())
            .into_any()
            .unbind()
    };
    Ok(PyPbeResult {
        t: PyArray1::from_slice(py, &sol.t).into_any().unbind(),
        n: PyArray1::from_slice(py, &sol.n)
            .reshape([rows, classes])?
            .into_any()
            .unbind(),
        number: col(|m| m.number),
        mass: col(|m| m.mass),
        mean_size: col(|m| m.mean_size),
        mass_mean_size: col(|m| m.mass_mean_size),
        fine_mass_fraction: col(|m| m.fine_mass_fraction),
        nfev: sol.info.nfev,
        nsteps: sol.info.nsteps,
        nrejected: sol.info.nrejected,
        stability_limited: sol.info.stability_limited,
        max_mass_error: sol.info.max_mass_error,
        success: sol.info.success,
        message: sol.info.message.clone(),
        method: sol.info.method.to_string(),
    })
}

/// The ternary kernel's daughters of a parent of size `q`: a list of `(p, beta)`.
#[pyfunction]
fn ternary_daughters(q: usize) -> Vec<(usize, f64)> {
    Kernel::ternary_daughters(q)
}

/// Result of `dispmix.ode.solve_adams`, with scipy's `solve_ivp` field names.
#[pyclass(frozen, module = "dispmix._dispmix", name = "OdeResult")]
struct PyOdeResult {
    #[pyo3(get)]
    t: Py<PyAny>,
    #[pyo3(get)]
    y: Py<PyAny>,
    #[pyo3(get)]
    nfev: usize,
    #[pyo3(get)]
    nsteps: usize,
    #[pyo3(get)]
    nrejected: usize,
    #[pyo3(get)]
    order: usize,
    #[pyo3(get)]
    stability_limited: bool,
    #[pyo3(get)]
    status: i32,
    #[pyo3(get)]
    message: String,
    #[pyo3(get)]
    success: bool,
}

#[pymethods]
impl PyOdeResult {
    fn __repr__(&self) -> String {
        format!(
            "OdeResult(success={}, status={}, nsteps={}, nfev={}, message={:?})",
            self.success, self.status, self.nsteps, self.nfev, self.message
        )
    }
}

/// A Python exception raised inside the user's right-hand side, carried through the integrator.
#[derive(Debug)]
struct CallbackFailed;

impl std::fmt::Display for CallbackFailed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("the right-hand side raised an exception")
    }
}

impl std::error::Error for CallbackFailed {}

/// Integrates `dy/dt = fun(t, y)` with the Adams-Moulton method; see `dispmix.ode.solve_adams`.
#[pyfunction]
#[pyo3(signature = (fun, t_span, y0, *, rtol = 1e-3, atol = None, t_eval = None, max_order = 12, first_step = None, max_step = f64::INFINITY, max_steps = 500_000))]
#[allow(clippy::too_many_arguments)]
fn ode_solve_adams(
    py: Python<'_>,
    fun: &Bound<'_, PyAny>,
    t_span: (f64, f64),
    y0: &Bound<'_, PyAny>,
    rtol: f64,
    atol: Option<&Bound<'_, PyAny>>,
    t_eval: Option<&Bound<'_, PyAny>>,
    max_order: usize,
    first_step: Option<f64>,
    max_step: f64,
    max_steps: usize,
) -> PyResult<PyOdeResult> {
    if !fun.is_callable() {
        return Err(invalid("fun", "must be callable as fun(t, y)"));
    }
    let y0 = vector(py, "y0", y0)?;
    let n = y0.len();
    let atol = match atol {
        None => Atol::Scalar(1e-6),
        Some(a) => {
            if let Ok(v) = a.extract::<f64>() {
                Atol::Scalar(v)
            } else {
                Atol::Vector(vector(py, "atol", a)?)
            }
        }
    };
    let (t0, t1) = t_span;
    if !(t0.is_finite() && t1.is_finite()) {
        return Err(invalid(
            "t_span",
            format!("must be two finite times, got ({t0}, {t1})"),
        ));
    }
    let t_out = match t_eval {
        Some(t) => vector(py, "t_eval", t)?,
        None => vec![t0, t1],
    };
    if let Some((i, &t)) = t_out
        .iter()
        .enumerate()
        .find(|(_, &t)| (t - t0) * (t1 - t0) < 0.0 || (t - t1) * (t0 - t1) < 0.0)
    {
        return Err(invalid(
            &format!("t_eval[{i}]"),
            format!("{t} lies outside t_span ({t0}, {t1})"),
        ));
    }
    let opts = AdamsOptions {
        rtol,
        atol,
        max_order,
        first_step,
        max_step,
        max_steps,
        ..AdamsOptions::default()
    };
    let np_asarray = py.import("numpy")?.getattr("asarray")?;
    let failure: RefCell<Option<PyErr>> = RefCell::new(None);
    let rhs = |t: f64, y: &[f64], dydt: &mut [f64]| -> pbe::ode::RhsResult {
        let mut call = || -> PyResult<()> {
            let arr = PyArray1::from_slice(py, y);
            let out = fun.call1((t, arr))?;
            let out = np_asarray.call1((out, "float64"))?;
            let out: PyReadonlyArray1<f64> = out
                .extract()
                .map_err(|_| invalid("fun", "must return a one-dimensional array"))?;
            let out = out.as_slice()?;
            if out.len() != dydt.len() {
                return Err(invalid(
                    "fun",
                    format!(
                        "returned {} values for a state of {}",
                        out.len(),
                        dydt.len()
                    ),
                ));
            }
            dydt.copy_from_slice(out);
            Ok(())
        };
        call().map_err(|e| {
            *failure.borrow_mut() = Some(e);
            Box::new(CallbackFailed) as Box<dyn std::error::Error + Send + Sync>
        })
    };
    let result = rust_solve_adams(rhs, t0, &y0, &t_out, &opts);
    if let Some(err) = failure.into_inner() {
        return Err(err);
    }
    let sol = result.map_err(ode_err)?;
    let m = sol.t.len();
    // scipy's layout: y has shape (n, len(t)).
    let mut y = vec![0.0; n * m];
    for k in 0..m {
        for i in 0..n {
            y[i * m + k] = sol.y[k * n + i];
        }
    }
    let status = match sol.status {
        Status::Success => 0,
        _ => -1,
    };
    Ok(PyOdeResult {
        t: PyArray1::from_slice(py, &sol.t).into_any().unbind(),
        y: PyArray1::from_vec(py, y)
            .reshape([n, m])?
            .into_any()
            .unbind(),
        nfev: sol.stats.nfev,
        nsteps: sol.stats.nsteps,
        nrejected: sol.stats.nrejected,
        order: sol.stats.order,
        stability_limited: sol.stats.stability_limited,
        status,
        message: sol.message.clone(),
        success: sol.status == Status::Success,
    })
}

/// Runs the `dispmix` command line with `argv` (without the program name); returns its exit code.
#[pyfunction]
fn run_cli(py: Python<'_>, argv: Vec<String>) -> i32 {
    let args: Vec<String> = std::iter::once("dispmix".to_string()).chain(argv).collect();
    py.detach(|| dispmix_cli::main_with_args(args) as i32)
}

/// Runs the whole study; see `dispmix.run`.
#[pyfunction]
#[pyo3(signature = (case_json = None, case_path = None, out_dir = "dispmix-out".to_string(), quiet = true, preset = None))]
fn run_study(
    py: Python<'_>,
    case_json: Option<String>,
    case_path: Option<std::path::PathBuf>,
    out_dir: String,
    quiet: bool,
    preset: Option<String>,
) -> PyResult<String> {
    use dispmix_cli::case::{Case, Preset};
    let given = case_json.is_some() || case_path.is_some();
    let preset = match preset.as_deref() {
        None if given => Preset::Paper,
        None => Preset::Quick,
        Some("quick") => Preset::Quick,
        Some("paper") => Preset::Paper,
        Some(other) => {
            return Err(InvalidArgumentError::new_err(format!(
                "preset: must be \"quick\" or \"paper\", got {other:?}"
            )))
        }
    };
    let result = py.detach(|| -> anyhow::Result<String> {
        let (case, label) = match (case_json, case_path) {
            (Some(json), _) => (
                preset.case_from_json(&json)?,
                format!("case from Python (preset {})", preset.name()),
            ),
            (None, Some(path)) => (
                Case::load_with_preset(Some(&path), preset)?,
                format!("{} (preset {})", path.display(), preset.name()),
            ),
            (None, None) => (
                preset.case(None)?,
                format!("built-in {} preset", preset.name()),
            ),
        };
        let verbosity = if quiet {
            dispmix_cli::Verbosity::Quiet
        } else {
            dispmix_cli::Verbosity::Normal
        };
        let summary =
            dispmix_cli::run_study(&case, &label, std::path::Path::new(&out_dir), verbosity)?;
        Ok(serde_json::to_string(&summary)?)
    });
    result.map_err(cli_err)
}

/// A cli error chain as a Python exception: [`InvalidArgumentError`] for bad input (what exits
/// with code 2 on the command line), [`DispmixError`] otherwise; the message joins the chain.
pub(crate) fn cli_err(err: anyhow::Error) -> PyErr {
    let message = err
        .chain()
        .map(|e| e.to_string())
        .collect::<Vec<_>>()
        .join(": ");
    match dispmix_cli::error::exit_status_of(&err) {
        dispmix_cli::ExitStatus::Error => InvalidArgumentError::new_err(message),
        _ => DispmixError::new_err(message),
    }
}

/// The default case file, commented (what `dispmix case init` writes).
#[pyfunction]
fn default_case_toml() -> String {
    dispmix_cli::case::default_case_toml()
}

/// The resolved case file (every default filled in) of a case given as JSON text.
#[pyfunction]
fn case_to_toml(case_json: &str) -> PyResult<String> {
    dispmix_cli::case::Case::from_json(case_json)
        .map(|c| c.to_toml())
        .map_err(|e| InvalidArgumentError::new_err(e.to_string()))
}

#[pymodule]
fn _dispmix(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("DispmixError", py.get_type::<DispmixError>())?;
    m.add(
        "InvalidArgumentError",
        py.get_type::<InvalidArgumentError>(),
    )?;
    m.add("IntegrationError", py.get_type::<IntegrationError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<PyPbeResult>()?;
    m.add_class::<PyOdeResult>()?;
    m.add_function(wrap_pyfunction!(pbe_solve, m)?)?;
    m.add_function(wrap_pyfunction!(ternary_daughters, m)?)?;
    m.add_function(wrap_pyfunction!(ode_solve_adams, m)?)?;
    m.add_function(wrap_pyfunction!(run_cli, m)?)?;
    m.add_class::<sd::PyMobilitySolution>()?;
    m.add_function(wrap_pyfunction!(sd::solve_mobility, m)?)?;
    m.add_function(wrap_pyfunction!(sd::generate_agglomerate, m)?)?;
    m.add_class::<sd::PyBreakupResult>()?;
    m.add_function(wrap_pyfunction!(sd::simulate_breakup, m)?)?;
    m.add_class::<track::PyShepard2D>()?;
    m.add_class::<track::PyBreakupFrequency>()?;
    m.add_function(wrap_pyfunction!(track::breakup_frequency, m)?)?;
    m.add_function(wrap_pyfunction!(track::track_run, m)?)?;
    m.add_function(wrap_pyfunction!(default_case_toml, m)?)?;
    m.add_function(wrap_pyfunction!(run_study, m)?)?;
    m.add_function(wrap_pyfunction!(case_to_toml, m)?)?;
    m.add_class::<flow::PyFlowResult>()?;
    m.add_function(wrap_pyfunction!(flow::flow_solve, m)?)?;
    m.add_function(wrap_pyfunction!(flow::couette_exact, m)?)?;
    Ok(())
}
