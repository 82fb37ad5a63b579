"""A second, independent derivation of the robot's equations of motion.

Lagrange's equations with :mod:`sympy.physics.mechanics`: no free-body
diagrams, no internal forces, only the kinetic and potential energies of the two
bodies and the virtual work of the motor torque. If this agrees with the
Newton-Euler derivation of :mod:`coursekit.models.twip`, both are very likely
right; where the thesis's printed equations differ from both, the thesis is.

Model: generalized coordinates ``x`` (axle position) and ``theta_p`` (tilt,
clockwise-positive as in the thesis). The two wheels are lumped into one body
of mass ``2 m_r`` and inertia ``2 J_r`` that rolls without slipping
(``theta_r = x / R``). Each motor applies ``T_r`` to its wheel and ``-T_r`` to
the chassis (its stator): the torque acts between the two bodies, so its virtual
work is ``2 T_r (delta theta_r - delta theta_p)``.
"""

from __future__ import annotations

from functools import lru_cache

import sympy as sp
import sympy.physics.mechanics as me

from coursekit.models import twip
from coursekit.models.diskcache import disk_cached

__all__ = ["equations_of_motion", "accelerations"]


@lru_cache(maxsize=1)
@disk_cached
def _lagrange() -> tuple[list[sp.Expr], dict[sp.Basic, sp.Basic]]:
    q_x, q_th = me.dynamicsymbols("x theta_p")
    torque = me.dynamicsymbols("T_r")
    t_me = me.dynamicsymbols._t
    g, m_p, m_r, R, l, J_p, J_r = twip.PARAMETERS

    N = me.ReferenceFrame("N")
    O = me.Point("O")
    O.set_vel(N, 0)
    axle = O.locatenew("A", q_x * N.x)
    axle.set_vel(N, q_x.diff(t_me) * N.x)

    chassis_frame = me.ReferenceFrame("B")
    chassis_frame.orient_axis(N, N.z, -q_th)  # clockwise tilt
    wheel_frame = me.ReferenceFrame("W")
    wheel_frame.orient_axis(N, N.z, -q_x / R)  # rolling without slip, clockwise

    com = axle.locatenew("G", l * chassis_frame.y)  # (x + l sin th, l cos th)
    com.v2pt_theory(axle, N, chassis_frame)

    chassis = me.RigidBody("chassis", com, chassis_frame, m_p,
                           (me.inertia(chassis_frame, 0, 0, J_p), com))
    wheels = me.RigidBody("wheels", axle, wheel_frame, 2 * m_r,
                          (me.inertia(wheel_frame, 0, 0, 2 * J_r), axle))
    chassis.potential_energy = m_p * g * com.pos_from(O).dot(N.y)
    wheels.potential_energy = 0

    lagrangian = me.Lagrangian(N, chassis, wheels)
    # clockwise torque 2 T_r on the wheels, its reaction on the chassis
    forces = [(wheel_frame, -2 * torque * N.z), (chassis_frame, 2 * torque * N.z)]
    method = me.LagrangesMethod(lagrangian, [q_x, q_th], forcelist=forces, frame=N)
    eqs = list(method.form_lagranges_equations())
    to_course = {q_x: twip.x, q_th: twip.theta, torque: twip.T_r}
    return eqs, to_course


def equations_of_motion() -> tuple[sp.Eq, sp.Eq]:
    """Lagrange's equations for ``x`` and ``theta_p`` (in :mod:`twip`'s symbols),
    each as ``expression = 0``."""
    eqs, to_course = _lagrange()
    t_me = me.dynamicsymbols._t
    out = []
    for e in eqs:
        e = e.xreplace(to_course)
        e = e.xreplace({t_me: twip.t})
        out.append(sp.Eq(sp.expand(e), 0))
    return out[0], out[1]


@disk_cached
def accelerations() -> dict[str, sp.Expr]:
    """``x''`` and ``theta_p''`` solved from Lagrange's equations, as functions of
    the state and the torque."""
    eq_x, eq_th = equations_of_motion()
    xpp, thpp = twip.x.diff(twip.t, 2), twip.theta.diff(twip.t, 2)
    a, b = sp.symbols("_xpp _thpp")
    sol = sp.solve([eq_x.lhs.subs({xpp: a, thpp: b}), eq_th.lhs.subs({xpp: a, thpp: b})], [a, b], dict=True)[0]
    return {"x_pp": sp.simplify(sol[a]), "theta_pp": sp.simplify(sol[b])}
