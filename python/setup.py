"""pip's build of the Python package lnt: CMake builds lnt's module (the target
lnt_python) in a build folder of its own, or in the one LNT_BUILD_DIR names (an
existing build of the project: only what changed is built), and the module and
the plot script go into the package beside lnt/__init__.py."""
import os
import pathlib
import shutil
import subprocess
import sys

from setuptools import Distribution, setup
from setuptools.command.build_py import build_py

SOURCE = pathlib.Path(__file__).resolve().parent.parent


class BuildWithCMake(build_py):
    def run(self):
        super().run()
        build = os.environ.get("LNT_BUILD_DIR")
        if not build:
            build = str(pathlib.Path(self.get_finalized_command("build").build_temp) / "cmake")
            subprocess.check_call(["cmake", "-S", str(SOURCE), "-B", build, "-DLNT_BUILD_TESTS=OFF",
                                   f"-DPython_EXECUTABLE={sys.executable}", "-DCMAKE_BUILD_TYPE=Release"])
        subprocess.check_call(["cmake", "--build", build, "--target", "lnt_python", "lnt_python_files", "-j2"])
        modules = list((pathlib.Path(build) / "python" / "lnt").glob("_lnt*.so"))
        if not modules:
            raise RuntimeError(f"the build in {build} made no _lnt module")
        target = pathlib.Path(self.build_lib) / "lnt"
        target.mkdir(parents=True, exist_ok=True)
        shutil.copy2(modules[0], target / modules[0].name)
        (target / "share").mkdir(exist_ok=True)  # the plot script, for lnt.train(..., plots=True)
        shutil.copy2(pathlib.Path(build) / "python" / "lnt" / "share" / "lnt_plot.py", target / "share" / "lnt_plot.py")
        shutil.copy2(pathlib.Path(build) / "python" / "lnt" / "_build.py", target / "_build.py")
        for bundled in ("configs", "experiments"):  # lnt.configs(): the bundled configs and experiment files
            shutil.copytree(pathlib.Path(build) / "python" / "lnt" / "share" / bundled, target / "share" / bundled,
                            dirs_exist_ok=True)


class BinaryDistribution(Distribution):
    def has_ext_modules(self):  # the wheel holds a compiled module
        return True


setup(packages=["lnt"], cmdclass={"build_py": BuildWithCMake}, distclass=BinaryDistribution)
