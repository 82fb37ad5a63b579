"""Chapter 1's identification lab figure: the noisy swing with its peaks, the noisy step with its first peak.

The data come from :mod:`coursekit.studies.identification`; this module only draws them.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from coursekit.studies.identification import (
    StepLab,
    SwingLab,
    refined_peaks,
    rising_zero_crossings,
    step_lab,
    swing_lab,
)
from coursekit.views.figures import style

__all__ = ["identification_figure"]

_FONT = style.MIN_FONT_PT


def identification_figure(swing: SwingLab | None = None, step: StepLab | None = None,
                          swing_window: float = 4.0) -> Any:
    """Two panels: (a) one seed's gyro record of the swing, its peaks (dots) and the damped
    period between two rising zero crossings; (b) one seed's noisy step of the propeller arm,
    the final value, the three peaks the decrement uses and the first peak's time."""
    import matplotlib.pyplot as plt

    swing = swing or swing_lab()
    step = step or step_lab()
    if swing_window <= 0 or not math.isfinite(swing_window):
        raise ValueError(f"swing_window must be a positive number of seconds, got {swing_window!r}")
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=style.figsize(2, height_in=6.3), layout="constrained")

    # (a) the swing
    keep = swing.t <= swing_window
    t, y = swing.t[keep], np.degrees(swing.reading[keep])
    ax1.plot(t, y, color="0.35", lw=1.0, label="gyro reading, every 5 ms")
    pk = swing.peak_times <= swing_window
    ax1.plot(swing.peak_times[pk], np.degrees(swing.peak_heights[pk]), "o", color="tab:red", ms=5,
             label="peaks $x_k$")
    crossings = rising_zero_crossings(swing.t, swing.reading)
    c0, c1 = crossings[1], crossings[2]
    top = float(np.max(y))
    ax1.annotate("", xy=(c1, -1.25 * top), xytext=(c0, -1.25 * top),
                 arrowprops=dict(arrowstyle="<->", color="tab:blue", lw=1.2))
    ax1.text(0.5 * (c0 + c1), -1.42 * top, r"$T_d$", color="tab:blue", ha="center", va="top", fontsize=_FONT)
    ax1.plot([c0, c1], [0.0, 0.0], "|", color="tab:blue", ms=12, mew=1.5)
    ax1.set_ylim(-1.75 * top, 1.7 * top)
    ax1.set_xlim(0.0, swing_window)
    ax1.set_xlabel("time after release (s)", fontsize=_FONT)
    ax1.set_ylabel("swing rate (deg/s)", fontsize=_FONT)
    ax1.set_title(f"(a) the chassis hung by its axle, released at {swing.release_deg:.0f}°",
                  fontsize=_FONT + 1, loc="left")
    ax1.legend(loc="upper right", fontsize=_FONT, ncols=2, frameon=False)
    ax1.tick_params(labelsize=_FONT)

    # (b) the propeller's step
    t2 = step.t
    ax2.plot(t2, np.degrees(step.reading), ".", color="0.55", ms=2.5, label="reading, every 20 ms")
    ax2.plot(t2, np.degrees(step.clean), color="tab:green", lw=1.0, label="the identified model")
    est = step.estimates[0]
    final = math.degrees(est.final)
    ax2.axhline(final, color="tab:purple", lw=1.0, ls="--", label=r"final value $\theta_\infty$")
    x = step.reading - est.final
    hw = max(1, int(round(0.25 / float(np.median(np.diff(t2))))))
    pt, ph = refined_peaks(t2, x, half_window=hw, min_height=0.15 * float(np.max(x)), min_spacing=0.5)
    ax2.plot(pt[:3], np.degrees(ph[:3] + est.final), "o", color="tab:red", ms=5,
             label="peaks the decrement uses")
    ax2.axvline(est.first_peak_time, color="tab:orange", lw=1.0, ls=":")
    ax2.text(est.first_peak_time + 0.12, 0.25 * final, r"first peak, $t_p$", color="tab:orange",
             fontsize=_FONT, va="center")
    ax2.set_xlim(0.0, 10.0)
    ax2.set_ylim(-0.15 * final, 1.95 * final)
    ax2.set_xlabel("time after the step (s)", fontsize=_FONT)
    ax2.set_ylabel("arm angle (deg)", fontsize=_FONT)
    ax2.set_title("(b) the propeller arm, one volt applied at t = 0", fontsize=_FONT + 1, loc="left")
    ax2.legend(loc="upper center", bbox_to_anchor=(0.5, -0.2), fontsize=_FONT, ncols=2, frameon=False)
    ax2.tick_params(labelsize=_FONT)
    return fig
