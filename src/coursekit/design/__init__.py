"""Controller design.

:mod:`coursekit.design.specs`      design pole from overshoot and settling time
:mod:`coursekit.design.rootlocus`  angle and magnitude conditions, zero placement, PD/PI/PID
:mod:`coursekit.design.tuning`     Ziegler-Nichols, pole placement, lead-lag, state feedback,
                                   frequency-response margins
"""
