"""`varteng view`: the three.js page in real Debian chromium (Playwright for Python, no browser
download) loads an exported .glb, lists its animations and draws it."""

from __future__ import annotations

import io
import os
import shutil
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("pygltflib")
sync_api = pytest.importorskip("playwright.sync_api")

import varteng  # noqa: E402
from varteng.interop.gltf import export  # noqa: E402
from varteng.interop.gltf.viewer import ViewerServer  # noqa: E402

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
WEB = Path(__file__).resolve().parent.parent / "web"
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
         "--disable-component-update", "--no-first-run", "--enable-unsafe-swiftshader"]

pytestmark = pytest.mark.skipif(not os.path.exists(CHROMIUM) or not (WEB / "node_modules" / "three").is_dir(),
                                reason="needs Debian's chromium and `npm ci` in web/")


def _image(png: bytes) -> np.ndarray:
    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=np.int16)


def test_viewer_page_plays_the_export(tmp_path):
    sc = varteng.humanoid()
    path = tmp_path / "walk.glb"
    export(sc, [varteng.walk_action(sc)], path)
    with ViewerServer(path, 0) as srv, sync_api.sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, args=FLAGS, headless=True)
        try:
            page = browser.new_page(viewport={"width": 640, "height": 480})
            errors: list[str] = []
            page.on("pageerror", lambda e: errors.append(str(e)))
            page.goto(srv.url)
            page.wait_for_function("document.body.dataset.loaded !== undefined", timeout=60_000)
            assert page.evaluate("document.body.dataset.loaded") == "true", page.inner_text("#status")
            assert page.eval_on_selector_all("#anims option", "os => os.map(o => o.textContent)") == ["walk"]
            assert float(page.get_attribute("#time", "max")) == pytest.approx(1.1, abs=0.05)
            page.click("#play")  # pause, then scrub
            page.eval_on_selector("#time", "e => { e.value = '0.1'; e.dispatchEvent(new Event('input')); }")
            page.wait_for_timeout(300)
            a = _image(page.screenshot())
            page.eval_on_selector("#time", "e => { e.value = '0.6'; e.dispatchEvent(new Event('input')); }")
            page.wait_for_timeout(300)
            b = _image(page.screenshot())
        finally:
            browser.close()
    assert not errors, errors
    view = a[: 480 - 64]
    # not blank: the body's colours stand out from the background over many pixels
    bg = np.array([0xD0, 0xD5, 0xDD])
    assert (np.abs(view - bg).sum(axis=2) > 60).sum() > 2000
    # scrubbing moved the body
    assert (np.abs(a[: 480 - 64] - b[: 480 - 64]).sum(axis=2) > 60).sum() > 200


def test_viewer_serves_only_its_files(tmp_path):
    import urllib.error
    import urllib.request

    sc = varteng.humanoid()
    path = tmp_path / "walk.glb"
    export(sc, [], path)
    with ViewerServer(path, 0) as srv:
        assert urllib.request.urlopen(srv.url + "model.glb").read() == path.read_bytes()
        assert b"GLTFLoader" in urllib.request.urlopen(srv.url + "viewer.js").read()
        for bad in ("three/../../package.json", "etc/passwd", "three/build/../package.json", "three/README.md"):
            with pytest.raises(urllib.error.HTTPError):
                urllib.request.urlopen(srv.url + bad)
