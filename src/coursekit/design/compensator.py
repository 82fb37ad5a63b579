"""Any compensator ``C(s) = K prod(s - z) / prod(s - p)``, as the design studio holds it.

The browser studio's module ``coursekit/views/explorer_web/compensator.js`` is this module's twin:
the same JSON, the same arithmetic (so the same coefficients, bit for bit, on one machine) and the
same sentences; the browser tests compare the two.

**The representation.** ``{"gain": K, "zeros": [[re, im], ...], "poles": [[re, im], ...]}``. Roots
are positions in the s-plane (what the studio draws and drags): a zero at ``re = -5`` is the factor
``(s + 5)``. An entry with ``im > 0`` stands for a complex-conjugate *pair* (its upper member, the
lower one implied), ``im == 0`` for one real root; ``im < 0`` is refused. :class:`Compensator`
stores the entries the same way, as complex numbers. At most :data:`MAX_ROOTS` roots, zeros and
poles together, a pair counting 2 (the studio's limit).

**The transfer function** (:attr:`Compensator.tf`) multiplies out each entry's real factor,
``s - r`` or ``s^2 - 2 a s + (a^2 + b^2)`` for the pair ``a ± jb``, in the listed order, so its
coefficients are exactly real.

**Problems** (:meth:`Compensator.problems`) are sentences, in this order: a gain of 0; a pole of
the compensator on one of its zeros; a zero of the compensator on a plant pole, or a pole on a plant
zero (with what the hidden mode does: it decays, never decays, or grows); the compensator improper
(an ideal PID, whose sampled loop runs the PID's difference equation, or not a PID, which cannot be
sampled); the loop ``C G`` improper. "On" means within :data:`CANCEL_RTOL` of the larger
magnitude of the two (at least :data:`CANCEL_FLOOR`). Numbers in them have four significant digits
(:func:`format_number`), as the JavaScript writes them.

**Edits** (:meth:`~Compensator.add_root`, :meth:`~Compensator.remove_root`,
:meth:`~Compensator.move_root`) return new compensators. A pair moved onto or below the real axis
becomes two equal real roots at its real part (``(s - a)^2 + b^2`` goes continuously to
``(s - a)^2``, and the order stays); a real root stays real unless ``pair=True``.

Bad input raises :class:`ValueError` naming the field (``zeros[1]``, ``gain``, ``tf``).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from decimal import ROUND_HALF_UP, Decimal
from typing import Any

import control
import numpy as np

from coursekit import validators
from coursekit.design.leadlag import LeadLag
from coursekit.design.loops import as_siso_tf
from coursekit.design.redesign import FilteredPID

__all__ = ["AXIS_RTOL", "CANCEL_FLOOR", "CANCEL_RTOL", "FOLD_RTOL", "MAX_ROOTS", "PRESETS", "Compensator",
           "format_number"]

#: At most this many roots, zeros and poles together, a pair counting 2.
MAX_ROOTS = 8
#: A root is "on" another within this fraction of the larger magnitude of the two ...
CANCEL_RTOL = 1e-3
#: ... taken as at least this (rad/s), so that roots at the origin meet.
CANCEL_FLOOR = 1e-3
#: A cancelled root whose real part is within this fraction of its magnitude (at least 1) is on the axis.
AXIS_RTOL = 1e-9
#: :meth:`Compensator.from_tf`: a root with ``|im|`` below this fraction of its magnitude is real
#: (``numpy.roots`` finds a k-fold real root within about ``eps**(1/k)`` of it, off the axis).
FOLD_RTOL = 1e-4
#: The shapes :meth:`Compensator.preset` knows.
PRESETS = ("pid", "pid-filter", "lead", "lag", "lead-lag")
_FIELDS = ("gain", "zeros", "poles")
_KINDS = {"zero": "zeros", "pole": "poles"}


def format_number(x: float) -> str:
    """``x`` in four significant digits as ``compensator.js`` writes it: rounded half away from zero
    (JavaScript's ``toPrecision``), positional from 1e-4 to 1e6, else ``1.234e+7``; 0 is ``"0"``."""
    x = validators.real("x", x)
    if x == 0.0:
        return "0"
    d = Decimal(abs(x))
    r = float(d.quantize(Decimal(1).scaleb(d.adjusted() - 3), rounding=ROUND_HALF_UP))
    if 1e-4 <= r < 1e6:
        text = repr(r)
        text = text[:-2] if text.endswith(".0") else text
    else:
        mantissa, exp = f"{r:.3e}".split("e")
        mantissa = mantissa.rstrip("0").rstrip(".")
        e = int(exp)
        text = f"{mantissa}e{'+' if e >= 0 else '-'}{abs(e)}"
    return ("-" if x < 0 else "") + text


def _root_text(r: complex) -> str:
    return f"{format_number(r.real)} ± j{format_number(r.imag)}" if r.imag > 0 else format_number(r.real)


def _polymul(a: Sequence[float], b: Sequence[float]) -> list[float]:
    """numerics.js's ``polymul``, the same sums in the same order."""
    out = [0.0] * (len(a) + len(b) - 1)
    for i, ai in enumerate(a):
        for j, bj in enumerate(b):
            out[i + j] += ai * bj
    return out


def _factor(r: complex) -> list[float]:
    a, b = r.real, r.imag
    return [1.0, -2.0 * a, a * a + b * b] if b > 0 else [1.0, -a]


def _monic(entries: Iterable[complex]) -> list[float]:
    p = [1.0]
    for r in entries:
        p = _polymul(p, _factor(r))
    return p


def _order(entries: Iterable[complex]) -> int:
    return sum(2 if r.imag > 0 else 1 for r in entries)


def _zero(x: float) -> float:
    return x + 0.0   # -0.0 written as 0.0


def _entries(name: str, values: object) -> tuple[complex, ...]:
    if isinstance(values, (str, bytes)) or not isinstance(values, Iterable):
        raise ValueError(f"{name} must be a sequence of roots, got {values!r}")
    out = []
    for i, v in enumerate(values):
        z = validators.complex_point(f"{name}[{i}]", v)
        if z.imag < 0:
            raise ValueError(f"{name}[{i}] has im < 0 ({z}): a complex pair is given by its upper member, im > 0")
        out.append(complex(_zero(z.real), _zero(z.imag)))
    return tuple(out)


def _fold(rts: np.ndarray) -> tuple[complex, ...]:
    """The roots of a real polynomial as entries: real ones, and each pair by its upper member."""
    out: list[complex] = []
    for r in sorted((complex(v) for v in np.ravel(rts)), key=lambda z: (z.real, abs(z.imag), z.imag)):
        if abs(r.imag) <= FOLD_RTOL * abs(r):
            out.append(complex(r.real, 0.0))
        elif r.imag > 0:
            out.append(r)
    return tuple(out)


def _plant_polys(plant: object) -> tuple[np.ndarray, np.ndarray]:
    G = as_siso_tf("plant", plant)
    nums, dens = control.tfdata(G)
    num = np.trim_zeros(np.atleast_1d(np.asarray(nums[0][0], dtype=float)), "f")
    den = np.trim_zeros(np.atleast_1d(np.asarray(dens[0][0], dtype=float)), "f")
    if not (np.all(np.isfinite(num)) and np.all(np.isfinite(den))):
        raise ValueError("plant must have finite coefficients")
    if num.size == 0:
        raise ValueError("plant has a zero numerator")
    return num, den


def _upper(p: np.ndarray) -> list[complex]:
    rts = [complex(v) for v in (np.roots(p) if p.size > 1 else [])]
    return sorted((r for r in rts if r.imag >= 0), key=lambda z: (z.real, z.imag))


def _near(a: complex, b: complex) -> bool:
    return abs(a - b) <= CANCEL_RTOL * max(abs(a), abs(b), CANCEL_FLOOR)


def _hidden(p: complex) -> str:
    tol = AXIS_RTOL * max(1.0, abs(p))
    if p.real > tol:
        return "a hidden unstable mode (the closed loop is unstable, whatever its step response shows)"
    if p.real >= -tol:
        return ("a hidden mode on the imaginary axis (it never decays: the closed loop is not stable, "
                "whatever its step response shows)")
    return "that mode stays in the closed loop, hidden from the response"


@dataclass(frozen=True)
class Compensator:
    """``C(s) = gain * prod(s - z) / prod(s - p)``; a complex entry (``imag > 0``) is a conjugate pair.

    See the module docstring for the representation, the problems and the edits.
    """

    gain: float
    zeros: tuple[complex, ...] = ()
    poles: tuple[complex, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "gain", _zero(validators.real("gain", self.gain)))
        object.__setattr__(self, "zeros", _entries("zeros", self.zeros))
        object.__setattr__(self, "poles", _entries("poles", self.poles))
        n = _order(self.zeros) + _order(self.poles)
        if n > MAX_ROOTS:
            raise ValueError(f"the compensator has {n} roots (zeros and poles, a pair counting 2): at most {MAX_ROOTS}")

    # ------------------------------------------------------------ the transfer function and the JSON
    @property
    def polynomials(self) -> tuple[list[float], list[float]]:
        """``(num, den)``, highest power first: ``num = gain * prod``, each entry's real factor multiplied out."""
        return [self.gain * v for v in _monic(self.zeros)], _monic(self.poles)

    @property
    def tf(self) -> control.TransferFunction:
        """The compensator as a continuous-time :class:`control.TransferFunction` (real coefficients)."""
        num, den = self.polynomials
        return control.tf(num, den)

    @property
    def order(self) -> tuple[int, int]:
        """``(number of zeros, number of poles)``, a pair counting 2."""
        return _order(self.zeros), _order(self.poles)

    @property
    def proper(self) -> bool:
        nz, np_ = self.order
        return nz <= np_

    def roots(self) -> tuple[np.ndarray, np.ndarray]:
        """Every zero and every pole (pairs expanded: the upper member, then the lower)."""
        def members(entries: tuple[complex, ...]) -> np.ndarray:
            out: list[complex] = []
            for r in entries:
                out.append(r)
                if r.imag > 0:
                    out.append(r.conjugate())
            return np.array(out, dtype=complex)
        return members(self.zeros), members(self.poles)

    def to_json(self) -> dict[str, Any]:
        """The studio's JSON: ``{"gain": K, "zeros": [[re, im], ...], "poles": [[re, im], ...]}``."""
        return {"gain": self.gain, "zeros": [[r.real, r.imag] for r in self.zeros],
                "poles": [[r.real, r.imag] for r in self.poles]}

    @classmethod
    def from_json(cls, d: object) -> Compensator:
        """The compensator of the studio's JSON, checked field by field (unknown fields are refused)."""
        if not isinstance(d, dict):
            raise ValueError(f"compensator must be a dict {{gain, zeros, poles}}, got {d!r}")
        for key in d:
            if key not in _FIELDS:
                raise ValueError(f'compensator has an unknown field "{key}" (its fields: gain, zeros, poles)')
        if "gain" not in d:
            raise ValueError("gain must be a finite number, got nothing (the field is missing)")
        entries: dict[str, list[complex]] = {}
        for name in ("zeros", "poles"):
            values = d.get(name)
            if not isinstance(values, (list, tuple)):
                raise ValueError(f"{name} must be a list of [re, im] pairs, got {values!r}")
            entries[name] = []
            for i, r in enumerate(values):
                ok = isinstance(r, (list, tuple)) and len(r) == 2 and all(
                    isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in r)
                if not ok:
                    raise ValueError(f"{name}[{i}] must be a pair of finite numbers [re, im], got {r!r}")
                entries[name].append(complex(float(r[0]), float(r[1])))
        g = d["gain"]
        if isinstance(g, bool) or not isinstance(g, (int, float)) or not math.isfinite(g):
            raise ValueError(f"gain must be a finite number, got {g!r}")
        return cls(float(g), tuple(entries["zeros"]), tuple(entries["poles"]))

    @classmethod
    def from_tf(cls, tf: object) -> Compensator:
        """The compensator of a continuous SISO transfer function: its roots, pairs folded to their upper
        member (a root with ``|im|`` below :data:`FOLD_RTOL` of its magnitude counts as real), and
        ``gain`` the ratio of the leading coefficients."""
        if not isinstance(tf, control.TransferFunction):
            raise ValueError(f"tf must be a control.TransferFunction, got {type(tf).__name__}")
        if tf.ninputs != 1 or tf.noutputs != 1:
            raise ValueError(f"tf must be SISO, got {tf.noutputs} outputs and {tf.ninputs} inputs")
        if not tf.isctime():
            raise ValueError("tf must be continuous-time")
        nums, dens = control.tfdata(tf)
        num = np.atleast_1d(np.asarray(nums[0][0], dtype=float))
        den = np.atleast_1d(np.asarray(dens[0][0], dtype=float))
        if not (np.all(np.isfinite(num)) and np.all(np.isfinite(den))):
            raise ValueError("tf has a coefficient that is not finite")
        return cls._from_polynomials("tf", num, den)

    @classmethod
    def _from_polynomials(cls, name: str, num: np.ndarray, den: np.ndarray) -> Compensator:
        num, den = np.trim_zeros(num, "f"), np.trim_zeros(den, "f")
        if den.size == 0:
            raise ValueError(f"{name} has a zero denominator")
        if num.size == 0:
            return cls(0.0, (), _fold(np.roots(den)))
        return cls(float(num[0] / den[0]), _fold(np.roots(num)), _fold(np.roots(den)))

    # ------------------------------------------------------------ the course's designs in this form
    @classmethod
    def pid(cls, pd_zero: float, pi_zero: float, gain: float) -> Compensator:
        """The explorer's PID ``K (s + z_PD)(s + z_PI)/s``."""
        a, b = validators.real("pd_zero", pd_zero), validators.real("pi_zero", pi_zero)
        return cls(validators.real("gain", gain), (complex(-a), complex(-b)), (0j,))

    @classmethod
    def filtered_pid(cls, z1: float, z2: float, gain: float, tau: float) -> Compensator:
        """``K (s + z1)(s + z2)/(s (tau s + 1))``: gain ``K/tau``, zeros ``-z1, -z2``, poles 0 and ``-1/tau``."""
        a, b, k = validators.real("z1", z1), validators.real("z2", z2), validators.real("gain", gain)
        t = validators.positive("tau", tau)
        return cls(k / t, (complex(-a), complex(-b)), (0j, complex(-1.0 / t)))

    @classmethod
    def _first_order(cls, kind: str, zero: float, pole: float, gain: float) -> Compensator:
        z, p, k = validators.real("zero", zero), validators.real("pole", pole), validators.real("gain", gain)
        if not z < 0:
            raise ValueError(f"zero must be negative (a position in the left half-plane, the factor s - zero), got {z}")
        if not p < 0:
            raise ValueError(f"pole must be negative (a position in the left half-plane, the factor s - pole), got {p}")
        if kind == "lead" and not -z < -p:
            raise ValueError(f"a lead has its zero nearer the origin: |zero| < |pole|, got zero = {z}, pole = {p}")
        if kind == "lag" and not -p < -z:
            raise ValueError(f"a lag has its pole nearer the origin: |pole| < |zero|, got zero = {z}, pole = {p}")
        return cls(k, (complex(z),), (complex(p),))

    @classmethod
    def lead(cls, zero: float, pole: float, gain: float) -> Compensator:
        """``K (s - zero)/(s - pole)``, both negative, ``|zero| < |pole|``."""
        return cls._first_order("lead", zero, pole, gain)

    @classmethod
    def lag(cls, zero: float, pole: float, gain: float) -> Compensator:
        """``K (s - zero)/(s - pole)``, both negative, ``|pole| < |zero|``."""
        return cls._first_order("lag", zero, pole, gain)

    @classmethod
    def from_lead_lag(cls, ll: LeadLag) -> Compensator:
        """teles2019's ``K (s + z1)(s + z2)/((s + p1)(s + p2))`` (:class:`~coursekit.design.leadlag.LeadLag`):
        zeros at ``-z1, -z2`` (a complex ``z1, z2`` must be a conjugate pair), poles at ``-p1, -p2``."""
        if not isinstance(ll, LeadLag):
            raise ValueError(f"ll must be a LeadLag, got {type(ll).__name__}")

        def entries(name: str, values: Sequence[complex]) -> tuple[complex, ...]:
            a, b = (-validators.complex_point(f"ll.{name}[{i}]", v) for i, v in enumerate(values))
            if abs(a.imag) <= FOLD_RTOL * abs(a) and abs(b.imag) <= FOLD_RTOL * abs(b):
                return complex(a.real), complex(b.real)
            if abs(a - b.conjugate()) > FOLD_RTOL * max(abs(a), 1.0):
                raise ValueError(f"ll.{name} must be real or a complex-conjugate pair, got {tuple(values)}")
            return (complex(a.real, abs(a.imag)),)

        return cls(validators.real("ll.gain", ll.gain), entries("zeros", ll.zeros), entries("poles", ll.poles))

    @classmethod
    def from_filtered_pid(cls, pid: FilteredPID) -> Compensator:
        """``kp + ki/s + kd s/(tau s + 1)`` (:class:`~coursekit.design.redesign.FilteredPID`) =
        ``((kp tau + kd) s^2 + (kp + ki tau) s + ki) / (tau s^2 + s)``."""
        if not isinstance(pid, FilteredPID):
            raise ValueError(f"pid must be a FilteredPID, got {type(pid).__name__}")
        kp, ki, kd, tau = pid.kp, pid.ki, pid.kd, pid.tau
        num = np.trim_zeros(np.array([kp * tau + kd, kp + ki * tau, ki], dtype=float), "f")
        if num.size == 0:
            return cls(0.0, (), (0j, complex(-1.0 / tau)))
        return cls(float(num[0] / tau), _fold(np.roots(num)), (0j, complex(-1.0 / tau)))

    @classmethod
    def preset(cls, name: str, plant: object) -> Compensator:
        """``presetFor(name, plant)`` of compensator.js: a starting compensator scaled to the plant.

        With ``w`` the largest magnitude of the plant's nonzero poles (1 rad/s if it has none):
        ``"pid"`` ``K (s + w)(s + w/10)/s``; ``"pid-filter"`` the same over ``s/(10 w) + 1``; ``"lead"``
        zero ``-w``, pole ``-10 w``; ``"lag"`` zero ``-w/10``, pole ``-w/100``; ``"lead-lag"`` both.
        ``K`` has the sign of the plant's high-frequency gain and makes ``|C(jw) G(jw)| = 1``, or
        ``|C(2jw) G(2jw)| = 1`` when a pole or zero of the plant is on ``jw`` (``K = ±1`` when one is
        on ``2jw`` too).
        """
        validators.choice("name", name, PRESETS)
        num, den = _plant_polys(plant)
        w = max((abs(complex(p)) for p in (np.roots(den) if den.size > 1 else [])), default=0.0)
        if not w > 0:
            w = 1.0
        shapes = {
            "pid": ((-w, -w / 10), (0.0,)),
            "pid-filter": ((-w, -w / 10), (0.0, -10 * w)),
            "lead": ((-w,), (-10 * w,)),
            "lag": ((-w / 10,), (-w / 100,)),
            "lead-lag": ((-w, -w / 10), (-10 * w, -w / 100)),
        }
        zeros, poles = (tuple(complex(v) for v in vs) for vs in shapes[name])
        unit_num, unit_den = cls(1.0, zeros, poles).polynomials
        sign = -1.0 if num[0] / den[0] < 0 else 1.0
        plant_roots = [complex(r) for r in (*(np.roots(den) if den.size > 1 else ()),
                                            *(np.roots(num) if num.size > 1 else ()))]
        gain = sign
        for omega in (w, 2 * w):
            if any(_near(complex(abs(r.real), abs(r.imag)), 1j * omega) for r in plant_roots):
                continue
            s = 1j * omega
            mag = (abs(np.polyval(unit_num, s)) * abs(np.polyval(num, s))) / (
                abs(np.polyval(unit_den, s)) * abs(np.polyval(den, s)))
            if math.isfinite(mag) and mag > 0:
                gain = sign / mag
                break
        return cls(float(gain), zeros, poles)

    # ------------------------------------------------------------ the studio's edits
    def _field(self, kind: str) -> str:
        return _KINDS[validators.choice("kind", kind, tuple(_KINDS))]

    def _index(self, field: str, index: object) -> int:
        n = len(getattr(self, field))
        if isinstance(index, bool) or not isinstance(index, (int, np.integer)) or not 0 <= int(index) < n:
            raise ValueError(f"index must be an integer from 0 to {n - 1} (an entry of {field}), got {index!r}")
        return int(index)

    def _with(self, field: str, entries: Sequence[complex]) -> Compensator:
        return Compensator(self.gain, tuple(entries), self.poles) if field == "zeros" else \
            Compensator(self.gain, self.zeros, tuple(entries))

    def add_root(self, kind: str, at: complex) -> Compensator:
        """A root added at ``at``: a pair if ``at`` is off the axis (below it: the same pair)."""
        field, z = self._field(kind), validators.complex_point("at", at)
        return self._with(field, (*getattr(self, field), complex(z.real, abs(z.imag))))

    def remove_root(self, kind: str, index: int) -> Compensator:
        """Entry ``index`` of the zeros or poles removed (a pair goes as a whole)."""
        field = self._field(kind)
        i = self._index(field, index)
        return self._with(field, [r for j, r in enumerate(getattr(self, field)) if j != i])

    def move_root(self, kind: str, index: int, at: complex, pair: bool = False) -> Compensator:
        """Entry ``index`` moved to ``at`` (see the module docstring for pairs and the real axis)."""
        field = self._field(kind)
        i = self._index(field, index)
        z = validators.complex_point("at", at)
        if not isinstance(pair, (bool, np.bool_)):
            raise ValueError(f"pair must be True or False, got {pair!r}")
        entries = list(getattr(self, field))
        if entries[i].imag > 0:
            moved = [z] if z.imag > 0 else [complex(z.real), complex(z.real)]
        else:
            moved = [complex(z.real, abs(z.imag))] if pair and z.imag != 0 else [complex(z.real)]
        entries[i:i + 1] = moved
        return self._with(field, entries)

    # ------------------------------------------------------------ what it is, what is wrong
    def as_pid(self) -> dict[str, float] | None:
        """``{"kp", "ki", "kd"}`` when the compensator is exactly ``kp + ki/s + kd s``: one pole at exactly 0
        and at most two zeros, or no pole and at most one zero (``ki = 0``); else ``None``."""
        nz = _order(self.zeros)
        if not self.poles:
            with_pole = False
        elif len(self.poles) == 1 and self.poles[0] == 0:
            with_pole = True
        else:
            return None
        if nz > (2 if with_pole else 1):
            return None
        m = [self.gain * v for v in _monic(self.zeros)]
        p = [0.0] * (3 - len(m)) + m
        if with_pole:
            return {"kp": _zero(p[1]), "ki": _zero(p[2]), "kd": _zero(p[0])}
        return {"kp": _zero(p[2]), "ki": 0.0, "kd": _zero(p[1])}

    def problems(self, plant: object) -> list[str]:
        """What is wrong with this compensator in the loop around ``plant``, in words (module docstring)."""
        gnum, gden = _plant_polys(plant)
        out: list[str] = []
        if self.gain == 0.0:
            out.append("the gain is 0: no feedback, the output stays at 0")
        for i, p in enumerate(self.poles):
            for j, z in enumerate(self.zeros):
                if _near(p, z):
                    out.append(f"poles[{i}] at s = {_root_text(p)} is on zeros[{j}] at s = {_root_text(z)}: "
                               "a pole dragged onto a zero cancels it (move or remove one of them)")
        for entries, name, theirs, what in ((self.zeros, "zeros", _upper(gden), "pole"),
                                            (self.poles, "poles", _upper(gnum), "zero")):
            for i, r in enumerate(entries):
                for q in theirs:
                    if _near(r, q):
                        out.append(f"{name}[{i}] at s = {_root_text(r)} cancels the plant's {what} at "
                                   f"s = {_root_text(q)}: {_hidden(q)}")
        nz, np_ = self.order
        if nz > np_:
            out.append("the compensator is improper (an ideal PID): fine for the continuous loop; the sampled "
                       "loop runs the PID's difference equation" if self.as_pid() is not None else
                       "the compensator is improper (more zeros than poles): fine for the continuous loop, "
                       "but it cannot be sampled: add a pole (a derivative filter)")
        if nz + gnum.size > np_ + gden.size:
            out.append("the loop is improper: add a pole (a derivative filter)")
        return out

    def tustin(self, sample_time: float) -> control.TransferFunction:
        """The compensator discretized by Tustin's rule (``control.sample_system(..., "tustin")``); proper only."""
        T = validators.sample_time(sample_time)
        nz, np_ = self.order
        if nz > np_:
            raise ValueError(f"the compensator is improper ({nz} zeros, {np_} poles): Tustin's rule needs a "
                             "proper one (add a pole)")
        return control.sample_system(self.tf, T, method="tustin")
