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
            "export", "view", "dataset", "retarget", "reduce"]


class _Sink:
    """A parser that builds nothing (see :class:`_Names`)."""

    def __getattr__(self, name: str):
        return lambda *a, **k: self


class _Names:
    """Stands in for argparse's subparsers when the command line names no command: keeps each
    command's one-line help for ``varteng --help`` and builds none of their arguments."""

    def __init__(self) -> None:
        self.helps: dict[str, str] = {}

    def add_parser(self, name: str, **kw) -> _Sink:
        self.helps[name] = kw.get("help") or ""
        return _Sink()


def build_parser(argv: list[str] | None = None) -> argparse.ArgumentParser:
    """The parser for ``argv``: every command's full arguments are built only when that command
    is named (``varteng --help`` builds one line per command, so it answers at once)."""
    ap = argparse.ArgumentParser(prog="varteng", description="Animate articulated bodies from V-ART files.")
    from . import __version__

    ap.add_argument("--version", action="version", version=f"varteng {__version__}")
    sub = ap.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    args = sys.argv[1:] if argv is None else argv
    chosen = next((a for a in args if not a.startswith("-")), None)
    modules = {}
    for name in COMMANDS:
        mod_name = f"varteng.commands.{name}"
        if importlib.util.find_spec(mod_name) is not None:
            modules[name] = importlib.import_module(mod_name)
    names = _Names()
    if chosen in modules:
        modules[chosen].register(sub)
    else:
        for mod in modules.values():
            mod.register(names)
    if chosen not in modules and chosen in names.helps:  # registered by a module of another name
        for mod in modules.values():
            mod.register(sub)
    elif chosen not in modules:  # no command (or an unknown one): names and one-line helps only
        for name, text in names.helps.items():
            sub.add_parser(name, help=text, add_help=False)
    for p in sub.choices.values():  # every command reads files a scene names: the same opt-out
        p.add_argument("--allow-outside", action="store_true",
                       help="read mesh and material files outside the scene's folder (trusted scenes only)")
    return ap


def main(argv: list[str] | None = None) -> int:
    ap = build_parser(argv)
    args = ap.parse_args(argv)
    if getattr(args, "allow_outside", False):
        from .files import set_allow_outside

        set_allow_outside(True)
    warnings.simplefilter("default")
    warnings.formatwarning = lambda msg, cat, *a, **k: f"varteng: warning: {msg}\n"
    try:
        rc = args.func(args)
    except VartengError as e:
        print(f"varteng: error: {e}", file=sys.stderr)
        return 1
    except ModuleNotFoundError as e:  # an optional extra that is not installed (varteng.extras)
        from .extras import extra_for

        text = extra_for(e)
        if text is None:
            raise
        print(f"varteng: error: {text}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130
    return int(rc or 0)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
