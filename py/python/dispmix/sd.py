"""Stokesian dynamics of rigid spheres (Durlofsky, Brady & Bossis 1987, with the two-sphere
resistance functions of Jeffrey & Onishi 1984 for lubrication); the DEM of agglomerate breakup
builds on it."""

from typing import Optional, Tuple

import numpy as np
from numpy.typing import ArrayLike

from ._dispmix import BreakupResult, MobilitySolution
from ._dispmix import generate_agglomerate as _generate_agglomerate
from ._dispmix import simulate_breakup as _simulate_breakup
from ._dispmix import solve_mobility as _solve_mobility

__all__ = [
    "BreakupResult",
    "MobilitySolution",
    "generate_agglomerate",
    "generate_agglomerate_with_bonds",
    "simulate_breakup",
    "solve_mobility",
]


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
    """Velocities, angular velocities and stresslets of equal spheres in a linear flow.

    Parameters
    ----------
    positions : (n, 3) array, m
        Sphere centres; spheres must not overlap.
    radius : float, m
    forces, torques : (n, 3) arrays, N and N m
        Non-hydrodynamic force and torque on each sphere.
    grad_u : (3, 3) array, 1/s
        Imposed velocity gradient, ``u(x) = grad_u @ x`` about the origin; must be traceless.
    viscosity : float, Pa s
    lubrication_cutoff : float
        Centre distance over radius below which pairwise lubrication is added (default 4).

    Returns
    -------
    MobilitySolution
        ``.velocities`` (n, 3) and ``.angular_velocities`` (n, 3), absolute; ``.stresslets``
        (n, 3, 3), symmetric and traceless, N m.
    """
    return _solve_mobility(
        positions, float(radius), forces, torques, grad_u, float(viscosity), lubrication_cutoff=lubrication_cutoff
    )


def generate_agglomerate(n: int, *, df: float = 2.3, kf: Optional[float] = None, seed: int = 0) -> np.ndarray:
    """A fractal agglomerate of ``n`` touching spheres by hierarchical cluster-cluster aggregation.

    Equal clusters collide so that each merged cluster obeys ``n = kf (Rg/a)^df`` exactly, with
    one new contact per collision (Thouy & Jullien 1994; Filippov et al. 2000). ``kf`` defaults
    to 1.68, which gives the paper's gyration radii (0.235 - 1.06 um for n = 12 - 384 at
    a = 100 nm). Seeded and reproducible.

    Returns the (n, 3) centres in units of the sphere radius ``a``; the bonds are available as
    ``generate_agglomerate_with_bonds``.
    """
    return _generate_agglomerate(n, df=df, kf=kf, seed=seed)[0]


def generate_agglomerate_with_bonds(
    n: int, *, df: float = 2.3, kf: Optional[float] = None, seed: int = 0
) -> Tuple[np.ndarray, np.ndarray]:
    """As :func:`generate_agglomerate`, also returning the (n - 1, 2) contact list."""
    return _generate_agglomerate(n, df=df, kf=kf, seed=seed)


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
    """Stokesian-dynamics DEM of an agglomerate under the paper's shear ramp.

    The stress ``mu * gdot`` of a linear flow (default simple shear ``u_x = gdot y``) rises as
    ``initial_stress + stress_rate * t`` until the first breakup (the bond graph splits), then is
    held until the sorted fragment sizes stay unchanged for ``hold_steps_stable`` steps, or until
    ``max_time``. Contacts: JKR with adhesion, sliding/rolling/twisting springs of the paper's
    Table 2 (restructuring past their limits), van der Waals between unbonded spheres; explicit
    Euler with time step ``dt``. See docs/dem.md.

    Parameters
    ----------
    positions : (n, 3) array
        Sphere centres in units of the radius (e.g. :func:`generate_agglomerate`); touching
        pairs start bonded.
    radius : float, m
    hamaker : float, J
    viscosity : float, Pa s
        Sets the time scale only (quasi-static): the strain per step is ``stress * dt / viscosity``.
    stress_rate : float, Pa/s
    initial_stress : float, Pa
    dt : float, s
    far_field_refresh : int
        The grand resistance matrix is recomputed and factorised every this many steps; in
        between, the far field is turned with the agglomerate and the system solved by
        preconditioned conjugate gradients (docs/dem.md).
    hold_steps_stable, max_time, record_every
        Protocol: see above; history rows every ``record_every`` steps.
    gradient : (3, 3) array, optional
        Shape of the velocity gradient (traceless, any scale), normalised to a unit
        generalised shear rate ``sqrt(2 E:E)``.
    threads : bool
        Run the hydrodynamics on the rayon thread pool.

    Returns
    -------
    BreakupResult
        ``.critical_stress`` (Pa, None without breakup), ``.breakup_time``; history arrays
        ``.times``, ``.stress``, ``.strain``, ``.rg`` (Rg/a of all spheres), ``.rg_largest``,
        ``.coordination`` (bonds per sphere), ``.fragments`` (count); ``.fragments_first`` and
        ``.fragments_final`` (sizes, descending); ``.final_positions`` (units of a).
    """
    return _simulate_breakup(
        positions,
        radius=float(radius),
        hamaker=float(hamaker),
        viscosity=float(viscosity),
        stress_rate=float(stress_rate),
        initial_stress=float(initial_stress),
        dt=float(dt),
        far_field_refresh=int(far_field_refresh),
        hold_steps_stable=int(hold_steps_stable),
        max_time=float(max_time),
        record_every=int(record_every),
        gradient=None if gradient is None else np.asarray(gradient, dtype=float),
        threads=bool(threads),
    )
