"""The README's result tables are the ones the main job wrote.

The README's *Results* copies each task's table and its head-to-head table from
``results/comparison/comparison.md`` (``python -m agents.compare --out
results/comparison``). A regenerated comparison whose README was not updated, or a README
figure edited by hand, fails here, naming the task.
"""

from __future__ import annotations

import re
from pathlib import Path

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
