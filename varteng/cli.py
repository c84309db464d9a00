"""The ``varteng`` command. Each subcommand lives in its own module of :mod:`varteng.commands`
(a concept a file) with ``register(subparsers)``; heavy imports happen inside the command, so
``varteng --help`` stays fast. User errors print ``file:line: message`` and exit 1."""

from __future__ import annotations

import argparse
import importlib
import sys
import warnings

from .commands import SUMMARY
from .errors import VartengError


class UsageError(VartengError):
    """A command line argparse refused (a missing argument, an unknown option, a bad number): a
    user error like any other, exit code 1 (argparse's own would be 2)."""

    def __init__(self, message: str, usage: str):
        super().__init__(message)
        self.usage = usage


class _Parser(argparse.ArgumentParser):
    """argparse, whose errors are :class:`UsageError` instead of ``exit(2)``."""

    def error(self, message: str):  # type: ignore[override]
        raise UsageError(f"{self.prog}: {message}", self.format_usage())


def _command_list() -> str:
    width = max(map(len, SUMMARY)) + 2
    lines = [f"  {name:<{width}}{text}" for name, text in SUMMARY.items()]
    return "commands:\n" + "\n".join(lines) + "\n\n`varteng COMMAND --help` gives a command's arguments."


def build_parser(argv: list[str] | None = None) -> argparse.ArgumentParser:
    """The parser for ``argv``: only the command it names is imported and gets its full arguments.
    With no command (or an unknown one) the parser lists every command by its one-line help from
    :data:`varteng.commands.SUMMARY` and builds none of them, so ``varteng --help`` answers at once."""
    from . import __version__

    args = sys.argv[1:] if argv is None else argv
    chosen = next((a for a in args if not a.startswith("-")), None)
    ap = _Parser(prog="varteng", description="Animate articulated bodies from V-ART files.",
                                 epilog=None if chosen in SUMMARY else _command_list(),
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--version", action="version", version=f"varteng {__version__}")
    if chosen not in SUMMARY:  # names only: an unknown command is refused with the list of choices
        ap.add_argument("command", metavar="COMMAND", choices=list(SUMMARY), help="one of the commands below")
        return ap
    sub = ap.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    importlib.import_module(f"varteng.commands.{chosen}").register(sub)
    for p in sub.choices.values():  # every command reads files a scene names: the same opt-out
        p.add_argument("--allow-outside", action="store_true",
                       help="read mesh and material files outside the scene's folder (trusted scenes only)")
    return ap


def main(argv: list[str] | None = None) -> int:
    """Run ``varteng`` with ``argv`` (default: ``sys.argv[1:]``); returns the exit code: 0, or 1
    for every user error (a bad argument as much as a bad file), 130 on Ctrl+C."""
    try:
        ap = build_parser(argv)
        args = ap.parse_args(argv)
    except UsageError as e:
        print(e.usage.rstrip(), file=sys.stderr)
        print(f"varteng: error: {e}", file=sys.stderr)
        return 1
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
    except BrokenPipeError:  # `varteng ... | head`: the reader left; say nothing more
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())  # no second error at exit
        return 1
    return int(rc or 0)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
