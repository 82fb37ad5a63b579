"""The names of the entries of every claim whose value is a list of numbers (issue 21, item 4).

An audit table that prints ``[0.85, 0.116]`` beside ``[0, 0]`` makes the reader guess what each
entry is. Each claim below gets ``labels`` (:attr:`coursekit.claims.Claim.labels`), in the order
of its values, and the tables print ``m_p = 0.85; m_r = 0.116``. A set of complex poles or roots,
and a matrix, keep their list form. ``tests/test_claims.py`` checks that
every claim with a list of plain numbers is named here (or in its own module), with as many names
as values.
"""

from __future__ import annotations

#: claim id -> names of its values, in order
LABELS: dict[str, tuple[str, ...]] = {
    "twip.eq64.unnormalized": ("-(C + D) R", "A - E", "-B"),
    "twip.eq64": ("b", "a0"),
    "twip.eq64.sign_corrected": ("b", "a0"),
    "twip.eq64.corrected": ("b", "a0"),
    "twip.eq65": ("unstable pole", "stable pole"),
    "twip.eq65.closed_loop": ("unstable pole", "stable pole"),
    "twip.figure.fig24.start": ("unstable pole", "stable pole"),
    "twip.eq70.thesis_pd": ("K_PD", "z_c"),
    "twip.eq78": ("K_PD", "z_c"),
    "twip.eq79": ("coefficient of s^2", "coefficient of s"),
    "twip.eq83": ("K_PI", "z_PI"),
    "twip.eq89.zeros": ("z_c", "z_PI"),
    "twip.eq102.unrounded": ("a", "b", "c"),
    "twip.s54.firmware_coefficients": ("a", "b", "c"),
    "twip.twin.why.effective_gains": ("K_p", "K_i", "K_d"),
    "twip.eq103.weights": ("gyro path", "accelerometer"),
    "prop.plaus.natural_frequency": ("lower bound", "upper bound"),
    "prop.plaus.inertia": ("lower bound", "upper bound"),
    "prop.s33.table2": ("Kp/Kcr P", "Kp/Kcr PI", "Kp/Kcr PID", "Ti/Pcr PI", "Ti/Pcr PID", "Td/Pcr PID"),
    "prop.s39.design": ("K", "z1", "z2", "p1", "p2"),
    "prop.s310.k_on_printed_plant": ("k1", "k2"),
    "prop.s43.gains": ("Kd", "Kp", "Ki"),
    "prop.s44.design": ("z1", "z2", "p1", "p2"),
    "course.ch7.held_lean.acceleration_per_tilt": ("0.5 deg", "1 deg", "2 deg", "3 deg"),
    "course.ch5.req.sampled_step": ("overshoot %", "settling time s"),
    "course.ch5.req.noise_gain": ("worked PID", "thesis's PID"),
    "course.ch7.limits.wheel_step": ("full", "1/2", "1/4", "1/8", "1/16"),
    "course.ch8.model.denominator": ("s^2", "a1", "a0"),
    "course.ch8.placement.gain": ("k1", "k2"),
    "course.ch8.placement.ackermann": ("k1", "k2"),
    "course.ch8.lqr.gain": ("k1", "k2"),
    "course.ch8.lqr.definite": ("real symmetric solutions", "positive definite"),
    "course.ch9.imu.noise": ("accelerometer tilt", "gyro rate"),
    "course.ch9.observability.ranks": ("tilt alone", "tilt and step count"),
    "course.ch9.observer.poles": ("error pole 1", "error pole 2", "error pole 3", "error pole 4"),
    "course.ch9.parity.step_count": ("loop pole 1", "loop pole 2", "loop pole 3", "loop pole 4", "controller pole"),
    "course.ch10.sensitivity.redesign": ("|S|", "|T|", "|PS|", "|CS|"),
    "course.ch10.sensitivity.firmware": ("|S|", "|T|", "|PS|", "|CS|"),
    "course.ch10.sensitivity.lqr": ("|S|", "|T|", "|PS|", "|CS|"),
    "course.ch10.waterbed.redesign": ("area below 0", "area above 0"),
    "course.ch10.window": ("lower bound 2p", "upper bound 1/tau"),
}
