"""Every bad input of the catalogue (``probes.py``) gets a clear error; every valid value
at a boundary is accepted."""

from __future__ import annotations

from pathlib import Path

import pytest

pytest.importorskip("stable_baselines3")

from . import probes as P

PROBES = P.probes()
ACCEPTS = P.accepts()


@pytest.fixture(scope="module")
def fx(tmp_path_factory: pytest.TempPathFactory) -> P.Fixtures:
    return P.build(Path(tmp_path_factory.mktemp("probes")))


@pytest.mark.parametrize("probe", PROBES, ids=[p.name for p in PROBES])
def test_bad_input_gets_a_clear_error(probe: P.Probe, fx: P.Fixtures) -> None:
    outcome, msg = P.run_probe(probe, fx)
    assert outcome == "clear", f"{outcome}: {msg!r} (want {probe.match!r})"


@pytest.mark.parametrize("case", ACCEPTS, ids=[a.name for a in ACCEPTS])
def test_valid_boundary_value_is_accepted(case: P.Accept, fx: P.Fixtures) -> None:
    outcome, msg = P.run_accept(case, fx)
    assert outcome == "accepted", msg


def test_the_probe_harness_tells_silent_from_clear(fx: P.Fixtures) -> None:
    """The classification itself: a probe that raises nothing is silent, one with the
    wrong message unclear, one that raises an unexpected type wrong."""
    assert P.run_probe(P.Probe("nothing", lambda fx: None, "x"), fx)[0] == "silent"
    assert P.run_probe(P.Probe("other", lambda fx: int("z"), "nomatch"), fx)[0] == "unclear"

    def boom(fx: P.Fixtures) -> None:
        raise KeyError("k")

    assert P.run_probe(P.Probe("boom", boom, "k"), fx)[0] == "wrong"
