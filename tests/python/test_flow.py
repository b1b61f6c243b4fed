import math
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import dispmix
from dispmix import flow

OMEGA = 30 * 2 * math.pi / 60  # 30 rpm


def couette(n, refine=1):
    """A Couette case at `refine` times the default cell counts (8 + 8 radial, 96/120 around)."""
    return {
        "flow": {
            "geometry": "couette",
            "power_law_index": n,
            "steps": 1,
            "couette": {
                "n_radial_rotor": 8 * refine,
                "n_radial_stator": 8 * refine,
                "n_theta_rotor": 96 * refine,
                "n_theta_stator": 120 * refine,
            },
        }
    }


def couette_error(n, refine):
    r = flow.solve(couette(n, refine))
    x, y = r.cell_centres.T
    radius = np.hypot(x, y)
    u_theta = (-y * r.velocity[:, 0] + x * r.velocity[:, 1]) / radius
    exact, torque = flow.couette_exact(
        radius, r_inner=0.1, r_outer=0.2, omega=OMEGA, n=n, k=5.8e4
    )
    u_wall = OMEGA * 0.1
    # Radial velocity vanishes in the exact flow.
    u_r = (x * r.velocity[:, 0] + y * r.velocity[:, 1]) / radius
    inner = dict(r.patch_torque)["inner_wall"]
    area = r.cell_areas
    l2 = np.sqrt(np.sum(area * (u_theta - exact) ** 2) / np.sum(area))
    return (
        l2 / u_wall,
        np.max(np.abs(u_r)) / u_wall,
        abs(abs(inner) / torque - 1.0),
        r,
    )


@pytest.mark.parametrize("n", [0.5, 1.0])
def test_solved_couette_matches_the_exact_solution_at_second_order(n):
    e1, r1, t1, res = couette_error(n, 1)
    e2, r2, t2, _ = couette_error(n, 2)
    order = math.log2(e1 / e2)
    print(f"n = {n}: velocity error {e1:.3e} -> {e2:.3e} (order {order:.2f}), torque {t1:.2e} -> {t2:.2e}")
    assert order > 1.8, order
    assert e2 < 1e-2 and r2 < 1e-2
    assert t2 < t1
    assert res.cell_centres.shape == (len(res.pressure), 2)
    assert res.velocity.shape == res.cell_centres.shape
    assert res.node_values.shape == (len(res.node_positions), 7)
    assert res.case["flow"]["power_law_index"] == n
    assert max(res.mass_imbalance) < 1e-10
    # Simple-shear-like flow: lambda near 1/2 (curvature adds strain: between 0.5 and 0.7).
    assert 0.5 < res.mean_mixing_index < 0.7
    np.testing.assert_allclose(res.stress, res.viscosity * res.shear_rate, rtol=1e-12)


def test_couette_exact_meets_the_walls():
    u, torque = flow.couette_exact(
        [0.1, 0.2], r_inner=0.1, r_outer=0.2, omega=2.0, n=1.0, k=3.0
    )
    np.testing.assert_allclose(u, [0.2, 0.0], atol=1e-15)
    # Newtonian: 4 pi mu omega R1^2 R2^2 / (R2^2 - R1^2).
    assert torque == pytest.approx(4 * math.pi * 3.0 * 2.0 * 0.01 * 0.04 / 0.03, rel=1e-12)
    with pytest.raises(dispmix.InvalidArgumentError, match="r:"):
        flow.couette_exact([0.3], r_inner=0.1, r_outer=0.2, omega=1.0, n=1.0, k=1.0)


def test_bad_flow_input_names_the_field():
    with pytest.raises(dispmix.InvalidArgumentError, match="flow.power_law_index"):
        flow.solve(couette(0.5), power_law_index=-1.0)
    with pytest.raises(dispmix.InvalidArgumentError, match="flow.couette.r_interface"):
        flow.solve(couette(0.5), couette={"r_interface": 0.5})
    with pytest.raises(dispmix.InvalidArgumentError, match="bogus"):
        flow.solve(couette(0.5), bogus=1)


def test_cli_flow_file_opens_in_h5py_and_its_xdmf_references_exist(tmp_path):
    h5py = pytest.importorskip("h5py")
    case = tmp_path / "c.toml"
    case.write_text(
        '[flow]\ngeometry = "couette"\nsteps = 2\n'
        "[flow.couette]\nn_radial_rotor = 3\nn_radial_stator = 3\nn_theta_rotor = 24\nn_theta_stator = 30\n"
    )
    out = tmp_path / "f.h5"
    assert dispmix.run_cli(["flow", str(case), "--out", str(out), "-q"]) == 0
    root = ET.parse(tmp_path / "f.xdmf").getroot()
    items = root.iter("DataItem")
    with h5py.File(out) as f:
        assert f.attrs["stage"] == "flow"
        n = 0
        for item in items:
            name, path = item.text.strip().split(":")
            assert name == "f.h5"
            ds = f[path]
            dims = tuple(int(d) for d in item.attrib["Dimensions"].split())
            assert ds.shape == dims, path
            n += 1
        assert n == 2 * 14
        nodes = f["tracking/zone_1/nodes"][...]
        values = f["steps/000001/tracking/zone_1"][...]
        assert values.shape == (len(nodes), 7)
        assert f["steps/000001/stress"].attrs["units"] == "Pa"
        cdf = f["distributions/stress_cdf"][...]
        assert np.all(np.diff(cdf) >= 0) and cdf[-1] == pytest.approx(1.0)


def test_xdmf_opens_in_vtks_xdmf_reader(tmp_path):
    """VTK's XDMF reader (the one ParaView wraps) reads every step with its cell fields."""
    h5py = pytest.importorskip("h5py")
    xdmf2 = pytest.importorskip("vtkmodules.vtkIOXdmf2")
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline

    case = tmp_path / "c.toml"
    case.write_text(
        '[flow]\ngeometry = "couette"\nsteps = 3\nsingle_precision = true\n'
        "[flow.couette]\nn_radial_rotor = 3\nn_radial_stator = 3\nn_theta_rotor = 24\nn_theta_stator = 30\n"
    )
    out = tmp_path / "f.h5"
    assert dispmix.run_cli(["flow", str(case), "--out", str(out), "-q"]) == 0
    reader = xdmf2.vtkXdmfReader()
    reader.SetFileName(str(tmp_path / "f.xdmf"))
    reader.UpdateInformation()
    times = reader.GetOutputInformation(0).Get(vtkStreamingDemandDrivenPipeline.TIME_STEPS())
    np.testing.assert_allclose(times, [0.0, 1e-3, 2e-3])
    reader.UpdateTimeStep(times[-1])
    grid = reader.GetOutputDataObject(0)
    assert grid.GetNumberOfCells() == 162
    with h5py.File(out) as f:
        for name in ["u", "p", "stress", "lambda"]:
            np.testing.assert_array_equal(
                vtk_to_numpy(grid.GetCellData().GetArray(name)), f[f"steps/000002/{name}"][...]
            )
