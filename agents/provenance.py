"""What a result was made with: the versions of the packages that can move it and the
code's commit (recorded by the comparison's ``run.json`` and by every training run's
``config.json``)."""

from __future__ import annotations

import subprocess
from pathlib import Path

# the packages whose versions can move a result (the float arithmetic of the physics, the
# estimator and the policies): run.json and the training runs record them,
# constraints-cpu.txt pins them. A training run is chaotic in them: the same config and
# seed on another numpy / numba / torch build gives another agent.
RESULT_PACKAGES = ("numpy", "scipy", "numba", "llvmlite", "gymnasium", "torch",
                   "stable-baselines3", "control", "filterpy")


def package_versions() -> dict[str, str | None]:
    """The installed version of each of :data:`RESULT_PACKAGES` (None: not installed)."""
    from importlib import metadata

    found: dict[str, str | None] = {}
    for name in RESULT_PACKAGES:
        try:
            found[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            found[name] = None
    return found


def code_commit(exclude: Path | None = None) -> str | None:
    """The short commit of the code (this package's checkout), with " with uncommitted
    changes" when tracked files differ from it (those under ``exclude``, an output folder,
    aside); None outside a git checkout."""
    root = Path(__file__).resolve().parents[1]
    spec = ["--", "."]
    if exclude is not None and exclude.resolve().is_relative_to(root):
        spec.append(f":(exclude){exclude.resolve()}")  # (a path outside fails git status)
    try:
        commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=root,
                                capture_output=True, text=True, check=False).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no", *spec],
                               cwd=root, capture_output=True, text=True,
                               check=False).stdout.strip()
    except OSError:
        return None
    if not commit:
        return None
    return commit + (" with uncommitted changes" if dirty else "")


def version_differences(meta: dict[str, object]) -> list[str]:
    """How the versions a training run recorded (its ``config.json``'s ``packages``)
    differ from this install's: one ``"name: trained on A, installed B"`` per package,
    ``["no version record"]`` for a run that predates the record; empty where its
    training reproduces here."""
    recorded = meta.get("packages")
    if not isinstance(recorded, dict):
        return ["no version record"]
    here = package_versions()
    return [f"{name}: trained on {recorded.get(name)}, installed {here[name]}"
            for name in RESULT_PACKAGES if recorded.get(name) != here[name]]
