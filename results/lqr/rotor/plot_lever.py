"""The rotor-speed lever's premise and one approach flown with it.

    python results/lqr/rotor/plot_lever.py [--out results/lqr/rotor]

Left: the power-off glide ratio and collective of the trims with the rotor speed held
(the trim solver's paper formulation) at 36, 40 and 44 m/s. Right: validation case 0
at moderate turbulence flown by the LQR + EKF with the shipped guidance, the rotor-speed
reference and the rotor speed against the time. Writes ``rotor_lever.png``.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from alsr_gym.analysis.trim import trim
from alsr_gym.dynamics import StateIdx as S
from alsr_gym.evaluation import evaluate_batch
from alsr_gym.params.presets import alsr_av
from baselines.controller import LQRController


class _Recorder(LQRController):
    """The LQR + EKF, its rotor-speed reference and the true rotor speed kept per step."""

    def __init__(self) -> None:
        super().__init__("ForcedLanding", "ekf")
        self.ref: list[float] = []

    def predict(self, obs, state=None, episode_start=None, deterministic=True):  # type: ignore[override]
        out = super().predict(obs, state, episode_start, deterministic)
        flaring = bool(self._flaring[0])
        self.ref.append(math.nan if flaring else self.nominal_omega + self._omega_off[0])
        return out


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", default="results/lqr/rotor")
    a = p.parse_args()
    params = alsr_av()
    omegas = np.arange(90.0, 116.0, 2.5)
    fig, (ax1, ax3) = plt.subplots(1, 2, figsize=(11, 4.2))
    ax2 = ax1.twinx()
    for speed, style in ((36.0, ":"), (40.0, "-"), (44.0, "--")):
        glides = [trim(params, speed, power_off=True, formulation="paper", rotor_speed=w)
                  for w in omegas]
        ratio = [-1.0 / math.tan(t.flight_path_angle) for t in glides]
        coll = [math.degrees(t.u[4]) for t in glides]
        ax1.plot(omegas, ratio, "C0" + style, label=f"glide ratio, {speed:.0f} m/s")
        ax2.plot(omegas, coll, "C1" + style, label=f"collective, {speed:.0f} m/s")
    ax1.set_xlabel("rotor speed (rad/s)")
    ax1.set_ylabel("power-off glide ratio", color="C0")
    ax2.set_ylabel("collective (deg)", color="C1")
    ax1.axvspan(95, 105, color="0.9", zorder=0)
    ax1.legend(loc="lower left", fontsize=8)
    ax2.legend(loc="upper right", fontsize=8)
    ax1.set_title("power-off trims (shaded: the lever's +-5 rad/s)")
    rec = _Recorder()
    res = evaluate_batch(rec, "ForcedLanding", ["moderate"], 1, split="validation",
                         set_version="v1", record=True)
    states = np.asarray(res[0]["states"])
    t = np.arange(len(states)) * rec.dt
    ax3.plot(t, states[:, S.OMEGA], "C2", label="rotor speed")
    ax3.plot(t[: len(rec.ref)], rec.ref[: len(t)], "k--", label="reference (off in the flare)")
    ax3.set_xlabel("time (s)")
    ax3.set_ylabel("rad/s")
    ax3.set_title(f"validation case 0, moderate: {'landed' if res[0]['success'] else 'missed'}")
    ax3.legend(fontsize=8)
    fig.tight_layout()
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    fig.savefig(out / "rotor_lever.png", dpi=110)
    print(f"wrote {out / 'rotor_lever.png'}")


if __name__ == "__main__":
    main()
