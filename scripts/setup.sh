#!/usr/bin/env bash
# Installs the Debian 12 packages that lnt needs to build, test and plot.
# Works as root or through sudo; does nothing when everything is there.
# --with-reference also installs python3-torch, for `lnt bench --python`.
set -euo pipefail

packages=(
  cmake g++ make                 # toolchain
  libtorch-dev libopenblas-dev   # networks, autograd, optimisers; fast BLAS
  libtomlplusplus-dev            # configs
  libcli11-dev                   # command line
  nlohmann-json3-dev             # summaries, checkpoints
  zlib1g-dev                     # checkpoint checksums (CRC-32)
  libgtest-dev                   # tests
  libmujoco-dev libqhull-dev     # MuJoCo physics
  libbox2d-dev                   # Box2D physics (bipedal-walker)
  libegl-dev libegl-mesa0 libgl1-mesa-dri  # offscreen rendering (EGL, Mesa's software renderer)
  ffmpeg                         # videos and images of rollouts
  libmujoco-samples              # mujoco-testspeed, for lnt bench --mujoco
  python3-matplotlib             # plots
  slurm-wlm munge                # the Slurm backend's test cluster (scripts/slurm_cluster.sh)
)
if [ "${1:-}" = "--with-reference" ]; then
  packages+=(python3-torch)       # the PyTorch reference of lnt bench
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages are installed"
  exit 0
fi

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
