"""The live explorer's sampled-loop mode (issue 11, item 8): the same PID in the zero-order-hold loop."""

from __future__ import annotations

import numpy as np
import pytest

from coursekit.design import explorer
from coursekit.sim.poles import loop_poles
from coursekit.views import explorer_live as el


def _model(version: str):  # type: ignore[no-untyped-def]
    return next(m for m in explorer.models() if m.version == version)


@pytest.mark.parametrize("version", ["published", "corrected"])
def test_sampled_mode_reports_the_loop_poles_of_the_thesis_pid_at_5_ms(version: str) -> None:
    m = _model(version)
    box = el.root_locus_explorer(m)
    box._coursekit_sample.value = 0.005
    state = explorer.state_for(m)
    radius = float(np.ravel(loop_poles(m.tf, state.pid_gains, 0.005).radius)[0])
    assert radius > 1.0                                   # chapter 6: unstable on both plants
    assert f"{radius:.4f}" in box._coursekit_message.value and "UNSTABLE" in box._coursekit_message.value
    line = box._coursekit_figure.artists["sampled"]
    assert len(line.get_xdata()) == len(box._coursekit_figure.sampled.t) > 10
    box._coursekit_sample.value = None                    # back to the continuous loop only
    assert len(line.get_xdata()) == 0 and "sampled at" not in box._coursekit_message.value


def test_sampled_view_of_a_stable_loop_settles_like_the_continuous_one() -> None:
    m = _model("printed")                                 # the propeller: stable at 5 ms
    state = explorer.state_for(m)
    sv = el.sampled_view(m, state, 0.005)
    assert sv.stable and sv.radius < 1.0
    final_cont = float(np.nanmean(state.y[-20:]))
    assert float(np.mean(sv.y[-20:])) == pytest.approx(final_cont, abs=0.02)


def test_sampled_view_rejects_a_bad_sample_time() -> None:
    m = _model("printed")
    with pytest.raises(ValueError, match="sample_time"):
        el.sampled_view(m, explorer.state_for(m), 0.0)
