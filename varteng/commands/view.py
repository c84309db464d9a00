"""``varteng view FILE.glb [--port N] [--open]``: play a glTF file in the browser with three.js
(:mod:`varteng.interop.gltf.viewer`), on 127.0.0.1 until Ctrl-C."""

from __future__ import annotations

from . import SUMMARY


def register(sub) -> None:
    p = sub.add_parser("view", help=SUMMARY["view"])
    p.add_argument("file", help="a binary glTF file (what `varteng export` writes)")
    p.add_argument("--port", type=int, default=8765, help="port on 127.0.0.1 (default 8765; 0: any free one)")
    p.add_argument("--open", action="store_true", help="open the page in the default browser")
    p.set_defaults(func=run)


def run(args) -> int:
    import time

    from ..errors import VartengError
    from ..interop.gltf.viewer import ViewerServer

    if not 0 <= args.port <= 65535:
        raise VartengError(f"--port must be between 0 and 65535 (got {args.port})")
    with ViewerServer(args.file, args.port) as srv:
        print(f"varteng view: {args.file} at {srv.url} (Ctrl-C to stop)", flush=True)
        if args.open:
            import webbrowser

            webbrowser.open(srv.url)
        try:
            while True:
                time.sleep(3600)
        except KeyboardInterrupt:
            pass
    return 0
