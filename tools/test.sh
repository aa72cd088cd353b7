#!/usr/bin/env bash
# Installs what is missing (Debian 12, as root), builds in Release and runs the whole test suite
# (the fuzz corpora replayed among it), then each libFuzzer target for a bounded time
# (tools/fuzz.sh, build-fuzz/). Any failure or finding stops it with a non-zero exit.
# The suite under AddressSanitizer and UndefinedBehaviorSanitizer is tools/sanitize.sh; it is
# not called here until a clean run of it has been measured (README, "Inputs and their limits").
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"
ctest --test-dir build --output-on-failure -j"$(nproc)"
bash tools/fuzz.sh
