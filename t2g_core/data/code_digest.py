"""The digest of the code that determines a shard's content, for the build key.

It covers every ``t2g_core`` module that the shard code
(``t2g_core.data.object_shard``) and the hand loader import, directly or not,
read from the source (imports inside functions included): the object
generators, the synthesiser, the geometry, the filters' metrics, the hand
model; tokens only, so comments, docstrings and layout do not count. This
module is not part of it: how the digest is computed changes no shard.
"""
from __future__ import annotations

import ast
import hashlib
import io
import tokenize
from pathlib import Path

from t2g_core.domain.npz_io import sha256_files
from t2g_core.hand.openhand import ASSET_PATH as OPENHAND_ASSET


# What a shard's content depends on besides the preset (its to_json), seed and hand asset: the
# shard code and every t2g_core module it imports, directly or not (the object generators, the
# synthesiser, the geometry, the filters' metrics), and the hand loader's (the hand model reaches
# ``build_object`` as an argument, not an import); the generator and synthesiser packages whole,
# whatever imports them. Any change to their code makes old shards stale; how the jobs are run
# (``build``'s processes, ``ray_executor``) does not.
_CLOSURE_ROOTS = ("t2g_core/data/object_shard.py", "t2g_core/hand/load.py")
_CODE_PACKAGES = ("t2g_core/data/objects", "t2g_core/data/grasps")
# Imported, but cannot change what a shard holds: messages, file writing, the preset table (the
# preset itself is in the key), and this module.
_CONTENT_FREE = ("t2g_core/errors.py", "t2g_core/domain/atomic_file.py", "t2g_core/domain/npz_io.py",
                 "t2g_core/data/presets.py", "t2g_core/data/code_digest.py")
_ROOT = Path(__file__).resolve().parents[2]


def shard_code_files() -> list[Path]:
    """The source files ``code_digest`` hashes, sorted: the import closure within ``t2g_core`` of
    ``_CLOSURE_ROOTS`` (read from the source, imports inside functions included) and
    ``_CODE_PACKAGES``, less ``_CONTENT_FREE``."""
    return sorted(_shard_trees())


def _shard_trees() -> dict[Path, ast.Module]:
    """The parsed source of every file ``shard_code_files`` names, each read and parsed once."""
    trees: dict[Path, ast.Module] = {}

    def tree(path: Path) -> ast.Module:
        if path not in trees:
            trees[path] = ast.parse(path.read_text())
        return trees[path]

    todo = [_ROOT / f for f in _CLOSURE_ROOTS]
    done: set[Path] = set()
    while todo:
        path = todo.pop()
        if path not in done:
            done.add(path)
            todo += _imported_files(tree(path), tree)
    done |= {f for pkg in _CODE_PACKAGES for f in (_ROOT / pkg).glob("*.py")}
    return {f: tree(f) for f in done if f.relative_to(_ROOT).as_posix() not in _CONTENT_FREE}


def _ours(module: str | None) -> bool:
    return (module or "").split(".")[0] == "t2g_core"


def _imported_files(module: ast.Module, tree) -> list[Path]:
    """The t2g_core source files that ``module``'s imports load the imported names from (a name a
    package re-exports resolves to the module defining it, not to the whole package); ``tree``
    parses a file."""
    out = []
    for node in ast.walk(module):
        if isinstance(node, ast.Import):
            out += [f for f in (_module_file(a.name) for a in node.names if _ours(a.name)) if f is not None]
        elif isinstance(node, ast.ImportFrom) and not node.level and _ours(node.module):
            for alias in node.names:
                found = _module_file(f"{node.module}.{alias.name}") or _defining_file(node.module, alias.name, tree)
                if found is not None:
                    out.append(found)
    return out


def _module_file(name: str) -> Path | None:
    """The file of dotted module ``name`` (a package's ``__init__.py``), or None."""
    base = _ROOT.joinpath(*name.split("."))
    for f in (base.with_suffix(".py"), base / "__init__.py"):
        if f.is_file():
            return f
    return None


def _defining_file(module: str, name: str, tree=None) -> Path | None:
    """The file defining ``name`` imported from ``module``: the module itself, or for a package
    whose ``__init__`` re-exports the name, the module it re-exports it from; ``tree`` parses a
    file (None: read and parse it here)."""
    f = _module_file(module)
    if f is None or f.name != "__init__.py":
        return f
    for node in (ast.parse(f.read_text()) if tree is None else tree(f)).body:
        if isinstance(node, ast.ImportFrom) and not node.level and _ours(node.module):
            for alias in node.names:
                if (alias.asname or alias.name) == name:
                    return _module_file(f"{node.module}.{alias.name}") or _defining_file(node.module, alias.name, tree)
    return f


def _code_tokens(path: Path, module: ast.Module | None = None) -> bytes:
    """The tokens of a Python file without comments, docstrings and layout, so that editing
    those keeps built shards (and a shipped grasp bank) current; ``module``: its parsed source,
    when the caller has it."""
    src = path.read_text()
    docstrings = set()
    for node in ast.walk(ast.parse(src) if module is None else module):
        body = getattr(node, "body", None)
        if isinstance(body, list) and body and isinstance(body[0], ast.Expr) \
                and isinstance(body[0].value, ast.Constant) and isinstance(body[0].value.value, str):
            docstrings.add((body[0].lineno, body[0].col_offset))
    skip = {tokenize.COMMENT, tokenize.NL, tokenize.NEWLINE, tokenize.INDENT, tokenize.DEDENT, tokenize.ENCODING}
    kept = [f"{t.type}:{t.string}" for t in tokenize.generate_tokens(io.StringIO(src).readline)
            if t.type not in skip and not (t.type == tokenize.STRING and t.start in docstrings)]
    return "\n".join(kept).encode()


def code_digest() -> str:
    """sha256 over the code that determines a shard's content (``shard_code_files``) and the open
    hand's asset bytes."""
    digest = hashlib.sha256()
    trees = _shard_trees()
    for f in sorted(trees):
        digest.update(f.relative_to(_ROOT).as_posix().encode() + b"\0" + _code_tokens(f, trees[f]) + b"\0")
    digest.update(sha256_files([OPENHAND_ASSET]).encode())
    return digest.hexdigest()
