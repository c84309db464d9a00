"""Which joint of a capture drives which joint of a V-ART body (the *joint map* of retargeting).

A map is ``{source joint: target joint}``. Where none is given, :func:`choose_map` takes the best
of: the joints both bodies name alike (a capture of the body itself), the built-in name maps in
``varteng/interop/maps/*.json`` (CMU, Mixamo and common BVH names onto the humanoid's V-ART
joints, VART-FORMATS §5), and an automatic map by name similarity and topology. Names compare
without case, namespace prefixes (``mixamorig:``), spaces, underscores, dots and hyphens.

A JSON map file is one object from source joint names to target joint names::

    {"Hips": "hipJoint", "LeftUpLeg": "L_thighJoint", "LeftLeg": "L_legJoint"}

(or that object under the key ``"joints"``). Joints left out are not driven: they keep their rest
rotation relative to their parent.
"""

from __future__ import annotations

import json
import os
import re
from dataclasses import dataclass
from importlib import resources

from ..errors import VartengError
from ..files import read_bytes_bounded

MAX_MAP_BYTES = 1024 * 1024


def norm(name: str) -> str:
    """A name as maps compare it: no namespace prefix, no case, no separators."""
    base = re.split(r"[:|]", name)[-1]
    return re.sub(r"[\s_.\-]", "", base).lower()


@dataclass
class JointMap:
    """``pairs`` {target joint: source joint} and where the map came from (``source``: ``"given"``,
    ``"same names"``, ``"built-in <name>"`` or ``"automatic"``)."""

    pairs: dict[str, str]
    source: str


MAP_ORDER = ("cmu", "mixamo", "bvh")  # of two maps that drive as many joints, the earlier wins


def builtin_maps() -> dict[str, dict]:
    """The built-in maps by name, in :data:`MAP_ORDER` (``cmu``, ``mixamo``, ``bvh``): each
    ``{"description", "joints": {target: [source candidates, preferred first]}}``."""
    found = {}
    for f in resources.files("varteng.interop").joinpath("maps").iterdir():
        if f.name.endswith(".json"):
            found[f.name[:-5]] = json.loads(f.read_text(encoding="utf-8"))
    order = [n for n in MAP_ORDER if n in found] + sorted(set(found) - set(MAP_ORDER))
    return {n: found[n] for n in order}


def read_map(path: str | os.PathLike[str]) -> dict[str, str]:
    """A JSON map file ``{source: target}`` (see the module doc)."""
    file = os.fspath(path)
    data = read_bytes_bounded(file, MAX_MAP_BYTES, what="joint map file")
    try:
        obj = json.loads(data.decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as e:
        line = getattr(e, "lineno", None)
        raise VartengError(f"not a JSON joint map: {getattr(e, 'msg', e)}", file, line) from None
    if isinstance(obj, dict) and isinstance(obj.get("joints"), dict):
        obj = obj["joints"]
    if not isinstance(obj, dict) or not all(isinstance(k, str) and isinstance(v, str) for k, v in obj.items()):
        raise VartengError('a joint map is one JSON object of names, {"source joint": "target joint", ...}', file)
    return dict(obj)


def check_map(source_to_target: dict[str, str], source_names: list[str], target_names: list[str],
              where: str | None = None) -> JointMap:
    """A given ``{source: target}`` map checked against both bodies: every joint it names must exist
    (the error names all that do not) and no target joint may be driven twice."""
    src, tgt = set(source_names), set(target_names)
    bad_s = sorted(k for k in source_to_target if k not in src)
    bad_t = sorted(v for v in source_to_target.values() if v not in tgt)
    parts = []
    if bad_s:
        parts.append("source joints not in the capture: " + ", ".join(repr(n) for n in bad_s))
    if bad_t:
        parts.append("target joints not in the body: " + ", ".join(repr(n) for n in bad_t))
    if parts:
        raise VartengError("joint map names joints that do not exist: " + "; ".join(parts), where)
    pairs: dict[str, str] = {}
    for s, t in source_to_target.items():
        if t in pairs:
            raise VartengError(f"joint map drives target joint '{t}' from both '{pairs[t]}' and '{s}'", where)
        pairs[t] = s
    return JointMap(pairs, "given")


# -- automatic maps ----------------------------------------------------------------------------------
_PARTS: list[tuple[str, tuple[str, ...]]] = [
    ("forearm", ("forearm", "lowarm", "lowerarm", "elbow", "radius")),
    ("arm", ("arm", "uparm", "upperarm", "shldr", "humerus", "shoulder")),
    ("hand", ("hand", "wrist")),
    ("thigh", ("thigh", "upleg", "upperleg", "femur", "hip")),
    ("leg", ("leg", "shin", "calf", "knee", "tibia", "lowleg", "lowerleg")),
    ("foot", ("foot", "ankle")),
    ("hips", ("hips", "pelvis", "root", "hip")),
    ("belly", ("belly", "abdomen", "spine", "lowerback", "waist")),
    ("chest", ("chest", "thorax", "upperback", "spine2", "spine1")),
    ("head", ("head",)),
    ("neck", ("neck",)),
]


def side(name: str) -> str:
    """``"L"``, ``"R"`` or ``""`` from a joint name (LeftArm, L_armJoint, lShldr, Bip01 L Thigh)."""
    base = re.split(r"[:|]", name)[-1]
    if re.search(r"left", base, re.IGNORECASE) or re.search(r"(^|[\s_.\-])l([\s_.\-]|$)", base, re.IGNORECASE) \
            or re.match(r"^l(?=[A-Z_])", base):
        return "L"
    if re.search(r"right", base, re.IGNORECASE) or re.search(r"(^|[\s_.\-])r([\s_.\-]|$)", base, re.IGNORECASE) \
            or re.match(r"^r(?=[A-Z_])", base):
        return "R"
    return ""


def part(name: str) -> tuple[str, int] | None:
    """(body part, rank of the word that named it; lower is surer) of a joint name, or None."""
    n = norm(name)
    n = re.sub(r"^(left|right|bip\d*[lr]?|l(?=[a-z]{3})|r(?=[a-z]{3}))", "", n)
    n = re.sub(r"(joint|jnt|bone)$", "", n)
    best = None
    for p, words in _PARTS:
        for rank, w in enumerate(words):
            if n == w:
                score = (0, rank)
            elif w in n and len(w) >= 3:
                score = (1, rank)
            else:
                continue
            if best is None or score < best[1]:
                best = (p, score)
    return None if best is None else (best[0], best[1][0] * 10 + best[1][1])


def automatic_map(source_sk, target_sk) -> dict[str, str]:
    """{target: source} by body part and side, keeping the trees' order: a target joint's source
    must lie below the source of its nearest mapped target ancestor."""
    tinfo = [part(n) for n in target_sk.joint_names]
    sinfo = [part(n) for n in source_sk.joint_names]
    ssides = [side(n) for n in source_sk.joint_names]
    sdepth = source_sk.depth
    mapped: dict[int, int] = {}
    for t, name in enumerate(target_sk.joint_names):
        if tinfo[t] is None:
            continue
        anc = int(target_sk.parent[t])
        while anc >= 0 and anc not in mapped:
            anc = int(target_sk.parent[anc])
        below = mapped.get(anc) if anc >= 0 else None
        tp, ts = tinfo[t][0], side(name)
        cands = []
        for s, info in enumerate(sinfo):
            if info is None or info[0] != tp or ssides[s] != ts or s in mapped.values():
                continue
            if below is not None and not _is_below(source_sk, s, below):
                continue
            cands.append((info[1], int(sdepth[s]), s))
        if cands:
            mapped[t] = min(cands)[2]
    return {target_sk.joint_names[t]: source_sk.joint_names[s] for t, s in mapped.items()}


def _is_below(sk, j: int, anc: int) -> bool:
    p = int(sk.parent[j])
    while p >= 0:
        if p == anc:
            return True
        p = int(sk.parent[p])
    return False


def choose_map(source_sk, target_sk) -> JointMap:
    """The best map between two skeletons when none is given (see the module doc): the one that
    drives the most target joints, preferring same names, then a built-in map, then automatic."""
    by_norm: dict[str, str] = {}
    for n in source_sk.joint_names:
        by_norm.setdefault(norm(n), n)
    options: list[JointMap] = []
    same = {t: by_norm[norm(t)] for t in target_sk.joint_names if norm(t) in by_norm}
    options.append(JointMap(same, "same names"))
    for name, m in builtin_maps().items():
        pairs = {}
        for t, cands in m["joints"].items():
            if not target_sk.has_joint(t):
                continue
            for c in cands:
                s = by_norm.get(norm(c))
                if s is not None and s not in pairs.values():
                    pairs[t] = s
                    break
        options.append(JointMap(pairs, f"built-in {name}"))
    options.append(JointMap(automatic_map(source_sk, target_sk), "automatic"))
    best = max(options, key=lambda m: len(m.pairs))  # max keeps the first of equals
    if not best.pairs:
        raise VartengError("no joint of the capture matches a joint of the body by name; give a joint map "
                           "(--map MAP.json)")
    return best
