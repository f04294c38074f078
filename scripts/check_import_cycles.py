"""Print the import graph between ``t2g_core`` subpackages; exit 1 if it has a cycle.

A subpackage is the first name under ``t2g_core`` (``data``, ``geometry``, ...;
a top-level module such as ``errors`` counts as one). Every ``import`` and
``from ... import`` in the source counts, including those inside functions:
a deferred import still makes the two packages depend on each other.

    python scripts/check_import_cycles.py [--root t2g_core] [--json]
"""
from __future__ import annotations

import argparse
import ast
import json
import sys
from pathlib import Path


def _unit(module: str, package: str) -> str | None:
    """The subpackage of a dotted module name inside ``package``, else None."""
    parts = module.split(".")
    if parts[0] != package or len(parts) < 2:
        return None
    return parts[1]


def import_graph(root: Path) -> dict[str, dict[str, list[str]]]:
    """subpackage -> imported subpackage -> sorted files (relative to root's parent) that import it."""
    package = root.name
    graph: dict[str, dict[str, set[str]]] = {}
    for path in sorted(root.rglob("*.py")):
        rel = path.relative_to(root)
        src = rel.parts[0].removesuffix(".py")
        if src == "__init__":
            continue
        graph.setdefault(src, {})
        tree = ast.parse(path.read_text(), filename=str(path))
        here = [package, *rel.with_suffix("").parts]
        if here[-1] == "__init__":
            here = here[:-1]
        for node in ast.walk(tree):
            names: list[str] = []
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                if node.level:  # relative import: resolve against this module's package
                    base = here[: len(here) - node.level] if rel.name != "__init__.py" else here[: len(here) - node.level + 1]
                    mod = ".".join(base + ([node.module] if node.module else []))
                else:
                    mod = node.module or ""
                names = [mod] + [f"{mod}.{a.name}" for a in node.names] if mod == package else [mod]
            for name in names:
                dst = _unit(name, package)
                if dst and dst != src and dst != "__init__":
                    graph[src].setdefault(dst, set()).add(str(Path(package) / rel))
    return {s: {d: sorted(f) for d, f in sorted(e.items())} for s, e in sorted(graph.items())}


def cycles(graph: dict[str, dict[str, list[str]]]) -> list[list[str]]:
    """Strongly connected components with more than one subpackage (Tarjan), each sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in graph.get(v, {}):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return sorted(out)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--root", type=Path, default=Path(__file__).resolve().parents[1] / "t2g_core")
    ap.add_argument("--json", action="store_true", help="print the graph and cycles as JSON")
    args = ap.parse_args(argv)
    graph = import_graph(args.root)
    found = cycles(graph)
    if args.json:
        print(json.dumps({"graph": graph, "cycles": found}, indent=2))
    else:
        for src, edges in graph.items():
            print(f"{src:>10} -> {', '.join(edges) or '-'}")
        print(f"{len(found)} cycle(s) between {args.root.name} subpackages")
        for comp in found:
            inner = [f"  {s} -> {d}: {', '.join(graph[s][d])}" for s in comp for d in comp if d in graph[s]]
            print(" <-> ".join(comp))
            print("\n".join(inner))
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
