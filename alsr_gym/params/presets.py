"""Named, cited parameter presets of the ALSR AV.

The paper (JGCD 2004) gives the vehicle's layout but almost none of its numbers; MODEL.md
section 5 gives a back-fitted estimate. Every number below says where it came from:

- ``paper``: stated in the paper;
- ``derived``: computed from the paper's figures (e.g. R from mu = 0.22 at 34 m/s);
- ``estimate``: a back-fit or engineering estimate, with the reason;
- ``calibrated``: fitted by :func:`alsr_gym.analysis.calibrate` to the paper's tables.

Two presets, one per inflow model (MODEL.md section 6):

- :func:`alsr_av` with the physical live Glauert inflow;
- :func:`alsr_av_paper` with the fixed hover-value inflow that reproduces the paper's
  unstable phugoid.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from types import MappingProxyType
from typing import Literal

from .components import (
    AircraftParams,
    AirframeParams,
    MassParams,
    ModelOptions,
    PropulsionParams,
    RotorParams,
    TailParams,
)

Provenance = Literal["paper", "derived", "estimate", "calibrated"]


@dataclass(frozen=True)
class Source:
    """Where a preset number came from."""

    kind: Provenance
    note: str


_DEG = math.pi / 180.0

SOURCES = MappingProxyType({
    "rotor.radius": Source("derived", "mu = 0.22 at 34 m/s and 0.34 at 53 m/s, Omega = 100"),
    "rotor.n_blades": Source("paper", "two-bladed rotor/wing"),
    "rotor.chord": Source("estimate", "MODEL.md s.5 back-fit, sigma = 0.108"),
    "rotor.lift_slope": Source("estimate", "thin-aerofoil 2 pi less thickness losses"),
    "rotor.cd0": Source("estimate", "thick elliptical blunt section; MODEL.md s.5"),
    "rotor.cd2": Source("estimate", "drag rise with blade loading (paper: c_d rises with"
                        " collective)"),
    "rotor.lock_number": Source("estimate", "heavy rigid blades; MODEL.md s.5 back-fit"),
    "rotor.polar_inertia": Source("estimate", "from the rotor-speed root; MODEL.md s.5"),
    "rotor.shaft_tilt": Source("paper", "shaft tilted 5 deg aft"),
    "rotor.hub_x": Source("estimate", "hub slightly aft of the c.g. (paper); MODEL.md s.5"),
    "rotor.hub_z": Source("estimate", "MODEL.md s.5 back-fit"),
    "rotor.nominal_speed": Source("paper", "Omega = 100 rad/s at every trim"),
    "rotor.direction": Source("paper", "counter-clockwise seen from above"),
    "airframe.drag_area": Source("estimate", "fuselage + hub + tail, from Table 1's T_prop"),
    "tail.*": Source("estimate", "MODEL.md s.5 back-fit (layout from the paper)"),
    "propulsion.thrust_z": Source("estimate", "thrust line 0.05 m below the c.g."),
    "propulsion.max_thrust": Source("estimate", "Table 1's largest T_prop, 998 N, with margin"),
    "mass.mass": Source("estimate", "thrust ~ weight, 170 lb of fuel; MODEL.md s.5"),
    "mass.i*": Source("estimate", "MODEL.md s.5 back-fit with the hub height"),
    "options.b1s_inflow_factor": Source("estimate", "reproduces Table 1's A1; MODEL.md s.3"),
})


def _base() -> AircraftParams:
    return AircraftParams(
        rotor=RotorParams(
            radius=1.55, n_blades=2, chord=0.262, lift_slope=5.73, cd0=0.033, cd2=0.0,
            lock_number=2.75, polar_inertia=16.6, shaft_tilt=5.0 * _DEG,
            hub_x=-0.17, hub_z=-0.71, nominal_speed=100.0,
        ),
        airframe=AirframeParams(drag_area=0.089),
        tail=TailParams(
            hs_area=0.70, hs_lift_slope=3.5, hs_x=-1.4, hs_z=0.0, hs_incidence=-2.5 * _DEG,
            hs_cd0=0.01, elevon_effectiveness=0.27, elevon_arm=0.5,
            vs_area=1.25, vs_lift_slope=2.5, vs_x=-1.4, vs_z=-0.13, rudder_effectiveness=0.081,
        ),
        propulsion=PropulsionParams(thrust_x=0.0, thrust_z=0.05, max_thrust=1500.0),
        mass=MassParams(mass=306.0, ixx=27.0, iyy=126.0, izz=131.0, ixz=10.0),
        options=ModelOptions(inflow="live", a1s_denominator="printed", b1s_inflow_factor=1.97),
    )


def alsr_av_section5() -> AircraftParams:
    """MODEL.md section 5's back-fit, unchanged (constant c_d, live inflow)."""
    return _base()


def alsr_av() -> AircraftParams:
    """The ALSR AV with the physical live Glauert inflow (default preset)."""
    return _base()


def alsr_av_paper() -> AircraftParams:
    """The ALSR AV with the paper's fixed hover-value inflow (reproduces Table 2)."""
    p = _base()
    return replace(p, options=replace(p.options, inflow="paper"))


PRESETS = MappingProxyType({
    "alsr_av": alsr_av,
    "alsr_av_paper": alsr_av_paper,
    "alsr_av_section5": alsr_av_section5,
})


def preset(name: str) -> AircraftParams:
    """Return the preset called ``name`` (one of :data:`PRESETS`)."""
    try:
        return PRESETS[name]()
    except KeyError:
        raise ValueError(f"unknown preset {name!r}; choose one of {sorted(PRESETS)}") from None
