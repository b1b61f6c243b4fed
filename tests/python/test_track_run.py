"""dispmix.track.run: the tracking stage from Python on a small Couette case."""

import h5py
import numpy as np
import pytest

import dispmix

CASE = {
    "flow": {
        "geometry": "couette",
        "power_law_index": 0.5,
        "dt": 0.004,
        "steps": 6,
        "couette": {"n_radial_rotor": 3, "n_radial_stator": 3, "n_theta_rotor": 24, "n_theta_stator": 30},
    },
    "track": {"tracers": 20, "periods": 0.01},
}


def test_in_process_run_writes_histories(tmp_path):
    out = dispmix.track.run(CASE, out=tmp_path / "track.h5")
    with h5py.File(out) as f:
        stress = f["track/stress"][...]
        assert stress.shape == (20, 6)
        assert f["track/position"].shape == (20, 6, 2)
        assert f["track/stress"].attrs["units"] == "Pa"
        assert f["track"].attrs["put_backs"] == f["track/put_backs"][...].sum()
        r = np.hypot(f["track/position"][:, :, 0], f["track/position"][:, :, 1])
    # Couette: tracers stay on their circles, between the cylinders.
    assert np.all((r > 0.1) & (r < 0.2))
    assert np.all(np.abs(r - r[:, :1]) < 1e-3 * 0.1)
    assert (tmp_path / "track-trajectories.png").exists()


def test_bad_track_section_names_the_field(tmp_path):
    with pytest.raises(dispmix.InvalidArgumentError, match="track.scheme"):
        dispmix.track.run({"track": {"scheme": "leapfrog"}}, out=tmp_path / "t.h5")
