import shutil
import subprocess
import sys

import numpy as np
import pytest

import dispmix

h5py = pytest.importorskip("h5py")


def test_case_init_writes_the_default_case(tmp_path):
    path = tmp_path / "case.toml"
    assert dispmix.run_cli(["case", "init", "--out", str(path)]) == 0
    assert path.read_text() == dispmix.default_case_toml()
    # Refuses to overwrite without --force: bad usage, exit 2.
    assert dispmix.run_cli(["case", "init", "--out", str(path)]) == 2


def test_pbe_file_reads_in_h5py_in_the_same_process(tmp_path):
    case = tmp_path / "case.toml"
    case.write_text("[pbe]\nclasses = 40\ninitial_size = 40\ntimes_count = 30\nhamaker = [9.66e-20]\n")
    out = tmp_path / "pbe.h5"
    assert dispmix.run_cli(["--quiet", "pbe", str(case), "--out", str(out)]) == 0
    with h5py.File(out, "r") as f:
        assert f.attrs["stage"] == "pbe"
        assert "classes = 40" in f.attrs["case"]
        run = f["pbe/run_0"]
        n = run["number_concentration"][...]
        assert n.shape == (31, 40)
        assert run["time"].attrs["units"] == "s"
        assert run["rate"].attrs["units"] == "1/s"
        p = f["pbe/class_size"][...]
        mass = n @ p
        assert np.max(np.abs(mass / mass[0] - 1)) < 1e-6
        assert run.attrs["max_mass_error"] < 1e-6
    assert (tmp_path / "pbe.png").stat().st_size > 10_000


def test_console_script_and_exit_codes(tmp_path):
    exe = shutil.which("dispmix")
    cmd = [exe] if exe else [sys.executable, "-m", "dispmix"]
    ok = subprocess.run(cmd + ["--help"], capture_output=True, text=True)
    assert ok.returncode == 0 and "population balance" in ok.stdout
    bad = tmp_path / "bad.toml"
    bad.write_text("[pbe]\nclases = 3\n")
    res = subprocess.run(cmd + ["pbe", str(bad), "--out", str(tmp_path / "x.h5")], capture_output=True, text=True)
    assert res.returncode == 2
    assert "clases" in res.stderr and "Traceback" not in res.stderr
    assert not (tmp_path / "x.h5").exists()


def test_run_from_python_with_a_dict_and_caching(tmp_path):
    case = {
        "study": {"stages": ["pbe"]},
        "pbe": {"classes": 20, "initial_size": 20, "times_count": 10, "hamaker": [9.66e-20]},
    }
    out = dispmix.run(case, tmp_path / "study")
    assert (out / "pbe.h5").exists() and (out / "figures" / "fig11_pbe.png").exists()
    stamp = (out / "pbe.h5").stat().st_mtime_ns
    dispmix.run(case, out)
    assert (out / "pbe.h5").stat().st_mtime_ns == stamp  # unchanged inputs: cached
    with pytest.raises(dispmix.InvalidArgumentError, match="clases"):
        dispmix.run({"pbe": {"clases": 3}}, tmp_path / "bad")
    with pytest.raises(dispmix.InvalidArgumentError, match="pbe.rtol"):
        dispmix.run({"pbe": {"rtol": 5.0}}, tmp_path / "bad")
