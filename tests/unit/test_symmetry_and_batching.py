"""Mirror symmetry, batched against looped evaluation, and finiteness over the envelope."""

from dataclasses import replace

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from alsr_gym.dynamics import CONTROL_SPEC, STATE_SPEC, derivatives, diagnostics
from alsr_gym.dynamics import ControlIdx as C
from alsr_gym.dynamics import StateIdx as S
from alsr_gym.params import AircraftParams

from ..conftest import DEG, table1_controls, table1_state

_LATERAL = [S.V, S.P, S.R, S.YE, S.PHI, S.PSI]


def mirror_state(x: np.ndarray) -> np.ndarray:
    m = x.copy()
    m[..., _LATERAL] *= -1
    return m


def mirror_controls(u: np.ndarray) -> np.ndarray:
    m = u.copy()
    m[..., C.RUDDER] *= -1
    m[..., C.A1] *= -1
    m[..., C.ELEVON_L], m[..., C.ELEVON_R] = u[..., C.ELEVON_R], u[..., C.ELEVON_L]
    return m


def _asymmetric_case() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    x = table1_state()
    x[[S.V, S.P, S.Q, S.R]] = [3.0, 0.2, -0.1, 0.15]
    x[[S.YE, S.PHI, S.PSI]] = [12.0, 0.3, 0.4]
    u = table1_controls()
    u[[C.RUDDER, C.ELEVON_L, C.ELEVON_R]] = [5 * DEG, 3 * DEG, -2 * DEG]
    return x, u, np.array([2.0, -3.0, 0.5])


def test_mirrored_aircraft_gives_mirrored_derivatives(params: AircraftParams) -> None:
    """The mirror image of a counter-clockwise rotor is a clockwise one."""
    x, u, wind = _asymmetric_case()
    mirrored = replace(params, rotor=replace(params.rotor, direction=-1))
    xd = derivatives(x, u, params, wind)
    xd_m = derivatives(mirror_state(x), mirror_controls(u), mirrored, wind * [1, -1, 1])
    np.testing.assert_allclose(xd_m, mirror_state(xd), rtol=1e-12, atol=1e-12)
    b1s = diagnostics(x, u, params, wind)["b1s"]
    b1s_m = diagnostics(mirror_state(x), mirror_controls(u), mirrored, wind * [1, -1, 1])["b1s"]
    assert b1s_m == -b1s


def test_rotor_handedness_breaks_the_mirror(params: AircraftParams) -> None:
    """Without flipping the rotor, the mirror must fail: the test above can fail."""
    x, u, wind = _asymmetric_case()
    xd = derivatives(x, u, params, wind)
    xd_m = derivatives(mirror_state(x), mirror_controls(u), params, wind * [1, -1, 1])
    assert np.max(np.abs(xd_m - mirror_state(xd))) > 1e-3


def _random_batch(n: int, seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    x = np.tile(table1_state(), (n, 1))
    x[:, :6] += rng.normal(0, [8, 4, 4, 0.3, 0.3, 0.3], (n, 6))
    x[:, S.PHI : S.PSI + 1] += rng.normal(0, 0.3, (n, 3))
    x[:, S.OMEGA] += rng.normal(0, 15, n)
    u = np.tile(table1_controls(), (n, 1)) + rng.normal(0, 2 * DEG, (n, 7))
    u[:, C.THRUST] = rng.uniform(0, 1200, n)
    wind = rng.normal(0, 3, (n, 3))
    return x, u, wind


def test_batched_equals_looped(params: AircraftParams) -> None:
    for n in (7, 300):  # serial and threaded paths
        x, u, wind = _random_batch(n, n)
        batched = derivatives(x, u, params, wind)
        looped = np.array([derivatives(x[i], u[i], params, wind[i]) for i in range(n)])
        np.testing.assert_allclose(batched, looped, rtol=1e-12, atol=1e-12)


def test_controls_and_wind_broadcast(params: AircraftParams) -> None:
    x, _, _ = _random_batch(5, 1)
    u = table1_controls()
    np.testing.assert_array_equal(
        derivatives(x, u, params, [1.0, 2.0, 0.0]),
        derivatives(x, np.tile(u, (5, 1)), params, np.tile([1.0, 2.0, 0.0], (5, 1))),
    )


def _spec_strategy(spec, idx, lo_override=None, hi_override=None):  # type: ignore[no-untyped-def]
    s = spec[idx]
    lo = s.low if lo_override is None else lo_override
    hi = s.high if hi_override is None else hi_override
    return st.floats(lo, hi, allow_nan=False)


_STATE_BOUNDS = {S.THETA: (-85 * DEG, 85 * DEG), S.U: (-20.0, 120.0)}


@settings(max_examples=300, deadline=None)
@given(
    xs=st.tuples(
        *[_spec_strategy(STATE_SPEC, i, *_STATE_BOUNDS.get(S(i), (None, None))) for i in range(13)]
    ),
    us=st.tuples(*[_spec_strategy(CONTROL_SPEC, i) for i in range(7)]),
    wind=st.tuples(*[st.floats(-20, 20) for _ in range(3)]),
)
def test_derivatives_finite_over_envelope(params: AircraftParams, xs, us, wind) -> None:  # type: ignore[no-untyped-def]
    xd = derivatives(np.array(xs), np.array(us), params, np.array(wind))
    assert np.all(np.isfinite(xd))


@settings(max_examples=200, deadline=None)
@given(
    speed=st.floats(25.0, 85.0),
    alpha=st.floats(-5 * DEG, 20 * DEG),
    omega=st.floats(70.0, 130.0),
    th0=st.floats(2 * DEG, 12 * DEG),
    b1=st.floats(-10 * DEG, 10 * DEG),
    q=st.floats(-0.5, 0.5),
)
def test_inflow_converges_in_the_flight_envelope(params, speed, alpha, omega, th0, b1, q):  # type: ignore[no-untyped-def]
    x = table1_state()
    x[S.U], x[S.W], x[S.OMEGA], x[S.Q] = speed * np.cos(alpha), speed * np.sin(alpha), omega, q
    u = table1_controls()
    u[C.THETA0], u[C.B1] = th0, b1
    for p in (params, replace(params, options=replace(params.options, inflow="paper"))):
        assert diagnostics(x, u, p)["converged"] == 1.0


def test_derivatives_without_diagnostics_are_the_kernels_with_them() -> None:
    """``derivatives`` runs the kernel with its diagnostics off (they cost about seven
    times the derivatives); the derivatives must be the bits the diagnostics kernel
    writes beside them, on both presets' rotors (the stall table's included) and on the
    serial and threaded loops, or the analysis and the estimators would see another model."""
    from alsr_gym.dynamics import kernel
    from alsr_gym.dynamics.model import PARALLEL_THRESHOLD
    from alsr_gym.dynamics.stall import table_for
    from alsr_gym.params import preset

    rng = np.random.default_rng(7)
    for name in ("alsr_av", "alsr_av_stall"):
        p = preset(name)
        for n in (5, PARALLEL_THRESHOLD + 3):
            x = np.tile(table1_state(), (n, 1))
            x[:, :6] += rng.normal(0.0, [8, 4, 6, 0.5, 0.5, 0.5], (n, 6))
            x[:, 9:12] += rng.normal(0.0, 0.4, (n, 3))
            x[:, 12] *= rng.uniform(0.5, 1.3, n)
            u = np.tile(table1_controls(), (n, 1)) + rng.normal(0.0, 0.05, (n, 7))
            wind = rng.normal(0.0, 3.0, (n, 3))
            want = np.empty_like(x)
            diag = np.empty((n, kernel.N_DIAG))
            kernel.derivatives_batch(x, u, wind, p.packed, table_for(p), want, diag)
            assert np.array_equal(derivatives(x, u, p, wind), want), (name, n)
            # and the test can fail: the diagnostics were computed (and differ by row)
            assert np.ptp(diag[:, kernel.D.ALPHA_MAX]) > 0
