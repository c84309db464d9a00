"""``varteng validate FILE...``: schema and meaning checks; each problem is a user error like every
other (``varteng: error: file:line: message`` on stderr), each good file ``FILE: ok`` on stdout;
exit 1 when any file has a problem.

Every problem of an action file is listed, up to ``--max-problems`` (default :data:`MAX_PROBLEMS`):
the readers stop at the first problem they meet, so validate reads the file again without the
element that problem names (its line), and again, until the file reads or the cap is reached (a
problem that names no element of its own, such as an action without keys, ends the list). Every
schema violation is listed at once (the schema check does not stop at the first)."""

from __future__ import annotations

import sys
import warnings

from . import SUMMARY

MAX_PROBLEMS = 100  # problems listed per file (each costs one more read of the file)


def register(sub) -> None:
    p = sub.add_parser("validate", help=SUMMARY["validate"])
    p.add_argument("files", nargs="+", help="V-ART scene or action files")
    p.add_argument("--max-problems", type=int, default=MAX_PROBLEMS, metavar="N",
                   help=f"list at most N problems per file (default {MAX_PROBLEMS})")
    p.add_argument("--scene", help="scene the action files refer to (default: the file their model attribute "
                                  "names, if it is beside them, else the built-in humanoid)")
    p.set_defaults(func=run)


def action_problems(path: str, scene_path: str | None, cap: int = MAX_PROBLEMS) -> list:
    """Every problem of the action file ``path`` (read against the scene at ``scene_path``, default
    the humanoid), up to ``cap``: see the module doc."""
    import os

    from ..errors import VartengError
    from ..runtime.action import check_action, read_action

    first = check_action(path, scene_path)
    if len(first) != 1 or first[0].line is None or first[0].file != os.fspath(path):
        return first[:cap]  # valid, schema violations (all listed), or a problem of the scene
    from ..scene import humanoid, load_scene
    from ..xmlio import parse_file

    scene = load_scene(scene_path) if scene_path else humanoid()
    root = parse_file(path)
    problems: list = [first[0]]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # (numframes no longer matches once frames are taken out)
        while len(problems) < cap:
            if not _take_out(root, problems[-1].line):
                break  # a problem of the whole file (or of its root element): the list ends here
            try:
                act = read_action(root, os.fspath(path), scene)
                act.compile(scene.skeleton)
                break
            except VartengError as e:
                # what taking elements out caused (an empty action, a frame without joints) is
                # not a problem of the file: the list ends there
                if (e.line in (None, root.sourceline) or e.message.startswith("schema:")
                        or any(str(e) == str(p) for p in problems)):
                    break
                problems.append(e)
    return problems


def _take_out(root, line: int | None) -> bool:
    """Remove the outermost element at ``line`` (not the root), and the parents it leaves empty."""
    el = next((x for x in root.iter() if x is not root and x.sourceline == line), None)
    if el is None:
        return False
    parent = el.getparent()
    parent.remove(el)
    while parent is not root and not any(isinstance(c.tag, str) for c in parent):
        up = parent.getparent()
        up.remove(parent)
        parent = up
    return True


def check_file(path: str, scene_path: str | None = None, cap: int = MAX_PROBLEMS) -> list:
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

        if scene_path is None:
            # V-ART's optional model attribute names the body the action is for: a scene file
            # beside the action is used when there is one (else the built-in humanoid)
            from .inputs import model_scene

            scene_path = model_scene(path)
        return action_problems(path, scene_path, cap)
    return check_scene(path)[:cap]


def run(args) -> int:
    from ..errors import VartengError

    if args.max_problems < 1:
        raise VartengError(f"--max-problems must be at least 1 (got {args.max_problems})")
    bad = 0
    for f in args.files:
        problems = check_file(f, args.scene, args.max_problems)
        for p in problems:
            print(f"varteng: error: {p}", file=sys.stderr)
        if len(problems) >= args.max_problems:
            print(f"varteng: {f}: stopped at {args.max_problems} problems (--max-problems)", file=sys.stderr)
        if problems:
            bad += 1
        else:
            print(f"{f}: ok")
    if bad:
        print(f"varteng: {bad} of {len(args.files)} file(s) have problems", file=sys.stderr)
    return 1 if bad else 0
