"""The root-locus explorer's pure function, and where it starts on each plant.

The root-locus explorer (:mod:`coursekit.views.explorer_web`: one browser module, the same
in the static book and as a JupyterLab widget; this function is its Python reference) lets a reader
place the two zeros and the gain of cintra2021's PID (Section 5.3, Eq. (84)),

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
  into continuous branches (:mod:`coursekit.design.explorer_locus`). The same
  polynomials as ``control.root_locus_map`` of ``control.tf(loop_num, loop_den)``,
  so the two agree on the same gains;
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

**Which plants.** The explorer works on plant objects, never on names: :func:`models` lists the
:class:`~coursekit.plants.LinearModel` of every registered plant that has an explorer preset
(:meth:`coursekit.plants.Plant.explorer_models`), and a menu shows each by its ``label``.
:func:`default_ranges` reads the model's :class:`~coursekit.plants.ExplorerPreset`: the starting
design it gives, or the one cintra2021's procedure gives on the model (:func:`thesis_procedure`)
when it gives none; :func:`state_for` is :func:`update` there. :func:`update` itself takes a
:class:`~coursekit.plants.LinearModel` or any SISO python-control system.

**Which sign of gain, which rules.** ``gain`` is the controller's ``K``, with its sign (cintra2021
uses ``K = +1.7924``). The locus drawn is the one the current gain lies on: ``k`` from 0 towards
``+inf`` if ``gain_sign = +1``, towards ``-inf`` if ``-1`` (default: the sign of ``gain``, ``+1``
for ``gain = 0``). Sketching rules depend on the sign of ``k`` times the loop's high-frequency
gain: for the robot's plant, whose gain is negative (``-0.8401 s/(s^2 - 91.4209)``), a positive
``K`` follows the *positive-feedback* rules (angle condition ``0° + k 360°``), which is why the
thesis uses them. :attr:`ExplorerState.rules_sign` is that sign, ``-1`` for the positive-feedback
rules, and it is what is passed to ``angle_deficiency``.

**Every slider position is valid.** Zeros exactly on a plant pole or at the origin, a design pole
on a zero, ``K = 0``, a gain at which the characteristic polynomial loses its leading
coefficient, an unstable loop: each gives a state, with ``nan``/``inf`` where a number does not
exist and a reason in :attr:`ExplorerState.flags`. Only programmer errors raise
:class:`ValueError` naming the parameter: a NaN or infinite number, a plant that is not SISO, a
``gain_sign`` other than ``+1``/``-1``, a non-positive ``t_final`` or settling time, an overshoot
outside the range :func:`coursekit.design.specs.design_pole` accepts.

**Hidden modes.** ``T(s)`` is computed after cancelling the roots shared by the loop's numerator
and denominator: with cintra2021's controller the PI pole at ``s = 0`` cancels the plant's zero at
``s = 0`` exactly, so one closed-loop pole sits at the origin for every gain, invisible from the
reference to the tilt (the robot may roll at any constant wheel speed while balancing). Such poles
are in :attr:`ExplorerState.hidden_poles`; they count for internal stability, not for the step.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

import control
import numpy as np

from coursekit import metrics, validators
from coursekit.design import rootlocus, specs
from coursekit.design.explorer_locus import (
    N_GAINS,
    in_region,
    loop_polynomials,
    plot_scale,
    reference_gain,
    sorted_locus,
)
from coursekit.numerics import (
    cancel_common_roots,
    closed_loop_characteristic,
    locus_roots,
    siso_polynomials,
    step_response,
)
from coursekit.plants import LinearModel, all_plants

__all__ = [
    "N_SAMPLES",
    "ExplorerDefaults",
    "ExplorerState",
    "SliderRange",
    "default_ranges",
    "format_complex",
    "format_number",
    "models",
    "state_for",
    "thesis_procedure",
    "update",
]

#: Samples of the step response.
N_SAMPLES = 401
#: A final value under this share of the reference: the response returns to 0 (explorer.js's too).
FINAL_NEAR_ZERO = 0.05


# ------------------------------------------------------------------ models and ranges


def models() -> list[LinearModel]:
    """The linear models the explorers offer, in menu order (each shown by its ``label``).

    Every registered plant's :meth:`~coursekit.plants.Plant.explorer_models` (the
    versions with an :class:`~coursekit.plants.ExplorerPreset`), plants in
    registration order: cintra2021's published and corrected robot, teles2019's
    printed propeller plant, then any plant registered later.
    """
    return [m for p in all_plants() for m in p.explorer_models()]


@dataclass(frozen=True)
class SliderRange:
    """One slider: its limits, step, starting value and label (in the problem's words)."""

    min: float
    max: float
    step: float
    value: float
    label: str

    def __post_init__(self) -> None:
        for name in ("min", "max", "value"):
            validators.finite_number(name, getattr(self, name))
        validators.positive("step", validators.finite_number("step", self.step))
        if not self.min < self.max:
            raise ValueError(f"min must be below max, got {self.min} and {self.max}")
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
    """Default slider ranges (and starting values) of an explorer on one linear model."""

    model: LinearModel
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


def _explorer_model(model: object) -> LinearModel:
    """``model`` if it is a :class:`~coursekit.plants.LinearModel` with an explorer preset."""
    if not isinstance(model, LinearModel) or model.preset is None:
        offered = ", ".join(repr(m) for m in models())
        raise ValueError(f"model must be a LinearModel with an explorer preset (one of {offered}), "
                         f"got {model!r}")
    return model


def default_ranges(model: LinearModel) -> ExplorerDefaults:
    """Slider ranges and starting values for the explorer on ``model`` (built once per model).

    From ``model.preset``: the requirements, their slider ranges and the step
    response's length; the starting PD zero, PI zero and gain as the preset gives
    them (cintra2021's own design on its published plant, a PID matching
    teles2019's reported response on the propeller) or, when it gives none, the
    design the thesis's procedure gives on ``model`` (:func:`thesis_procedure`): PD
    zero from the angle condition at the design pole, the preset's PI zero, and the
    gain from the magnitude condition, unrounded (the explorer's typed inputs keep
    them exact; a slider's step never moves them). Each range contains the degenerate
    positions (a zero at the origin or on a plant pole).
    """
    return _default_ranges(_explorer_model(model))


@lru_cache(maxsize=64)
def _default_ranges(model: LinearModel) -> ExplorerDefaults:
    preset = model.preset
    assert preset is not None
    spec = {"overshoot_pct": preset.overshoot_pct, "settling_time": preset.settling_time}
    if preset.start is None:
        start = {**spec, **thesis_procedure(model, pi_zero=preset.pi_zero, **spec)}
    else:
        start = {**spec, **{k: float(preset.start[k]) for k in ("pd_zero", "pi_zero", "gain")}}
    os_rng, ts_rng = preset.overshoot_range, preset.settling_range
    poles = np.roots(siso_polynomials(model.tf)[1])
    reach = max(20.0, 2.0 * float(np.max(np.abs(poles))) if poles.size else 20.0)
    reach = float(math.ceil(max(reach, 2.0 * abs(start["pd_zero"])) / 5.0) * 5.0)
    k0 = abs(start["gain"])
    return ExplorerDefaults(
        model=model,
        pd_zero=SliderRange(-reach, reach, 0.01, start["pd_zero"],
                            "PD zero z_PD (zero at s = -z_PD)"),
        pi_zero=SliderRange(-2.0, max(2.0, float(math.ceil(2.0 * start["pi_zero"]))), 0.01,
                            start["pi_zero"], "PI zero z_PI (zero at s = -z_PI)"),
        gain=SliderRange(0.0, _nice_ceiling(4.0 * k0), _nice_ceiling(4.0 * k0) / 1000.0,
                         start["gain"], "loop gain K (= K_d)"),
        overshoot_pct=SliderRange(os_rng[0], os_rng[1], os_rng[2], start["overshoot_pct"],
                                  "maximum overshoot (%)"),
        settling_time=SliderRange(ts_rng[0], ts_rng[1], ts_rng[2], start["settling_time"],
                                  "settling time, 2 % (s)"),
        t_final=preset.t_final,
        source=preset.source,
    )


def _system(plant: object) -> object:
    """A :class:`~coursekit.plants.LinearModel`'s transfer function; anything else as given."""
    return plant.tf if isinstance(plant, LinearModel) else plant


def thesis_procedure(plant: LinearModel | control.LTI, *, overshoot_pct: float,
                     settling_time: float, pi_zero: float) -> dict[str, float]:
    """cintra2021's Section 5.3 procedure on ``plant``: PD zero, PI zero and gain.

    ``plant``: a :class:`~coursekit.plants.LinearModel` or a SISO system. The
    design pole from the requirements; the PD zero that supplies the angle
    deficiency of ``G(s)`` there (with the rules for ``K > 0``: positive-feedback
    rules when the plant's gain is negative); the PI zero as given; the gain from
    the magnitude condition on ``G(s)(s + z_PD)(s + z_PI)/s``. Uses
    :mod:`coursekit.design.rootlocus` throughout. Raises :class:`ValueError` (from
    ``zero_for_angle``) if no real zero can supply the angle.
    """
    system = _system(plant)
    pole = complex(specs.design_pole(overshoot_pct, settling_time))
    rules = rootlocus.rule_sign(system, controller_gain=1.0)  # K > 0, negative feedback
    theta = rootlocus.angle_deficiency(system, pole, gain_sign=rules)
    pd_zero = float(rootlocus.zero_for_angle(pole, theta))
    num, den = siso_polynomials(system)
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


# ---------------------------------------------------------------- the computation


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

    def overshoot_text(self) -> str:
        """The overshoot as the browser explorer words it (the peak, if it ends near 0: :data:`FINAL_NEAR_ZERO`)."""
        y = np.asarray(self.y, dtype=float)[np.isfinite(self.y)]
        if abs(self.final_value) < FINAL_NEAR_ZERO and np.isfinite(self.overshoot_pct_measured) and y.size:
            return f"returns to 0: OS not defined, peak {float(y[np.argmax(np.abs(y))]):.3g}"
        return f"OS {format_number(self.overshoot_pct_measured, ' %')}"

    def summary(self) -> str:
        """One line with the numbers a slider label shows."""
        f = format_number
        status = "stable" if self.stable else ("unstable" if not self.io_stable else "hidden mode")
        return (f"K={self.gain:.4g}: {status}; {self.overshoot_text()}, "
                f"Ts {f(self.settling_time_measured, ' s')}, e_ss {f(self.steady_state_error)}, "
                f"angle deficiency {f(self.angle_deficiency_deg, ' deg')}")


def update(plant: LinearModel | control.LTI, pd_zero: float, pi_zero: float, gain: float,
           overshoot_pct: float, settling_time: float, gain_sign: int | None = None,
           t_final: float = 2.0, *, n_gains: int = N_GAINS, n_samples: int = N_SAMPLES,
           locus_gains: np.ndarray | None = None) -> ExplorerState:
    """One slider position: locus, design pole and region, closed loop, step metrics.

    ``plant``: a :class:`~coursekit.plants.LinearModel` (its ``tf``) or a SISO
    python-control system (or ``(num, den)``). ``pd_zero``,
    ``pi_zero``: the controller's zeros sit at ``-pd_zero`` and ``-pi_zero``.
    ``gain``: the controller's ``K`` (signed). ``overshoot_pct``, ``settling_time``: the
    requirements. ``gain_sign``: which locus to draw (default: the sign of ``gain``).
    ``t_final``: length of the step response (s). ``locus_gains``: gains (of any
    sign) to use instead of the default grid of ``n_gains`` gains.
    """
    num, den = siso_polynomials(_system(plant))
    pd_zero = validators.finite_number("pd_zero", pd_zero)
    pi_zero = validators.finite_number("pi_zero", pi_zero)
    gain = validators.finite_number("gain", gain)
    overshoot_pct = validators.finite_number("overshoot_pct", overshoot_pct)
    settling_time = validators.finite_number("settling_time", settling_time)
    t_final = validators.finite_number("t_final", t_final)
    validators.positive("settling_time", settling_time)
    validators.positive("t_final", t_final)
    if gain_sign is None:
        gain_sign = -1 if gain < 0 else 1
    gain_sign = validators.sign("gain_sign", gain_sign)
    n_gains = validators.integer("n_gains", n_gains, minimum=2)
    n_samples = validators.integer("n_samples", n_samples, minimum=2)
    try:
        pole = complex(specs.design_pole(overshoot_pct, settling_time))
        zeta_min = float(specs.damping_ratio(overshoot_pct))
    except ValueError as exc:
        raise ValueError(f"overshoot_pct / settling_time: {exc}") from exc
    sigma_max = pole.real
    flags: list[str] = []

    loop_num, loop_den = loop_polynomials(num, den, pd_zero, pi_zero)
    # the sign of the loop's high-frequency gain times gain_sign (= rootlocus.rule_sign)
    rules_sign = gain_sign * (1 if loop_num[0] * loop_den[0] > 0 else -1)
    open_loop_poles = np.roots(loop_den)
    open_loop_zeros = np.roots(loop_num) if loop_num.size > 1 else np.array([], dtype=complex)
    pid = tuple(float(g) for g in rootlocus.pid_gains(pd_zero, pi_zero, gain))

    # --- the locus
    if locus_gains is None:
        k_ref = reference_gain(loop_num, loop_den, pole, gain)
        scale = plot_scale(open_loop_poles, open_loop_zeros, pole)
        grid, locus = sorted_locus(loop_num, loop_den, gain_sign, k_ref, n_gains, scale)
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
    num_r, den_r, hidden = cancel_common_roots(loop_num, loop_den)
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
        where = ", ".join(format_complex(h) for h in hidden)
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


def format_number(x: float, unit: str = "", digits: int = 3, never: str = "never") -> str:
    """``x`` to ``digits`` significant digits and ``unit``; NaN is ``"n/a"``, infinity ``"inf"``
    (or ``never`` when ``unit`` is ``" s"``: a time that is never reached)."""
    if math.isnan(x):
        return "n/a"
    if math.isinf(x):
        return never if unit == " s" else "inf"
    return f"{x:.{digits}g}{unit}"


def format_complex(z: complex) -> str:
    """``z`` in four significant digits, ``a`` or ``a +/- jb`` (the flags' and the live message's format)."""
    z = complex(z)
    if abs(z.imag) < 1e-12 * max(1.0, abs(z.real)):
        return f"{z.real:.4g}"
    return f"{z.real:.4g} {'+' if z.imag >= 0 else '-'} j{abs(z.imag):.4g}"


def state_for(model: LinearModel, **overrides: Any) -> ExplorerState:
    """:func:`update` on ``model`` at its default slider values (:func:`default_ranges`), with ``overrides``."""
    defaults = default_ranges(model)
    kwargs: dict[str, Any] = {**defaults.values(), **overrides}
    return update(model, **kwargs)
