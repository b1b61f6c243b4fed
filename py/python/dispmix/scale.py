"""Scale-out: a stage's independent tasks on any :class:`concurrent.futures.Executor`.

The DEM campaign's runs and the quasi-steady flow's rotor positions are independent.
:func:`run_sharded` splits such a stage into ``shards`` tasks, submits each to an executor (a
``ProcessPoolExecutor``, a Dask ``distributed.Client().get_executor()``, ...), waits for them and
merges the parts. Every task is a plain call of the ``dispmix`` command line with picklable
arguments, so any executor whose workers have dispmix installed and share the output folder's file
system can run it.

- ``"dem"``: shard K takes every N-th run (``dispmix dem campaign --shard K/N``), then
  ``dispmix dem merge``; the merged file equals the serial one (each run is seeded by its index).
- ``"flow"``: shard K solves the K-th slice of rotor positions into ``flow.h5.parts/``
  (``dispmix flow --shard K/N``; one contiguous block, or with mirror images the same slice of
  every quarter turn), then ``dispmix flow --resume`` assembles ``flow.h5``; each block starts
  from rest or from mirror images, so the fields equal the serial run's to the Picard tolerance.

Example::

    from distributed import Client, LocalCluster
    import dispmix.scale

    with LocalCluster(n_workers=2, threads_per_worker=1) as cluster, Client(cluster) as client:
        dem = dispmix.scale.run_sharded("dem", "case.toml", "out", executor=client.get_executor())
"""

from __future__ import annotations

import json
import os
import pathlib
from concurrent.futures import Executor, Future
from typing import Any, Dict, List, Optional, Union

from ._dispmix import DispmixError, InvalidArgumentError, case_to_toml, run_cli

#: Stages that can be sharded.
SHARDED = ("dem", "flow")


class _Serial(Executor):
    """Runs each task at submission, in this process."""

    def submit(self, fn, /, *args, **kwargs):  # type: ignore[override]
        future: Future = Future()
        try:
            future.set_result(fn(*args, **kwargs))
        except BaseException as exc:  # noqa: BLE001 - handed to the caller through the future
            future.set_exception(exc)
        return future


def run_shard(stage: str, case_path: str, shard: int, shards: int, out_dir: str) -> str:
    """Runs shard ``shard`` of ``shards`` of ``stage``; returns the part file's path.

    A module-level function with plain arguments, so executors can pickle it. Resumes: a shard
    rerun after a failure skips the runs it finished.
    """
    out = pathlib.Path(out_dir)
    if stage == "flow":
        part = out / "flow.h5.parts"
        argv = ["--quiet", "flow", case_path, "--shard", f"{shard}/{shards}"]
        argv += ["--out", os.fspath(out / "flow.h5")]
    else:
        part = out / f"{stage}-part-{shard}.h5"
        runs = out / f"{stage}-runs-{shard}"
        argv = ["--quiet", "dem", "campaign", case_path, "--shard", f"{shard}/{shards}"]
        argv += ["--runs-dir", os.fspath(runs), "--out", os.fspath(part)]
    code = run_cli(argv)
    if code != 0:
        raise DispmixError(f"shard {shard}/{shards} of {stage} failed (exit code {code})")
    return os.fspath(part)


def run_sharded(
    stage: str,
    case: Union[str, os.PathLike, Dict[str, Any], None],
    out_dir: Union[str, os.PathLike],
    *,
    executor: Optional[Executor] = None,
    shards: Optional[int] = None,
) -> pathlib.Path:
    """Runs ``stage`` of ``case`` as ``shards`` independent tasks on ``executor`` and merges them.

    ``case`` is a TOML path, a dict with the case file's structure, or ``None`` (the default
    case). ``executor`` defaults to running the tasks one after the other in this process;
    ``shards`` defaults to 4. Returns the merged file,
    ``out_dir/<stage>.h5``.
    """
    if stage not in SHARDED:
        raise InvalidArgumentError(
            f"stage: {stage!r} cannot be sharded (allowed: {', '.join(sorted(SHARDED))})"
        )
    if shards is not None and shards < 1:
        raise InvalidArgumentError(f"shards: must be at least 1, got {shards}")
    out = pathlib.Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    case_path = _case_file(case, out)
    executor = executor or _Serial()
    n = shards or 4
    futures = [executor.submit(run_shard, stage, case_path, k, n, os.fspath(out)) for k in range(n)]
    parts: List[str] = [f.result() for f in futures]
    target = out / f"{stage}.h5"
    if stage == "flow":
        merge = ["flow", case_path, "--resume", "--out", os.fspath(target)]
    else:
        merge = ["dem", "merge", *parts, "--out", os.fspath(target)]
    code = run_cli(["--quiet", *merge])
    if code != 0:
        raise DispmixError(f"merging the {stage} parts failed (exit code {code})")
    return target


def _case_file(case, out: pathlib.Path) -> str:
    if case is None:
        case = {}
    if isinstance(case, dict):
        path = out / "case.toml"
        path.write_text(case_to_toml(json.dumps(case)))
        return os.fspath(path.resolve())
    return os.fspath(pathlib.Path(case).resolve())
