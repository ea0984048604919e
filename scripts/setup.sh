#!/usr/bin/env bash
# Installs every Debian 12 package coopmmr needs to build, test and benchmark.
# Run as root on a fresh machine; safe to run again (apt-get skips what is there).
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev            # linear algebra
  coinor-libipopt-dev      # NLP solver (with MUMPS)
  libboost-dev libboost-graph-dev   # Boost.Geometry; Boost.Graph for OMPL's headers (bench)
  libyaml-cpp-dev          # scenarios
  nlohmann-json3-dev       # outputs
  libcli11-dev             # command line
  libfmt-dev libspdlog-dev # messages
  libgtest-dev libgmock-dev libbenchmark-dev  # tests and benchmarks
  libompl-dev              # sampling-based baseline (bench only); its CMake config
  libboost-serialization-dev libboost-filesystem-dev libboost-system-dev libode-dev  # names these
  libcairo2-dev            # PNG snapshots
  libopencv-imgproc-dev libpng-dev  # map import: contours; map images
  pybind11-dev python3-dev python3-numpy python3-pytest  # the Python module and its tests
  chromium                 # the browser test of report.html (headless)
  clang libclang-rt-14-dev # libFuzzer targets
)

missing=()
for p in "${packages[@]}"; do
  dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup.sh: all ${#packages[@]} packages already installed"
  exit 0
fi
if [ "$(id -u)" -ne 0 ]; then
  echo "setup.sh: missing ${missing[*]}; run as root to apt-get install them" >&2
  exit 1
fi
echo "setup.sh: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
