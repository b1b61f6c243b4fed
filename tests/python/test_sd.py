import numpy as np
import pytest

import dispmix
from dispmix import sd

MU, A = 2.0, 1e-7


def shear(rate):
    g = np.zeros((3, 3))
    g[0, 1] = rate  # u_x = rate * y
    return g


def test_single_sphere_in_shear():
    x = np.array([[0.0, 2e-7, 0.0]])
    zero = np.zeros((1, 3))
    res = sd.solve_mobility(x, A, zero, zero, shear(3.0), MU)
    np.testing.assert_allclose(res.velocities[0], [3.0 * 2e-7, 0, 0], rtol=1e-10, atol=1e-20)
    # Rotates at half the vorticity: omega_z = -rate / 2.
    np.testing.assert_allclose(res.angular_velocities[0], [0, 0, -1.5], rtol=1e-10, atol=1e-12)
    E = 0.5 * (shear(3.0) + shear(3.0).T)
    np.testing.assert_allclose(res.stresslets[0], 20 / 3 * np.pi * MU * A**3 * E, rtol=1e-10, atol=1e-35)


def test_forced_sphere_obeys_stokes_drag():
    x = np.zeros((1, 3))
    F = np.array([[1e-9, 0, 0]])
    res = sd.solve_mobility(x, A, F, np.zeros((1, 3)), np.zeros((3, 3)), MU)
    np.testing.assert_allclose(res.velocities[0, 0], 1e-9 / (6 * np.pi * MU * A), rtol=1e-10)


def test_two_spheres_approach_slower_than_stokes():
    """Lubrication: equal and opposite forces along the line of centres close the gap slower than
    two isolated spheres would."""
    x = np.array([[0, 0, 0], [2.01 * A, 0, 0]])
    F = np.array([[1e-9, 0, 0], [-1e-9, 0, 0]])
    res = sd.solve_mobility(x, A, F, np.zeros((2, 3)), np.zeros((3, 3)), MU)
    closing = res.velocities[0, 0] - res.velocities[1, 0]
    isolated = 2 * 1e-9 / (6 * np.pi * MU * A)
    assert 0 < closing < 0.05 * isolated


@pytest.mark.parametrize(
    "kwargs, name",
    [
        (dict(positions=np.zeros((2, 3))), "overlap"),
        (dict(radius=-1.0), "radius"),
        (dict(grad_u=np.eye(3)), "traceless"),
        (dict(forces=np.zeros((3, 3))), "forces"),
    ],
)
def test_bad_input(kwargs, name):
    args = dict(
        positions=np.array([[0, 0, 0], [3e-7, 0, 0]]),
        radius=A,
        forces=np.zeros((2, 3)),
        torques=np.zeros((2, 3)),
        grad_u=shear(1.0),
        viscosity=MU,
    )
    args.update(kwargs)
    with pytest.raises(dispmix.InvalidArgumentError) as info:
        sd.solve_mobility(**args)
    assert name in str(info.value).lower()


@pytest.mark.parametrize("n", [12, 48, 96])
def test_generated_agglomerates_obey_the_fractal_law(n):
    x, bonds = sd.generate_agglomerate_with_bonds(n, seed=3)
    assert x.shape == (n, 3) and bonds.shape == (n - 1, 2)
    rg = np.sqrt(((x - x.mean(axis=0)) ** 2).sum(axis=1).mean())
    assert abs(n - 1.68 * rg**2.3) < 1e-9 * n
    d = np.linalg.norm(x[:, None] - x[None], axis=2) + 10 * np.eye(n)
    assert d.min() > 2 - 1e-9  # no overlaps
    np.testing.assert_allclose(np.linalg.norm(x[bonds[:, 0]] - x[bonds[:, 1]], axis=1), 2.0, atol=1e-9)
    np.testing.assert_array_equal(sd.generate_agglomerate(n, seed=3), x)  # reproducible


def test_generator_bad_parameters():
    with pytest.raises(dispmix.InvalidArgumentError, match="df"):
        sd.generate_agglomerate(24, df=3.5)


def test_small_agglomerate_breaks_under_the_ramp():
    x = sd.generate_agglomerate(12, seed=0)
    res = sd.simulate_breakup(x, stress_rate=2e6, hold_steps_stable=200, max_time=0.5)
    assert res.critical_stress is not None and res.critical_stress > 0
    # The stress at breakup lies on the ramp, at the breakup time.
    assert abs(res.critical_stress - 2e6 * res.breakup_time) < 2e6 * 2e-5
    assert res.fragments_first.sum() == 12 and len(res.fragments_first) >= 2
    assert res.fragments_final.sum() == 12
    assert list(res.fragments_first) == sorted(res.fragments_first, reverse=True)
    n = len(res.times)
    assert n >= 2 and res.rg.shape == res.coordination.shape == res.fragments.shape == (n,)
    # Starts as the generated tree: 11 bonds, coordination 2 (n - 1)/n, one fragment.
    assert res.coordination[0] == pytest.approx(22 / 12)
    assert res.fragments[0] == 1
    assert res.final_positions.shape == (12, 3)


@pytest.mark.parametrize(
    "positions, kwargs, name",
    [
        ([[0, 0, 0], [1.5, 0, 0]], {}, "overlap"),
        ([[0, 0, 0], [np.nan, 0, 0]], {}, "positions"),
        ([[0, 0, 0], [2, 0, 0]], dict(radius=0.0), "radius"),
        ([[0, 0, 0], [2, 0, 0]], dict(gradient=np.eye(3)), "traceless"),
        ([[0, 0, 0], [2, 0, 0]], dict(viscosity=-1.0), "viscosity"),
        ([[0, 0, 0], [2, 0, 0]], dict(dt=0.0), "dt"),
    ],
)
def test_simulate_breakup_bad_input(positions, kwargs, name):
    with pytest.raises(dispmix.InvalidArgumentError) as info:
        sd.simulate_breakup(np.array(positions, dtype=float), **kwargs)
    assert name in str(info.value).lower()
