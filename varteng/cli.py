"""The ``varteng`` command. Each subcommand lives in its own module of :mod:`varteng.commands`
(a concept a file) with ``register(subparsers)``; heavy imports happen inside the command, so
``varteng --help`` stays fast. User errors print ``file:line: message`` and exit 1."""

from __future__ import annotations

import argparse
import importlib
import importlib.util
import sys
import warnings

from .errors import VartengError

COMMANDS = ["info", "validate", "convert", "bake", "render", "play", "demo", "ik", "bench", "edit", "plot",
            "retarget", "reduce"]


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="varteng", description="Animate articulated bodies from V-ART files.")
    from . import __version__

    ap.add_argument("--version", action="version", version=f"varteng {__version__}")
    sub = ap.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for name in COMMANDS:
        mod_name = f"varteng.commands.{name}"
        if importlib.util.find_spec(mod_name) is None:
            continue
        importlib.import_module(mod_name).register(sub)
    return ap


def main(argv: list[str] | None = None) -> int:
    ap = build_parser()
    args = ap.parse_args(argv)
    warnings.simplefilter("default")
    warnings.formatwarning = lambda msg, cat, *a, **k: f"varteng: warning: {msg}\n"
    try:
        rc = args.func(args)
    except VartengError as e:
        print(f"varteng: error: {e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130
    return int(rc or 0)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
