"""Where the Python tests find lnt's sources and binary (ctest sets both)."""
import os
import pathlib
import sys

SOURCE_DIR = pathlib.Path(os.environ.get("LNT_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
LNT_BINARY = os.environ.get("LNT_BINARY", str(SOURCE_DIR / "build" / "bin" / "lnt"))
sys.path.insert(0, str(SOURCE_DIR / "examples" / "python"))  # corridor.py, train_corridor.py
