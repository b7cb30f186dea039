"""Vehicle parameters: frozen, validated dataclasses and named, cited presets."""

from .components import (
    AircraftParams,
    AirframeParams,
    MassParams,
    ModelOptions,
    PropulsionParams,
    RotorParams,
    TailParams,
)
from .layout import N_PARAMS, P, pack
from .presets import (
    PRESETS,
    SOURCES,
    Source,
    alsr_av,
    alsr_av_paper,
    alsr_av_paper_v0,
    alsr_av_section5,
    alsr_av_v0,
    preset,
)

__all__ = [
    "N_PARAMS",
    "PRESETS",
    "SOURCES",
    "AircraftParams",
    "AirframeParams",
    "MassParams",
    "ModelOptions",
    "P",
    "PropulsionParams",
    "RotorParams",
    "Source",
    "TailParams",
    "alsr_av",
    "alsr_av_paper",
    "alsr_av_paper_v0",
    "alsr_av_section5",
    "alsr_av_v0",
    "pack",
    "preset",
]
