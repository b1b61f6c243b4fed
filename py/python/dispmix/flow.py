"""The flow stage (paper section 2.1): power-law flow on a sliding mesh, solved in memory.

- :func:`solve`: solves the ``[flow]`` section of a case (a dict with the case file's structure,
  a TOML path, or the default case) with keyword overrides of ``[flow]`` keys, and returns a
  :class:`FlowResult` with the mesh, the fields of the last step and per-step diagnostics.
- :func:`couette_exact`: the exact power-law circular Couette solution.

To write the HDF5 time series (mesh once, every stored step, tracking nodes), run
``dispmix flow CASE.toml --out flow.h5`` instead.
"""

import json
import os
from typing import Any, Dict, Optional, Tuple, Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._dispmix import FlowResult
from ._dispmix import couette_exact as _couette_exact
from ._dispmix import flow_solve as _flow_solve

__all__ = ["FlowResult", "couette_exact", "solve"]


def solve(
    case: Union[None, Dict[str, Any], str, "os.PathLike[str]"] = None, **flow: Any
) -> FlowResult:
    """Solve the flow of a case.

    Parameters
    ----------
    case : dict, path or None
        A dict with the case file's structure (``{"flow": {"geometry": "couette", ...}}``), a
        path to a TOML case file, or ``None`` for the default case (the mixer, quick mesh, a
        half turn of 999 positions: slow; pass ``steps=1`` for one position).
    **flow
        Keys of the ``[flow]`` section, merged over the case: ``geometry="couette"``,
        ``power_law_index=0.5``, ``steps=1``, ``couette={"n_radial_rotor": 16}``...

    Returns
    -------
    FlowResult
        ``.cell_centres`` (n, 2), ``.velocity`` (n, 2), ``.pressure``, ``.viscosity``,
        ``.shear_rate``, ``.stress``, ``.mixing_index``, ``.mean_mixing_index``, the polygons
        (``.vertices``, ``.cell_offsets``, ``.cell_vertices``), the tracking nodes
        (``.node_positions``, ``.node_values``), per step ``.times``, ``.iterations``,
        ``.mass_imbalance``, ``.mean_mixing_index_per_step``; ``.case`` (the resolved case).

    Raises :class:`dispmix.InvalidArgumentError` for a bad case (the message names the field)
    and :class:`dispmix.DispmixError` when the solve fails.
    """
    overrides = json.dumps(flow) if flow else None
    if case is None:
        return _flow_solve(overrides_json=overrides)
    if isinstance(case, dict):
        return _flow_solve(case_json=json.dumps(case), overrides_json=overrides)
    return _flow_solve(case_path=os.fspath(case), overrides_json=overrides)


def couette_exact(
    r: ArrayLike, *, r_inner: float, r_outer: float, omega: float, n: float, k: float
) -> Tuple[NDArray[np.float64], float]:
    """Exact power-law circular Couette flow (inner cylinder turning, outer at rest).

    With ``b = r_inner^(-2/n) - r_outer^(-2/n)``: ``u_theta(r) = omega r (r^(-2/n) -
    r_outer^(-2/n)) / b`` and the torque per unit length ``2 pi k (2 omega / (n b))^n``.

    Parameters: radii ``r`` (m, inside the gap), cylinder radii (m), ``omega`` (rad/s), index
    ``n`` and consistency ``k`` (Pa s^n). Returns ``(u_theta (m/s), torque per length (N m/m))``.
    """
    u, torque = _couette_exact(
        np.asarray(r, dtype=float).ravel(),
        r_inner=float(r_inner),
        r_outer=float(r_outer),
        omega=float(omega),
        n=float(n),
        k=float(k),
    )
    return u.reshape(np.shape(r)), torque

