"""Loading: the humanoid scene file (parse, build, compile the skeleton) and the walk action
read back from its keyframe file and compiled for the skeleton."""

from __future__ import annotations

import tempfile
from pathlib import Path

from .harness import Section, measure

NAME = "load"
TITLE = "Loading"


def run(sec: Section) -> None:
    import varteng

    runs = sec.runs(30, 10)
    sec.add("load.humanoid", "load humanoid scene (XML → skeleton arrays)", "ms",
            measure(lambda: varteng.humanoid().skeleton, runs), 1e3, target="<= 20")
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "walk.xml"
        scene = varteng.humanoid()
        varteng.walk_action(scene).save(path)

        def both():
            sc = varteng.humanoid()
            act = varteng.load_action(path, sc)
            return act.compile(sc.skeleton)

        sec.add("load.humanoid_walk", "load humanoid + walk (both files, clip compiled)", "ms",
                measure(both, runs), 1e3, target="<= 50")
