"""ISA against the published US Standard Atmosphere 1976 table (geometric altitude)."""

import numpy as np
import pytest

from alsr_gym.dynamics import isa

# altitude (m), temperature (K), pressure (Pa), density (kg/m^3): USSA 1976 tables
TABLE = [
    (0.0, 288.150, 101325.0, 1.2250),
    (1000.0, 281.651, 89876.0, 1.1117),
    (5000.0, 255.676, 54048.0, 0.73643),
    (10000.0, 223.252, 26500.0, 0.41351),
    (15000.0, 216.650, 12111.0, 0.19476),
    (20000.0, 216.650, 5529.3, 0.088910),
]


@pytest.mark.parametrize(("h", "t", "p", "rho"), TABLE)
def test_isa_matches_published_table(h: float, t: float, p: float, rho: float) -> None:
    atm = isa(h)
    assert atm.temperature == pytest.approx(t, abs=0.01)
    assert atm.pressure == pytest.approx(p, rel=2e-4)
    assert atm.density == pytest.approx(rho, rel=3e-4)


def test_isa_speed_of_sound_sea_level() -> None:
    assert isa(0.0).speed_of_sound == pytest.approx(340.294, abs=0.01)


def test_isa_is_vectorised() -> None:
    h = np.array([[0.0, 1000.0], [5000.0, 10000.0]])
    atm = isa(h)
    assert atm.density.shape == (2, 2)
    assert atm.density[1, 0] == pytest.approx(isa(5000.0).density)


@pytest.mark.parametrize("h", [np.nan, np.inf, -1000.0, 25000.0])
def test_isa_rejects_bad_altitude(h: float) -> None:
    with pytest.raises(ValueError, match="altitude"):
        isa(h)
