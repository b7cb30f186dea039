"""The paper's Tables 1-3 reproduced by the calibrated ``paper`` preset.

Tolerances (from the issue, not loosened): every Table 1 angle within 0.5 deg and T_prop
within 3 %; every Table 2 eigenvalue within 10 % of its magnitude,
|lambda_model - lambda_paper| <= 0.1 |lambda_paper|, with the paper's stability (the
phugoid and the spiral unstable). Table 3 is checked to follow from Table 2.
"""

import math

import pytest

from alsr_gym.analysis import characteristics, linearize, modes, trim
from alsr_gym.analysis.paper import TABLE1, TABLE2, TABLE2_AIRSPEED, TABLE2_ZETA_WN, TABLE3
from alsr_gym.params import AircraftParams

DEG = math.pi / 180
ANGLE_TOL_DEG = 0.5
THRUST_TOL = 0.03
EIG_TOL = 0.10


@pytest.mark.parametrize("row", TABLE1, ids=lambda r: f"u={r.u:g}")
def test_table1_trim(paper_params: AircraftParams, row) -> None:  # type: ignore[no-untyped-def]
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
def paper_modes(paper_params: AircraftParams):  # type: ignore[no-untyped-def]
    tr = trim(paper_params, TABLE2_AIRSPEED)
    return modes(linearize(tr.x, tr.u, paper_params))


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


def test_live_inflow_preset_trims_like_the_paper(params: AircraftParams) -> None:
    """The physical variant meets Table 1 too; its phugoid is stable (docs/model.md)."""
    for row in TABLE1:
        tr = trim(params, row.airspeed)
        assert tr.success
        assert abs(tr.u[4] / DEG - row.theta0_deg) <= ANGLE_TOL_DEG
        assert tr.u[3] == pytest.approx(row.t_prop, rel=THRUST_TOL)
    tr = trim(params, TABLE2_AIRSPEED)
    ma = modes(linearize(tr.x, tr.u, params))
    assert ma["phugoid"].stable
