"""The computation behind one move of a root-locus explorer slider, as a pure function.

The explorers (:mod:`coursekit.widgets` live in JupyterLab, :mod:`coursekit.interactive`
precomputed for the static book) let a reader place the two zeros and the gain of
cintra2021's PID (Section 5.3, Eq. (84)),

.. math::

    C(s) = K\\,\\frac{(s + z_{PD})(s + z_{PI})}{s},
    \\qquad K_d = K,\\; K_p = K (z_{PD} + z_{PI}),\\; K_i = K z_{PD} z_{PI},

in a unity negative-feedback loop around a plant ``G(s) = N(s)/D(s)``, and see at
once what the design does. :func:`update` returns everything one slider position
shows, as an :class:`ExplorerState`:

* the **root locus** (*lugar geométrico das raízes*) of ``1 + k L(s) = 0`` with the
  loop shape ``L(s) = (s + z_PD)(s + z_PI) N(s) / (s D(s))``, for ``k`` from 0 to
  large values of one sign (``gain_sign``): the roots of ``s D(s) + k (s + z_PD)(s +
  z_PI) N(s)`` for all gains at once (batched companion-matrix eigenvalues), sorted
  into continuous branches. The same polynomials as ``control.root_locus_map`` of
  ``control.tf(loop_num, loop_den)``, so the two agree on the same gains;
* the **design pole** ``design.specs.design_pole(overshoot_pct, settling_time)`` and the
  **requirement region**: damping ratio at least ``zeta_min`` (the overshoot limit)
  and real part at most ``sigma_max = -4/T_s`` (the 2 % settling-time limit);
* the **closed-loop poles** at the current gain ``K`` (all roots of the
  characteristic polynomial, including those hidden by a pole-zero cancellation);
* the **angle deficiency** at the design pole,
  ``design.rootlocus.angle_deficiency(L, design_pole, rules_sign)``: zero when the
  compensated locus passes through the design pole;
* the closed-loop **step response** ``T(s) = K L(s) / (1 + K L(s))`` (unit reference
  step) and its metrics from :mod:`coursekit.metrics` (overshoot, 2 % settling time and
  steady-state error, all against the reference 1), plus the exact final value
  ``T(0)`` and the overshoot and settling time measured against that final value
  (the convention of MATLAB's ``stepinfo`` and ``rltool``).

**Which sign of gain, which rules.** ``gain`` is the controller's ``K``, with its sign
(cintra2021 uses ``K = +1.7924``). The locus drawn is the one the current gain lies
on: ``k`` from 0 towards ``+inf`` if ``gain_sign = +1``, towards ``-inf`` if ``-1``
(default: the sign of ``gain``, ``+1`` for ``gain = 0``). Sketching rules depend on
the sign of ``k`` times the loop's high-frequency gain: for the robot's plant, whose
gain is negative (``-0.8401 s/(s^2 - 91.4209)``), a positive ``K`` follows the
*positive-feedback* rules (angle condition ``0° + k 360°``), which is why the thesis
uses them. :attr:`ExplorerState.rules_sign` is that sign, ``-1`` for the positive-
feedback rules, and it is what is passed to ``angle_deficiency``.

**Every slider position is valid.** Zeros exactly on a plant pole or at the origin, a
design pole on a zero, ``K = 0``, a gain at which the characteristic polynomial loses
its leading coefficient, an unstable loop: each gives a state, with ``nan``/``inf``
where a number does not exist and a human-readable reason in
:attr:`ExplorerState.flags`. Only programmer errors raise :class:`ValueError` naming
the parameter: a NaN or infinite number, a plant that is not SISO, a ``gain_sign``
other than ``+1``/``-1``, a non-positive ``t_final`` or settling time, an overshoot
outside the range :func:`coursekit.design.specs.design_pole` accepts.

**Hidden modes.** ``T(s)`` is computed after cancelling the roots shared by the loop's
numerator and denominator: with cintra2021's controller the PI pole at ``s = 0``
cancels the plant's zero at ``s = 0`` exactly, so one closed-loop pole sits at the
origin for every gain, invisible from the reference to the tilt (the robot may roll
at any constant wheel speed while balancing). Such poles are reported in
:attr:`ExplorerState.hidden_poles` and count for internal stability, not for the
step response.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

import control
import numpy as np

from coursekit import metrics
from coursekit.design import rootlocus, specs
from coursekit.numerics import cancel_common_roots as _cancel_common_roots
from coursekit.numerics import closed_loop_characteristic, locus_roots, step_response
from coursekit.numerics import match_consecutive_rows as _match
from coursekit.numerics import siso_polynomials as _plant_coefficients
from coursekit.numerics import sort_branches as _sort_branches
from coursekit.plants import PROPELLER, ROBOT

__all__ = [
    "PLANT_NAMES",
    "ExplorerDefaults",
    "ExplorerState",
    "SliderRange",
    "default_ranges",
    "locus_gain_grid",
    "loop_polynomials",
    "plant_choices",
    "requirement_region",
    "update",
]

#: Display names of the plants the explorers offer, in menu order.
PLANT_NAMES = (
    "cintra2021 Eq. (64) (published)",
    "cintra2021 corrected",
    "teles2019 G(s) as printed",
)

#: Number of gains on the locus grid, and the span of the log-spaced grid around the reference gain.
N_GAINS = 240
GAIN_DECADES = (-3.0, 3.0)
#: Samples of the step response.
N_SAMPLES = 401


# ------------------------------------------------------------------ plants and ranges


def plant_choices() -> dict[str, control.TransferFunction]:
    """The plants the explorers offer, by display name (see :data:`PLANT_NAMES`).

    ``ROBOT.transfer_function("published")`` (cintra2021 Eq. (64)), ``ROBOT.transfer_function("corrected")`` and
    ``PROPELLER.transfer_function("printed")`` (teles2019). Built once (the robot's plants come
    from SymPy, which takes a while) and returned as a new dict each call.
    """
    return dict(_plants())


@lru_cache(maxsize=1)
def _plants() -> tuple[tuple[str, control.TransferFunction], ...]:
    return (
        (PLANT_NAMES[0], ROBOT.transfer_function("published")),
        (PLANT_NAMES[1], ROBOT.transfer_function("corrected")),
        (PLANT_NAMES[2], PROPELLER.transfer_function("printed")),
    )


@dataclass(frozen=True)
class SliderRange:
    """One slider: its limits, step, starting value and label (in the problem's words)."""

    min: float
    max: float
    step: float
    value: float
    label: str

    def __post_init__(self) -> None:
        for name in ("min", "max", "step", "value"):
            _finite(name, getattr(self, name))
        if not self.min < self.max:
            raise ValueError(f"min must be below max, got {self.min} and {self.max}")
        if not self.step > 0:
            raise ValueError(f"step must be positive, got {self.step}")
        if not self.min <= self.value <= self.max:
            raise ValueError(f"value {self.value} must lie in [{self.min}, {self.max}]")

    def grid(self, n: int | None = None, include: tuple[float, ...] = ()) -> np.ndarray:
        """``n`` evenly spaced values from ``min`` to ``max`` (or every ``step``), plus ``value`` and ``include``."""
        if n is None:
            n = int(round((self.max - self.min) / self.step)) + 1
        values = np.linspace(self.min, self.max, n)
        return np.unique(np.concatenate([values, [self.value], np.asarray(include, dtype=float)]))


@dataclass(frozen=True)
class ExplorerDefaults:
    """Default slider ranges (and starting values) of an explorer on one plant."""

    plant_name: str
    pd_zero: SliderRange
    pi_zero: SliderRange
    gain: SliderRange
    overshoot_pct: SliderRange
    settling_time: SliderRange
    t_final: float
    source: str  # where the starting values come from

    def values(self) -> dict[str, float]:
        """The starting values as keyword arguments of :func:`update`."""
        return {"pd_zero": self.pd_zero.value, "pi_zero": self.pi_zero.value,
                "gain": self.gain.value, "overshoot_pct": self.overshoot_pct.value,
                "settling_time": self.settling_time.value, "t_final": self.t_final}


#: cintra2021 Section 5.3 as printed: requirements (Section 5.3), PD zero Eq. (74),
#: PI zero Eq. (80), loop gain Eq. (82).
CINTRA2021_DESIGN = {"overshoot_pct": 10.0, "settling_time": 0.5, "pd_zero": 5.3277,
                     "pi_zero": 0.1, "gain": 1.7924}
#: teles2019 Section 4.1: what its rltool PID achieved (overshoot 5.7 %, settling 2.98 s);
#: the report's requirements are overshoot below 40 % and settling within 4 s. The report
#: prints no gains (claim prop.s34.gains).
TELES2019_RESULT = {"overshoot_pct": 5.7, "settling_time": 2.98}
#: A PID found with this explorer (a coarse grid over the two zeros and K) whose step
#: response has teles2019's reported overshoot and settling time, both measured against
#: the final value as MATLAB does: 5.68 % and 2.97 s. It is one of many (the two
#: numbers do not determine three gains); cintra2021's procedure itself fails on this
#: plant (:func:`thesis_procedure` puts the PD zero in the right half-plane).
TELES2019_MATCH = {"pd_zero": 3.4, "pi_zero": 2.5, "gain": 2.0}


@lru_cache(maxsize=None)
def default_ranges(plant_name: str) -> ExplorerDefaults:
    """Slider ranges and starting values for the explorer on ``plant_name``.

    The published robot plant starts at cintra2021's own design. The corrected robot
    plant and the propeller start at the design the same procedure gives on them
    (:func:`thesis_procedure`): PD zero from the angle condition at the design pole,
    the chosen PI zero, and the gain from the magnitude condition. Each range
    contains the degenerate positions (a zero at the origin or on a plant pole).
    """
    if plant_name not in PLANT_NAMES:
        raise ValueError(f"plant_name must be one of {PLANT_NAMES}, got {plant_name!r}")
    plant = plant_choices()[plant_name]
    if plant_name == PLANT_NAMES[0]:
        start = dict(CINTRA2021_DESIGN)
        source = "cintra2021 Section 5.3 as printed: Eqs. (74), (80) and (82)"
        os_rng, ts_rng, t_final = (1.0, 30.0, 0.5), (0.1, 2.0, 0.05), 2.0
    elif plant_name == PLANT_NAMES[1]:
        spec = {k: CINTRA2021_DESIGN[k] for k in ("overshoot_pct", "settling_time")}
        start = {**spec, **thesis_procedure(plant, pi_zero=CINTRA2021_DESIGN["pi_zero"], **spec)}
        source = ("cintra2021's procedure and requirements (10 % overshoot, 0.5 s) "
                  "applied to the corrected plant")
        os_rng, ts_rng, t_final = (1.0, 30.0, 0.5), (0.1, 2.0, 0.05), 2.0
    else:
        start = {**TELES2019_RESULT, **TELES2019_MATCH}
        source = ("a PID found with this explorer that reproduces the overshoot (5.7 %) and "
                  "settling time (2.98 s) teles2019 reports from rltool (the report prints no gains)")
        os_rng, ts_rng, t_final = (1.0, 40.0, 0.1), (0.5, 6.0, 0.02), 6.0
    poles = np.roots(_plant_coefficients(plant)[1])
    reach = max(20.0, 2.0 * float(np.max(np.abs(poles))) if poles.size else 20.0)
    reach = float(math.ceil(max(reach, 2.0 * abs(start["pd_zero"])) / 5.0) * 5.0)
    k0 = abs(start["gain"])
    return ExplorerDefaults(
        plant_name=plant_name,
        pd_zero=SliderRange(-reach, reach, 0.01, round(start["pd_zero"], 4),
                            "PD zero z_PD (zero at s = -z_PD)"),
        pi_zero=SliderRange(-2.0, max(2.0, float(math.ceil(2.0 * start["pi_zero"]))), 0.01,
                            round(start["pi_zero"], 4), "PI zero z_PI (zero at s = -z_PI)"),
        gain=SliderRange(0.0, _nice_ceiling(4.0 * k0), _nice_step(4.0 * k0), round(start["gain"], 4),
                         "loop gain K (= K_d)"),
        overshoot_pct=SliderRange(os_rng[0], os_rng[1], os_rng[2], start["overshoot_pct"],
                                  "maximum overshoot (%)"),
        settling_time=SliderRange(ts_rng[0], ts_rng[1], ts_rng[2], start["settling_time"],
                                  "settling time, 2 % (s)"),
        t_final=t_final,
        source=source,
    )


def thesis_procedure(plant: control.TransferFunction, *, overshoot_pct: float,
                     settling_time: float, pi_zero: float) -> dict[str, float]:
    """cintra2021's Section 5.3 procedure on ``plant``: PD zero, PI zero and gain.

    The design pole from the requirements; the PD zero that supplies the angle
    deficiency of ``G(s)`` there (with the rules for ``K > 0``: positive-feedback
    rules when the plant's gain is negative); the PI zero as given; the gain from
    the magnitude condition on ``G(s)(s + z_PD)(s + z_PI)/s``. Uses
    :mod:`coursekit.design.rootlocus` throughout. Raises :class:`ValueError` (from
    ``zero_for_angle``) if no real zero can supply the angle.
    """
    pole = complex(specs.design_pole(overshoot_pct, settling_time))
    rules = rootlocus.rule_sign(plant, controller_gain=1.0)  # K > 0, negative feedback
    theta = rootlocus.angle_deficiency(plant, pole, gain_sign=rules)
    pd_zero = float(rootlocus.zero_for_angle(pole, theta))
    num, den = _plant_coefficients(plant)
    loop = control.tf(*loop_polynomials(num, den, pd_zero, pi_zero))
    gain = float(rootlocus.gain_for_point(loop, pole))
    return {"pd_zero": pd_zero, "pi_zero": float(pi_zero), "gain": abs(gain)}


def _nice_ceiling(x: float) -> float:
    if not x > 0:
        return 1.0
    mag = 10.0 ** math.floor(math.log10(x))
    for m in (1.0, 2.0, 2.5, 5.0, 10.0):
        if m * mag >= x:
            return m * mag
    return 10.0 * mag


def _nice_step(span: float) -> float:
    return _nice_ceiling(span) / 1000.0


# ------------------------------------------------------------------- validation


from coursekit.metrics import _finite_number  # noqa: E402

_finite = _finite_number  # one validator for numbers, shared with coursekit.metrics


def _high_frequency_sign(num: np.ndarray, den: np.ndarray) -> int:
    """Sign of the ratio of leading coefficients (the sign of the plant's gain)."""
    return 1 if num[0] * den[0] > 0 else -1


# ---------------------------------------------------------------- the computation


def loop_polynomials(num: np.ndarray, den: np.ndarray, pd_zero: float,
                     pi_zero: float) -> tuple[np.ndarray, np.ndarray]:
    """``L(s) = (s + z_PD)(s + z_PI) N(s) / (s D(s))``, not simplified: ``(loop_num, loop_den)``."""
    zeros = np.polymul([1.0, pd_zero], [1.0, pi_zero])
    return np.polymul(zeros, num), np.polymul([1.0, 0.0], den)


def requirement_region(overshoot_pct: float, settling_time: float) -> tuple[float, float]:
    """``(zeta_min, sigma_max)``: poles with damping ratio ``>= zeta_min`` and real part ``<= sigma_max`` meet both requirements."""
    zeta = float(specs.damping_ratio(overshoot_pct))
    pole = complex(specs.design_pole(overshoot_pct, settling_time))
    return zeta, float(pole.real)


def in_region(points: np.ndarray, zeta_min: float, sigma_max: float) -> np.ndarray:
    """Which ``points`` lie in the region (damping ratio ``>= zeta_min``, real part ``<= sigma_max``)."""
    p = np.asarray(points, dtype=complex)
    with np.errstate(invalid="ignore"):
        cos_angle = -p.real / np.abs(p)  # = damping ratio of a pole at p
        return np.isfinite(p) & (p.real <= sigma_max + 1e-12) & (cos_angle >= zeta_min - 1e-12)


@dataclass(frozen=True, eq=False)
class ExplorerState:
    """Everything one slider position shows. Arrays are numpy; see :func:`update`."""

    # inputs
    pd_zero: float
    pi_zero: float
    gain: float
    overshoot_pct: float
    settling_time: float
    gain_sign: int                   # sign of k along the drawn locus
    rules_sign: int                  # -1: positive-feedback rules (0 deg angle condition)
    # the loop
    loop_num: np.ndarray             # (s+z_PD)(s+z_PI) N(s)
    loop_den: np.ndarray             # s D(s)
    open_loop_poles: np.ndarray
    open_loop_zeros: np.ndarray
    pid_gains: tuple[float, float, float]  # (Kp, Ki, Kd)
    # the locus
    locus_gains: np.ndarray          # (n_gains,), signed, starting at 0
    locus: np.ndarray                # (n_gains, order) complex, sorted into branches
    # requirements
    design_pole: complex
    zeta_min: float
    sigma_max: float
    angle_deficiency_deg: float      # nan if undefined at this position
    # the closed loop at `gain`
    closed_loop_poles: np.ndarray    # all roots of loop_den + gain * loop_num
    hidden_poles: np.ndarray         # those cancelled by a zero (not seen in the step response)
    stable: bool                     # every closed-loop pole, hidden ones included, has Re < 0
    io_stable: bool                  # the poles of T(s) (hidden ones excluded) have Re < 0
    poles_in_region: bool            # every pole of T(s) meets both requirements
    cl_num: np.ndarray               # T(s) after cancellation
    cl_den: np.ndarray
    final_value: float               # T(0) (nan if not io_stable)
    t: np.ndarray
    y: np.ndarray                    # unit-step response (nan if it does not exist)
    overshoot_pct_measured: float    # against the reference 1 (coursekit.metrics)
    settling_time_measured: float    # 2 % band of the reference; inf if not settled
    steady_state_error: float        # reference - mean of the last 5 % of y
    overshoot_pct_final: float       # against the final value (MATLAB stepinfo style)
    settling_time_final: float
    flags: tuple[str, ...] = field(default_factory=tuple)

    @property
    def steady_state_error_exact(self) -> float:
        """``1 - T(0)``: the error the loop settles to (nan if it does not settle)."""
        return 1.0 - self.final_value

    def summary(self) -> str:
        """One line with the numbers a slider label shows."""
        def f(x: float, unit: str = "", digits: int = 3) -> str:
            if math.isnan(x):
                return "n/a"
            if math.isinf(x):
                return "never" if unit == " s" else "inf"
            return f"{x:.{digits}g}{unit}"
        status = "stable" if self.stable else ("unstable" if not self.io_stable else "hidden mode")
        return (f"K={self.gain:.4g}: {status}; OS {f(self.overshoot_pct_measured, ' %')}, "
                f"Ts {f(self.settling_time_measured, ' s')}, e_ss {f(self.steady_state_error)}, "
                f"angle deficiency {f(self.angle_deficiency_deg, ' deg')}")


def _plot_scale(poles: np.ndarray, zeros: np.ndarray, design_pole: complex) -> float:
    """A length on the s-plane: the largest distance of the poles, zeros and design pole from 0."""
    pts = np.concatenate([np.asarray(poles, dtype=complex), np.asarray(zeros, dtype=complex),
                          [design_pole]])
    pts = pts[np.isfinite(pts)]
    return float(max(1.0, np.max(np.abs(pts)))) if pts.size else 1.0


def locus_gain_grid(loop_num: np.ndarray, loop_den: np.ndarray, gain_sign: int, k_ref: float,
                    n_gains: int = N_GAINS, scale: float = 1.0) -> np.ndarray:
    """``n_gains`` gain magnitudes (``0`` first, increasing) for a smooth locus.

    Half of them log-spaced over :data:`GAIN_DECADES` around ``k_ref``; the rest
    inserted, in up to four rounds, in the intervals where the roots move furthest
    (more than 2 % of ``scale`` in total), skipping intervals where every root is
    already far outside the plot (beyond ``20 scale``).
    """
    return _refined_locus(loop_num, loop_den, gain_sign, k_ref, n_gains, scale)[0]


def _refined_locus(loop_num: np.ndarray, loop_den: np.ndarray, gain_sign: int, k_ref: float,
                   n_gains: int, scale: float) -> tuple[np.ndarray, np.ndarray]:
    """:func:`locus_gain_grid` and the sorted locus on it (the roots computed once)."""
    n_base = max(2, n_gains // 2)
    grid = np.concatenate([[0.0], k_ref * np.logspace(*GAIN_DECADES, n_base - 1)])
    with np.errstate(all="ignore"):
        roots = locus_roots(loop_num, loop_den, gain_sign * grid, sort=False)
    big = 1e6 * scale
    for _ in range(4):
        budget = n_gains - grid.size
        if budget <= 0:
            break
        with np.errstate(all="ignore"):
            rr = np.where(np.isfinite(roots), roots, big)
            _best, jump = _match(rr)
            near = np.min(np.abs(rr), axis=1)
        on_plot = np.minimum(near[:-1], near[1:]) < 20.0 * scale
        candidates = np.flatnonzero((jump > 0.02 * scale) & on_plot)
        if candidates.size == 0:
            break
        chosen = candidates[np.argsort(jump[candidates])[::-1][:budget]]
        lo, hi = grid[chosen], grid[chosen + 1]
        mid = np.where(lo > 0, np.sqrt(lo * hi), 0.5 * hi)
        mid = mid[(mid > lo) & (mid < hi)]
        if mid.size == 0:
            break
        with np.errstate(all="ignore"):
            new_roots = locus_roots(loop_num, loop_den, gain_sign * mid, sort=False)
        grid = np.concatenate([grid, mid])
        roots = np.concatenate([roots, new_roots])
        order = np.argsort(grid, kind="stable")
        grid, roots = grid[order], roots[order]
    with np.errstate(all="ignore"):
        return grid, _sort_branches(roots)


def _reference_gain(loop_num: np.ndarray, loop_den: np.ndarray, pole: complex, gain: float) -> float:
    """A gain scale for the locus grid: the magnitude-condition gain at the design pole."""
    try:
        k = abs(float(rootlocus.gain_for_point(control.tf(loop_num, loop_den), pole)))
    except Exception:  # the design pole on a zero or pole of the loop
        k = math.nan
    if not (math.isfinite(k) and k > 0):
        k = abs(gain) if gain != 0 else 1.0
    return k


def update(plant: Any, pd_zero: float, pi_zero: float, gain: float,
           overshoot_pct: float, settling_time: float, gain_sign: int | None = None,
           t_final: float = 2.0, *, n_gains: int = N_GAINS, n_samples: int = N_SAMPLES,
           locus_gains: np.ndarray | None = None) -> ExplorerState:
    """One slider position: locus, design pole and region, closed loop, step metrics.

    ``plant``: a SISO python-control system (or ``(num, den)``). ``pd_zero``,
    ``pi_zero``: the controller's zeros sit at ``-pd_zero`` and ``-pi_zero``.
    ``gain``: the controller's ``K`` (signed). ``overshoot_pct``, ``settling_time``: the
    requirements. ``gain_sign``: which locus to draw (default: the sign of ``gain``).
    ``t_final``: length of the step response (s). ``locus_gains``: gains (of any
    sign) to use instead of the default grid of ``n_gains`` gains.
    """
    num, den = _plant_coefficients(plant)
    pd_zero = _finite("pd_zero", pd_zero)
    pi_zero = _finite("pi_zero", pi_zero)
    gain = _finite("gain", gain)
    overshoot_pct = _finite("overshoot_pct", overshoot_pct)
    settling_time = _finite("settling_time", settling_time)
    t_final = _finite("t_final", t_final)
    if settling_time <= 0:
        raise ValueError(f"settling_time must be positive, got {settling_time}")
    if t_final <= 0:
        raise ValueError(f"t_final must be positive, got {t_final}")
    if gain_sign is None:
        gain_sign = -1 if gain < 0 else 1
    if isinstance(gain_sign, bool) or gain_sign not in (1, -1):
        raise ValueError(f"gain_sign must be +1 or -1, got {gain_sign!r}")
    gain_sign = int(gain_sign)
    if not (isinstance(n_gains, int) and n_gains >= 2):
        raise ValueError(f"n_gains must be an integer >= 2, got {n_gains!r}")
    if not (isinstance(n_samples, int) and n_samples >= 2):
        raise ValueError(f"n_samples must be an integer >= 2, got {n_samples!r}")
    try:
        pole = complex(specs.design_pole(overshoot_pct, settling_time))
        zeta_min = float(specs.damping_ratio(overshoot_pct))
    except ValueError as exc:
        raise ValueError(f"overshoot_pct / settling_time: {exc}") from exc
    sigma_max = pole.real
    flags: list[str] = []

    loop_num, loop_den = loop_polynomials(num, den, pd_zero, pi_zero)
    rules_sign = gain_sign * _high_frequency_sign(loop_num, loop_den)  # = rootlocus.rule_sign
    open_loop_poles = np.roots(loop_den)
    open_loop_zeros = np.roots(loop_num) if loop_num.size > 1 else np.array([], dtype=complex)
    pid = tuple(float(g) for g in rootlocus.pid_gains(pd_zero, pi_zero, gain))

    # --- the locus
    if locus_gains is None:
        k_ref = _reference_gain(loop_num, loop_den, pole, gain)
        scale = _plot_scale(open_loop_poles, open_loop_zeros, pole)
        grid, locus = _refined_locus(loop_num, loop_den, gain_sign, k_ref, n_gains, scale)
        locus_gains = gain_sign * grid
    else:
        locus_gains = np.atleast_1d(np.asarray(locus_gains, dtype=float))
        if not np.all(np.isfinite(locus_gains)):
            raise ValueError("locus_gains must be finite")
        with np.errstate(all="ignore"):
            locus = locus_roots(loop_num, loop_den, locus_gains)

    # --- angle condition at the design pole
    try:
        with np.errstate(all="ignore"):
            deficiency = float(rootlocus.angle_deficiency(control.tf(loop_num, loop_den), pole,
                                                          gain_sign=rules_sign))
    except (ValueError, ArithmeticError, np.linalg.LinAlgError) as exc:
        deficiency = math.nan
        flags.append(f"angle deficiency undefined at the design pole: {exc}")
    if not math.isfinite(deficiency):
        deficiency = math.nan

    # --- the closed loop at the current gain
    with np.errstate(all="ignore"):
        cl_all = locus_roots(loop_num, loop_den, np.array([gain]), sort=False)[0]
    num_r, den_r, hidden = _cancel_common_roots(loop_num, loop_den)
    cl_num = gain * num_r
    cl_den = closed_loop_characteristic(num_r, den_r, np.array([gain]))[0]
    io_poles = np.roots(np.trim_zeros(cl_den, "f")) if np.trim_zeros(cl_den, "f").size > 1 \
        else np.array([], dtype=complex)
    improper = cl_den[0] == 0.0 and gain != 0.0
    if improper:
        flags.append("the characteristic polynomial loses its leading coefficient at this gain "
                     "(a closed-loop pole at infinity): T(s) is improper, no step response")
    io_stable = bool(not improper and np.all(io_poles.real < 0))
    # hidden poles come from np.roots of the loop polynomials: a cancelled root at the
    # origin is exactly 0 there (it is only ~1e-16 among the characteristic roots)
    stable = bool(io_stable and np.all(hidden.real < 0))
    hidden_unstable = hidden[hidden.real >= 0] if hidden.size else hidden
    if hidden.size:
        where = ", ".join(_fmt_complex(h) for h in hidden)
        flags.append(f"pole-zero cancellation at s = {where}: a closed-loop pole there is "
                     "hidden from the step response")
    if hidden_unstable.size and io_stable:
        flags.append("the step response looks stable but the loop is not: the cancelled pole "
                     + ("is marginal (on the imaginary axis)" if np.all(hidden_unstable.real == 0)
                        else "is unstable"))
    if gain == 0.0:
        flags.append("K = 0: no feedback, the output stays at 0")
    if not io_stable and not improper:
        flags.append("the closed loop is unstable: no overshoot, settling time or final value")
    poles_in_region = bool(io_poles.size > 0 and np.all(in_region(io_poles, zeta_min, sigma_max))) \
        if io_stable else False

    # --- the step response and its metrics
    t = np.linspace(0.0, t_final, n_samples)
    nan, inf = math.nan, math.inf
    final_value = nan
    os_m, ts_m, ess_m, os_f, ts_f = nan, inf, nan, nan, inf
    if improper:
        y = np.full_like(t, nan)
    else:
        y = step_response(cl_num, cl_den, t)
        if io_stable:
            final_value = float(np.polyval(cl_num, 0.0) / np.polyval(cl_den, 0.0))
        if np.all(np.isfinite(y)):
            if io_stable:
                m = metrics.step_metrics(t, y, 1.0)
                os_m, ts_m, ess_m = m.overshoot_pct, m.settling_time, m.steady_state_error
                if final_value != 0.0 and math.isfinite(final_value):
                    os_f = metrics.overshoot_pct(t, y, final_value)
                    ts_f = metrics.settling_time(t, y, final_value)
                else:
                    flags.append("the final value is 0: overshoot and settling time relative "
                                 "to it are undefined")
        else:
            flags.append("the step response overflows within t_final")
    return ExplorerState(
        pd_zero=pd_zero, pi_zero=pi_zero, gain=gain, overshoot_pct=overshoot_pct,
        settling_time=settling_time, gain_sign=gain_sign, rules_sign=rules_sign,
        loop_num=loop_num, loop_den=loop_den, open_loop_poles=open_loop_poles,
        open_loop_zeros=open_loop_zeros, pid_gains=pid,  # type: ignore[arg-type]
        locus_gains=locus_gains, locus=locus, design_pole=pole, zeta_min=zeta_min,
        sigma_max=sigma_max, angle_deficiency_deg=deficiency, closed_loop_poles=cl_all,
        hidden_poles=hidden, stable=stable, io_stable=io_stable,
        poles_in_region=poles_in_region, cl_num=cl_num, cl_den=cl_den,
        final_value=final_value, t=t, y=y, overshoot_pct_measured=os_m,
        settling_time_measured=ts_m, steady_state_error=ess_m, overshoot_pct_final=os_f,
        settling_time_final=ts_f, flags=tuple(flags),
    )


def _fmt_complex(z: complex) -> str:
    z = complex(z)
    if abs(z.imag) < 1e-12 * max(1.0, abs(z.real)):
        return f"{z.real:.4g}"
    return f"{z.real:.4g} {'+' if z.imag >= 0 else '-'} j{abs(z.imag):.4g}"


def state_for(plant_name: str, **overrides: Any) -> ExplorerState:
    """:func:`update` at the default slider values for ``plant_name``, with ``overrides``."""
    defaults = default_ranges(plant_name)
    kwargs: dict[str, Any] = {**defaults.values(), **overrides}
    return update(plant_choices()[plant_name], **kwargs)
