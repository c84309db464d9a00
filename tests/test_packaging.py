"""The package carries its shaders, schemas and data into a wheel and finds them from there."""

from __future__ import annotations

import os
import subprocess
import sys
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_wheel_carries_and_finds_its_resources(tmp_path):
    r = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q",
                        "-w", str(tmp_path), str(ROOT)], capture_output=True, text=True, timeout=300)
    if r.returncode != 0 and "hatchling" in (r.stderr + r.stdout):
        # no build backend in this environment: let pip fetch it (the same as `pip install .`)
        r = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(tmp_path),
                            str(ROOT)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    wheel = next(tmp_path.glob("varteng-*.whl"))
    names = set(zipfile.ZipFile(wheel).namelist())
    assert "varteng/data/humanoid.xml" in names
    assert "varteng/schemas/vart-scene.xsd" in names
    assert any(n.startswith("varteng/shaders/") for n in names) or not any((ROOT / "shaders").iterdir())
    site = tmp_path / "site"
    zipfile.ZipFile(wheel).extractall(site)
    code = ("import varteng, varteng.resources as r; "
            f"assert varteng.__file__.startswith({str(site)!r}), varteng.__file__; "
            f"assert str(r.schema_dir()).startswith({str(site)!r}); "
            "s = varteng.humanoid(); print(s.skeleton.n_joints)")
    env = dict(os.environ, PYTHONPATH=str(site))
    # the extracted package has a cold numba cache of its own: a bound for a hang, not a speed test
    # (120 s was once exceeded at load 10 on two cores)
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path, env=env,
                       timeout=300)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "16"
