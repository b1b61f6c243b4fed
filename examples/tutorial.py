"""dispmix tutorial: the quick study end to end, then its results plotted with matplotlib.

    pip install .  matplotlib h5py
    python examples/tutorial.py [OUT_DIR]

Runs `dispmix.run` on the built-in quick preset (a few minutes on two cores; a second call is
cached), then reads the HDF5 files with h5py and draws one figure, OUT_DIR/tutorial.png:
the stress CDF of the three fluids (paper Fig. 4), the breakup frequency against the critical
stress (Fig. 10), the DEM critical stresses against Rg/a (Fig. 7) and the population balance
(Fig. 11).
"""

import json
import pathlib
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import dispmix  # noqa: E402

out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "dispmix-tutorial")
dispmix.run(None, out, quiet=False)  # the quick preset; stages already done are cached

summary = json.loads((out / "summary.json").read_text())
for stage in summary["stages"]:
    print(f"{stage['stage']:<10} {stage['status']:<9} {stage['seconds']:8.1f} s")

fig, ax = plt.subplots(2, 2, figsize=(11, 8))

# Fig. 4: the volume-weighted CDF of the shear stress mu*gdot over the chamber.
for n in (0.2, 0.4, 0.8):
    with h5py.File(out / f"flow-n{n}.h5", "r") as f:
        d = f["distributions"]
        ax[0, 0].semilogx(d["stress"][...], d["stress_cdf"][...], label=f"n = {n}")
        print(f"n = {n}: mean mixing index {d.attrs['mean_lambda']:.3f}")
ax[0, 0].set(xlabel="shear stress mu*gdot (Pa)", ylabel="volume fraction below", title="Stress CDF")
ax[0, 0].legend()

# Fig. 10: breakup frequency from the first-passage times of the tracers.
for n in (0.2, 0.4, 0.8):
    with h5py.File(out / f"fpt-n{n}.h5", "r") as f:
        s, fr = f["fpt/critical_stress"][...], f["fpt/frequency"][...]
    keep = fr > 0
    ax[0, 1].loglog(s[keep], fr[keep], label=f"n = {n}")
ax[0, 1].set(xlabel="critical stress (Pa)", ylabel="breakup frequency (1/s)", title="Breakup frequency")
ax[0, 1].legend()

# Fig. 7: the DEM campaign's critical stresses.
with h5py.File(out / "dem.h5", "r") as f:
    runs = f["dem/runs"]
    rg, sigma, hamaker = runs["rg_over_a"][...], runs["critical_stress"][...], runs["hamaker"][...]
for h in sorted(set(hamaker)):
    sel = (hamaker == h) & (sigma == sigma)  # NaN: no breakup before max_time
    ax[1, 0].loglog(rg[sel], sigma[sel], "o", label=f"A_H = {h:.2e} J")
ax[1, 0].set(xlabel="Rg / a", ylabel="critical stress (Pa)", title="DEM critical stress")
ax[1, 0].legend()

# Fig. 11: the population balance.
with h5py.File(out / "pbe.h5", "r") as f:
    for name in sorted(k for k in f["pbe"] if k.startswith("run_")):
        r = f["pbe"][name]
        ax[1, 1].semilogx(r["time"][1:], r["mean_size"][1:], label=f"A_H = {r.attrs['hamaker']:.2e} J")
ax[1, 1].set(xlabel="time (s)", ylabel="mean size (primary particles)", title="Population balance")
ax[1, 1].legend()

fig.tight_layout()
fig.savefig(out / "tutorial.png", dpi=120)
print(f"wrote {out / 'tutorial.png'}")
