"""A plugin's run folder in Python: the lnt binary trains on an environment a plugin registers; a Python
process loads the plugin (LNT_PLUGINS, or lnt.load_plugin), whose calls into lnt resolve to the lnt module's
own copy, and then the folder's policy and abort test."""
import os
import subprocess
import sys

from conftest import LNT_BINARY, SOURCE_DIR

PLUGIN = os.environ.get("LNT_GRID_PLUGIN", str(SOURCE_DIR / "build" / "tests" / "liblnt_test_grid_plugin.so"))
ACT = ("import lnt, numpy as np; p = lnt.Policy.load({run!r}); m = lnt.AbortMonitor.load({run!r}); "
       "o = np.eye(16, dtype=np.float32)[0]; print(p.act(o) in range(4), m.q_values(o, 1).shape)")


def test_a_plugins_run_folder_loads_in_python(tmp_path):
    trained = subprocess.run([LNT_BINARY, "--plugin", PLUGIN, "train", str(SOURCE_DIR / "configs" / "gridworld4x4-lnt.toml"),
                              "env.name=plugin-gridworld", "run.total_steps=600", "--no-plots", "--no-progress",
                              f"run.output_dir={tmp_path}", "run.name=grid"], capture_output=True, text=True)
    assert trained.returncode == 0, trained.stdout + trained.stderr
    run = str(tmp_path / "grid")
    named = subprocess.run([sys.executable, "-c", ACT.format(run=run)], capture_output=True, text=True,
                           env={**os.environ, "LNT_PLUGINS": PLUGIN})
    assert named.returncode == 0 and named.stdout == "True (3,)\n", named.stdout + named.stderr
    loaded = subprocess.run([sys.executable, "-c", f"import lnt; lnt.load_plugin({PLUGIN!r}); " + ACT.format(run=run)],
                            capture_output=True, text=True, env={k: v for k, v in os.environ.items()
                                                                  if k != "LNT_PLUGINS"})
    assert loaded.returncode == 0 and loaded.stdout == "True (3,)\n", loaded.stdout + loaded.stderr
