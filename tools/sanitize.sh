#!/usr/bin/env bash
# The whole test suite built with GCC's AddressSanitizer and UndefinedBehaviorSanitizer
# (SCALEUP_SANITIZE, build-asan/) and run by ctest. A finding ends its process with an error
# (-fno-sanitize-recover), so its test fails and so does this script. Called by tools/test.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
# Ninja starts a test's objects while the libraries it links are still compiling (Make waits
# for them), which keeps both cores busy behind lib/dem's long force pass.
generator=()
if [[ ! -f build-asan/CMakeCache.txt ]] && command -v ninja >/dev/null; then generator=(-G Ninja); fi
cmake "${generator[@]}" -S . -B build-asan -DSCALEUP_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build-asan -j"$(nproc)"
# Leaks are reported at exit (detect_leaks); globals are checked for use before their
# initialisation in another file; strings passed to the C library are checked whole. The CLI
# tests' `scaleup` processes inherit these settings.
export ASAN_OPTIONS=detect_leaks=1:check_initialization_order=1:strict_init_order=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1
ctest --test-dir build-asan --output-on-failure -j"$(nproc)"
