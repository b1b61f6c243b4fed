"""Scattered-data interpolation and first-passage-time breakup frequencies (paper section 3.3).

- :class:`Shepard2D`: modified quadratic Shepard interpolation (Renka's QSHEP2D; Thacker et al.
  2010, ACM TOMS 905): nodal quadratics fitted by weighted least squares on the ``nq`` nearest
  nodes, blended with Shepard weights reaching the ``nw`` nearest. Reproduces quadratics exactly
  and is C1.
- :func:`breakup_frequency`: for each critical stress, the rate at which an agglomerate injected at
  a random time along a stress signal first sees the stress exceed it.
- :func:`run`: the tracking stage (``dispmix track``): tracers through a stored flow file or
  beside the flow solver, written to an HDF5 file.
"""

from typing import Sequence, Union

import numpy as np
from numpy.typing import ArrayLike

from ._dispmix import BreakupFrequency, Shepard2D
from ._dispmix import breakup_frequency as _breakup_frequency

__all__ = ["BreakupFrequency", "Shepard2D", "breakup_frequency", "run"]


def run(case=None, flow_h5=None, out="track.h5"):
    """Run the tracking stage (``dispmix track``) and return the output path.

    ``case`` is ``None`` (the default case), a path to a TOML case file, or a dict with the case
    file's structure (its ``[track]`` section sets the tracers; without ``flow_h5`` its
    ``[flow]`` section is solved position by position beside the tracker). ``flow_h5`` is a file
    written by ``dispmix flow``. The output (layout in ``docs/data-format.md``: ``track/position``,
    ``track/stress``, ``track/mixing_index``, ``track/put_backs``) is written atomically, with
    ``NAME-trajectories.png`` and ``NAME-stress.png`` beside it; unchanged inputs are not
    recomputed.

    Raises :class:`dispmix.InvalidArgumentError` for bad input (the message names the field) and
    :class:`dispmix.DispmixError` when the run fails.
    """
    import json
    import os
    import pathlib

    from ._dispmix import track_run

    flow = None if flow_h5 is None else os.fspath(flow_h5)
    target = os.fspath(out)
    if case is None:
        track_run(flow=flow, out=target)
    elif isinstance(case, dict):
        track_run(case_json=json.dumps(case), flow=flow, out=target)
    else:
        track_run(case_path=os.fspath(case), flow=flow, out=target)
    return pathlib.Path(target)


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
    """Breakup frequency against critical stress from stress time series.

    Parameters
    ----------
    stress : array (trajectories, samples), or a sequence of 1-D signals
        The stress ``mu * gdot`` each tracer felt, sampled every ``dt``.
    dt : float
        Sampling interval, s.
    thresholds : array
        Critical stresses, Pa (any order).
    estimator : "censored" or "paper"
        ``"censored"`` (default): breakups over the total observed time, counting injections that
        never saw an exceedance (censored) through their observed time. ``"paper"``: the paper's
        ``1 / <tau>`` over uncensored injections only (biased high when many are censored).

    Returns
    -------
    BreakupFrequency
        ``.thresholds``, ``.frequency``, ``.low``, ``.high`` (bootstrap percentile band over
        trajectories), ``.std_error``, ``.censored_fraction``, ``.events``.
    """
    return _breakup_frequency(
        stress,
        float(dt),
        np.asarray(thresholds, dtype=float),
        estimator=estimator,
        resamples=resamples,
        confidence=confidence,
        seed=seed,
    )
