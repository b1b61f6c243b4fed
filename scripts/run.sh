#!/usr/bin/env bash
# The main job: `dispmix run` on its built-in quick preset (every stage, minutes on 2 cores), into ./dispmix-out.
# Extra arguments go to `dispmix run` (e.g. a case file, or --out DIR).
set -euo pipefail
args=("$@")
set --  # setup.sh reads its own arguments as extra packages: give it none
source "$(dirname "$0")/setup.sh"
cd "$DISPMIX_ROOT"
cargo run --release --quiet -p dispmix-cli -- run "${args[@]}"
