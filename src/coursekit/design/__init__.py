"""Controller design, one module per method.

:mod:`coursekit.design.specs`             design pole from overshoot and settling time
:mod:`coursekit.design.rootlocus`         angle and magnitude conditions, zero placement, PD/PI/PID
:mod:`coursekit.design.pid`               THE PID: parallel form, continuous and discrete, limits,
                                          anti-windup, derivative filter, the firmware's quirks
:mod:`coursekit.design.discretization`    the discrete PID's difference equation derived with SymPy,
                                          checked against cintra2021 Eqs. (90)-(102)
:mod:`coursekit.design.loops`             the plant ``b0/(s^2 + a1 s + a0)``, unity feedback, target poles
:mod:`coursekit.design.stability`         Routh array, ultimate gain, the proportional loop
:mod:`coursekit.design.ziegler_nichols`   Ziegler-Nichols ultimate-gain tuning
:mod:`coursekit.design.pole_placement`    PID by pole placement and by pole cancellation, design poles
:mod:`coursekit.design.frequency`         stability margins, PID by frequency response
:mod:`coursekit.design.leadlag`           the lead-lag compensator, lead-lag by pole placement
:mod:`coursekit.design.state_feedback`    controllability, Ackermann, reference gain, integral action
:mod:`coursekit.design.lqr`               pole placement, continuous and discrete LQR, Kalman filter and
                                          observer (current form), integral augmentation; the robot's example
:mod:`coursekit.design.redesign`          the Section 5.3 method on the corrected robot with a derivative
                                          filter, its sampled-loop check, the steady-state error proof
:mod:`coursekit.design.pid_forms`         the PID's forms of cintra2021 Eqs. (1)-(4) and (70), derived
:mod:`coursekit.design.explorer`          the root-locus explorer's pure update (one slider move) on a plant model
:mod:`coursekit.design.explorer_locus`    its loop polynomials, adaptive gain grid and requirement region
"""
