"""The paper's published numbers reproduced by the ``paper`` presets.

Tolerances (from the issue, not loosened): every Table 1 angle within 0.5 deg and T_prop
within 3 %; every Table 2 eigenvalue within 10 % of its magnitude,
|lambda_model - lambda_paper| <= 0.1 |lambda_paper|, with the paper's stability (the
phugoid and the spiral unstable); Tables 4-6 within 10 %, the 34 m/s elevator within
15 %, the Fig. 2 signs. Table 3 is checked to follow from Table 2.

``alsr_av_paper_v0`` (fitted to Tables 1-2 only) meets Tables 1-2 entirely. The v1
``alsr_av_paper`` (every physics option, physical constraints) meets everything except
the entries of :data:`KNOWN_MISSES_V1`, each asserted outside its tolerance and inside a
ceiling, so that both a regression and an improvement make the test fail and get read.
"""

import math
from dataclasses import replace

import numpy as np
import pytest

from alsr_gym.analysis import characteristics, linearize, modes, trim
from alsr_gym.analysis.calibrate import fig2_response
from alsr_gym.analysis.paper import (
    CONTROL_TABLE,
    ELEVATOR_34,
    FIG2_SIGNS,
    TABLE1,
    TABLE2,
    TABLE2_AIRSPEED,
    TABLE2_ZETA_WN,
    TABLE3,
)
from alsr_gym.analysis.sweeps import control_effectiveness
from alsr_gym.params import AircraftParams, alsr_av_paper_v0

DEG = math.pi / 180
ANGLE_TOL_DEG = 0.5
THRUST_TOL = 0.03
EIG_TOL = 0.10
CONTROL_TOL = 0.10
ELEVATOR_TOL = 0.15

# v1 paper preset, outside tolerance (results/calibration/paper.txt): measured
# trim34 theta -0.72 deg, trim75 theta_0 -0.61 deg, phugoid 11.9 % (frequency 0.280
# against 0.314 rad/s: kappa_i and J at their physical bounds, docs/model.md)
KNOWN_MISSES_V1 = {"trim34.theta": 0.80, "trim75.theta_0": 0.70, "eig.phugoid": 0.13}


@pytest.fixture(scope="module")
def paper_v0() -> AircraftParams:
    return alsr_av_paper_v0()


@pytest.mark.parametrize("row", TABLE1, ids=lambda r: f"u={r.u:g}")
def test_table1_trim_v0(paper_v0: AircraftParams, row) -> None:  # type: ignore[no-untyped-def]
    paper_params = paper_v0
    tr = trim(paper_params, row.airspeed)
    assert tr.success, tr.message
    got = {
        "theta": tr.x[10] / DEG,
        "theta_0": tr.u[4] / DEG,
        "A1": tr.u[5] / DEG,
        "B1": tr.u[6] / DEG,
    }
    want = {"theta": row.theta_deg, "theta_0": row.theta0_deg, "A1": row.a1_deg, "B1": row.b1_deg}
    diff = {k: got[k] - want[k] for k in got}
    assert all(abs(d) <= ANGLE_TOL_DEG for d in diff.values()), "angles off by (deg): " + ", ".join(
        f"{k} {v:+.3f}" for k, v in diff.items()
    )
    assert tr.u[3] == pytest.approx(row.t_prop, rel=THRUST_TOL)


@pytest.fixture(scope="module")
def paper_modes(paper_v0: AircraftParams):  # type: ignore[no-untyped-def]
    tr = trim(paper_v0, TABLE2_AIRSPEED)
    return modes(linearize(tr.x, tr.u, paper_v0))


@pytest.mark.parametrize("name", list(TABLE2))
def test_table2_eigenvalues(paper_modes, name: str) -> None:  # type: ignore[no-untyped-def]
    want = TABLE2[name]
    got = paper_modes[name].eigenvalue
    err = abs(got - want) / abs(want)
    assert err <= EIG_TOL, f"{name}: model {got:.4f}, paper {want:.4f}, error {100 * err:.1f} %"
    assert (got.real > 0) == (want.real > 0), f"{name}: wrong stability"


def test_phugoid_and_spiral_unstable_the_rest_stable(paper_modes) -> None:  # type: ignore[no-untyped-def]
    unstable = {n for n, m in paper_modes.modes.items() if not m.stable}
    assert unstable == {"phugoid", "spiral"}


@pytest.mark.parametrize("name", list(TABLE2))
def test_table3_follows_from_table2(name: str) -> None:
    """The published zeta, omega_n, period and time to half/double from the eigenvalue.

    Table 2 prints eigenvalues to 4 decimals, so a real part of 0.0049 carries up to
    1 % rounding; times and cycles are compared within that rounding plus 0.2 %.
    """
    zeta, wn, period, t_half, cycles = characteristics(TABLE2[name])
    z_p, wn_p = TABLE2_ZETA_WN[name]
    assert zeta == pytest.approx(z_p, abs=2e-3)
    assert wn == pytest.approx(wn_p, rel=2e-3)
    per_p, t_p, n_p = TABLE3[name]
    rounding = 0.5e-4 / abs(TABLE2[name].real) + 2e-3
    assert t_half == pytest.approx(t_p, rel=rounding)
    if not math.isnan(per_p):
        assert period == pytest.approx(per_p, rel=2e-3)
        assert cycles == pytest.approx(n_p, rel=rounding + 3e-3)


def _within(key: str, err: float, tol: float) -> None:
    """Within tolerance, or a known miss outside it but under its ceiling."""
    if key in KNOWN_MISSES_V1:
        assert tol < abs(err) <= KNOWN_MISSES_V1[key], f"{key}: {err:+.4f} (known miss)"
    else:
        assert abs(err) <= tol, f"{key}: {err:+.4f} outside {tol}"


@pytest.mark.parametrize("row", TABLE1, ids=lambda r: f"u={r.u:g}")
def test_v1_table1(paper_params: AircraftParams, row) -> None:  # type: ignore[no-untyped-def]
    tr = trim(paper_params, row.airspeed).raise_if_failed()
    v = round(row.u)
    for key, got, want in (
        ("theta", tr.x[10] / DEG, row.theta_deg),
        ("theta_0", tr.u[4] / DEG, row.theta0_deg),
        ("A1", tr.u[5] / DEG, row.a1_deg),
        ("B1", tr.u[6] / DEG, row.b1_deg),
    ):
        _within(f"trim{v}.{key}", got - want, ANGLE_TOL_DEG)
    _within(f"trim{v}.T_prop", tr.u[3] / row.t_prop - 1.0, THRUST_TOL)


def test_v1_table2_with_the_papers_stability(paper_params: AircraftParams) -> None:
    tr = trim(paper_params, TABLE2_AIRSPEED)
    ma = modes(linearize(tr.x, tr.u, paper_params))
    for name, want in TABLE2.items():
        got = ma[name].eigenvalue
        _within(f"eig.{name}", abs(got - want) / abs(want), EIG_TOL)
        assert (got.real > 0) == (want.real > 0), f"{name}: wrong stability ({got:.4f})"


def test_v1_tables_4_to_6_elevator_and_fig2(paper_params: AircraftParams) -> None:
    for row, crow, sign in zip(TABLE1, CONTROL_TABLE, FIG2_SIGNS, strict=True):
        tr = trim(paper_params, row.airspeed).raise_if_failed()
        ce = control_effectiveness(linearize(tr.x, tr.u, paper_params))
        for key, want in (
            ("dp/dA1", crow.dp_da1),
            ("dq/dB1", crow.dq_db1),
            ("dr/drudder", crow.dr_drudder),
        ):
            assert abs(ce[key] / want - 1.0) <= CONTROL_TOL, f"{row.u:g} m/s {key}: {ce[key]}"
        if crow is CONTROL_TABLE[0]:
            assert abs(ce["dq/d(elevator)"] / ELEVATOR_34 - 1.0) <= ELEVATOR_TOL
        d_omega = fig2_response(paper_params, tr)[-1]
        assert np.sign(d_omega) == sign, f"Fig. 2 at {row.u:g} m/s: dOmega {d_omega:+.4f}"


def test_live_preset_trims_like_the_paper_but_for_the_side_force(params: AircraftParams) -> None:
    """The physical v1 preset: Table 1's collective and thrust within tolerance, a stable
    phugoid (live inflow), and Table 1's lateral cyclic missed by the rotor side force:
    the model's A1 is 1.2-1.9 deg less negative than the paper's at every speed, and
    switching the side force off moves it back by more than 1 deg (measured 1.4-1.7)."""
    no_side = replace(params, options=replace(params.options, rotor_side_force=False))
    for row in TABLE1:
        tr = trim(params, row.airspeed).raise_if_failed()
        assert abs(tr.u[4] / DEG - row.theta0_deg) <= ANGLE_TOL_DEG
        assert tr.u[3] == pytest.approx(row.t_prop, rel=THRUST_TOL)
        a1_miss = tr.u[5] / DEG - row.a1_deg
        assert 1.2 <= a1_miss <= 1.9
        tr0 = trim(no_side, row.airspeed).raise_if_failed()
        assert tr.u[5] / DEG - tr0.u[5] / DEG > 1.0
    tr = trim(params, TABLE2_AIRSPEED)
    ma = modes(linearize(tr.x, tr.u, params))
    assert ma["phugoid"].stable
