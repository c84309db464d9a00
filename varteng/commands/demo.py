"""``varteng demo`` (``make demo``): the built-in humanoid (its skinned look; ``--parts`` for the
capsules) walking across the floor for 4 s at 30 fps, 640×480, rendered headless to
``out/walk.mp4``, with a contact sheet of 8 frames in ``out/walk.png``. The walk's root motion
carries the body forward with its feet planted (``play(..., plant_feet=True)``); the camera
follows it (its target moves with the body's root through the renderer's public camera), so the
floor grid slides by underneath."""

from __future__ import annotations

from pathlib import Path

from . import SUMMARY


def register(sub) -> None:
    p = sub.add_parser("demo", help=SUMMARY["demo"])
    p.add_argument("--out", default="out", help="folder for walk.mp4 and walk.png (default out/)")
    p.add_argument("--seconds", type=float, default=4.0, help="length in seconds (default 4)")
    p.add_argument("--parts", action="store_true", help="the capsule humanoid instead of the skinned one")
    p.set_defaults(func=run)


def run(args) -> int:
    import numpy as np
    from PIL import Image

    from ..render import Offscreen, Renderer, contact_sheet, save_image, write_video
    from ..scene import humanoid
    from .inputs import walk
    from .render import frames, make_player, video_ticks

    fps, size = 30.0, (640, 480)
    out = Path(args.out)
    scene = humanoid(style="parts" if args.parts else "skinned")
    player = make_player(scene, [])
    player.play(walk(scene), plant_feet=True)
    ticks = video_ticks(args.seconds, fps, float(player.rate))
    pick = set(np.linspace(0, len(ticks) - 1, 8).round().astype(int).tolist())
    kept = []
    with Offscreen(size, samples=4) as surf:
        r = Renderer(surf.ctx, scene)
        r.set_view(55.0, 12.0, 3.6)
        start = np.array(r.camera.target, dtype=np.float64)

        def follow(p, rend) -> None:  # the camera keeps the body in the middle of the frame
            root = p.root_matrices()[0]
            rend.camera.target = start + [root[0, 3], 0.0, root[2, 3]]

        from .progress import bar

        def keep(it, pb):
            for k, f in enumerate(it):
                if k in pick:
                    small = Image.fromarray(f).resize((size[0] // 2, size[1] // 2), Image.LANCZOS)
                    kept.append(np.asarray(small))
                yield f
                pb.update(1)

        with bar("rendering walk.mp4", None, total=len(ticks)) as pb:  # (tqdm, after 1 s, on a terminal)
            n = write_video(out / "walk.mp4", keep(frames(player, r, surf, ticks, each=follow), pb), fps,
                            total=len(ticks), progress=False)
        r.release()
    save_image(out / "walk.png", contact_sheet(kept, columns=4))
    dist = float(np.hypot(*player.root_matrices()[0, [0, 2], 3]))
    print(f"varteng demo: the humanoid walking {dist:.1f} m, {n} frames at {fps:g} fps, {size[0]}x{size[1]}")
    print(f"  video:         {(out / 'walk.mp4').resolve()}")
    print(f"  contact sheet: {(out / 'walk.png').resolve()} (8 frames)")
    return 0
