"""Every number the course takes from cintra2021, typed once.

Citation: Gabriel Cintra, *Modelagem e controle de um pêndulo invertido sobre
duas rodas* (modelling and control of a two-wheeled inverted pendulum),
undergraduate thesis (Bacharelado em Engenharia Elétrica), Fundação Universidade
Federal do Tocantins (UFT), Campus de Palmas, 2021, 103 f. Advisor: Alex
Vilarindo Menezes. Cite as ``cintra2021``.

The thesis is in Portuguese and prints decimal commas (``0,850``); here they are
points. Labels are the course's English renderings of the thesis's own:
*Equação (64)* is ``Eq. (64)``, *Tabela 3* is ``Table 3``, *Figura 43* is
``Fig. 43``, *Seção 5.4* is ``Section 5.4``; *Apêndice XI* keeps its name.

How to add a number:

1. find it in the thesis and note its label exactly as printed;
2. add one constant below, in the order of the thesis, named in the problem's
   words with its label as prefix (``EQ74_PD_ZERO``, ``TABLE3_WHEEL_MASS``,
   ``APPENDIX_XI_...``): ``Published(value, unit, where, quantity)``; group
   numbers that belong together (a plant's coefficients, a PID's three gains) in
   one tuple, with a tuple of units if they differ;
3. if the thesis prints the same number again under another label, do not type
   it twice: build the second constant from the first one's ``.value``;
4. read it from here everywhere else (``from coursekit.sources import
   cintra2021 as src``; ``src.EQ74_PD_ZERO.value``); ``tests/test_sources.py``
   fails if the literal appears anywhere else under ``src/coursekit``.

Only numbers the thesis prints belong here, not the course's recomputations.
"""

from __future__ import annotations

from coursekit.sources import Published

KEY = "cintra2021"
CITATION = (
    "Cintra, G. (2021). Modelagem e controle de um pêndulo invertido sobre duas rodas. "
    "Undergraduate thesis, Fundação Universidade Federal do Tocantins, Palmas."
)

# ------------------------------------------------------------------ Chapter 3: the loop and the PID (formulas)
#: Eq. (1) (Section 3.2.1): the open loop, controller C(s) in series with the plant G(s).
EQ1_OPEN_LOOP = Published("Y(s)/R(s) = C(s) G(s)", "", "Eq. (1)", "transfer function of the open loop")
#: Eq. (2) (Section 3.2.2): the closed loop, the output fed back to the input (Fig. 8).
EQ2_CLOSED_LOOP = Published("Y(s)/R(s) = C(s) G(s) / (1 + C(s) G(s))", "", "Eq. (2)",
                            "transfer function of the closed loop, unity feedback")
#: Eq. (3) (Section 3.3): the PID's transfer function, as a sum and as one fraction.
EQ3_PID_TRANSFER_FUNCTION = Published("G_c(s) = K_p + K_i/s + K_d s = (K_p s + K_i + K_d s^2)/s", "",
                                      "Eq. (3)", "transfer function of the PID controller")
#: Eq. (4) (Section 3.3): the PID's output in the time domain.
EQ4_PID_TIME_DOMAIN = Published("u(t) = K_p e(t) + K_i ∫ e(t) dt + K_d d/dt e(t)", "", "Eq. (4)",
                                "output of the PID controller in the time domain")

# ------------------------------------------------------------------ Chapter 4: the model
#: Eq. (18): a 1.8 degree stepper, PPR = 360 / 1.8 = 200.
EQ18_STEP_ANGLE = Published(1.8, "deg", "Eq. (18)", "step angle of the stepper motor")
EQ18_FULL_STEPS_PER_REV = Published(200, "steps/rev", "Eq. (18)", "full steps per revolution, PPR")

#: Section 4.5: the linearization holds for |theta_p| <= 10 degrees.
SECTION_4_5_LINEAR_RANGE = Published(10.0, "deg", "Section 4.5",
                                     "largest tilt |theta_p| for which the linearized model is used")

# Table 3 (Section 4.8.6): the physical parameters, in the table's order.
TABLE3_GRAVITY = Published(9.807, "m/s^2", "Table 3", "acceleration of gravity g")
TABLE3_CHASSIS_MASS = Published(0.850, "kg", "Table 3", "chassis mass m_p", printed="0.850")
TABLE3_CHASSIS_INERTIA = Published(0.0039, "kg m^2", "Table 3",
                                   "chassis moment of inertia J_p, from Eq. (62)")
TABLE3_WHEEL_RADIUS = Published(0.040, "m", "Table 3", "wheel radius R", printed="0.040")
TABLE3_WHEEL_INERTIA = Published(0.0000928, "kg m^2", "Table 3",
                                 "wheel moment of inertia J_r, from Eq. (63)", printed="0.0000928")
TABLE3_WHEEL_MASS = Published(0.116, "kg", "Table 3", "mass of one wheel with its motor rotor m_r")
TABLE3_CHASSIS_HEIGHT = Published(0.160, "m", "Table 3", "chassis height H", printed="0.160")
TABLE3_CHASSIS_WIDTH = Published(0.075, "m", "Table 3", "chassis width L")
TABLE3_AXLE_TO_COM = Published(0.045, "m", "Table 3",
                               "distance l from the wheel axle to the centre of mass")

#: Eq. (64), left: G(s) = -0.003447 s / (0.004103 s^2 - 0.3751) from Table 3.
EQ64_UNNORMALIZED = Published(
    (-0.003447, 0.004103, -0.3751), "", "Eq. (64)",
    "coefficients -(C + D) R, A - E and -B of -(C + D) R s / ((A - E) s^2 - B)")
#: Eq. (64), right: G(s) = -0.8401 s / (s^2 - 91.4209), so b = -0.8401 and a0 = -91.4209.
EQ64_PLANT = Published((-0.8401, -91.4209), "", "Eq. (64)",
                       "gain b and constant term a0 of G(s) = b s / (s^2 + a0), normalised")
#: Eq. (65): G(s) = -0.8401 s / ((s - 9.991)(s + 9.151)): the roots 9.991 and -9.151.
EQ65_FACTORS = Published((9.991, -9.151), "rad/s", "Eq. (65)",
                         "roots of the factorised denominator (s - 9.991)(s + 9.151)")

# ------------------------------------------------------------------ Section 5.3: the root-locus PID
#: Section 5.3's requirements: settling time up to 0.5 s, overshoot at most 10 %,
#: steady-state error below 2 %.
SECTION_5_3_SETTLING_TIME = Published(0.5, "s", "Section 5.3", "required settling time T_a (at most)")
SECTION_5_3_OVERSHOOT = Published(10.0, "%", "Section 5.3", "required overshoot OS (at most)")
SECTION_5_3_STEADY_STATE_ERROR = Published(2.0, "%", "Section 5.3",
                                           "required steady-state error (strictly below)")

EQ67_DAMPING_RATIO = Published(0.591, "", "Eq. (67)", "damping ratio xi for 10 % overshoot")
EQ68_NATURAL_FREQUENCY = Published(13.533, "rad/s", "Eq. (68)",
                                   "natural frequency omega_n = 4 / (T_a xi)")
EQ69_DESIGN_POLE = Published(complex(-8.0, 10.915), "rad/s", "Eq. (69)",
                             "upper design pole P_d = -8 + j10.915")

#: Eq. (70) (Section 5.3.2): the PD compensator's form, a gain and a zero at s = -z_c.
EQ70_PD_FORM = Published("G_PD(s) = K_PD (s + z_c)", "", "Eq. (70)", "transfer function of the PD compensator")

#: Eq. (72): theta_z = (148.14 + 81.858) - (126.24) = 103.758 degrees.
EQ72_RHP_POLE_ANGLE = Published(148.14, "deg", "Eq. (72)", "angle from the pole at +9.5616 to P_d")
EQ72_LHP_POLE_ANGLE = Published(81.858, "deg", "Eq. (72)", "angle from the pole at -9.5616 to P_d")
EQ72_ZERO_ANGLE = Published(126.24, "deg", "Eq. (72)", "angle from the plant's zero at the origin to P_d")
EQ72_PD_ZERO_ANGLE = Published(103.758, "deg", "Eq. (72)",
                               "angle theta_z the PD zero must contribute at P_d")

EQ74_PD_ZERO = Published(5.3277, "", "Eq. (74)",
                         "PD zero z_c (zero at s = -z_c); repeated in Eqs. (75), (78), (84), (85), (89)")
EQ77_PD_GAIN = Published(1.7846, "", "Eq. (77)", "PD gain K_PD; repeated in Eq. (78)")
#: Eq. (79): G(s) G_PD = (-0.8401 s^2 - 4.5134 s) / (s^2 - 91.4209).
EQ79_NUMERATOR = Published((EQ64_PLANT.value[0], -4.5134), "", "Eq. (79)",
                           "coefficients of s^2 and s in the numerator of G(s)(s + z_c)")
EQ80_PI_ZERO = Published(0.1, "", "Eq. (80)",
                         "PI zero (zero at s = -0.1); repeated in Eqs. (83), (84), (89)")
EQ82_PID_GAIN = Published(1.7924, "", "Eq. (82)",
                          "gain K = K_PI of the PID from the magnitude condition; "
                          "repeated in Eqs. (83), (84), (85), (88)")
#: Eq. (85) prints the PI zero as (s + 0.01) (a typo for 0.1).
EQ85_PI_ZERO = Published(0.01, "", "Eq. (85)", "PI zero in the factored G_PID(s), as printed")
#: Eqs. (86)-(88): K_p = 9.7289, K_i = 0.9549, K_d = 1.7924 (K_d is K of Eq. (82)).
EQS86_88_PID_GAINS = Published((9.7289, 0.9549, EQ82_PID_GAIN.value), ("", "1/s", "s"),
                               "Eqs. (86)-(88)", "PID gains (K_p, K_i, K_d), parallel form")
#: Eq. (89): G_MF(s) = 2.9772 (s + 5.3277)(s + 0.1) / (s^2 + 16.16 s + 182.4).
EQ89_CLOSED_LOOP = Published((2.9772, 16.16, 182.4), ("", "1/s", "1/s^2"), "Eq. (89)",
                             "closed-loop gain, and the s and constant coefficients of its denominator")

# ------------------------------------------------------------------ Chapter 5's figures and their commands
#: Each figure of Chapter 5 that a listing draws: (the appendix, the listing's command, what the
#: thesis's text says the figure shows), quoted as printed. The listings are Apêndices III
#: (sistemaSemControlador.m), IV (projetoCompensadorPID.m) and VI (poloProjeto.m). Apêndice IV
#: uses ``gpid`` but defines it only in a comment; the line that defines it is Apêndice X's.
_FIG = ("", "", "")
FIG20_LISTING = Published(
    ("Apêndice III", "step(gs, 'r'); axis([0 1 -90 1])",
     "O ângulo de inclinação θp aumenta rapidamente resultando na queda do pêndulo. "
     "Esta resposta indica que o sistema é instável."), _FIG, "Fig. 20",
    "open-loop step response: the listing's command and what the text says it shows")
FIG21_LISTING = Published(
    ("Apêndice III", "pzmap(gs)",
     "Como um dos polos da função de transferência encontra-se no semiplano direito do plano s "
     "significa que o sistema é instável."), _FIG, "Fig. 21",
    "open-loop poles and zeros: the listing's command and what the text says it shows")
FIG23_LISTING = Published(
    ("Apêndice III", "gsmf = feedback(gs, 1); impulse(gsmf, 'r'); title('Resposta ao degrau em Malha Fechada', 'FontSize', 16)",
     "A resposta ao degrau do sistema em malha fechada é mostrada na Figura 23. O ângulo aumenta "
     "rapidamente, indicando instabilidade."), _FIG, "Fig. 23",
    "closed-loop 'step response': the listing's command and what the text says it shows")
FIG24_LISTING = Published(
    ("Apêndice III", "gsmf = feedback(gs, 1); rlocus(gsmf)",
     "Qualquer que seja o valor do ganho de malha fechada K, um ramo do lugar das raízes ainda "
     "permanece do lado direito (região instável) do plano s."), _FIG, "Fig. 24",
    "closed-loop root locus: the listing's command and what the text says it shows")
FIG26_LISTING = Published(
    ("Apêndice IV", "poloProjeto(OS, Ta); pzmap(gs)",
     "A inclinação da reta vermelha está associada ao fator de amortecimento para um sobre-sinal "
     "de 10% e o polo desejado é o asterisco preto."), _FIG, "Fig. 26",
    "design pole on the pole-zero map: the listing's command and what the text says it shows")
FIG28_LISTING = Published(
    ("Apêndice IV", "zcd = zeroCompensador(gs, Pd); gpd = (s + zcd); gspd = gs*gpd; rlocus(feedback(gspd, 1))",
     "O círculo formado pela adição do zero do controlador PD possibilita a estabilidade do sistema "
     "ao aplicar um ganho (K_PD) tal que o sistema opere na região desejada."), _FIG, "Fig. 28",
    "root locus with the PD zero: the listing's command and what the text says it shows")
FIG29_LISTING = Published(
    ("Apêndice IV", "gspdmf = feedback(Kcd*gspd, 1); rlocus(gspdmf)",
     "Pode-se observar que não existem polos do lado direito do plano s, ou seja, o sistema está "
     "estável, e aplicando o ganho K_PD, o sistema pode operar de acordo com os requisitos de projeto."),
    _FIG, "Fig. 29", "root locus with the PD and its gain: the listing's command and what the text says it shows")
FIG30_LISTING = Published(
    ("Apêndice IV", "step(gspdmf, 'r'); axis([0 1 -1 3])",
     "o sistema tem um pico no início do pulso que vai se estabilizando, e que em até 0,5s depois da "
     "entrada degrau o sistema já está estabilizado."), _FIG, "Fig. 30",
    "step response with the PD: the listing's command and what the text says it shows")
FIG31_LISTING = Published(
    ("Apêndice IV", "gpi = (s + zci)/s; gspid = gpi*gspd; rlocus(feedback(gspid, 1))",
     "O lugar das raízes é bem parecido com o da Figura 28, do sistema com compensação PD, a "
     "diferença é que o controlador PI adicionou um polo na origem anulando o zero da função, e "
     "adicionou outro zero em 0,1, próximo a origem"), _FIG, "Fig. 31",
    "root locus with the PI: the listing's command and what the text says it shows")
FIG33_LISTING = Published(
    ("Apêndices IV and X", "gpid = K*(s + zci)*(s + zcd) / s; gpidgs = feedback(gpid*gs, 1); rlocus(gpidgs)",
     "O gráfico do lugar das raízes do sistema completo adicionando as constantes do controlador PID "
     "é mostrado na Figura 33. A função de transferência do sistema em malha fechada é mostrada na "
     "Equação (89)."), _FIG, "Fig. 33",
    "root locus of the whole PID loop: the listing's command and what the text says it shows")
FIG34_LISTING = Published(
    ("Apêndice IV", "step(gpidgs, 'r'); axis([0 1 -1 3])",
     "A resposta do sistema ao degrau com o controlador PID é mostrado na Figura 34."), _FIG, "Fig. 34",
    "step response with the PID: the listing's command and what the text says it shows "
    "(the requirements it is to meet are Section 5.3's)")

# ------------------------------------------------------------------ Section 5.4: the discrete PID
#: Section 5.4: T_a = 5 ms, the program's execution time (also Eq. (102)'s).
SECTION_5_4_SAMPLE_TIME = Published(0.005, "s", "Section 5.4", "sample time T_a")
#: Section 5.4: "a sample time fifteen times shorter than the settling time".
SECTION_5_4_RULE_OF_THUMB_RATIO = Published(15, "", "Section 5.4",
                                            "settling time / sample time of the rule of thumb")
#: Eq. (102): u(k) = u(k - 1) + 368.22 e(k) - 726.7 e(k - 1) + 358.49 e(k - 2).
EQ102_COEFFICIENTS = Published((368.22, -726.7, 358.49), "", "Eq. (102)",
                               "coefficients (a, b, c) of e(k), e(k - 1), e(k - 2) for T_a = 5 ms")

# ------------------------------------------------------------------ the scripts and the firmware
#: Apêndice IV (and X): "O ganho encontrado foi K = 2.7949", a comment in the script.
APPENDIX_IV_COMMENT_GAIN = Published(2.7949, "", "Apêndice IV", "PID gain K quoted in the script's comment")

#: Apêndice XI: unsigned long sampleTime = 5000; // unit: microseconds.
APPENDIX_XI_SAMPLE_TIME = Published(5000, "µs", "Apêndice XI", "main loop period sampleTime")
#: Apêndice XI: stabilityKp = 12.0, stabilityKi = 1.00, stabilityKd = 2.00 (initial values,
#: replaced by readEEProm() in setup()).
APPENDIX_XI_STABILITY_GAINS = Published(
    (12.0, 1.0, 2.0), "speed unit/deg", "Apêndice XI",
    "initial stability PID gains (stabilityKp, stabilityKi, stabilityKd), per loop period "
    "since updatePID sets Ta = 1.0", printed=("12.0", "1.00", "2.00"))
#: Apêndice XIII: dPID::updatePID overwrites the period, Ta = 1.0.
APPENDIX_XIII_TA = Published(1.0, "", "Apêndice XIII", "period Ta that updatePID uses for a, b, c")
#: Apêndice XI: #define MAX_SPEED 300, const float speedLimit = 300.0.
APPENDIX_XI_SPEED_LIMIT = Published(300, "speed unit", "Apêndice XI",
                                    "limit of the stability PID's output (MAX_SPEED, speedLimit)")
#: Apêndice XI: #define MAX_ACCEL 10.
APPENDIX_XI_MAX_ACCEL = Published(10, "speed unit", "Apêndice XI",
                                  "largest change of the motor speed per loop period (MAX_ACCEL)")
#: Apêndice XI: balancing starts when abs(currentAngle) < 5.
APPENDIX_XI_ENGAGE_ANGLE = Published(5, "deg", "Apêndice XI", "tilt below which balancing starts")
#: Apêndice XI: ramp angulo(0.05, 0.1, 5.0) (inc, dec, limit of the ramp class, Apêndice XVII).
APPENDIX_XI_ANGLE_RAMP = Published((0.05, 0.1, 5.0), "deg", "Apêndice XI",
                                   "set-point ramp: increment and decrement per loop period, limit")
#: Apêndice XI: timer_period = 2000000.0 / (speedMotor1 * 25.0), a 2 MHz timer.
APPENDIX_XI_PULSES_PER_SPEED_UNIT = Published(25.0, "pulse/s", "Apêndice XI",
                                              "STEP pulses per second per speed unit")

# ------------------------------------------------------------------ Chapter 7: results
#: Section 7.2 on Fig. 43: released at about 3 degrees.
FIG43_RELEASE_ANGLE = Published(3.0, "deg", "Fig. 43", "tilt the robot is released from")
FIG43_LISTING = Published(
    ("Apêndice IX", "gsD = c2d(gs, Ts, 'tustin'); gpidD = c2d(gpid, Ts, 'tustin'); "
     "step(feedback(gpidD*gsD, 1), length(currentAngle)*Ts, 'r')",
     "Utilizando o controlador PID projetado, o pêndulo se equilibra com pequenas oscilações e com "
     "tempo de acomodação dentro do tempo determinado, entretanto ocorreu um sobre-sinal maior que o "
     "projetado, mas logo é estabilizado."), ("", "", ""), "Fig. 43",
    "simulated curve (red) beside the prototype's: the listing's command and what the text says")
#: Section 7.2 on Fig. 45: started close to 5 degrees, set-point changed every 2 s.
FIG45_START_ANGLE = Published(5.0, "deg", "Fig. 45", "tilt the robot is started from")
FIG45_SETPOINT_PERIOD = Published(2.0, "s", "Fig. 45", "period of the programmed set-point changes")

# ------------------------------------------------------------------ the hardware (Chapter 6) and the firmware twin
#: Section 4.1.1 (after Kung): below about 600 RPM a stepper's torque is about constant.
SECTION_4_1_1_CONSTANT_TORQUE_SPEED = Published(600, "RPM", "Section 4.1.1",
                                                "wheel speed below which the stepper's torque is taken as constant")
#: Table 2: pulses per revolution of each step mode (full, half, 1/4, 1/8, 1/16).
TABLE2_PULSES_PER_REV = Published((200, 400, 800, 1600, 3200), "pulse/rev", "Table 2",
                                  "pulses per revolution in full, half, 1/4, 1/8 and 1/16 step modes")
#: Table 9: the 17HS4401 stepper (MotionKing datasheet, as the thesis lists it).
TABLE9_HOLDING_TORQUE = Published(40, "N cm", "Table 9", "holding torque of the 17HS4401")
#: Eq. (103): theta_p = 0.995 (theta_p + theta_p' dt) + 0.005 theta_acc.
EQ103_FILTER_WEIGHTS = Published((0.995, 0.005), "", "Eq. (103)",
                                 "weights of the gyro path and of the accelerometer in the complementary filter")
#: Section 6.5.2: the program runs in a loop of about 5 ms.
SECTION_6_5_2_LOOP_PERIOD = Published(5.0, "ms", "Section 6.5.2", "period of the control loop (about)")

#: Apêndice XI: the speed PID's initial gains speedKp = 0.300, speedKi = 0.002, speedKd = 0.000.
APPENDIX_XI_SPEED_GAINS = Published((0.3, 0.002, 0.0), "deg/speed unit", "Apêndice XI",
                                    "initial speed PID gains (speedKp, speedKi, speedKd)",
                                    printed=("0.300", "0.002", "0.000"))
#: Apêndice XI: const float angleLimit = 30.00, the speed PID's output limit.
APPENDIX_XI_ANGLE_LIMIT = Published(30.0, "deg", "Apêndice XI", "limit of the target angle (angleLimit)",
                                    printed="30.00")
#: Apêndice XI: #define MAX_ANG 40 and if (abs(currentAngle) > 40) stop balancing.
APPENDIX_XI_STOP_ANGLE = Published(40, "deg", "Apêndice XI", "tilt beyond which balancing stops (MAX_ANG)")
#: Apêndice XI: speedFiltered = 0.99 speedFiltered + 0.01 estimatedSpeed.
APPENDIX_XI_SPEED_FILTER = Published((0.99, 0.01), "", "Apêndice XI",
                                     "weights of the old value and of the new estimate in the speed filter")
#: Apêndice XI: ramp velocidade(0.25, 0.5, 100.0) and ramp giro(0.25, 0.5, 50.0).
APPENDIX_XI_SPEED_RAMP = Published((0.25, 0.5, 100.0), "speed unit", "Apêndice XI",
                                   "throttle ramp velocidade: increment, decrement per loop period, limit")
APPENDIX_XI_STEER_RAMP = Published((0.25, 0.5, 50.0), "speed unit", "Apêndice XI",
                                   "steering ramp giro: increment, decrement per loop period, limit")
#: Apêndice XI: TCCR1B = (1 << WGM12) | (1 << CS11); // Prescaler=8, => 2Mhz; OCR1A = 65535.
APPENDIX_XI_TIMER = Published((8, 2e6, 65535), ("", "Hz", "count"), "Apêndice XI",
                              "step timers: prescaler, counting rate, longest period (motor stopped)",
                              printed=("8", "2e6", "65535"))
#: Apêndice XI: gx / 131.0 in computeAngle (LSB per deg/s at +-250 deg/s).
APPENDIX_XI_GYRO_SCALE = Published(131.0, "LSB/(deg/s)", "Apêndice XI", "gyro scale in computeAngle")
#: Apêndice XI: imu.setXAccelOffset(-49) ... setZGyroOffset(-10), the calibration written at setup.
APPENDIX_XI_IMU_OFFSETS = Published((-49, -4097, 1357, -81, 103, -10), "LSB", "Apêndice XI",
                                    "offsets written to XA, YA, ZA, XG, YG, ZG_OFFS")
#: Apêndice XV: GYRO_CONFIG = 0 (+-250 deg/s), ACCEL_CONFIG = 0 (+-2 g, 16384 LSB/g), CONFIG = 0b101 (DLPF 10 Hz).
APPENDIX_XV_IMU_CONFIG = Published((250, 2, 16384, 10), ("deg/s", "g", "LSB/g", "Hz"), "Apêndice XV",
                                   "gyro full scale, accelerometer full scale, accelerometer LSB per g, DLPF bandwidth")
#: Apêndice XV: _acelDeadzone = 8, _giroDeadzone = 1 (calibration tolerance, LSB).
APPENDIX_XV_DEADZONES = Published((8, 1), "LSB", "Apêndice XV",
                                  "calibration tolerance of the accelerometer and of the gyro")
#: Apêndice XI, serialData(): the steps of the Bluetooth gain commands (I/i, J/j, K/k, X/x, Y/y, Z/z, O/o).
APPENDIX_XI_SERIAL_STEPS = Published((0.01, 0.0001, 0.01, 0.5, 0.05, 0.1, 0.1), "", "Apêndice XI",
                                     "steps of speedKp, speedKi, speedKd, stabilityKp, stabilityKi, "
                                     "stabilityKd and angleOffset per command")

# ------------------------------------------------------------------ the listing as printed (for the code review)
#: Apêndice XI prints each gain declaration with its name twice.
APPENDIX_XI_GAIN_DECLARATION = Published("float stabilityKp stabilityKp = 12.0;", "", "Apêndice XI",
                                         "declaration of a gain, as printed (one of six alike)")
#: Apêndice XI: setup() and serialData() call readEEProm() and saveEEProm(); the functions defined are
#: readEEPROM() and saveEEPROM().
APPENDIX_XI_EEPROM_NAMES = Published(("readEEProm", "readEEPROM", "saveEEProm", "saveEEPROM"), "", "Apêndice XI",
                                     "name called and name defined, for reading and for saving the EEPROM")
#: Apêndice XI: the end of loop() as printed: the stop block follows the function's closing brace.
APPENDIX_XI_LOOP_END = Published(
    "void loop() { if (balancing){ setSpeedMotor2(motor2); } } "
    "if ( abs(currentAngle) > 40 || !stabilityStatus){ balancing = false; } serialData(); } //loop",
    "", "Apêndice XI", "the braces at the end of loop(), as printed (statements elided)")
#: Apêndice XV: Mpu6050::init() uses Wire.beginTransmission; getMotion() and the offset setters call
#: Wire.beginTransaction.
APPENDIX_XV_WIRE_CALLS = Published(("beginTransmission", "beginTransaction"), "", "Apêndice XV",
                                   "the Wire method init() calls, and the one getMotion() calls")
#: Apêndice XI, serialData(): char command = ' '; ... command = "";
APPENDIX_XI_CHAR_ASSIGNMENT = Published(("char", '""'), "", "Apêndice XI",
                                        "type of command, and the literal assigned to it")
#: Apêndice XI: setSpeedMotor1 tests `tspeed > 0`, setSpeedMotor2 tests `speedMotor2 > 0`.
APPENDIX_XI_DIRECTION_TESTS = Published(("tspeed", "speedMotor2"), "", "Apêndice XI",
                                        "what setSpeedMotor1 and setSpeedMotor2 test to choose the direction")
#: Apêndice XI: bool speedStatus = true; Apêndice I: "basta mudar a variável speedStatus para true".
APPENDIX_XI_SPEED_STATUS = Published("true", "", "Apêndice XI", "initial value of speedStatus (the cascade)")
#: Apêndice XI: estimatedSpeed = -currentSpeed + angularVelocity (speed units plus degrees per second).
APPENDIX_XI_SPEED_ESTIMATE = Published((-1.0, 1.0), "", "Apêndice XI",
                                       "weights of currentSpeed and of angularVelocity in estimatedSpeed")

# ------------------------------------------------------------------ the board (Table 5) and the listing's wiring
#: Table 5 (the Leonardo Pro Micro, ATmega32U4): flash 32 kB (2 kB used by the bootloader), SRAM 2 kB,
#: EEPROM 1 kB.
TABLE5_MEMORY = Published((32, 2, 2, 1), "kB", "Table 5",
                          "flash, flash used by the bootloader, SRAM and EEPROM of the Pro Micro")
#: Table 5: Velocidade de Clock 16 MHz.
TABLE5_CLOCK = Published(16, "MHz", "Table 5", "clock frequency of the Pro Micro's ATmega32U4")
#: Apêndice XI, PINOUT: DIR, STEP and ENA of motor 1 on PD4, PC6, PD7; of motor 2 on PE6, PB4, PB5;
#: the LED on PB6 (the listing's #define DM1 PORTD, 4 ... #define LED PORTB, 6).
APPENDIX_XI_PINOUT = Published(("PD4", "PC6", "PD7", "PE6", "PB4", "PB5", "PB6"), "", "Apêndice XI",
                               "port bits of DIR, STEP, ENABLE of motor 1, of motor 2, and of the LED")
#: Apêndice XI: Wire.setClock(400000); // 400000 = 400kHz I2C clock.
APPENDIX_XI_I2C_CLOCK = Published(400000, "Hz", "Apêndice XI", "I2C clock the MPU-6050 is read at")
