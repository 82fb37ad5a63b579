"""Every number the course takes from teles2019, typed once.

Citation: Caio Arthur Sales Teles, Evaldo Patrick dos Santos Cardoso, Frank
Williames Garcia dos Santos and Mailton Viana Farias, *Controle de posição de um
sistema pêndulo-hélice* (position control of a propeller pendulum), final
project report for the course Sistemas de Controle (Engenharia da Computação),
Faculdade de Tecnologia, Universidade Federal do Amazonas (UFAM), Manaus, 2019.
Supervisor: Florindo Antônio C. Ayres Júnior. Cite as ``teles2019``.

The report is in Portuguese and prints decimal points in some places and commas
in others (``1,3088``); here they are all points. Labels are the course's
English renderings of the report's own: its numbered sections (``Section
3.10``), equations (``Eq. (9)``, ``Eq. (3.1)``), *Tabela 2* as ``Table 2`` and
the English ``Abstract``. Many numbers of Section 3 are printed inside the text
without an equation number; their label is the section.

How to add a number:

1. find it in the report and note its label exactly as printed;
2. add one constant below, in the order of the report, named in the problem's
   words with its label as prefix (``SECTION_3_6_PID_GAINS``, ``EQ9_POLYNOMIAL``):
   ``Published(value, unit, where, quantity)``; group numbers that belong
   together (a plant's coefficients, a controller's gains) in one tuple, with a
   tuple of units if they differ;
3. if the report prints the same number again under another label, do not type
   it twice: build the second constant from the first one's ``.value``;
4. read it from here everywhere else (``from coursekit.sources import
   teles2019 as src``; ``src.SECTION_3_1_PLANT.value``); ``tests/test_sources.py``
   fails if the literal appears anywhere else under ``src/coursekit``.

Only numbers the report prints belong here, not the course's recomputations.
"""

from __future__ import annotations

import math

from coursekit.sources import Published

KEY = "teles2019"
CITATION = (
    "Teles, C. A. S., Cardoso, E. P. S., Santos, F. W. G., Farias, M. V. (2019). Controle de "
    "posição de um sistema pêndulo-hélice. Course report, Universidade Federal do Amazonas, Manaus."
)

# ------------------------------------------------------------------ the requirement
#: Abstract: "overshoot below 40% and a settling time of 4.0 seconds" (Resumo: "de até 4,0 segundos").
ABSTRACT_MAX_OVERSHOOT = Published(40.0, "%", "Abstract", "required overshoot (strictly below)")
ABSTRACT_MAX_SETTLING_TIME = Published(4.0, "s", "Abstract", "required settling time (at most)",
                                       printed="4.0")

# ------------------------------------------------------------------ Section 3.1: the model
#: omega_n and zeta: identified experimentally in the article the report cites as [1].
SECTION_3_1_NATURAL_FREQUENCY = Published(3.1621, "rad/s", "Section 3.1", "natural frequency omega_n")
SECTION_3_1_DAMPING_RATIO = Published(0.1137, "", "Section 3.1", "damping ratio zeta")
#: Eq. (9): P(s) = s^2 + 0.719 s + 9.998.
EQ9_POLYNOMIAL = Published((0.719, 9.998), ("1/s", "1/s^2"), "Eq. (9)",
                           "s coefficient 2 zeta omega_n and constant term omega_n^2 of P(s)")
SECTION_3_1_INERTIA = Published(0.00498, "kg m^2", "Section 3.1", "moment of inertia J = m g L / omega_n^2")
SECTION_3_1_FRICTION = Published(0.00349, "N m s/rad", "Section 3.1",
                                 "viscous friction c = 2 zeta omega_n J")
SECTION_3_1_MASS = Published(0.018, "kg", "Section 3.1", "mass m of the arm plus the motor",
                             printed="1.8e-2")
SECTION_3_1_ARM_LENGTH = Published(0.282, "m", "Section 3.1", "arm length L")
SECTION_3_1_GRAVITY = Published(9.81, "m/s^2", "Section 3.1", "acceleration of gravity g")
SECTION_3_1_TORQUE_CONSTANT = Published(0.00651, "N m/V", "Section 3.1, Eq. (3.1)",
                                        "torque per volt K of the propeller")
#: Section 3.1: G(s) = 1.3088 / (s^2 + 0.632 s + 9.998) (the 9.998 of Eq. (9)).
SECTION_3_1_PLANT = Published((1.3088, 0.632, EQ9_POLYNOMIAL.value[1]), ("rad/(V s^2)", "1/s", "1/s^2"),
                              "Section 3.1", "coefficients (b0, a1, a0) of G(s) = b0 / (s^2 + a1 s + a0)")
#: Section 3.1: s_{1,2} = -0.316 +/- j3.14.
SECTION_3_1_PLANT_POLES = Published((complex(-0.316, 3.14), complex(-0.316, -3.14)), "1/s", "Section 3.1",
                                    "roots of the denominator of G(s)")

# ------------------------------------------------------------------ Section 3.3: Ziegler-Nichols
#: Table 2 (Ogata's ultimate-gain rules): Kp/Kcr for P, PI, PID; Ti/Pcr for PI, PID; Td/Pcr for PID.
TABLE2_ZIEGLER_NICHOLS = Published(
    (0.5, 0.45, 0.6, 1 / 1.2, 0.5, 0.125), "", "Table 2",
    "Ziegler-Nichols ultimate-gain rules: Kp/Kcr (P, PI, PID), Ti/Pcr (PI, PID), Td/Pcr (PID)",
    printed=("0.5", "0.45", "0.6", repr(1 / 1.2), "0.5", "0.125"))
SECTION_3_3_ULTIMATE_GAIN = Published(17.0, "V/rad", "Section 3.3", "critical (ultimate) gain K_cr")
SECTION_3_3_ULTIMATE_PERIOD = Published(9.0, "s", "Section 3.3", "critical period P_cr")
SECTION_3_3_PI_KP = Published(7.65, "V/rad", "Section 3.3", "PI proportional gain Kp = 0.45 Kcr")
SECTION_3_3_PI_TI = Published(7.47, "s", "Section 3.3", "PI integral time Ti = Pcr / 1.2")
#: Section 3.3: "PID = 7.47 + 0.14/s" (7.47 is the Ti printed just before, in Kp's place).
SECTION_3_3_PI = Published((SECTION_3_3_PI_TI.value, 0.14), ("V/rad", "V/(rad s)"), "Section 3.3",
                           "proportional and integral coefficients of the printed PI 7.47 + 0.14/s")
#: Section 3.3: the reference is 45 (degrees); also in Sections 4.1 and 4.3.
SECTION_3_3_REFERENCE = Published(45.0, "deg", "Section 3.3", "set point of the position loop")
#: Section 3.3: "aproximado a um sistema linear apenas para ... zero a sessenta graus".
SECTION_3_3_LINEAR_RANGE = Published(60.0, "deg", "Section 3.3", "largest angle for which the model is linear")
#: Section 3.3: radToDegree = 180/pi.
SECTION_3_3_RAD_TO_DEGREE = Published(180 / math.pi, "deg/rad", "Section 3.3",
                                      "the radToDegree conversion gain 180/pi")

# ------------------------------------------------------------------ Section 3.6: PID by pole placement
#: Section 3.6 (also Section 3.9): the plant polynomial multiplied by s printed as s^3 + 0.632 s^2 + 11.31 s.
SECTION_3_6_S_COEFFICIENT = Published(11.31, "1/s^2", "Section 3.6",
                                      "s coefficient of s times the denominator of G(s), as printed")
SECTION_3_6_POLE_RATIO = Published(10.0, "", "Section 3.6",
                                   "the added pole is 'about 10 times' the existing ones")
SECTION_3_6_THIRD_POLE = Published(-3.3, "1/s", "Section 3.6", "the added real pole, (s + 3.3)")
#: Section 3.6: (s^2 + 0.632 s + 9.998)(s + 3.3) = s^3 + 3.932 s^2 + 12.0836 s + 32.993.
SECTION_3_6_TARGET = Published((3.932, 12.0836, 32.993), ("1/s", "1/s^2", "1/s^3"), "Section 3.6",
                               "coefficients q2, q1, q0 of the target polynomial")
#: Section 3.6 (repeated in Section 4.3): Kd = 2.521, Kp = 0.591, Ki = 25.208, here as (Kp, Ki, Kd).
SECTION_3_6_PID_GAINS = Published((0.591, 25.208, 2.521), ("V/rad", "V/(rad s)", "V s/rad"), "Section 3.6",
                                  "pole-placement PID gains (Kp, Ki, Kd)")

# ------------------------------------------------------------------ Section 3.9: lead-lag by pole placement
#: Section 3.9 (zeros and poles repeated in Section 4.4): K = 10, (s+9), (s+4), (s+0.6), (s+10).
SECTION_3_9_LEAD_LAG = Published((10.0, 9.0, 4.0, 0.6, 10.0), "", "Section 3.9",
                                 "lead-lag K (s + z1)(s + z2) / ((s + p1)(s + p2)): (K, z1, z2, p1, p2)")

# ------------------------------------------------------------------ Section 3.10: state feedback
SECTION_3_10_OPEN_LOOP_POLES = Published((complex(-0.35, 3.14), complex(-0.35, -3.14)), "1/s", "Section 3.10",
                                         "open-loop poles s_{1,2}")
#: Section 3.10: p_a = s^2 + 0.7 s + 9.998 (the 9.998 of Eq. (9)).
SECTION_3_10_OPEN_LOOP_POLYNOMIAL = Published((0.7, EQ9_POLYNOMIAL.value[1]), ("1/s", "1/s^2"), "Section 3.10",
                                              "coefficients a1, a0 of p_a = s^2 + a1 s + a0")
#: Section 3.10: b = 1.309, in Mc, pn_f and the formulas of K_1 and K_2.
SECTION_3_10_INPUT_GAIN = Published(1.309, "rad/(V s^2)", "Section 3.10", "input coefficient b of the model")
SECTION_3_10_A_MATRIX = Published(
    ((0.0, -SECTION_3_10_OPEN_LOOP_POLYNOMIAL.value[1]), (1.0, -SECTION_3_10_OPEN_LOOP_POLYNOMIAL.value[0])),
    "", "Section 3.10", "state matrix A as printed (rows)")
SECTION_3_10_CONTROLLABILITY_MATRIX = Published(
    ((0.0, SECTION_3_10_INPUT_GAIN.value), (SECTION_3_10_INPUT_GAIN.value, -0.91)), "", "Section 3.10",
    "controllability matrix Mc as printed (rows)")
SECTION_3_10_CONTROLLABILITY_DET = Published(-1.71, "", "Section 3.10", "det(Mc)")
SECTION_3_10_POLE_FACTOR = Published(5.0, "", "Section 3.10",
                                     "the new poles are five times farther from the origin")
SECTION_3_10_NEW_POLES = Published((complex(-1.58, 15.7), complex(-1.58, -15.7)), "1/s", "Section 3.10",
                                   "new closed-loop poles sn_{1,2}")
#: Section 3.10: p_f = s^2 + 3.5 s + 249.9.
SECTION_3_10_DESIRED_POLYNOMIAL = Published((3.5, 249.9), ("1/s", "1/s^2"), "Section 3.10",
                                            "coefficients b1, b0 of p_f = s^2 + b1 s + b0")
#: Section 3.10: K_1 = (249.86 - 9.998) / 1.309 (the b0 used there).
SECTION_3_10_K1_FORMULA_B0 = Published(249.86, "1/s^2", "Section 3.10", "b0 in the printed formula of K_1")
#: Section 3.10: K = [183.24 2.14].
SECTION_3_10_STATE_GAIN = Published((183.24, 2.14), ("V/rad", "V s/rad"), "Section 3.10",
                                    "state-feedback gains (k1 on the angle, k2 on the rate)")

# ------------------------------------------------------------------ Section 4: results
SECTION_4_1_OVERSHOOT = Published(5.7, "%", "Section 4.1", "overshoot of the rltool PID (Figure 10)")
SECTION_4_1_SETTLING_TIME = Published(2.98, "s", "Section 4.1", "settling time of the rltool PID (Figure 10)")
SECTION_4_2_OPEN_LOOP_OVERSHOOT = Published(70.4, "%", "Section 4.2",
                                            "overshoot of the open-loop step response (Figure 11)")
SECTION_4_2_PI_OVERSHOOT = Published(30.0, "%", "Section 4.2", "overshoot with the ZN PI (Figure 13), 'about'")
SECTION_4_2_PI_SETTLING_TIME = Published(0.14, "s", "Section 4.2", "settling time with the ZN PI (Figure 13)")
SECTION_4_3_OVERSHOOT = Published(4.84, "%", "Section 4.3",
                                  "overshoot with the pole-placement PID (Figure 14)")
SECTION_4_3_SETTLING_TIME = Published(3.97, "s", "Section 4.3",
                                      "settling time with the pole-placement PID (Figure 14)")
SECTION_4_4_OVERSHOOT = Published(1.04, "%", "Section 4.4", "overshoot with the lead-lag (Figure 15)")
SECTION_4_4_SETTLING_TIME = Published(0.87, "s", "Section 4.4", "settling time with the lead-lag (Figure 15)")
SECTION_4_4_STEADY_STATE_ERROR = Published(0.1, "", "Section 4.4", "steady-state error with the lead-lag")
SECTION_4_5_OVERSHOOT = Published(37.5, "%", "Section 4.5",
                                  "overshoot with the state-feedback regulator (Figure 17), 'about'")
SECTION_4_5_SETTLING_TIME = Published(1.57, "s", "Section 4.5",
                                      "settling time with the state-feedback regulator (Figure 17)")
