"""``varteng edit``: the editor — a window with the 3D view, the joint panel, the timeline and the
curve editor, all editing the playing action live (see :mod:`varteng.editor.app` for the keys);
``--screenshot`` draws one frame of it offscreen (EGL) to a PNG and exits."""

from __future__ import annotations

import math
from pathlib import Path

from ..errors import VartengError
from . import SUMMARY


def register(sub) -> None:
    p = sub.add_parser("edit", help=SUMMARY["edit"])
    p.add_argument("scene", nargs="?", metavar="SCENE",
                   help="V-ART scene file (default: the built-in humanoid); an action file here means "
                        "the humanoid with that action")
    p.add_argument("action", nargs="?", metavar="ACTION",
                   help="action file to edit, keyframe or joint-mover (default: the built-in walk)")
    p.add_argument("--size", default="1280x800", metavar="WxH", help="window or screenshot size (1280x800)")
    p.add_argument("--screenshot", metavar="OUT.png", help="draw one frame offscreen to OUT.png and exit")
    p.add_argument("--at", type=float, default=0.0, metavar="T", help="show the action at T seconds")
    p.add_argument("--select", metavar="JOINT", help="select this joint")
    p.add_argument("--watch", action="store_true", help="reload the action file when it changes on disk")
    p.add_argument("--frames", type=int, default=0, metavar="N", help="close the window after N frames")
    p.add_argument("--replay", metavar="EVENTS.json",
                   help="feed recorded mouse and keyboard events (window pixels, times; see "
                        "varteng.editor.replay) to the editor, then exit; in a window when a display "
                        "is set ($DISPLAY), else headless")
    p.add_argument("--headless", action="store_true", help="with --replay: use the headless frame even with a display")
    p.add_argument("--save", metavar="OUT.xml", help="after --replay (or --screenshot): save the action to OUT.xml")
    p.set_defaults(func=run)


def inputs(scene_arg: str | None, action_arg: str | None):
    """(scene, action path or None) from the command line."""
    from ..scene import humanoid, load_scene
    from ..xmlio import parse_file
    from .inputs import BUILTIN_ACTIONS, BUILTIN_SCENES, load_scene_arg

    if action_arg in BUILTIN_ACTIONS:
        action_arg = None  # the editor's default action is the built-in walk
    if scene_arg in BUILTIN_ACTIONS:
        if action_arg is not None:
            raise VartengError(f"two actions given ({scene_arg}, {action_arg}); the editor edits one")
        return humanoid(), None
    if scene_arg is None or scene_arg in BUILTIN_SCENES:
        return humanoid(), action_arg
    if not Path(scene_arg).is_file():
        load_scene_arg(scene_arg)  # the error naming it and the built-in names
    if parse_file(scene_arg).tag == "action":
        if action_arg is not None:
            raise VartengError(f"two actions given ({scene_arg}, {action_arg}); the editor edits one")
        return humanoid(), scene_arg
    return load_scene(scene_arg), action_arg


def run(args) -> int:
    from ..extras import require

    require("editor", "imgui_bundle")
    from ..editor import Editor
    from ..render import parse_size

    size = parse_size(args.size)
    if not math.isfinite(args.at) or args.at < 0:
        raise VartengError(f"--at must be a time >= 0 in seconds (got {args.at})")
    if args.screenshot and Path(args.screenshot).suffix.lower() != ".png":
        raise VartengError(f"cannot write '{Path(args.screenshot).name}': the screenshot must be a .png")
    if args.headless and not args.replay:
        raise VartengError("--headless goes with --replay")
    events = None
    if args.replay:
        from ..editor.replay import load_events

        events = load_events(args.replay, size)  # checked whole before the editor starts
    scene, action = inputs(args.scene, args.action)
    if action is not None and not Path(action).is_file():
        raise VartengError("action file not found", action)
    from ..editor.recent import default_path

    # the window keeps the recent-files list in the user's config folder; a screenshot touches nothing
    scripted = bool(args.screenshot or args.replay)
    recent = None if scripted else default_path()
    editor = Editor(scene, action, watch=args.watch and not scripted, recent=recent)
    try:
        if args.select:
            editor.select(args.select)
        editor.seek(args.at)
        if events is not None:
            return _replay(editor, events, size, args)
        if args.screenshot:
            from ..editor.app import screenshot

            out = Path(args.screenshot)
            screenshot(editor, out, size)
            print(f"wrote {out} ({size[0]}x{size[1]}, t = {editor.time:g} s)")
            return _save(editor, args.save)
        from ..editor.app import run_window

        n = run_window(editor, size, args.frames)
        print(f"edited for {n} frames")
        return 0
    finally:
        editor.close()


def _replay(editor, events, size, args) -> int:
    import os

    from ..editor.app import run_replay

    window = bool(os.environ.get("DISPLAY")) and not args.headless
    n = run_replay(editor, events, size, window=window, screenshot=args.screenshot)
    where = "window" if window else "headless frame"
    print(f"replayed {len(events)} events in {n} frames ({where}); t = {editor.time:g} s")
    if editor.error:
        print(f"status: {editor.error}")
    if args.screenshot:
        print(f"wrote {args.screenshot}")
    return _save(editor, args.save)


def _save(editor, out: str | None) -> int:
    if out is None:
        return 0
    if not editor.save(out, "keyframe"):
        raise VartengError(editor.error or "not saved", out)
    print(f"saved {out}")
    return 0
