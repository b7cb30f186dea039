"""LQR design report and evaluation on the fixed sets: one command for both.

    python -m baselines.report --out results/lqr [--cases 100]

Writes ``design.md`` (open- and closed-loop eigenvalues, damping and frequency of each
named mode at each design speed, stability at intermediate speeds), ``poles.png``,
``gains.png``, and ``evaluation.md`` / ``evaluation.csv`` / ``success_vs_turbulence.png``
(every task at every turbulence level, with and without the state estimator, on the v1
evaluation set's test split).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

import numpy as np
from scipy.optimize import linear_sum_assignment

from alsr_gym import ENV_PRESETS, ENV_VERSION
from alsr_gym.envs import EVALUATION_LEVELS

from .controller import LQRController
from .lqr import (
    _IDX,
    _SIGN,
    DESIGN_STATES,
    NZ,
    DesignPoint,
    closed_loop_with_flap_lag,
    regulated_states,
    schedule,
)

TASKS = ("Stabilize", "Recovery", "Landing", "ForcedLanding")
_CHAR = {
    "phugoid": ("u", "theta"),
    "short_period": ("w", "q"),
    "dutch_roll": ("v", "r"),
    "roll": ("p",),
    "spiral": ("phi",),
    "rotor_speed": ("Omega",),
    "heading": ("psi",),
    "height": ("h",),
    "cross_track": ("y_e",),
}
_OSC = {"phugoid", "short_period", "dutch_roll"}


def design_system(point: DesignPoint, task: str, closed: bool) -> tuple[np.ndarray, list[str]]:
    """Continuous design model (regulated states only), open or closed loop (ideal
    actuators), and its state names."""
    lin = point.linear
    a = lin.A[np.ix_(_IDX, _IDX)] * np.outer(_SIGN, _SIGN)
    b = lin.B[_IDX, :] * _SIGN[:, None]
    keep = regulated_states(task)
    if closed:
        a = a - b @ point.K[:, :NZ]
    return a[np.ix_(keep, keep)], [DESIGN_STATES[i] for i in keep]


def named_roots(a: np.ndarray, names: list[str]) -> dict[str, complex]:
    """Name the roots of ``a`` by participation (one name per root or pair)."""
    lam, right = np.linalg.eig(a)
    left = np.linalg.inv(right)
    part = np.abs(left.T * right)
    part /= part.sum(axis=0, keepdims=True)
    cand = [k for k in range(lam.size) if lam[k].imag >= -1e-10]
    labels = [m for m in _CHAR if all(s in names for s in _CHAR[m][:1])]
    score = np.zeros((len(labels), len(cand)))
    for i, m in enumerate(labels):
        rows = [names.index(s) for s in _CHAR[m] if s in names]
        for j, k in enumerate(cand):
            osc = abs(lam[k].imag) > 1e-8
            score[i, j] = part[rows, k].sum() - (0.0 if osc == (m in _OSC) else 0.5)
    r, c = linear_sum_assignment(-score)
    return {labels[i]: complex(lam[cand[j]]) for i, j in zip(r, c, strict=True)}


def _fmt(lam: complex) -> str:
    wn = abs(lam)
    zeta = -lam.real / wn if wn > 0 else 1.0
    return f"{lam.real:+.3f}{abs(lam.imag):+.3f}i (zeta {zeta:+.2f}, wn {wn:.2f})"


def design_report(out: Path) -> dict[str, Any]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    lines = [
        "# LQR stability augmentation: design report",
        "",
        "Designed from the model's own trim and linearisation (preset `alsr_av`: v1, live "
        "inflow, the ALSR/*-v1 envs' model), Bryson weights from "
        "`baselines.lqr.MAX_DEVIATION` / `MAX_COMMAND`, "
        "`control.dlqr` on the exact zero-order-hold model at 50 Hz with the actuators. "
        "Eigenvalues below are continuous-time (1/s), regulated states only, ideal "
        "actuators for the naming; the stability column is the discrete closed loop "
        "with the actuators (largest |z|, must be < 1).",
        "",
    ]
    result: dict[str, Any] = {}
    fig, axes = plt.subplots(1, len(TASKS), figsize=(5 * len(TASKS), 4.5))
    gfig, gaxes = plt.subplots(1, len(TASKS), figsize=(5 * len(TASKS), 4.2))
    for t_i, task in enumerate(TASKS):
        sched = schedule(task)
        lines += [
            f"## {task}",
            "",
            "| V (m/s) | mode | open loop | closed loop |",
            "|---|---|---|---|",
        ]
        for p in sched.points:
            ao, names = design_system(p, task, False)
            ac, _ = design_system(p, task, True)
            ro, rc = named_roots(ao, names), named_roots(ac, names)
            for m in ro:
                closed = _fmt(rc[m]) if m in rc else "(merged with another root)"
                lines.append(f"| {p.airspeed:g} | {m} | {_fmt(ro[m])} | {closed} |")
            ev = np.linalg.eigvals(ac)
            axes[t_i].plot(ev.real, ev.imag, "o", ms=3, color="C0")
            eo = np.linalg.eigvals(ao)
            axes[t_i].plot(eo.real, eo.imag, "x", ms=4, color="C3")
            result.setdefault(task, []).append(
                {
                    "airspeed": p.airspeed,
                    "open": {k: [v.real, v.imag] for k, v in ro.items()},
                    "closed": {k: [v.real, v.imag] for k, v in rc.items()},
                }
            )
        # stability with the scheduled gains between and at the design speeds
        lines += [
            "",
            "| V (m/s) | largest discrete |z| closed loop (regulated states) | "
            "slowest closed-loop real part (1/s) |",
            "|---|---|---|",
        ]
        speeds = np.arange(sched.speeds[0], sched.speeds[-1] + 1e-9, 2.5)
        from alsr_gym.params import preset

        params = preset("alsr_av")
        worst = []
        for v in speeds:
            _, cl = sched.closed_loop_check(params, float(v), regulated=True)
            zmax = float(np.abs(cl).max())
            slow = float(np.max(np.log(cl).real / sched.dt))
            worst.append(zmax)
            lines.append(f"| {v:.1f} | {zmax:.5f} | {slow:+.4f} |")
        result.setdefault("stability", {})[task] = {"speeds": speeds.tolist(), "max_z": worst}
        # the same gains on the plant whose disc tilt lags by 16 / (gamma Omega)
        lines += [
            "",
            "With the first-order flap lag the model leaves out (`alsr_gym.analysis.flapping`;"
            " the controller does not see it), quasi-static / lagged: the least-damped "
            "closed-loop root faster than 0.3 1/s, the least-damped of the fast attitude "
            "loops (real part below -8 1/s), and the largest |z| over the non-integrator roots.",
            "",
            "| V (m/s) | least zeta | its root (1/s) | least zeta, fast loops | its root (1/s) "
            "| largest |z| |",
            "|---|---|---|---|---|---|",
        ]
        for p in sched.points:
            cells = []
            for ev in (np.linalg.eigvals(p.closed_loop_discrete()),
                       closed_loop_with_flap_lag(p, params, sched.dt)):
                sc = np.log(ev.astype(complex)) / sched.dt
                zm = np.abs(ev)[np.abs(np.abs(ev) - 1.0) > 1e-9].max()
                row = []
                for sf in (sc[np.abs(sc) > 0.3], sc[sc.real < -8.0]):
                    i = int(np.argmin(-sf.real / np.abs(sf)))
                    row.append((-sf[i].real / abs(sf[i]), sf[i]))
                cells.append((row, zm))
            (r0, m0), (r1, m1) = cells
            txt = [f"{r0[k][0]:.3f} / {r1[k][0]:.3f} | {r0[k][1].real:+.2f}"
                   f"{abs(r0[k][1].imag):+.2f}i / {r1[k][1].real:+.2f}{abs(r1[k][1].imag):+.2f}i"
                   for k in (0, 1)]
            lines.append(f"| {p.airspeed:g} | {txt[0]} | {txt[1]} | {m0:.5f} / {m1:.5f} |")
        axes[t_i].set_title(f"{task}: x open loop, o closed loop")
        axes[t_i].set_xlim(-12, 1)
        axes[t_i].axvline(0, color="k", lw=0.6)
        axes[t_i].grid(alpha=0.3)
        axes[t_i].set_xlabel("real (1/s)")
        # gains against airspeed: the largest entries
        ks = np.array([p.K for p in sched.points])
        flat = ks.reshape(len(sched.points), -1)
        top = np.argsort(-np.abs(flat).max(axis=0))[:8]
        for j in top:
            ci, si = divmod(int(j), NZ + 7)
            sname = DESIGN_STATES[si] if si < NZ else f"act{si - NZ}"
            gaxes[t_i].plot(
                sched.speeds,
                flat[:, j],
                "o-",
                ms=3,
                label=f"{['rud', 'eL', 'eR', 'T', 'th0', 'A1', 'B1'][ci]}/{sname}",
            )
        gaxes[t_i].set_title(f"{task}: largest gains")
        gaxes[t_i].set_xlabel("airspeed (m/s)")
        gaxes[t_i].legend(fontsize=6)
        gaxes[t_i].grid(alpha=0.3)
        lines.append("")
    axes[0].set_ylabel("imaginary (rad/s)")
    fig.tight_layout()
    fig.savefig(out / "poles.png", dpi=110)
    gfig.tight_layout()
    gfig.savefig(out / "gains.png", dpi=110)
    plt.close("all")
    lines += ["![poles](poles.png)", "", "![gains](gains.png)", ""]
    (out / "design.md").write_text("\n".join(lines))
    return result


def evaluation_report(
    out: Path,
    cases: int,
    levels: tuple[str, ...] = EVALUATION_LEVELS,
    tasks: tuple[str, ...] = TASKS,
) -> list[dict[str, Any]]:
    """Both LQR variants on every task and level: ``evaluation.md``, ``.csv`` and
    ``success_vs_turbulence.png`` (the runner and tables of :mod:`alsr_gym.evaluation`,
    as ``agents.compare`` writes them)."""
    from alsr_gym.evaluation import plot_success, score, write_tables

    kinds = ("lqr", "lqr_ekf")
    estimators = {"lqr": "none", "lqr_ekf": "ekf"}
    name = ENV_PRESETS[ENV_VERSION]
    rows = score(lambda kind, task: LQRController(task, estimators[kind], preset_name=name),
                 tasks, levels, cases, kinds, set_version="v1", split="test")
    write_tables(out, rows, tasks, levels, kinds, cases, stem="evaluation")
    plot_success(out, rows, tasks, levels, kinds)
    return rows


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", required=True)
    p.add_argument("--cases", type=int, default=100)
    p.add_argument("--no-evaluation", action="store_true")
    args = p.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    design_report(out)
    print(f"wrote {out / 'design.md'}")
    if not args.no_evaluation:
        evaluation_report(out, args.cases)
        print(f"wrote {out / 'evaluation.md'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
