"""Benchmark of trim, linearisation and the report (prints figures; not a timed test).

python tests/benchmarks/bench_analysis.py
"""

from __future__ import annotations

import tempfile
import time

import numpy as np

from alsr_gym.analysis import linearize, modes, trim
from alsr_gym.analysis.report import write_report
from alsr_gym.params import alsr_av, alsr_av_paper


def main() -> None:
    for name, p in (("alsr_av", alsr_av()), ("alsr_av_paper", alsr_av_paper())):
        trim(p, 53.0)  # load the compiled kernel
        for v in (34.12, 53.02, 75.02):
            times = []
            for _ in range(20):
                t0 = time.perf_counter()
                tr = trim(p, v)
                lin = linearize(tr.x, tr.u, p)
                times.append(time.perf_counter() - t0)
            t_lin = min(_time(lambda tr=tr, p=p: linearize(tr.x, tr.u, p)) for _ in range(20))
            print(
                f"{name:14s} V = {v:5.2f}: trim + linearise {1e3 * np.median(times):6.2f} ms"
                f" (median of 20; linearise alone {1e3 * t_lin:5.2f} ms; {tr.iterations} residual"
                f" evaluations)"
            )
        modes(lin)
    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        write_report(d, "paper")
        write_report(d, "live")
        print(f"full report, both variants with figures: {time.perf_counter() - t0:.1f} s")


def _time(fn) -> float:  # type: ignore[no-untyped-def]
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


if __name__ == "__main__":
    main()
