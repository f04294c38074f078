"""The evaluation as markdown: the paper's tables (GT / baselines / ours; ablations; generalisation)."""
from __future__ import annotations

from t2g_core.eval.rows import TABLES
from t2g_core.metrics.diversity import NUM_CLUSTERS as DIVERSITY_CLUSTERS

# (header, how a row's values print) per column; SD prints as mean +- std.
COLUMNS = (
    ("PD (cm)", lambda r: _num(r["pd_cm"], 2)),
    ("SIV (cm^3)", lambda r: _num(r["siv_cm3"], 2)),
    ("SD (cm)", lambda r: "-" if r["sd_cm_mean"] is None else f"{r['sd_cm_mean']:.2f} ± {r['sd_cm_std']:.2f}"),
    ("entropy", lambda r: _num(r["entropy"], 2)),
    ("cluster size (cm)", lambda r: _num(r["cluster_size_cm"], 2)),
    ("part acc (%)", lambda r: _num(r["part_acc"], 1)),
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
    for base in names:  # a row, then its per-settings variants (ROW@preset)
        for name in [base] + [r for r in rows if r.startswith(base + "@")]:
            if name in rows:
                lines.append(f"| {name} | " + " | ".join(fmt(rows[name]) for _, fmt in COLUMNS) + " |")
    return "\n".join(lines)


def markdown(result_json: dict) -> str:
    """The whole report of a ``t2g eval`` JSON object ({"preset", "rows", "meta"})."""
    rows, meta = result_json["rows"], result_json.get("meta", {})
    out = [f"# t2g eval ({result_json['preset']} preset)", ""]
    data = meta.get("data", {})
    if data:
        out += [f"Data: `{data.get('dir')}` (hash {str(data.get('hash'))[:12]}); objects: "
                + ", ".join(f"{s} {len(v)}" for s, v in meta.get("objects", {}).items())
                + f"; seed {meta.get('seed')}; {meta.get('wall_s')} s.", ""]
    for title, names in TABLES:
        if any(r == n or r.startswith(n + "@") for n in names for r in rows):
            out += [f"## {title}", "", table(rows, names), ""]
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
    if notes:
        out += ["Notes:", ""] + [f"- {k}: {v}" for k, v in notes.items()] + [""]
    return "\n".join(out)
