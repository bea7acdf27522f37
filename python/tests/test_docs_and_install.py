"""docs/python.md's worked example runs as written (the simulated days shortened), and `cmake --install` gives a
package that imports."""

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import run_cli

ROOT = Path(__file__).resolve().parents[2]


def test_worked_example_runs(tmp_path):
    pytest.importorskip("matplotlib")
    text = (ROOT / "docs" / "python.md").read_text()
    code = re.search(r"## A worked example\n\n```python\n(.*?)```", text, re.S).group(1)
    code = code.replace("days=0.5", "days=0.02").replace("skip_hours=2", "skip_hours=0")
    for name in ("archipelago", "inlet"):
        run_cli("example", name, "-o", tmp_path / f"{name}.14")
    package = os.path.dirname(os.path.dirname(os.path.abspath(__import__("bsgen").__file__)))
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONPATH=package)
    r = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "mask.png").stat().st_size > 10000
    assert (tmp_path / "grid_out" / "grid.14").exists()
    assert "<bsgen.Grid 120 x 128 triangles" in r.stdout


def test_install_gives_an_importable_package(tmp_path):
    build = os.environ.get("BSGEN_BUILD_DIR")
    if not build or not shutil.which("cmake"):
        pytest.skip("BSGEN_BUILD_DIR not set (ctest sets it)")
    env = dict(os.environ, DESTDIR=str(tmp_path))
    subprocess.run(["cmake", "--install", build], env=env, check=True, capture_output=True)
    sites = list(tmp_path.glob("**/dist-packages/bsgen/__init__.py"))
    assert len(sites) == 1
    env = dict(os.environ, PYTHONPATH=str(sites[0].parent.parent))
    r = subprocess.run([sys.executable, "-c", "import bsgen; print(bsgen.__file__, bsgen.__version__)"], env=env,
                       cwd=tmp_path, capture_output=True, text=True, check=True)
    assert r.stdout.startswith(str(sites[0]))
    cli = next(tmp_path.glob("**/bin/bsgen"))
    assert subprocess.run([cli, "--version"], capture_output=True, text=True).stdout.split()[1] == r.stdout.split()[1]
