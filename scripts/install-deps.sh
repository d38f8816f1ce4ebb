#!/usr/bin/env bash
# Installs the Debian 12 packages troupe needs to build, test and benchmark.
# Idempotent: prints nothing and changes nothing when all are present.
set -euo pipefail

PACKAGES=(
  cmake ninja-build g++ pkg-config git   # toolchain
  libfmt-dev nlohmann-json3-dev libcli11-dev   # troupe itself
  libeigen3-dev libnanoflann-dev libhnswlib-dev libann-dev   # perf: local models, k-NN
  libgtest-dev libgmock-dev libbenchmark-dev   # tests and benchmarks
  libassimp-dev                                # independent BVH cross-check and speed reference
  libcairo2-dev                                # PNG charts for reports and experiments
  libcgal-dev libgmp-dev libmpfr-dev           # crowd: concave hulls, constrained Delaunay cages
  liblo-dev                                    # live: OSC over UDP (VMC protocol)
  python3                                      # live tests: an independent VMC receiver (tests/vmc_receiver.py)
  libsdp-dev liblapack-dev                     # crowd: snapback by the SDP relaxation (CSDP, on LAPACK/BLAS)
  libglfw3-dev libimgui-dev libepoxy-dev       # studio: window, Dear ImGui, OpenGL loading
  xvfb xauth libgl1-mesa-dri                   # studio tests: a virtual display with Mesa's software OpenGL
  clang libfuzzer-14-dev libomp-dev            # fuzzing the readers (preset "fuzz", scripts/fuzz.sh): libFuzzer, OpenMP for clang
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "troupe: installing Debian packages: ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "troupe: need root or sudo to install ${missing[*]}" >&2; exit 1; }
  SUDO=sudo
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
