#!/usr/bin/env bash
# Installs the Debian 12 packages that lnt needs to build, test and plot.
# Works as root or through sudo; does nothing when everything is there.
# python3-torch is among them: the PyTorch reference of `lnt bench --python` and the Python tests.
# Then ONNX Runtime from the npm registry into tests/deploy, for the export test.
set -euo pipefail

packages=(
  cmake g++ make                 # toolchain
  libtorch-dev libopenblas-dev   # networks, autograd, optimisers; fast BLAS
  libtomlplusplus-dev            # configs
  libcli11-dev                   # command line
  nlohmann-json3-dev             # summaries, checkpoints
  zlib1g-dev                     # checkpoint checksums (CRC-32)
  libgtest-dev                   # tests
  clang-format                   # the sources' formatting, checked by a test (.clang-format)
  libmujoco-dev libqhull-dev     # MuJoCo physics
  libbox2d-dev                   # Box2D physics (bipedal-walker)
  libegl-dev libegl-mesa0 libgl1-mesa-dri  # offscreen rendering (EGL, Mesa's software renderer)
  ffmpeg                         # videos and images of rollouts
  libmujoco-samples              # mujoco-testspeed, for lnt bench --mujoco
  python3-matplotlib             # plots
  libonnx-dev libprotobuf-dev    # ONNX models of exported policies (lnt export)
  python3-onnx                   # onnx.checker, in the export test
  slurm-wlm munge                # the Slurm backend's test cluster (scripts/slurm_cluster.sh)
  python3-dev pybind11-dev python3-numpy  # the Python package lnt (python/)
  python3-pytest python3-torch   # its tests (python3-torch: one libtorch with lnt in a process)
  python3-venv python3-pip python3-setuptools  # pip install ./python, in a venv
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# Node.js and npm only where the machine has none of its own
command -v npm >/dev/null 2>&1 || missing+=(nodejs npm)

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages are installed"
else
  if [ "$(id -u)" -eq 0 ]; then
    as_root=()
  elif command -v sudo >/dev/null 2>&1; then
    as_root=(sudo)
  else
    echo "error: installing ${missing[*]} needs root or sudo" >&2
    exit 1
  fi
  echo "setup: installing ${missing[*]}"
  "${as_root[@]}" apt-get update -qq
  "${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# onnxruntime-node, at the version tests/deploy/package-lock.json holds; --ignore-scripts:
# its install script would fetch GPU binaries from a host outside the npm registry
deploy="$(cd "$(dirname "$0")/../tests/deploy" && pwd)"
if [ ! -f "$deploy/node_modules/onnxruntime-node/package.json" ]; then
  echo "setup: installing onnxruntime-node into tests/deploy"
  (cd "$deploy" && npm ci --ignore-scripts --no-audit --no-fund --loglevel=error)
fi
