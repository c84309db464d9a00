"""The browser viewer's server (``varteng view FILE.glb``): the page in ``web/`` and three.js from
``web/node_modules/three`` (installed by ``npm ci`` in ``web/``; never a CDN), on 127.0.0.1.

Only these paths are served: ``/`` (``index.html``), ``/viewer.js``, ``/model.glb`` (the file being
viewed) and ``/three/build/…`` and ``/three/examples/jsm/…`` inside the three.js package. Nothing
else of the machine is reachable through it.
"""

from __future__ import annotations

import os
import threading
from http import HTTPStatus
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from urllib.parse import unquote, urlsplit

from ...errors import VartengError

_TYPES = {".html": "text/html; charset=utf-8", ".js": "text/javascript; charset=utf-8",
          ".glb": "model/gltf-binary", ".json": "application/json"}


def web_dir() -> Path:
    """The ``web/`` folder of the repository (or of an installation that carries it)."""
    here = Path(__file__).resolve()
    for base in (here.parents[3] / "web", here.parents[2] / "web"):
        if (base / "index.html").is_file():
            return base
    raise VartengError("the viewer page (web/index.html) is not part of this installation")


def three_dir(web: Path) -> Path:
    d = web / "node_modules" / "three"
    if not (d / "build" / "three.module.js").is_file():
        raise VartengError("three.js is not installed: run `npm ci` in web/ (make venv does it)", d)
    return d


class ViewerServer:
    """Serves the viewer for one ``.glb`` on 127.0.0.1; ``url`` is its address. Use as a context
    manager or call :meth:`close`."""

    def __init__(self, model: str | os.PathLike[str], port: int = 0):
        from ...files import read_bytes_bounded
        from ...limits import MAX_GLTF_BYTES

        self.model = Path(model)
        self._glb = read_bytes_bounded(self.model, MAX_GLTF_BYTES, what="glTF file")
        if self._glb[:4] != b"glTF":
            raise VartengError("the viewer plays binary glTF files (.glb); `varteng export` writes one", model)
        web = web_dir()
        three = three_dir(web)
        files = {"/": web / "index.html", "/index.html": web / "index.html", "/viewer.js": web / "viewer.js"}
        glb = self._glb

        class Handler(BaseHTTPRequestHandler):
            def log_message(self, *args) -> None:  # quiet
                pass

            def do_GET(self) -> None:  # noqa: N802 - the http.server name
                path = unquote(urlsplit(self.path).path)
                body = None
                kind = "application/octet-stream"
                if path == "/model.glb":
                    body, kind = glb, _TYPES[".glb"]
                elif path in files:
                    body, kind = files[path].read_bytes(), _TYPES[files[path].suffix]
                elif path.startswith(("/three/build/", "/three/examples/jsm/")) and ".." not in path:
                    f = three / path[len("/three/"):]
                    if f.suffix == ".js" and f.is_file() and f.resolve().is_relative_to(three.resolve()):
                        body, kind = f.read_bytes(), _TYPES[".js"]
                if body is None:
                    self.send_error(HTTPStatus.NOT_FOUND)
                    return
                self.send_response(HTTPStatus.OK)
                self.send_header("Content-Type", kind)
                self.send_header("Content-Length", str(len(body)))
                self.send_header("Cache-Control", "no-store")
                self.end_headers()
                self.wfile.write(body)

        try:
            self.httpd = ThreadingHTTPServer(("127.0.0.1", int(port)), Handler)
        except OSError as e:
            raise VartengError(f"cannot listen on 127.0.0.1:{port}: {e.strerror or e}") from None
        self.httpd.daemon_threads = True
        self.url = f"http://127.0.0.1:{self.httpd.server_address[1]}/"
        self._thread = threading.Thread(target=self.httpd.serve_forever, name="varteng-viewer", daemon=True)
        self._thread.start()

    def close(self) -> None:
        self.httpd.shutdown()
        self.httpd.server_close()
        self._thread.join(timeout=5)

    def __enter__(self) -> ViewerServer:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
