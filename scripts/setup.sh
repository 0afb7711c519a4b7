#!/usr/bin/env bash
# Installs the Debian 12 packages that ambra's build needs. Idempotent: does nothing when all are
# present; uses sudo when not run as root. The list is the whole dependency set (README:
# "Dependencies").
set -euo pipefail

packages=(
  g++ cmake ninja-build
  libeigen3-dev          # linear algebra (Eigen 3.4)
  libtomlplusplus-dev    # machine files (TOML)
  nlohmann-json3-dev     # JSON output
  libcli11-dev           # command line
  libboost-dev           # Boost.Math quadrature (Bode and Poisson integrals), Boost.Odeint (simulation)
  libdsdp-dev            # semidefinite programs (LMIs of the structured singular value)
  libslicot-dev          # H-infinity synthesis and balanced truncation (SLICOT SB10FD, AB09MD)
  liblapack-dev libopenblas-serial-dev  # eigenvalues of large matrices (LAPACK on OpenBLAS, single-threaded)
  libspectra-dev         # shift-and-invert Arnoldi (the finite-element rotor on its supports)
  libnlopt-cxx-dev       # derivative-free tuning of the modal controller (NLopt subplex)
  pkg-config librsvg2-dev  # PNG versions of the figures (librsvg + cairo), ambra --format png
  chromium               # the browser test of the HTML report (tests/apps/report_command_test)
  libgtest-dev           # tests (GoogleTest)
  libbenchmark-dev       # benchmarks (Google Benchmark)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "ambra setup: installing ${missing[*]}" >&2
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  sudo_cmd=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
