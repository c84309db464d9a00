"""Writes the README's pictures of what varteng makes, from the repository's own code:

- ``docs/walk.png``: ``varteng demo``'s contact sheet (the skinned humanoid walking);
- ``docs/crowd.png``: a frame of ``examples/crowd.py`` (100 bodies walking their paths);
- ``docs/gltf.png``: the exported walk drawn by varteng (left) and by three.js in the viewer page
  (right; Debian's chromium through Playwright, skipped with a message when either is missing).

Run from the repository's top: ``.venv/bin/python tools/docs_images.py``. Nothing is downloaded.
"""

from __future__ import annotations

import io
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
DOCS = ROOT / "docs"
ENV = dict(os.environ, PYTHONPATH=str(ROOT))  # this checkout's varteng, whatever is installed
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
         "--disable-component-update", "--no-first-run", "--enable-unsafe-swiftshader"]


def walk(tmp: Path) -> None:
    subprocess.run([sys.executable, "-m", "varteng", "demo", "--out", str(tmp / "demo")], check=True, cwd=ROOT, env=ENV)
    shutil.copyfile(tmp / "demo" / "walk.png", DOCS / "walk.png")


def crowd(tmp: Path) -> None:
    import imageio.v3 as iio

    video = tmp / "crowd.mp4"
    subprocess.run([sys.executable, str(ROOT / "examples" / "crowd.py"), "--bodies", "100", "--seconds", "6",
                    "--size", "960x540", "--out", str(video)], check=True, cwd=ROOT, env=ENV)
    iio.imwrite(DOCS / "crowd.png", iio.imread(video, index=143))


def gltf(tmp: Path, t: float = 0.3) -> None:
    from PIL import Image

    import varteng
    from varteng.interop.gltf import export
    from varteng.render import Offscreen, Renderer

    chromium = shutil.which("chromium")
    if chromium is None or not (ROOT / "web" / "node_modules" / "three").is_dir():
        print("docs/gltf.png: needs Debian's chromium and `npm ci` in web/; kept as it is")
        return
    from playwright.sync_api import sync_playwright

    from varteng.interop.gltf.viewer import ViewerServer

    sc = varteng.humanoid(style="skinned")
    walk_action = varteng.walk_action(sc)
    path = tmp / "walk.glb"
    export(sc, [walk_action], path)
    player = varteng.Player(sc, rate=60)
    player.play(walk_action, root_motion="in_place")
    player.step(int(round(t * player.rate)))
    with Offscreen((640, 480)) as surf:
        r = Renderer(surf.ctx, sc)
        r.set_view(25.0, 10.0, aspect=640 / 480)
        r.draw(player.world, surf.fbo)
        left = surf.read()
        r.release()
    with ViewerServer(path, 0) as srv, sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=chromium, args=FLAGS, headless=True)
        try:
            page = browser.new_page(viewport={"width": 640, "height": 544})
            page.goto(srv.url)
            page.wait_for_function("document.body.dataset.loaded !== undefined", timeout=60_000)
            page.click("#play")  # pause, then scrub to t
            page.eval_on_selector("#time", f"e => {{ e.value = '{t}'; e.dispatchEvent(new Event('input')); }}")
            page.wait_for_timeout(500)
            right = np.asarray(Image.open(io.BytesIO(page.screenshot())).convert("RGB"))
        finally:
            browser.close()
    sheet = np.full((544, 1280, 3), 255, dtype=np.uint8)
    sheet[:480, :640] = left[..., :3]
    sheet[:, 640:] = right[:544, :640]
    Image.fromarray(sheet).save(DOCS / "gltf.png", optimize=True)


def main() -> None:
    DOCS.mkdir(exist_ok=True)
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        walk(tmp)
        crowd(tmp)
        gltf(tmp)
    print("wrote docs/walk.png, docs/crowd.png, docs/gltf.png")


if __name__ == "__main__":
    main()
