"""dispmix: how filler agglomerates break up while a polymer is compounded in an internal mixer.

Available now: ``dispmix.flow`` (the power-law flow solver), ``dispmix.pbe`` (fragmentation population balance), ``dispmix.ode`` (the
Adams-Moulton integrator it uses) and ``dispmix.track`` (Shepard interpolation, first-passage-time
breakup frequencies); the flow, tracer and DEM stages follow.

Every error raised by dispmix derives from :class:`DispmixError`; bad arguments raise
:class:`InvalidArgumentError`, whose message names the argument.
"""

from ._dispmix import (
    DispmixError,
    IntegrationError,
    InvalidArgumentError,
    __version__,
    default_case_toml,
    run_cli,
)
from . import flow, ode, pbe, sd, track

__all__ = [
    "DispmixError",
    "IntegrationError",
    "InvalidArgumentError",
    "__version__",
    "default_case_toml",
    "flow",
    "ode",
    "pbe",
    "run",
    "run_cli",
    "sd",
    "track",
]


def run(case=None, out_dir="dispmix-out", *, quiet=True):
    """Run the whole study (every stage that exists so far) into the folder ``out_dir``.

    ``case`` is ``None`` (the built-in default case), a path to a TOML case file, or a dict with
    the case file's structure (``{"pbe": {"classes": 50, "rates": {...}}}``); unknown keys are
    rejected. Stages whose inputs are unchanged since the last run in ``out_dir`` are not
    recomputed. Returns the output folder as a ``pathlib.Path``.

    Raises :class:`InvalidArgumentError` for a bad case (the message names the field) and
    :class:`DispmixError` when a stage fails.
    """
    import json
    import os
    import pathlib

    from ._dispmix import run_study

    out = os.fspath(out_dir)
    if case is None:
        run_study(out_dir=out, quiet=quiet)
    elif isinstance(case, dict):
        run_study(case_json=json.dumps(case), out_dir=out, quiet=quiet)
    else:
        run_study(case_path=os.fspath(case), out_dir=out, quiet=quiet)
    return pathlib.Path(out)
