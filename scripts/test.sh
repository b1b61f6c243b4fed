#!/usr/bin/env bash
# Every test: the Rust workspace (cargo test), then the Python package built as a wheel and
# installed into .venv, tested with pytest.
set -euo pipefail
source "$(dirname "$0")/setup.sh" "numpy>=1.21" "pytest>=7" "h5py>=3" "scipy>=1.8" "distributed>=2023.1" "vtk>=9.2"
cd "$DISPMIX_ROOT"

echo "== cargo test"
cargo test --quiet

# The flow solver's convergence-order tests go through faer's sparse LU, which is far too slow
# unoptimised: they are ignored in debug builds and run here in release.
echo "== cargo test --release (flow convergence orders)"
cargo test --release --quiet -p dispmix-flow
echo "== cargo test --release (flow stage resume on the mixer)"
cargo test --release --quiet -p dispmix-cli --test flow

# The DEM's slope-convergence and far-field-reuse tests run thousands of steps: release only.
echo "== cargo test --release (sd DEM)"
cargo test --release --quiet -p dispmix-sd
# Tracking on a solved mixer flow (the release-only test of the cli's tracking stage).
echo "== cargo test --release (tracking on the mixer)"
cargo test --release --quiet -p dispmix-cli --lib stages::track

echo "== build and install the wheel"
python -m pip install --quiet --disable-pip-version-check --force-reinstall --no-deps .

echo "== pytest"
cd "$DISPMIX_ROOT/tests/python"
python -m pytest -q -p no:cacheprovider
