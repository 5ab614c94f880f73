#!/usr/bin/env bash
# pip installs the Python package from the source tree into a fresh venv (with
# the system's numpy: --system-site-packages --no-build-isolation --no-index),
# reusing the build folder BUILD_DIR, and imports it from outside the tree. The
# package's folder is copied first: pip builds in the folder it is given.
# Usage: pip_install.sh SOURCE_DIR BUILD_DIR WORK_DIR
set -euo pipefail
source=$1
build=$2
work=$3
rm -rf "$work" && mkdir -p "$work"
/usr/bin/python3 -m venv --system-site-packages "$work/venv"
cp -r "$source/python" "$work/package"
LNT_BUILD_DIR="$build" "$work/venv/bin/pip" install --no-build-isolation --no-index --quiet "$work/package"
cd "$work"
"$work/venv/bin/python" -c "
import lnt, pathlib
assert lnt.__file__.startswith('$work/venv'), lnt.__file__
assert (pathlib.Path(lnt.__file__).parent / 'share' / 'lnt_plot.py').exists()
assert (lnt.configs() / 'gridworld4x4-lnt.toml').exists() and lnt.__version__, lnt.configs()
obs, info = lnt.make('cliff-cheetah').reset(seed=0)
print('pip-installed', lnt.__file__, obs.shape)
"
