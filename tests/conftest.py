"""Shared fixtures: presets, a near-trim state at 53 m/s, and aerodynamics-off parameters."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from alsr_gym.dynamics import StateIdx as S
from alsr_gym.params import AircraftParams, alsr_av, alsr_av_paper

DEG = math.pi / 180.0


@pytest.fixture(scope="session")
def params() -> AircraftParams:
    return alsr_av()


@pytest.fixture(scope="session")
def paper_params() -> AircraftParams:
    return alsr_av_paper()


@pytest.fixture(scope="session")
def aero_off(params: AircraftParams) -> AircraftParams:
    """No fuselage, tail or fin aerodynamics; run with Omega = 0 so the rotor is stalled."""
    return replace(
        params,
        airframe=replace(params.airframe, drag_area=0.0),
        tail=replace(params.tail, hs_area=0.0, vs_area=0.0),
    )


def table1_state(u_body: float = 53.0, w_body: float = 1.32, theta_deg: float = 1.43) -> np.ndarray:
    x = np.zeros(13)
    x[S.U], x[S.W], x[S.THETA], x[S.OMEGA] = u_body, w_body, theta_deg * DEG, 100.0
    return x


def table1_controls(
    t_prop: float = 715.43, th0: float = 7.28, a1: float = -2.29, b1: float = 2.95
) -> np.ndarray:
    return np.array([0.0, 0.0, 0.0, t_prop, th0 * DEG, a1 * DEG, b1 * DEG])
