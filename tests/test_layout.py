"""The house shows its seams: no private names taken, no import cycle, the dynamics below.

Issue 21: 42 imports of another module's private names across ``crosslink/`` and
``dashboard/`` (``study._options`` by 7 modules, ``_resolve_cases`` by 5, ...), and an import
cycle ``propagation`` ↔ ``multilink``. These read every module's syntax tree (imports inside
functions too, not a grep) and fail on the first of either.
"""

from __future__ import annotations

import ast
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PACKAGES = ("crosslink", "dashboard")


def modules() -> dict[str, Path]:
    """Dotted name → file of every module of the packages."""
    return {".".join(p.relative_to(ROOT).with_suffix("").parts).removesuffix(".__init__"): p
            for base in PACKAGES for p in (ROOT / base).rglob("*.py")}  # fmt: skip


def imports(name: str, path: Path, known: dict[str, Path]) -> list[tuple[str, str]]:
    """(module imported, name taken from it) for every import of the packages in a module.

    A name that is itself a module (``from . import planar``) is taken as that module.
    """
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    out = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom):
            parts = package.split(".")
            base = (".".join(parts[: len(parts) - node.level + 1])
                    + (f".{node.module}" if node.module else "")) if node.level else (
                node.module or "")  # fmt: skip
            for alias in node.names:
                full = f"{base}.{alias.name}"
                out.append((full, "") if full in known else (base, alias.name))
        elif isinstance(node, ast.Import):
            out += [(alias.name, "") for alias in node.names]
    return [(m, n) for m, n in out if m.split(".")[0] in PACKAGES]


def private_imports() -> list[str]:
    """Every import of another module's private name, in words."""
    known = modules()
    return [f"{name} takes {module}.{taken}" for name, path in known.items()
            for module, taken in imports(name, path, known)
            if module != name and taken.startswith("_") and not taken.startswith("__")]  # fmt: skip


def cycles() -> list[str]:
    """Every module that imports, through others, itself."""
    known = modules()
    graph = {name: {m for m, _ in imports(name, path, known) if m in known and m != name}
             for name, path in known.items()}  # fmt: skip
    out = []
    for start in graph:
        seen, frontier = set(), set(graph[start])
        while frontier:
            seen |= frontier
            frontier = {m for f in frontier for m in graph[f]} - seen
        if start in seen:
            out.append(start)
    return out


def test_no_module_takes_another_module_s_private_names():
    assert private_imports() == []


def test_there_is_no_import_cycle():
    assert cycles() == []


def test_the_checks_see_what_they_look_for(tmp_path, monkeypatch):
    """A private import and a cycle, planted, are both found (the tests can fail)."""
    pkg = tmp_path / "crosslink"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "a.py").write_text("from .b import _hidden\n")
    (pkg / "b.py").write_text("def f():\n    from . import a\n")
    monkeypatch.setattr(sys.modules[__name__], "ROOT", tmp_path)
    monkeypatch.setattr(sys.modules[__name__], "PACKAGES", ("crosslink",))
    assert private_imports() == ["crosslink.a takes crosslink.b._hidden"]
    assert sorted(cycles()) == ["crosslink.a", "crosslink.b"]


#: The dynamics and what they stand on: below every study (issue 21 item 5).
BELOW_THE_STUDIES = ("crosslink.dynamics", "crosslink.planar", "crosslink.control",
                     "crosslink.trajectory", "crosslink.arm", "crosslink.materials",
                     "crosslink.uncertainty", "crosslink.errors", "crosslink.case")  # fmt: skip
#: The studies and what stands on them.
STUDIES = ("crosslink.study", "crosslink.model", "crosslink.propagation",
           "crosslink.multilink", "crosslink.gsa", "crosslink.allocate", "crosslink.optimise",
           "crosslink.sweep", "crosslink.cost", "crosslink.report", "crosslink.cli")  # fmt: skip


def reaches(start: str) -> set[str]:
    """Every module ``start`` imports, directly or through others."""
    known = modules()
    graph = {name: {m for m, _ in imports(name, path, known) if m in known and m != name}
             for name, path in known.items()}  # fmt: skip
    seen, frontier = set(), set(graph[start])
    while frontier:
        seen |= frontier
        frontier = {m for f in frontier for m in graph[f]} - seen
    return seen


@pytest.mark.parametrize("low", BELOW_THE_STUDIES)
def test_the_dynamics_sit_below_the_studies(low):
    """Regression: planar took its limits from study."""
    assert reaches(low) & set(STUDIES) == set()


ROOT = Path(__file__).resolve().parent.parent
#: What the server's first page imports before the core, and must stay light.
EARLY = ["dashboard.legacy", "dashboard.livechart", "dashboard.workers"]


def test_what_a_page_does_before_importing_the_core_imports_no_core():
    """Issue 25's cold start: app.py starts the worker pool and plotly.js's load, and each
    page leaves Streamlit's legacy mode, before importing the core (~1 s); so those modules
    add to Streamlit's own imports none of crosslink, numpy, pandas, scipy or plotly."""
    import subprocess

    code = ("import sys, streamlit; before = set(sys.modules); import " + ", ".join(EARLY) +
            "; print(sorted(m for m in set(sys.modules) - before if m.split('.')[0] in "
            "{'crosslink', 'numpy', 'pandas', 'scipy', 'plotly'}))")  # fmt: skip
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True,
                         check=True).stdout  # fmt: skip
    assert out.strip() == "[]"


def _first_statements(path: Path) -> list[str]:
    body = ast.parse(path.read_text()).body
    if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
        body = body[1:]  # the docstring
    return [ast.unparse(node) for node in body]


@pytest.mark.parametrize("page", sorted((ROOT / "pages").glob("*.py")), ids=lambda p: p.name)
def test_every_page_leaves_the_legacy_mode_before_anything_else(page):
    """On a fresh server's first visit by a deep link the page runs alone (legacy mode) and
    reruns from legacy.leave(): importing the core first made that run cost 1.2 s."""
    assert _first_statements(page)[:2] == ["from dashboard import legacy", "legacy.leave()"]


def test_app_starts_the_pool_and_plotly_before_its_imports():
    """And after it leaves the legacy mode: a rerun while the pool starts its workers would
    put app.py in place of the stand-in ``__main__`` they are started with."""
    first = _first_statements(ROOT / "app.py")
    assert first[:4] == ["from dashboard import legacy, livechart, workers", "legacy.leave()",
                         "workers.warm()", "livechart.preload()"]  # fmt: skip


def test_import_crosslink_leaves_scipy_to_the_first_computation():
    """Issue 25: SciPy's integrate, optimize and special took 0.3-0.4 s of ``import
    crosslink`` (a command's --help, the server's first page, whose workers compute); the
    workers' forkserver imports them before the first task instead."""
    import subprocess

    from dashboard.workers import PRELOAD

    code = ("import sys, crosslink, crosslink.figures, crosslink.report, dashboard.views, "
            "dashboard.sidebar, dashboard.compute; "
            "print(sorted(m for m in sys.modules if m.split('.')[0] == 'scipy'))")  # fmt: skip
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True,
                         check=True).stdout  # fmt: skip
    assert out.strip() == "[]"
    assert {"scipy.integrate", "scipy.optimize"} <= set(PRELOAD)
