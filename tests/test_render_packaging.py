"""An installed wheel renders: the shaders travel inside the package and are found there."""

from __future__ import annotations

import os
import subprocess
import sys
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_a_wheel_renders_with_its_own_shaders(tmp_path):
    r = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q",
                        "-w", str(tmp_path), str(ROOT)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    wheel = next(tmp_path.glob("varteng-*.whl"))
    names = set(zipfile.ZipFile(wheel).namelist())
    shipped = {Path(n).name for n in names if n.startswith("varteng/shaders/")}
    assert shipped == {p.name for p in (ROOT / "shaders").glob("*.glsl")}
    site = tmp_path / "site"
    zipfile.ZipFile(wheel).extractall(site)
    out = tmp_path / "frame.png"
    code = ("import varteng, varteng.resources as r\n"
            f"assert str(r.shader_dir()).startswith({str(site)!r}), r.shader_dir()\n"
            "from varteng.render import Offscreen, Renderer, save_image\n"
            "s = varteng.humanoid(); sk = s.skeleton\n"
            "with Offscreen((64, 48)) as surf:\n"
            "    rr = Renderer(surf.ctx, s); rr.draw(sk.forward(sk.rest_pose()), surf.fbo)\n"
            f"    save_image({str(out)!r}, surf.read())\n")
    env = dict(os.environ, PYTHONPATH=str(site))
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path, env=env,
                       timeout=120)
    assert r.returncode == 0, r.stderr
    assert out.stat().st_size > 200
