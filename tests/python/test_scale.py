"""Scale-out: the DEM campaign's shards on a concurrent.futures executor and on a real Dask
cluster give the serial campaign's results."""

import h5py
import numpy as np
import pytest

import dispmix
import dispmix.scale

# Two small sizes, a ramp steep enough to break them in a few dozen steps (as the Rust tests).
CASE = {
    "dem": {
        "sizes": [4, 5],
        "structures": 2,
        "orientations": 1,
        "hamaker": [0.966e-20],
        "record_every": 10,
        "ramp": {"stress_rate": 1e9, "confirm_steps": 5, "hold_steps": 10, "max_time": 1e-3},
    }
}


def runs_table(path):
    with h5py.File(path, "r") as f:
        out = {}

        def visit(name, obj):
            if isinstance(obj, h5py.Dataset) and obj.dtype.kind in "fiu":
                out[name] = obj[...]

        f.visititems(visit)
    return out


def assert_same(a, b):
    assert a.keys() == b.keys()
    assert any("critical" in k or "run" in k for k in a), sorted(a)
    for k in a:
        np.testing.assert_array_equal(a[k], b[k], err_msg=k)


def test_sharded_campaign_equals_the_serial_one(tmp_path):
    serial = dispmix.scale.run_sharded("dem", CASE, tmp_path / "serial", shards=1)
    sharded = dispmix.scale.run_sharded("dem", CASE, tmp_path / "sharded", shards=3)
    assert serial.name == "dem.h5" and serial.exists()
    assert_same(runs_table(serial), runs_table(sharded))


def on_dask(stage, case, out, shards):
    """``run_sharded`` on a real two-worker ``distributed.LocalCluster``."""
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        return dispmix.scale.run_sharded(
            stage, case, out, executor=client.get_executor(), shards=shards
        )


def test_dask_local_cluster_equals_the_serial_campaign(tmp_path):
    serial = dispmix.scale.run_sharded("dem", CASE, tmp_path / "serial", shards=1)
    merged = on_dask("dem", CASE, tmp_path / "dask", 4)
    assert_same(runs_table(serial), runs_table(merged))


FLOW = {
    "flow": {
        "geometry": "couette",
        "power_law_index": 0.5,
        "steps": 6,
        "dt": 0.05,
        "tolerance": 1e-10,
        "couette": {"n_radial_rotor": 3, "n_radial_stator": 3, "n_theta_rotor": 24, "n_theta_stator": 30},
    }
}


def test_flow_positions_on_dask_equal_the_serial_flow(tmp_path):
    serial = dispmix.scale.run_sharded("flow", FLOW, tmp_path / "serial", shards=1)
    merged = on_dask("flow", FLOW, tmp_path / "dask", 3)
    with h5py.File(serial, "r") as a, h5py.File(merged, "r") as b:
        assert len(a["steps/time"]) == 6
        np.testing.assert_array_equal(a["steps/time"][...], b["steps/time"][...])
        for name in a["steps"]:
            if not name.isdigit():
                continue
            u, v = a[f"steps/{name}/u"][...], b[f"steps/{name}/u"][...]
            np.testing.assert_allclose(v, u, rtol=0, atol=1e-7 * abs(u).max())


def test_bad_arguments_name_the_field(tmp_path):
    with pytest.raises(dispmix.InvalidArgumentError, match="stage"):
        dispmix.scale.run_sharded("pbe", CASE, tmp_path)
    with pytest.raises(dispmix.InvalidArgumentError, match="shards"):
        dispmix.scale.run_sharded("dem", CASE, tmp_path, shards=0)
