#!/usr/bin/env bash
# The test command: set-up (packages, configure, build), then every test through CTest.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${FLUIDBED_BUILD:-$here/build}"
"$here/ci/setup.sh" "$build"
cd "$build"
# Tests labelled `long` (a second build, campaign-scale checks) run with `ctest -L long`.
ctest --output-on-failure -j "${FLUIDBED_JOBS:-$(nproc)}" --timeout 1200 -LE long
