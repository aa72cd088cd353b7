#!/usr/bin/env bash
# Installs the Debian packages scaleup builds against, only where one is missing.
set -euo pipefail
# ninja-build lets the sanitized build (tools/sanitize.sh) keep both cores busy. clang and
# libfuzzer-14-dev build the fuzz targets (tools/fuzz.sh); libclang-rt-14-dev holds clang's
# sanitizer runtimes, only recommended by clang; llvm-14 gives llvm-symbolizer, which puts
# file:line into the fuzzers' reports.
packages=(g++ cmake make ninja-build libeigen3-dev libgsl-dev libcli11-dev nlohmann-json3-dev catch2
          clang libfuzzer-14-dev libclang-rt-14-dev llvm-14)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "installing: ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq "${missing[@]}" >/dev/null
fi
