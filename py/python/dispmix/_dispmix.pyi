"""Type stubs of the compiled extension ``dispmix._dispmix``."""

from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

__version__: str

class DispmixError(Exception):
    """Base class of every dispmix error."""

class InvalidArgumentError(DispmixError):
    """An argument is out of its allowed range; the message names it."""

class IntegrationError(DispmixError):
    """A time integration could not proceed (a non-finite state, or the right-hand side failed)."""

class PbeResult:
    """Solution of the population balance at the requested times."""

    t: NDArray[np.float64]
    """Output times, s, shape (T,)."""
    n: NDArray[np.float64]
    """Number concentrations, shape (T, P): ``n[k, p - 1]`` is ``n_p(t_k)``."""
    number: NDArray[np.float64]
    """``M0 = sum_p n_p`` at each time."""
    mass: NDArray[np.float64]
    """``M1 = sum_p p n_p`` (conserved) at each time."""
    mean_size: NDArray[np.float64]
    """Number-mean size ``M1 / M0``, primary particles per agglomerate."""
    mass_mean_size: NDArray[np.float64]
    """Mass-mean size ``M2 / M1``."""
    fine_mass_fraction: NDArray[np.float64]
    """Fraction of the mass in classes ``p < 4``."""
    nfev: int
    """Right-hand-side evaluations (operator applications for the exact method)."""
    nsteps: int
    """Steps taken (sub-intervals for the exact method)."""
    nrejected: int
    """Steps rejected by the error test."""
    stability_limited: bool
    """Whether the Adams step size was limited by stability rather than accuracy."""
    max_mass_error: float
    """Largest relative deviation of ``M1`` from its initial value."""
    success: bool
    """Whether every requested time was reached."""
    message: str
    """Why not, when ``success`` is false."""
    method: str
    """``"adams"`` or ``"exact"``."""

class OdeResult:
    """Solution of ``solve_adams``, with scipy's ``solve_ivp`` field names."""

    t: NDArray[np.float64]
    """Output times, shape (m,)."""
    y: NDArray[np.float64]
    """Solution, shape (n, m)."""
    nfev: int
    """Right-hand-side evaluations."""
    nsteps: int
    """Steps taken."""
    nrejected: int
    """Steps rejected by the error test."""
    order: int
    """Order of the last step."""
    stability_limited: bool
    """Whether the step size was limited by the stability of the functional iteration."""
    status: int
    """0 on success, -1 on failure."""
    message: str
    """What happened."""
    success: bool
    """Whether ``t_span[1]`` (and every ``t_eval``) was reached."""

def pbe_solve(
    n0: ArrayLike,
    rates: ArrayLike,
    t_eval: ArrayLike,
    *,
    kernel: Optional[Union[str, ArrayLike]] = None,
    method: str = "adams",
    rtol: float = 1e-8,
    atol: float = 1e-12,
    max_steps: int = 5_000_000,
) -> PbeResult:
    """Solve the fragmentation population balance; see ``dispmix.pbe.solve``."""

def ternary_daughters(q: int) -> List[Tuple[int, float]]:
    """The ternary kernel's fragments of a parent of size ``q``: ``(p, beta)`` pairs."""

def ode_solve_adams(
    fun: Callable[[float, NDArray[np.float64]], ArrayLike],
    t_span: Tuple[float, float],
    y0: ArrayLike,
    *,
    rtol: float = 1e-3,
    atol: Optional[Union[float, ArrayLike]] = None,
    t_eval: Optional[ArrayLike] = None,
    max_order: int = 12,
    first_step: Optional[float] = None,
    max_step: float = ...,
    max_steps: int = 500_000,
) -> OdeResult:
    """Integrate ``dy/dt = fun(t, y)`` by Adams-Moulton; see ``dispmix.ode.solve_adams``."""

def run_cli(argv: Sequence[str]) -> int:
    """Run the ``dispmix`` command line with ``argv`` (without the program name); return its exit code."""

def run_study(
    case_json: Optional[str] = None,
    case_path: Optional[str] = None,
    out_dir: str = "dispmix-out",
    quiet: bool = True,
    preset: Optional[str] = None,
) -> str:
    """Run the whole study; see ``dispmix.run``. Returns the summary (JSON text)."""

def default_case_toml() -> str:
    """The default case file, every field commented (what ``dispmix case init`` writes)."""

class Shepard2D:
    """Modified quadratic Shepard interpolation of scattered 2-D data (QSHEP2D style)."""

    n: int
    """Number of nodes."""
    columns: int
    """Number of value columns."""

    def __init__(self, x: ArrayLike, y: ArrayLike, values: ArrayLike, *, nq: int = 13, nw: int = 19) -> None:
        """Build the interpolant of ``values`` (shape (n,) or (n, columns)) at nodes ``(x, y)``.

        ``nq``: nodes in each nodal least-squares fit (5 ..= min(40, n - 1)); ``nw``: nodes reached
        by each Shepard weight (1 ..= min(40, n - 1)). Raises ``InvalidArgumentError`` for too few,
        duplicate or collinear nodes, NaN, or out-of-range ``nq``/``nw``.
        """
    def evaluate(self, px: ArrayLike, py: ArrayLike) -> NDArray[np.float64]:
        """Values at ``(px[i], py[i])``: shape (m,) for 1-D values, else (m, columns)."""
    def gradient(self, px: ArrayLike, py: ArrayLike) -> NDArray[np.float64]:
        """Gradients ``(d/dx, d/dy)``: shape (m, 2) for 1-D values, else (m, columns, 2)."""

class BreakupFrequency:
    """First-passage-time breakup frequency per critical stress."""

    thresholds: NDArray[np.float64]
    """Critical stresses, Pa, in the order given."""
    frequency: NDArray[np.float64]
    """Breakup frequency, 1/s."""
    low: NDArray[np.float64]
    """Lower end of the bootstrap confidence band."""
    high: NDArray[np.float64]
    """Upper end of the bootstrap confidence band."""
    std_error: NDArray[np.float64]
    """Bootstrap standard error."""
    censored_fraction: NDArray[np.float64]
    """Fraction of injections that never saw the stress exceed the threshold."""
    events: NDArray[np.uint64]
    """Uncensored injections (breakups) per threshold."""
    estimator: str
    """``"censored"`` or ``"paper"``."""
    dt: float
    """Sampling interval, s."""

def breakup_frequency(
    stress: Union[ArrayLike, Sequence[ArrayLike]],
    dt: float,
    thresholds: ArrayLike,
    *,
    estimator: str = "censored",
    resamples: int = 200,
    confidence: float = 0.95,
    seed: int = 2022,
) -> BreakupFrequency:
    """First-passage-time breakup frequency; see ``dispmix.track.breakup_frequency``."""

class MobilitySolution:
    """Solution of the FTS mobility problem."""

    velocities: NDArray[np.float64]
    """Absolute translational velocities, m/s, shape (n, 3)."""
    angular_velocities: NDArray[np.float64]
    """Absolute angular velocities, rad/s, shape (n, 3)."""
    stresslets: NDArray[np.float64]
    """Hydrodynamic stresslets, N m, shape (n, 3, 3), symmetric and traceless."""

def solve_mobility(
    positions: ArrayLike,
    radius: float,
    forces: ArrayLike,
    torques: ArrayLike,
    grad_u: ArrayLike,
    viscosity: float,
    *,
    lubrication_cutoff: float = 4.0,
) -> MobilitySolution:
    """Stokesian-dynamics mobility problem; see ``dispmix.sd.solve_mobility``."""

class BreakupResult:
    """Outcome of one shear ramp (``dispmix.sd.simulate_breakup``)."""

    critical_stress: Optional[float]
    """Stress at the first breakup, Pa; None if the agglomerate did not break."""
    breakup_time: Optional[float]
    """Time of the first breakup, s."""
    times: NDArray[np.float64]
    """Times of the history rows, s."""
    stress: NDArray[np.float64]
    """Imposed stress of each row, Pa."""
    strain: NDArray[np.float64]
    """Accumulated generalised strain of each row."""
    rg: NDArray[np.float64]
    """Radius of gyration of all spheres over a."""
    rg_largest: NDArray[np.float64]
    """Radius of gyration of the largest fragment over a."""
    coordination: NDArray[np.float64]
    """Mean coordination number (bonds per sphere)."""
    fragments: NDArray[np.uint64]
    """Number of fragments of each row."""
    fragments_first: NDArray[np.uint64]
    """Fragment sizes right after the first breakup, descending."""
    fragments_final: NDArray[np.uint64]
    """Fragment sizes at the end, descending."""
    final_positions: NDArray[np.float64]
    """Sphere centres at the end, units of a, shape (n, 3)."""
    steps: int
    """Time steps taken."""
    restructuring_events: int
    """Contacts formed during the run."""
    bonds_broken: int
    """Bonds broken during the run."""
    plastic_slips: int
    """Bond-steps with a spring at its plastic limit."""
    equilibrium: bool
    """Whether the fragment distribution reached the stable criterion."""

def simulate_breakup(
    positions: ArrayLike,
    *,
    radius: float = 1e-7,
    hamaker: float = 9.66e-20,
    viscosity: float = 1e3,
    stress_rate: float = 1e6,
    initial_stress: float = 0.0,
    dt: float = 1e-5,
    far_field_refresh: int = 10,
    hold_steps_stable: int = 10_000,
    max_time: float = 1.0,
    record_every: int = 100,
    gradient: Optional[ArrayLike] = None,
    threads: bool = False,
) -> BreakupResult:
    """Stokesian-dynamics DEM under a shear ramp; see ``dispmix.sd.simulate_breakup``."""

def generate_agglomerate(
    n: int, *, df: float = 2.3, kf: Optional[float] = None, seed: int = 0
) -> Tuple[NDArray[np.float64], NDArray[np.uint64]]:
    """Cluster-cluster aggregation: (positions (n, 3) in units of a, bonds (n - 1, 2))."""

def case_to_toml(case_json: str) -> str:
    """The resolved case file (every default filled in) of a case given as JSON text."""
class FlowResult:
    """The flow of a case: mesh, fields of the last step, per-step diagnostics."""

    case_json: str
    """The resolved case as JSON (``.case`` gives it as a dict)."""
    case: Dict[str, Any]
    """The resolved case as a dict (every default filled in)."""
    cell_centres: NDArray[np.float64]
    """Cell centroids at the last step's pose, m, shape (n, 2)."""
    cell_areas: NDArray[np.float64]
    """Cell areas, m^2."""
    cell_zone: NDArray[np.uint64]
    """Zone of each cell (0 the stator)."""
    vertices: NDArray[np.float64]
    """Vertex positions at the last step's pose, m, shape (v, 2)."""
    cell_offsets: NDArray[np.uint64]
    """Cell c has the vertices ``cell_vertices[cell_offsets[c]:cell_offsets[c+1]]``."""
    cell_vertices: NDArray[np.uint64]
    """Concatenated counter-clockwise vertex indices."""
    velocity: NDArray[np.float64]
    """Cell velocity, m/s, shape (n, 2)."""
    pressure: NDArray[np.float64]
    """Cell pressure, Pa."""
    viscosity: NDArray[np.float64]
    """Cell viscosity, Pa s."""
    shear_rate: NDArray[np.float64]
    """Cell shear rate, 1/s."""
    stress: NDArray[np.float64]
    """Cell shear stress mu * gdot, Pa."""
    mixing_index: NDArray[np.float64]
    """Cell mixing index lambda (0 rotation, 0.5 shear, 1 elongation)."""
    mean_mixing_index: float
    """Area-weighted mean mixing index of the last step."""
    node_positions: NDArray[np.float64]
    """Tracking node positions at the last step's pose, m, shape (m, 2)."""
    node_values: NDArray[np.float64]
    """``u, v, du/dx, du/dy, dv/dx, dv/dy, mu`` at the tracking nodes, shape (m, 7)."""
    times: List[float]
    """Time of each solved step, s."""
    mean_mixing_index_per_step: List[float]
    """Area-weighted mean mixing index per step."""
    iterations: List[int]
    """Picard iterations per step."""
    mass_imbalance: List[float]
    """Discrete mass imbalance per step (round-off level)."""
    patch_torque: List[Tuple[str, float]]
    """Torque of the fluid on each patch at the last step, N m/m."""

def flow_solve(
    case_json: Optional[str] = None,
    case_path: Optional[str] = None,
    overrides_json: Optional[str] = None,
) -> FlowResult:
    """Solve a case's flow; see ``dispmix.flow.solve``."""

def couette_exact(
    r: ArrayLike, *, r_inner: float, r_outer: float, omega: float, n: float, k: float
) -> Tuple[NDArray[np.float64], float]:
    """Exact power-law Couette flow; see ``dispmix.flow.couette_exact``."""

def track_run(
    case_json: Optional[str] = None,
    case_path: Optional[str] = None,
    flow: Optional[str] = None,
    out: str = "track.h5",
) -> Optional[Tuple[int, int, int]]:
    """Run the tracking stage; see ``dispmix.track.run``. ``(tracers, records, put-backs)``, or
    ``None`` when the output was up to date."""
