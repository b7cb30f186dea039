"""Copy a regenerated comparison's tables into the README.

    python -m agents.readme_tables [--comparison results/comparison/comparison.md]
        [--readme README.md] [--check]

The README's *Results* carries each task's table (under ``### Task``) and its head-to-head
table (under ``#### Task``) as ``agents.compare`` wrote them to ``comparison.md`` (under
``## Task`` and ``### Task``); ``tests/unit/test_readme_results.py`` holds the two equal.
This replaces each README table by the comparison's, leaving the prose around them alone,
and names what it changed. ``--check`` changes nothing and exits 1 where they differ.

The prose is not rewritten: the main job's time (the comparison's ``in X min on 2 CPUs
(commit C``, which the test looks for in the README too) and every figure quoted in a
sentence are for the author to update; this prints the time line to copy.
"""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

# (README heading, comparison.md heading, what): a task's table and its head to head
LEVELS = (("###", "##", "table"), ("####", "###", "head-to-head table"))


def _table_re(heading: str) -> re.Pattern[str]:
    return re.compile(rf"^{heading} (\w+)\n\n((?:\|.*\n)+)", re.M)


def tables(text: str, heading: str) -> dict[str, str]:
    """The first markdown table under each ``heading`` title (e.g. '###'), by title."""
    found: dict[str, str] = {}
    for m in _table_re(heading).finditer(text):
        found.setdefault(m.group(1), m.group(2))
    return found


def sync(readme: str, comparison: str) -> tuple[str, list[str]]:
    """``readme`` with every task table the comparison has replaced by the comparison's,
    and what changed ('Landing table', ...). A task the comparison has and the README
    lacks is an error: where it would go is the author's choice."""
    changed: list[str] = []
    for readme_level, shipped_level, what in LEVELS:
        readme = _replace(readme, readme_level, tables(comparison, shipped_level), what,
                          changed)
    return readme, changed


def _replace(readme: str, level: str, theirs: dict[str, str], what: str,
             changed: list[str]) -> str:
    """``readme`` with the first table under each ``level`` task title replaced by
    ``theirs``' (appending what differed to ``changed``)."""
    missing = sorted(set(theirs) - set(tables(readme, level)))
    if missing:
        raise ValueError(f"the README has no {what} for {', '.join(missing)} (a "
                         f"'{level} Task' heading, a blank line, the table)")
    seen: set[str] = set()

    def swap(m: re.Match[str]) -> str:
        task = m.group(1)
        if task in seen or task not in theirs:  # only the first table under a title
            return m.group(0)
        seen.add(task)
        if m.group(2) != theirs[task]:
            changed.append(f"{task} {what}")
        return f"{level} {task}\n\n{theirs[task]}"

    return _table_re(level).sub(swap, readme)


def time_line(comparison: str) -> str | None:
    """The comparison's own statement of how long it took and at which commit."""
    m = re.search(r"in [\d.]+ min on 2 CPUs \(commit \w+[^)]*\)", comparison)
    return m.group(0) if m else None


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--comparison", type=Path, default=Path("results/comparison/comparison.md"))
    p.add_argument("--readme", type=Path, default=Path("README.md"))
    p.add_argument("--check", action="store_true",
                   help="change nothing; exit 1 where the README's tables differ")
    a = p.parse_args(argv)
    for path in (a.comparison, a.readme):
        if not path.is_file():
            p.error(f"{path}: no such file")
    readme, comparison = a.readme.read_text(), a.comparison.read_text()
    try:
        new, changed = sync(readme, comparison)
    except ValueError as e:
        p.error(str(e))
    took = time_line(comparison)
    if not changed:
        print(f"{a.readme}: its tables are {a.comparison}'s")
    elif a.check:
        print(f"{a.readme} differs from {a.comparison}: {', '.join(changed)}")
    else:
        a.readme.write_text(new)
        print(f"{a.readme}: replaced {', '.join(changed)}")
    if took:
        print(f"the comparison ran {took}: the README's sentence on the main job's time "
              "is yours to update")
    return 1 if changed and a.check else 0


if __name__ == "__main__":
    sys.exit(main())
