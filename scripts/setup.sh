#!/usr/bin/env bash
# Installs, as root on Debian 12, every package pipescan builds and tests with that is missing.
# Sourced or run by scripts/demo.sh and scripts/test.sh; safe to run again (installs nothing new).
set -euo pipefail

packages=(
  cmake g++ ninja-build pkg-config clang libclang-rt-14-dev   # toolchains (clang: sanitizers, libFuzzer)
  libeigen3-dev                                               # core: linear algebra
  libexpected-dev nlohmann-json3-dev libcli11-dev libtomlplusplus-dev  # io and app: results, JSON, CLI, TOML
  libgtest-dev libgmock-dev libbenchmark-dev                  # tests and benchmarks
  qt6-base-dev libxkbcommon-dev libopencv-dev libpcl-dev      # viz and reports (figures, PDF, point clouds)
  python3 python3-numpy python3-scipy python3-serial          # the reference scripts; brping needs pyserial
  poppler-utils xvfb xauth fonts-dejavu-core                  # checking PDFs and rendering headless
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then echo "setup: run as root to install packages" >&2; exit 1; fi
  apt-get update -o DPkg::Lock::Timeout=300
  DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends -o DPkg::Lock::Timeout=300 "${missing[@]}"
else
  echo "setup: every package is installed"
fi
