"""Command-line interface: ``alsr-gym [look|report] ...``.

``alsr-gym look`` (the default) prints the model's state derivatives at the paper's
Table 1 trim points, so a new user sees the model work.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Sequence

import numpy as np

from .dynamics import STATE_SPEC, ControlIdx, StateIdx, derivatives, diagnostics
from .params import PRESETS, preset

_DEG = math.pi / 180.0

# Table 1 of the paper: u, w (m/s), theta, T_prop (N), theta_0, A1, B1 (deg)
TABLE1 = (
    (34.0, 2.86, 4.80, 998.25, 6.11, -3.23, -4.48),
    (53.0, 1.32, 1.43, 715.43, 7.28, -2.29, 2.95),
    (75.0, 1.68, 1.28, 793.38, 8.85, -1.78, 7.75),
)


def _look(args: argparse.Namespace) -> int:
    params = preset(args.preset)
    print(f"alsr-gym: state derivatives at the paper's Table 1 points, preset {args.preset!r}")
    print(f"(inflow model {params.options.inflow!r}; a trimmed aircraft would show zeros "
          "in the body accelerations)\n")
    for u_b, w_b, th, tp, th0, a1, b1 in TABLE1:
        x = np.zeros(13)
        x[StateIdx.U], x[StateIdx.W], x[StateIdx.THETA] = u_b, w_b, th * _DEG
        x[StateIdx.OMEGA] = params.rotor.nominal_speed
        u = np.zeros(7)
        u[ControlIdx.THRUST], u[ControlIdx.THETA0] = tp, th0 * _DEG
        u[ControlIdx.A1], u[ControlIdx.B1] = a1 * _DEG, b1 * _DEG
        xd = derivatives(x, u, params)
        dg = diagnostics(x, u, params)
        print(f"u = {u_b:.0f} m/s: mu = {dg['mu']:.3f}, C_T/sigma = {dg['ct_sigma']:.4f}, "
              f"a1s = {dg['a1s'] / _DEG:.2f} deg, b1s = {dg['b1s'] / _DEG:.2f} deg, "
              f"T_M = {dg['thrust']:.0f} N")
        for i in (0, 1, 2, 3, 4, 5, 12):
            s = STATE_SPEC[i]
            print(f"    d{s.name:<6s}/dt = {xd[i]:+10.4f} {s.unit}/s")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="alsr-gym", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command")
    look = sub.add_parser("look", help="print the model's derivatives at Table 1's points")
    look.add_argument("--preset", default="alsr_av", choices=sorted(PRESETS))
    args = parser.parse_args(argv)
    if args.command in (None, "look"):
        if args.command is None:
            args.preset = "alsr_av"
        return _look(args)
    parser.error(f"unknown command {args.command!r}")
    return 2


if __name__ == "__main__":
    sys.exit(main())
