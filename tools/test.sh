#!/usr/bin/env bash
# Installs what is missing (Debian 12, as root), builds in Release and runs the whole test suite;
# then the same suite built with AddressSanitizer and UndefinedBehaviorSanitizer
# (tools/sanitize.sh, build-asan/), then each libFuzzer target for a bounded time
# (tools/fuzz.sh, build-fuzz/). Any failure or finding stops it with a non-zero exit.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"
ctest --test-dir build --output-on-failure -j"$(nproc)"
bash tools/sanitize.sh
bash tools/fuzz.sh
