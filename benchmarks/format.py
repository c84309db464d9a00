"""Format benchmark results (the dict ``varteng bench --json`` writes) as the printed table and
as ``benchmarks/RESULTS.md``, each figure beside its target with a met/missed mark.

    python benchmarks/format.py results.json > benchmarks/RESULTS.md

``varteng bench --md benchmarks/RESULTS.md --only tick`` rewrites only the sections it ran
(:func:`merge`): the others, and sections written by hand (``## ...`` headings no benchmark
writes), stay as they were. Each section says when and under what load it was measured.
"""

from __future__ import annotations

import json
import sys


def num(v: float | None) -> str:
    """A figure with about three significant digits."""
    if v is None:
        return "—"
    a = abs(v)
    if a >= 1000:
        return f"{v:,.0f}"
    if a >= 100:
        return f"{v:.0f}"
    if a >= 10:
        return f"{v:.1f}"
    if a >= 1:
        return f"{v:.2f}"
    if a >= 0.01:
        return f"{v:.3f}"
    return f"{v:.2g}"


def mark(f: dict) -> str:
    if f["status"] != "ok":
        return f["status"]
    if f.get("met") is None:
        return ""
    return "met" if f["met"] else "MISSED"


def _target(f: dict) -> str:
    t = f.get("target")
    return "" if not t else t.replace("<=", "≤").replace(">=", "≥") + " " + f["unit"]


def header_lines(res: dict) -> list[str]:
    h = res["header"]
    jit = "on" if h.get("jit") else "off"
    return [
        f"date: {h['date']}   {'quick run' if res.get('quick') else 'full run'}"
        + (f" ({res['elapsed_s']:.0f} s)" if "elapsed_s" in res else ""),
        f"cpu: {h['cpu']}, {h['cores']} cores   python {h['python']}",
        f"numpy {h['numpy']}, BLAS {h['blas']}   numba {h.get('numba') or 'not installed'} (JIT {jit}, "
        f"FK threads {h.get('fk_threads')})"
        + (f"   load average {', '.join(map(str, h['load_average']))}" if h.get("load_average") else ""),
    ]


def table(res: dict) -> str:
    """The plain-text table ``varteng bench`` prints."""
    lines = header_lines(res)
    w = max([len(f["label"]) for s in res["sections"] for f in s["figures"]] + [20])
    for s in res["sections"]:
        lines.append("")
        lines.append(f"{s['title']}")
        lines.append(f"  {'figure':<{w}}  {'median':>10}  {'min':>10}  {'max':>10}  {'unit':<9} target")
        for f in s["figures"]:
            if f["status"] != "ok":
                lines.append(f"  {f['label']:<{w}}  {f['status']}: {f['note']}")
                continue
            nums = f"{num(f['median']):>10}  {num(f['min']):>10}  {num(f['max']):>10}"
            lines.append(f"  {f['label']:<{w}}  {nums}  {f['unit']:<9} {_target(f):<14} {mark(f)}")
    return "\n".join(lines)


def _extra(f: dict) -> str:
    parts = []
    ex = f.get("extra") or {}
    if "draw_calls" in ex:
        parts.append(f"{ex['draw_calls']} draw calls, {ex['triangles']:,} triangles")
    if "reached" in ex:
        parts.append(f"reached {ex['reached']:.0%}")
    if "bodies_per_s" in ex:
        parts.append(f"{ex['bodies_per_s']:,.0f} bodies/s")
    if f.get("note"):
        parts.append(f["note"])
    return "; ".join(parts)


def markdown(res: dict) -> str:
    """``benchmarks/RESULTS.md``."""
    out = ["# varteng benchmark results", "",
           "Written by `varteng bench --json results.json --md benchmarks/RESULTS.md` (or "
           "`python benchmarks/format.py results.json`). Each figure is the median of repeated runs "
           "after a warm-up, with the fastest and slowest run.", ""]
    out += [f"- {line}" for line in header_lines(res)]
    misses = []
    for s in res["sections"]:
        out += ["", f"## {s['title']}", "", _provenance(res), "",
                "| figure | median | min – max | target | |", "|---|---:|---:|---|---|"]
        for f in s["figures"]:
            if f["status"] != "ok":
                out.append(f"| {f['label']} | — | — | {_target(f)} | {f['status']}: {f['note']} |")
                continue
            m = mark(f)
            if m == "MISSED":
                misses.append(f)
            ex = _extra(f)
            verdict = "; ".join(x for x in ("**missed**" if m == "MISSED" else m, ex) if x)
            rng = f"{num(f['min'])} – {num(f['max'])}"
            med = f"{num(f['median'])} {f['unit']}"
            out.append(f"| {f['label']} | {med} | {rng} | {_target(f)} | {verdict} |")
    out += ["", TARGETS, "", _targets_line(misses, [f for s in res["sections"] for f in s["figures"]
                                                   if f.get("target")])]
    return "\n".join(out) + "\n"


TARGETS = "## Targets"


def _provenance(res: dict) -> str:
    h = res["header"]
    load = f", load average {', '.join(map(str, h['load_average']))}" if h.get("load_average") else ""
    return f"_Measured {h['date']}{load}._"


def _targets_line(misses: list, targeted: list) -> str:
    met = sum(1 for f in targeted if f.get("met"))
    return (f"{met} of {len(targeted)} targeted figures met"
            + (f"; missed: {', '.join(f['label'] for f in misses)}." if misses else "."))


def _split(md: str) -> tuple[str, list[tuple[str, str]]]:
    """The text before the first ``## `` heading, and (heading, text) per section in order."""
    parts = md.split("\n## ")
    return parts[0], [("## " + p.split("\n", 1)[0], p) for p in parts[1:]]


def _targets_in(sections: list[tuple[str, str]]) -> str:
    """The Targets line recounted over every table row with a target in ``sections``."""
    met, missed = 0, []
    for _, text in sections:
        for row in text.splitlines():
            cells = [c.strip() for c in row.strip().strip("|").split("|")]
            if len(cells) != 5 or not cells[3] or cells[3] == "target" or set(cells[3]) <= set("-:"):
                continue
            if cells[4].startswith("**missed**"):
                missed.append(cells[0])
            elif cells[4].startswith("met"):
                met += 1
    total = met + len(missed)
    return (f"{met} of {total} targeted figures met"
            + (f"; missed: {', '.join(missed)}." if missed else "."))


def _pieces(text: str, provenance: bool = True) -> tuple[list[str], list[str], list[str]]:
    """A section's text (its heading line first) as (lines before its first table, the table,
    the lines after it); ``provenance`` False leaves the run's ``_Measured ..._`` line out."""
    lines = text.rstrip("\n").split("\n")[1:]
    rows = [i for i, line in enumerate(lines) if line.startswith("|")]
    if not rows:
        return lines, [], []
    a = rows[0]
    b = a
    while b < len(lines) and lines[b].startswith("|"):
        b += 1
    before = [line for line in lines[:a]
              if provenance or not (line.startswith("_Measured ") and line.endswith("._"))]
    return before, lines[a:b], lines[b:]


def _with_notes(new: str, old: str) -> str:
    """Section ``new`` (as this run wrote it) with the notes written by hand around the table of
    ``old`` (the same section before): paragraphs before the table and everything after it. The
    notes say when they were measured; the table and its ``_Measured ..._`` line are this run's."""
    o_before, o_table, o_after = _pieces(old, provenance=False)
    if not o_table:  # not a section this writes (no table): nothing of it to keep
        return new
    n_before, n_table, n_after = _pieces(new)
    heading = new.split("\n", 1)[0]
    keep_before = "\n".join(o_before).strip("\n")
    keep_after = "\n".join(o_after).strip("\n")
    parts = ["\n".join(n_before).strip("\n")] + ([keep_before] if keep_before else [])
    parts += ["\n".join(n_table)] + ([keep_after] if keep_after else [])
    parts += [x for x in ("\n".join(n_after).strip("\n"),) if x]
    return heading + "\n\n" + "\n\n".join(p for p in parts if p) + "\n"


def merge(old: str, res: dict) -> str:
    """``old`` (a RESULTS.md) with the sections of ``res`` replaced (their hand-written notes
    kept: :func:`_with_notes`) or appended; every other section kept as it was; the Targets line
    recounted over the whole file."""
    head, old_sections = _split(old)
    _, new_sections = _split(markdown(res))
    fresh = {h: t for h, t in new_sections if h != TARGETS}
    merged: list[tuple[str, str]] = []
    for h, t in old_sections:
        if h == TARGETS:
            continue
        merged.append((h, _with_notes(fresh.pop(h), t) if h in fresh else t))
    merged += list(fresh.items())
    body = [t.rstrip("\n") for _, t in merged]
    out = head.rstrip("\n") + "\n\n## " + "\n\n## ".join(body)
    return out + f"\n\n{TARGETS}\n\n{_targets_in(merged)}\n"


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if not argv:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    with open(argv[0], encoding="utf-8") as fh:
        res = json.load(fh)
    sys.stdout.write(markdown(res))
    return 0


if __name__ == "__main__":
    sys.exit(main())
