"""Helpers of the rendering tests: reference-image comparison and counting live GL objects."""

from __future__ import annotations

import gc
import os
from pathlib import Path

import moderngl
import numpy as np
from PIL import Image

REFERENCE = Path(__file__).parent / "reference"
#: a pixel counts as different beyond this (0–255 per channel): Mesa versions round edges differently
PIXEL_TOL = 24
#: at most this fraction of the pixels may differ
AREA_TOL = 0.01


def compare_reference(name: str, img: np.ndarray) -> None:
    """Assert ``img`` matches ``tests/reference/<name>.png`` within the tolerances; on failure the
    actual image is written beside it as ``<name>.actual.png``. ``VARTENG_UPDATE_REFERENCES=1``
    (re)writes the reference instead."""
    ref_path = REFERENCE / f"{name}.png"
    actual_path = REFERENCE / f"{name}.actual.png"
    if os.environ.get("VARTENG_UPDATE_REFERENCES") == "1":
        Image.fromarray(img).save(ref_path)
        actual_path.unlink(missing_ok=True)
        return
    assert ref_path.is_file(), f"missing reference {ref_path} (VARTENG_UPDATE_REFERENCES=1 makes it)"
    ref = np.asarray(Image.open(ref_path).convert("RGB"))
    ok = ref.shape == img.shape
    if ok:
        diff = np.abs(ref.astype(np.int16) - img.astype(np.int16)).max(axis=2)
        frac = float((diff > PIXEL_TOL).mean())
        ok = frac <= AREA_TOL
    if not ok:
        Image.fromarray(img).save(actual_path)
        detail = f"{frac:.2%} of pixels differ by > {PIXEL_TOL}" if ref.shape == img.shape else \
            f"size {img.shape} != {ref.shape}"
        raise AssertionError(f"{name}: {detail}; actual image written to {actual_path}")
    actual_path.unlink(missing_ok=True)


def live_gl_objects() -> int:
    """Number of moderngl objects alive (not released) in this process: buffers, textures, …"""
    gc.collect()
    kinds = tuple(getattr(moderngl, k) for k in ("Buffer", "Texture", "Program", "VertexArray", "Framebuffer",
                                                 "Renderbuffer", "Context"))
    invalid = moderngl.InvalidObject if hasattr(moderngl, "InvalidObject") else type(None)
    # by the object's own type: a weak proxy to a moderngl object passes isinstance() through its
    # referent and raises ReferenceError once that is gone (seen in a whole-suite run)
    return sum(1 for o in gc.get_objects() if issubclass(type(o), kinds) and not isinstance(o.mglo, invalid))


def rss_bytes() -> int:
    """Resident memory of this process (Linux /proc)."""
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def background_mask(img: np.ndarray, background=(0.80, 0.83, 0.87)) -> np.ndarray:
    """True where ``img`` (H, W, 3) is not the clear colour."""
    bg = np.round(np.asarray(background) * 255).astype(np.int16)
    return np.abs(img.astype(np.int16) - bg).max(axis=2) > 3


def _die_with_parent() -> None:
    """In the child before exec: get SIGTERM when the test process ends, even if it crashes, so
    no X server outlives a test run (Linux prctl PR_SET_PDEATHSIG)."""
    import ctypes
    import signal

    ctypes.CDLL(None, use_errno=True).prctl(1, int(signal.SIGTERM), 0, 0, 0)


class Xvfb:
    """A virtual X server for the window tests: ``with Xvfb() as display:`` starts ``Xvfb`` on a
    display number it picks itself (``-displayfd``), yields ``":N"`` and kills it afterwards."""

    def __init__(self, size: str = "1024x768x24"):
        self.size = size
        self.proc = None

    def __enter__(self) -> str:
        import shutil
        import subprocess

        exe = shutil.which("Xvfb")
        if exe is None:
            raise AssertionError("Xvfb is not installed (apt-get install xvfb; .ci/run installs it)")
        r, w = os.pipe()
        cmd = [exe, "-displayfd", str(w), "-screen", "0", self.size, "-nolisten", "tcp"]
        self.proc = subprocess.Popen(cmd, pass_fds=(w,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                     preexec_fn=_die_with_parent)
        os.close(w)
        with os.fdopen(r) as f:
            num = f.readline().strip()
        if not num:
            self.proc.kill()
            raise AssertionError("Xvfb did not start")
        self.display = f":{num}"
        return self.display

    def __exit__(self, *exc) -> None:
        if self.proc is not None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=10)
            except Exception:
                self.proc.kill()
                self.proc.wait()
