"""The README's result tables are the ones the main job wrote.

The README's *Results* copies each task's table and its head-to-head table from
``results/comparison/comparison.md`` (``python -m agents.compare --out
results/comparison``). A regenerated comparison whose README was not updated, or a README
figure edited by hand, fails here, naming the task.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
TASKS = ("Stabilize", "Recovery", "Landing", "ForcedLanding")


def tables(text: str, heading: str) -> dict[str, str]:
    """The first markdown table under each ``heading`` title (e.g. '###'), by title."""
    found: dict[str, str] = {}
    for m in re.finditer(rf"^{heading} (\w+)\n\n((?:\|.*\n)+)", text, re.M):
        found.setdefault(m.group(1), m.group(2))
    return found


def test_readme_tables_are_the_shipped_comparison() -> None:
    readme = (ROOT / "README.md").read_text()
    shipped = (ROOT / "results" / "comparison" / "comparison.md").read_text()
    # the README: a task's table under '### Task', its head to head under '#### Task';
    # the comparison: '## Task' and '### Task'
    for readme_level, shipped_level, what in (("###", "##", "table"),
                                              ("####", "###", "head-to-head table")):
        mine, theirs = tables(readme, readme_level), tables(shipped, shipped_level)
        for task in TASKS:
            assert task in theirs, f"comparison.md has no {what} for {task}"
            assert mine.get(task) == theirs[task], (
                f"README's {task} {what} differs from results/comparison/comparison.md")
    # ... and the time it states is the shipped run's
    took = re.search(r"in ([\d.]+) min on 2 CPUs \(commit (\w+)", shipped)
    assert took, "comparison.md does not say how long it took"
    assert f"{took.group(1)} min" in readme and took.group(2) in readme


def test_readme_tables_copies_a_regenerated_table_and_nothing_else() -> None:
    """``python -m agents.readme_tables`` replaces a README table that differs from the
    comparison's, names it, and leaves the text around the tables alone."""
    readme_tables = pytest.importorskip("agents.readme_tables")
    readme = (ROOT / "README.md").read_text()
    shipped = (ROOT / "results" / "comparison" / "comparison.md").read_text()
    same, changed = readme_tables.sync(readme, shipped)
    assert same == readme and changed == []
    # a figure edited in Landing's head to head and a prose line outside any table
    row = tables(readme, "####")["Landing"].splitlines()[2]
    edited = readme.replace(row, row.replace("worse", "better", 1), 1) + "a closing line\n"
    assert edited != readme + "a closing line\n"
    restored, changed = readme_tables.sync(edited, shipped)
    assert changed == ["Landing head-to-head table"]
    assert restored == readme + "a closing line\n"
    with pytest.raises(ValueError, match="no table for Recovery"):
        readme_tables.sync(readme.replace("### Recovery\n", "### Recovery results\n"), shipped)
