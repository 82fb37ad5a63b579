"""Symbolic models of the course's plants (SymPy).

:mod:`coursekit.models.twip`
    the two-wheeled inverted pendulum of cintra2021: Newton-Euler equations of
    each body, the nonlinear equations of motion, their linearization, the
    Laplace-domain equations and the transfer functions, each step labelled
    with the source equation it corresponds to.
:mod:`coursekit.models.twip_lagrange`
    an independent derivation of the same equations of motion by Lagrange's
    equations with :mod:`sympy.physics.mechanics`.
:mod:`coursekit.models.twip_nonlinear`
    the tilt dynamics under a kinematic wheel input, with a push (the twin's body).
:mod:`coursekit.models.twip_statespace`
    the robot's state-space models (wheel-acceleration and wheel-rate inputs),
    linearized in SymPy, with controllability and observability.
:mod:`coursekit.models.symbolic`
    helpers shared by the models (equation equivalence, Laplace transform of
    equations with zero initial conditions).
"""
