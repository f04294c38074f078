"""The evaluation as markdown: the paper's tables (GT / baselines / ours; ablations; generalisation)."""
from __future__ import annotations

from t2g_core.eval.rows import TABLES
from t2g_core.metrics.diversity import ENTROPY_SEEDS
from t2g_core.metrics.diversity import NUM_CLUSTERS as DIVERSITY_CLUSTERS
from t2g_core.metrics.diversity import OBJECT_CLUSTERS

# (header, how a row's values print) per column; SD prints as mean +- std.
COLUMNS = (
    ("PD (cm)", lambda r: _num(r["pd_cm"], 2)),
    ("SIV (cm^3)", lambda r: _num(r["siv_cm3"], 2)),
    ("SD (cm)", lambda r: "-" if r["sd_cm_mean"] is None else f"{r['sd_cm_mean']:.2f} ± {r['sd_cm_std']:.2f}"),
    ("entropy", lambda r: _num(r["entropy"], 2)),
    (f"entropy, {ENTROPY_SEEDS} seeds", lambda r: "-" if r.get("entropy_seed_mean") is None
     else f"{r['entropy_seed_mean']:.3f} ± {r['entropy_seed_std']:.3f}"),
    ("cluster size (cm)", lambda r: _num(r["cluster_size_cm"], 2)),
    ("entropy / object", lambda r: _num(r.get("entropy_per_object"), 2)),
    ("cluster size / object (cm)", lambda r: _num(r.get("cluster_size_per_object_cm"), 2)),
    ("part acc (%)", lambda r: _num(r["part_acc"], 1)),
    ("answered (%)", lambda r: _num(r.get("answered"), 1)),
    ("contact (%)", lambda r: _num(r["contact_ratio"], 1)),
    ("gripper valid (%)", lambda r: _num(r.get("gripper_valid"), 1)),
    ("gripper success (%)", lambda r: _num(r.get("gripper_success"), 1)),
    ("grasps", lambda r: str(r["n_grasps"])),
)


def _num(value: float | None, digits: int) -> str:
    return "-" if value is None else f"{value:.{digits}f}"


def table(rows: dict[str, dict], names: tuple[str, ...]) -> str:
    """One markdown table of the ``names`` present in ``rows`` (a row dict per ``metrics.ROW_KEYS``)."""
    lines = ["| row | " + " | ".join(h for h, _ in COLUMNS) + " |",
             "|---|" + "---:|" * len(COLUMNS)]
    done: set[str] = set()  # a variant named in ``names`` too comes once, after its row
    for base in names:  # a row, then its per-settings variants (ROW@preset)
        for name in [base] + [r for r in rows if r.startswith(base + "@")]:
            if name in rows and name not in done:
                done.add(name)
                lines.append(f"| {name} | " + " | ".join(fmt(rows[name]) for _, fmt in COLUMNS) + " |")
    return "\n".join(lines)


def part_table(rows: dict[str, dict], key: str = "part_acc_by_part", digits: int = 1) -> str | None:
    """Markdown of a per-part figure (a row's ``key``: {"category/part": value}, e.g. part accuracy
    in %) with a column per named part, for the rows that have it."""
    have = {n: r[key] for n, r in rows.items() if r.get(key)}
    if not have:
        return None
    keys = sorted({k for by_part in have.values() for k in by_part})
    lines = ["| row | " + " | ".join(keys) + " |", "|---|" + "---:|" * len(keys)]
    for name, by_part in have.items():
        lines.append(f"| {name} | " + " | ".join(_num(by_part.get(k), digits) for k in keys) + " |")
    return "\n".join(lines)


def markdown(result_json: dict) -> str:
    """The whole report of a ``t2g eval`` JSON object ({"preset", "rows", "meta"})."""
    rows, meta = result_json["rows"], result_json.get("meta", {})
    out = [f"# t2g eval ({result_json['preset']} preset)", ""]
    data = meta.get("data", {})
    if data:
        out += [f"Data: `{data.get('dir')}` (hash {str(data.get('hash'))[:12]}); objects: "
                + ", ".join(f"{meta.get('split', s) if s == 'test' else s} {len(v)}"  # val objects stand in for test
                            for s, v in meta.get("objects", {}).items())
                + f"; seed {meta.get('seed')}; {meta.get('wall_s')} s.", ""]
    for title, names in TABLES:
        if any(r == n or r.startswith(n + "@") for n in names for r in rows):
            out += [f"## {title}", "", table(rows, names), ""]
    for key, digits, title in (("part_acc_by_part", 1, "Part accuracy per named part (%)"),
                               ("sd_cm_by_part", 2, "Simulation displacement per named part (cm, mean)")):
        parts = part_table(rows, key, digits)
        if parts:
            out += [f"## {title}", "", parts, ""]
    palmar = {n: r["palmar_contact"] for n, r in rows.items() if r.get("palmar_contact") is not None}
    if palmar:
        out += ["## Contact on the palmar side", "",
                "| row | grasps touching with >= 90 % palm and finger pads (%) |", "|---|---:|"]
        out += [f"| {n} | {v:.1f} |" for n, v in palmar.items()] + [""]
    notes = dict(meta.get("notes", {}))
    for name, info in meta.get("rows", {}).items():
        if info.get("same_as"):
            notes.setdefault(name, f"same recipe as {info['same_as']} (computed once)")
        failed = info.get("failed_requests") or []
        if failed:
            lost = sum(f["grasps"] for f in failed)
            notes.setdefault(name, f"{len(failed)} of {info['requests']} requests failed, {lost} grasps not made "
                                   f"(first: {failed[0]['error']}; all in the JSON meta)")
    pooled = [r["n_grasps"] for r in rows.values() if r["n_grasps"]]
    if pooled and min(pooled) < 3 * DIVERSITY_CLUSTERS:
        notes["diversity"] = (f"entropy and cluster size cluster the pooled grasps into {DIVERSITY_CLUSTERS} "
                              f"groups; with fewer than {3 * DIVERSITY_CLUSTERS} grasps in a row they say little")
    if any(r.get("entropy_per_object") is not None for r in rows.values()):
        notes.setdefault("diversity per object", f"each object's grasps clustered alone into {OBJECT_CLUSTERS} "
                                                 f"groups (entropy at most ln {OBJECT_CLUSTERS} = 1.61), averaged")
    if any(r.get("entropy_seed_mean") is not None for r in rows.values()):
        notes.setdefault("entropy over seeds", f"the pooled entropy's mean ± std over k-means seeds "
                                               f"0-{ENTROPY_SEEDS - 1} for the same grasps (the entropy column "
                                               f"is seed 0's)")
    if notes:
        out += ["Notes:", ""] + [f"- {k}: {v}" for k, v in notes.items()] + [""]
    return "\n".join(out)
