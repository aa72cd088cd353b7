#!/usr/bin/env bash
# Installs what is missing (Debian 12, as root), builds everything with AddressSanitizer and
# UndefinedBehaviorSanitizer and runs the whole test suite under them (tools/sanitize.sh,
# build-asan/; the fuzz corpora are replayed among it), then each libFuzzer target for a bounded
# time (tools/fuzz.sh, build-fuzz/). Any failure, sanitizer finding or fuzz crash stops it with
# a non-zero exit.
# The suite runs once, in the sanitized build: it is the same tests with every memory access and
# every undefined operation checked, and a second, Release run of them would not fit CI's time
# (README, under its two commands). The Release build is the README's first command.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
bash tools/sanitize.sh
FUZZ_SECONDS=${FUZZ_SECONDS:-5} bash tools/fuzz.sh
