"""``varteng validate FILE...``: schema and meaning checks; each problem is a user error like every
other (``varteng: error: file:line: message`` on stderr), each good file ``FILE: ok`` on stdout;
exit 1 when any file has a problem."""

from __future__ import annotations

import sys
from pathlib import Path

from . import SUMMARY


def register(sub) -> None:
    p = sub.add_parser("validate", help=SUMMARY["validate"])
    p.add_argument("files", nargs="+", help="V-ART scene or action files")
    p.add_argument("--scene", help="scene the action files refer to (default: the file their model attribute "
                                  "names, if it is beside them, else the built-in humanoid)")
    p.set_defaults(func=run)


def check_file(path: str, scene_path: str | None = None) -> list:
    """Every problem of one file: scene files by their schema and meaning; action files (root
    ``<action>``) against the scene, when the runtime can read them."""
    from ..errors import VartengError
    from ..scene import check_scene
    from ..xmlio import parse_file

    try:
        root = parse_file(path)
    except VartengError as e:
        return [e]
    if root.tag == "action":
        from ..runtime import check_action

        if scene_path is None:
            # V-ART's optional model attribute names the body the action is for: a scene file
            # beside the action is used when there is one (else the built-in humanoid)
            model = (root.get("model") or "").strip()
            if model and (Path(path).parent / model).is_file():
                scene_path = str(Path(path).parent / model)
        return check_action(path, scene_path)
    return check_scene(path)


def run(args) -> int:
    bad = 0
    for f in args.files:
        problems = check_file(f, args.scene)
        for p in problems:
            print(f"varteng: error: {p}", file=sys.stderr)
        if problems:
            bad += 1
        else:
            print(f"{f}: ok")
    if bad:
        print(f"varteng: {bad} of {len(args.files)} file(s) have problems", file=sys.stderr)
    return 1 if bad else 0
