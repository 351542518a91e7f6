"""Only the CLI parses command lines: no module outside ``cli/`` imports argparse or the CLI.

Every import of every source module is read with :mod:`ast` (function-level imports too) and
resolved to an absolute module name. Exceptions: ``bench/run.py`` (``make bench``'s own
options) and the ROS tools that parse their own argv (``ros/latency_bench.py``'s internal
echo/client processes); ``scripts/`` are executables and not under ``src/``.
"""
from __future__ import annotations

import ast
from pathlib import Path

import pytest

import g500_onshore

PACKAGE = Path(g500_onshore.__file__).resolve().parent
ALLOWED_ARGPARSE = {"bench/run.py", "ros/latency_bench.py"}


def _module_name(path: Path) -> str:
    rel = path.relative_to(PACKAGE.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def imported_modules(path: Path) -> set[str]:
    """Absolute names of every module ``path`` imports (``from a import b`` gives a and a.b)."""
    name = _module_name(path)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    out: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), filename=str(path))):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base_parts = package.split(".")
                base_parts = base_parts[:len(base_parts) - (node.level - 1)]
                base = ".".join(base_parts + ([node.module] if node.module else []))
            else:
                base = node.module or ""
            out.add(base)
            out.update(f"{base}.{a.name}" for a in node.names)
    return out


def _sources() -> list[Path]:
    return sorted(p for p in PACKAGE.rglob("*.py") if "cli" not in p.relative_to(PACKAGE).parts[:1])


def _is_cli(mod: str) -> bool:
    return mod == "g500_onshore.cli" or mod.startswith("g500_onshore.cli.")


def test_the_scan_sees_relative_and_nested_imports() -> None:
    # the checker itself: a relative import of the CLI inside a function is found
    f = PACKAGE / "gnc" / "coverage.py"
    assert "g500_onshore.params" in imported_modules(f)
    assert "g500_onshore.params.ParameterError" in imported_modules(f)
    cli_init = PACKAGE / "cli" / "__init__.py"
    assert "argparse" in imported_modules(cli_init)
    assert any(_is_cli(m) for m in imported_modules(PACKAGE / "cli" / "simulate.py"))
    assert len(_sources()) > 30


@pytest.mark.parametrize("path", _sources(), ids=lambda p: str(p.relative_to(PACKAGE)))
def test_no_domain_module_imports_argparse_or_the_cli(path: Path) -> None:
    mods = imported_modules(path)
    rel = str(path.relative_to(PACKAGE))
    assert not [m for m in mods if _is_cli(m)], f"{rel} imports the CLI"
    if rel not in ALLOWED_ARGPARSE:
        assert "argparse" not in mods, f"{rel} imports argparse: only cli/ parses command lines"
