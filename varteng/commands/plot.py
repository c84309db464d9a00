"""``varteng plot``: the curve view of an action as a PNG (matplotlib, no display needed) — each
DOF of a joint in its own colour over the action's time, its keys marked and its start and end
(the per-DOF time control) as dotted lines; every animated joint in its own panel by default."""

from __future__ import annotations

import math
from pathlib import Path

from ..errors import VartengError
from . import SUMMARY


def register(sub) -> None:
    from .inputs import add_scene_args

    p = sub.add_parser("plot", help=SUMMARY["plot"])
    add_scene_args(p)
    p.add_argument("-o", "--output", required=True, metavar="OUT.png", help="the image to write")
    p.add_argument("--joint", metavar="JOINT", help="only this joint (default: every animated joint)")
    p.add_argument("--samples", type=int, default=300, help="points per curve (default 300)")
    p.set_defaults(func=run)


def plot_action(action, skeleton, out: Path, joint: str | None = None, samples: int = 300) -> int:
    """Write the curve panels of ``action`` for ``skeleton`` to ``out`` (PNG); returns the number
    of panels."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..editor.curves import DOF_COLORS, animated_joints, joint_curves

    if samples < 2:
        raise VartengError(f"--samples must be at least 2 (got {samples})")
    clip = action.compile(skeleton)
    if joint is not None:
        skeleton.joint_index(joint)  # an unknown name is an error naming it
        joints = [joint]
    else:
        joints = animated_joints(action, skeleton)
    if not joints:
        raise VartengError(f"action '{action.name}' animates no joint")
    n = len(joints)
    cols = 1 if n == 1 else 2 if n <= 6 else 3
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(5.2 * cols, 2.4 * rows + 0.6), squeeze=False,
                             sharex=True)
    T = float(action.length)
    for ax, name in zip(axes.flat, joints, strict=False):
        curves = joint_curves(action, clip, skeleton, name, samples)
        for c in curves:
            col = DOF_COLORS[("FLEX", "ADDUCT", "TWIST").index(c.dof)]
            ax.plot(c.times, c.values, color=col, lw=1.6, label=c.dof)
            ax.plot(c.keys[:, 0], c.keys[:, 1], "o", color=col, ms=4.5, mec="black", mew=0.6)
            for x in (c.start, c.end):
                if 0.0 < x < T:
                    ax.axvline(x, color=col, ls=":", lw=1.0)
        if not curves:
            ax.text(0.5, 0.5, "not animated", ha="center", va="center", transform=ax.transAxes, color="0.4")
        ax.set_title(name, fontsize=9)
        ax.set_ylim(-0.03, 1.03)
        ax.set_xlim(0.0, max(T, 1e-6))
        ax.grid(alpha=0.3)
        if curves:
            ax.legend(fontsize=7, loc="upper right", ncol=3, frameon=False)
    for ax in list(axes.flat)[n:]:
        ax.set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
    for ax in axes[:, 0]:
        ax.set_ylabel("position (0–1)")
    fig.suptitle(f"{action.name}: {T:g} s, {action.loop}, speed {action.speed:g}", fontsize=10)
    fig.tight_layout()
    try:
        fig.savefig(out, dpi=100)
    except OSError as e:
        raise VartengError(f"cannot write: {e.strerror}", out) from None
    finally:
        plt.close(fig)
    return n


def run(args) -> int:
    from ..extras import require

    require("editor", "matplotlib")
    from ..runtime import to_keyframe
    from .inputs import load_inputs

    out = Path(args.output)
    if out.suffix.lower() != ".png":
        raise VartengError(f"cannot write '{out.name}': the output must end in .png")
    scene, actions = load_inputs(args.scene, args.actions)
    if not actions:
        raise VartengError("no action to plot (give an action file)")
    act = actions[0]
    if isinstance(act, (str, Path)):
        from ..runtime import load_action

        act = load_action(act, scene)
    if getattr(act, "kind", "keyframe") == "joint-mover":
        act = to_keyframe(act, scene)
    n = plot_action(act, scene.skeleton, out, args.joint, args.samples)
    print(f"wrote {out} ({n} panel{'s' * (n != 1)})")
    return 0
