"""Every figure of the sources, checked against its own code (issue 20, item 4).

For each figure that a listing of cintra2021 draws (Apêndices III, IV, VI and IX), the claims
here run the listing's command on the system the listing gives it
(:mod:`coursekit.studies.source_figures`) and compare what the command draws with what the
thesis's text says the figure shows. teles2019 prints no listing: its figures come from
``rltool``, Simulink and ``step`` on transfer functions that the report states, and the claims
of its chapters check each of those systems already; :data:`FIGURES` names them.

:data:`FIGURES` is the index: one :class:`FigureCheck` per figure of both sources' design
chapters, with the claims that check it, the new ones of this module (ids ``twip.figure.*``)
or the chapters' own where they already did (for example Fig. 30's step response is
``twip.s532.pd_step``). A figure that is a diagram or a photograph, with no command behind it,
is listed with none. ``tests/test_source_figures.py`` keeps the index whole.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from coursekit.claims import Claim, Tolerance
from coursekit.claimsets.rootlocus_results import zero_compensador_as_printed
from coursekit.sources import Published
from coursekit.sources import cintra2021 as src
from coursekit.sources import teles2019 as rep
from coursekit.studies import source_figures as sf

__all__ = ["FIGURES", "FigureCheck", "SIMILAR_FRACTION", "claims", "figure_claim_ids"]

_CINTRA = "cintra2021"
_TELES = "teles2019"

#: How close (a fraction of |P_d|) two loci must stay to be "much alike" (Fig. 31 against
#: Fig. 28): their starting points and their poles at the design gain.
SIMILAR_FRACTION = 0.05


@dataclass(frozen=True)
class FigureCheck:
    """One figure of a source: the command that draws it, what the text says, the claims."""

    source: str
    where: str                   # "Fig. 20", the source's own label
    listing: str                 # "Apêndice III", or what the figure is when no listing draws it
    command: str                 # the listing's command, "" when there is none
    text: str                    # what the source's text says the figure shows, quoted or summarised
    claim_ids: tuple[str, ...]   # the claims that check it; empty for a diagram or a photograph


def _from(pub: Published, *claim_ids: str) -> FigureCheck:
    appendix, command, text = pub.value
    return FigureCheck(_CINTRA, pub.where, appendix, command, text, tuple(claim_ids))


def _none(source: str, where: str, what: str) -> FigureCheck:
    return FigureCheck(source, where, what, "", "", ())


def _report(where: str, what: str, text: str, *claim_ids: str) -> FigureCheck:
    return FigureCheck(_TELES, where, what, "", text, tuple(claim_ids))


#: The figures of cintra2021's Chapter 5 and Section 7.2 and of teles2019's Sections 3-4.
FIGURES: tuple[FigureCheck, ...] = (
    _none(_CINTRA, "Fig. 19", "block diagram (no command)"),
    _from(src.FIG20_LISTING, "twip.figure.fig20.diverges", "twip.figure.fig20.rises"),
    _from(src.FIG21_LISTING, "twip.s51.rhp_poles"),
    _none(_CINTRA, "Fig. 22", "block diagram (no command)"),
    _from(src.FIG23_LISTING, "twip.figure.fig23.is_step", "twip.figure.fig23.diverges"),
    _from(src.FIG24_LISTING, "twip.figure.fig24.start", "twip.figure.fig24.rhp_branch",
          "twip.s52.no_proportional_gain"),
    _none(_CINTRA, "Fig. 25", "block diagram (no command)"),
    _from(src.FIG26_LISTING, "twip.figure.fig26.red_line", "twip.eq69"),
    _none(_CINTRA, "Fig. 27", "sketch of the angle contributions (no command; Eq. (72) is its content)"),
    _from(src.FIG28_LISTING, "twip.figure.fig28.circle", "twip.figure.fig28.as_listed", "twip.apendice7"),
    _from(src.FIG29_LISTING, "twip.figure.fig29.start", "twip.figure.fig29.no_rhp"),
    _from(src.FIG30_LISTING, "twip.s532.pd_step"),
    _from(src.FIG31_LISTING, "twip.figure.fig31.cancellation", "twip.figure.fig31.similar"),
    _none(_CINTRA, "Fig. 32", "block diagram (no command)"),
    _from(src.FIG33_LISTING, "twip.figure.fig33.eq89", "twip.figure.fig33.hidden_pole"),
    _from(src.FIG34_LISTING, "twip.eq89.stable", "twip.s53.settling", "twip.s53.overshoot",
          "twip.s53.steady_state_error"),
    _from(src.FIG43_LISTING, "twip.fig43.simulated_stable", "twip.fig43.simulated_settling",
          "twip.fig43.simulated_final_value", "twip.twin.fig43.balances"),
    _report("Fig. 3", "pole map of G(s) (MATLAB, command not printed)",
            "two roots in the left half-plane: stable in open loop", "prop.gs.roots", "prop.gs.stable"),
    _none(_TELES, "Fig. 4", "block diagram (no command)"),
    _report("Fig. 5", "open-loop step response of G(s) (command not printed)",
            "the response of the transfer function to a step (Section 4.2 measures it on Fig. 11)",
            "prop.s42.open_loop_overshoot"),
    _none(_TELES, "Fig. 6", "Simulink diagram (no command)"),
    _report("Fig. 7", "rltool root locus (the design is not printed)",
            "the PID tuned with rltool", "prop.s34.gains"),
    _report("Figures 8-9", "Bode diagrams (command not printed)",
            "the plant's Bode diagram gives no information for tuning",
            "prop.s35.no_crossover", "prop.s35.tunable", "prop.s35.figures"),
    _report("Fig. 10", "step response of the rltool PID", f"overshoot {rep.SECTION_4_1_OVERSHOOT.value:g} %, settling {rep.SECTION_4_1_SETTLING_TIME.value:g} s",
            "prop.s41.overshoot", "prop.s41.settling", "prop.s41.meets"),
    _report("Fig. 11", "open-loop step response", f"overshoot {rep.SECTION_4_2_OPEN_LOOP_OVERSHOOT.value:g} %, long settling",
            "prop.s42.open_loop_overshoot"),
    _report("Fig. 12", "unity feedback, no controller", "very oscillatory, not the desired result",
            "prop.s42.unity_feedback"),
    _report("Fig. 13", "the Ziegler-Nichols PI in the loop", f"overshoot about {rep.SECTION_4_2_PI_OVERSHOOT.value:g} %, settling {rep.SECTION_4_2_PI_SETTLING_TIME.value:g} s",
            "prop.s42.pi_overshoot", "prop.s42.pi_settling", "prop.s42.pi_zero_error", "prop.s42.meets"),
    _report("Fig. 14", "the pole-placement PID in the loop", f"overshoot {rep.SECTION_4_3_OVERSHOOT.value:g} %, settling {rep.SECTION_4_3_SETTLING_TIME.value:g} s",
            "prop.s43.overshoot", "prop.s43.settling", "prop.s43.meets"),
    _report("Fig. 15", "the lead-lag in the loop", (f"overshoot {rep.SECTION_4_4_OVERSHOOT.value:g} %, settling {rep.SECTION_4_4_SETTLING_TIME.value:g} s, "
             f"error {rep.SECTION_4_4_STEADY_STATE_ERROR.value:g}"),
            "prop.s44.overshoot", "prop.s44.settling", "prop.s44.steady_state_error", "prop.s44.meets"),
    _report("Fig. 16", "Simulink diagram of the state-feedback regulator", "",),
    _report("Fig. 17", "the state-feedback regulator's response", f"overshoot {rep.SECTION_4_5_OVERSHOOT.value:g} %, settling {rep.SECTION_4_5_SETTLING_TIME.value:g} s",
            "prop.s45.overshoot", "prop.s45.settling", "prop.s45.tracks", "prop.s45.meets"),
)


def figure_claim_ids() -> tuple[str, ...]:
    """Every claim id :data:`FIGURES` names, in order, each once."""
    seen: dict[str, None] = {}
    for f in FIGURES:
        for i in f.claim_ids:
            seen.setdefault(i, None)
    return tuple(seen)


# ---------------------------------------------------------------- the new claims
def _c(id_: str, where: str, quantity: str, published: object, recompute, note: str, *,
       verdict: str = "reproduced", cause: str | None = None, unit: str = "",
       tolerance: Tolerance | None = None) -> Claim:
    return Claim(id=id_, source=_CINTRA, where=where, quantity=quantity, published=published, unit=unit,
                 verdict=verdict, note=note, recompute=recompute, tolerance=tolerance, cause=cause)


def _upper(roots: tuple[complex, ...]) -> complex:
    return max(roots, key=lambda c: c.imag)


def _fig28_circle() -> bool:
    L = sf.listing()
    plotted = sf.feedback_unity(L.gspd)
    _c0, _r, deviation = sf.circle_fit(sf.complex_branch(plotted))
    return deviation < 1e-9 and sf.on_plotted_locus(plotted, L.design_pole)


def _fig28_as_listed() -> bool:
    drawn = sf.listing()
    L = sf.listing(zero_compensador_as_printed(drawn.gs, drawn.design_pole))
    return sf.on_plotted_locus(sf.feedback_unity(L.gspd), L.design_pole)


def _fig31_cancellation() -> bool:
    L = sf.listing()
    zeros = np.sort(np.abs(sf.nonzero_roots(sf.zeros_of(L.gspid))))
    return (sf.pole_zero_pairs_at_origin(L.gspid) == 1
            and bool(np.allclose(zeros, sorted([L.zci, L.zcd]), rtol=1e-9)))


def _fig31_similar() -> bool:
    return sf.fig31_departure() <= SIMILAR_FRACTION


def claims() -> list[Claim]:
    eq89_poles = sorted((complex(p) for p in np.roots([1.0, *src.EQ89_CLOSED_LOOP.value[1:]])),
                        key=lambda c: -c.imag)
    return [
        _c("twip.figure.fig20.diverges", "Fig. 20",
           "Apêndice III's step(gs) of Eq. (64) runs away within the plotted second (the text: the "
           "pendulum falls, the system is unstable)", True,
           lambda: sf.curve(sf.listing().gs).diverges,
           "It does: the step response of -0.8401 s/(s^2 - 91.42) is -0.0879 sinh(9.56 t), which leaves "
           "the listing's axis (down to -90) at 0.80 s."),
        _c("twip.figure.fig20.rises", "Fig. 20",
           "the plotted angle increases (the text: 'O ângulo de inclinação aumenta rapidamente')", True,
           lambda: sf.curve(sf.listing().gs).rises,
           "Its size grows, but the angle itself falls: the plant's gain -0.8401 is negative, so a step "
           "up in wheel rate tips the body to negative angles, and the listing's own axis, -90 to 1, "
           "was set for a falling curve.", verdict="differs", cause="sign"),
        _c("twip.figure.fig23.is_step", "Fig. 23",
           "the figure titled 'Resposta ao degrau em Malha Fechada' is the closed loop's step response",
           True,
           lambda: sf.same_curve(sf.curve(sf.listing().gsmf, "step"), sf.curve(sf.listing().gsmf, "impulse")),
           "Apêndice III draws it with impulse(gsmf), not step(gsmf): the curve is the impulse response, "
           "ten times the step response at 1 s. Both run away, so the text's verdict stands.",
           verdict="differs", cause="typo"),
        _c("twip.figure.fig23.diverges", "Fig. 23",
           "the curve Apêndice III plots, impulse(feedback(gs, 1)), runs away (the text: instability)",
           True, lambda: sf.curve(sf.listing().gsmf, "impulse").diverges,
           "It does, as exp(9.99 t): unity feedback leaves a pole at +9.991 (Eq. (65))."),
        _c("twip.figure.fig24.start", "Fig. 24",
           "where the plotted locus rlocus(feedback(gs, 1)) starts, against Eq. (65)'s factors",
           src.EQ65_FACTORS.value,
           lambda: [r.real for r in sf.locus_summary(sf.listing().gsmf).start],
           "The listing draws the locus of the closed loop G/(1 + G): its roots at gain k solve "
           "1 + (1 + k) G = 0, so it is G's locus from gain 1 upwards and starts at the unity-feedback "
           "poles 9.991 and -9.151, the numbers Eq. (65) prints as the poles of G.",
           unit="rad/s", tolerance=Tolerance(abs=0.0005)),
        _c("twip.figure.fig24.rhp_branch", "Fig. 24",
           "on the plotted locus a branch stays in the right half-plane at every gain "
           "(0 and 10^-3 to 10^4)", True,
           lambda: sf.locus_summary(sf.listing().gsmf).always_unstable,
           "It does: the constant term of the characteristic polynomial is -91.42 at every gain, so one "
           "root is always positive."),
        _c("twip.figure.fig26.red_line", "Fig. 26",
           "overshoot of a pole pair on Apêndice VI's red line y = tan(acos(csi)) x, through the marked "
           "design pole P_d of Eq. (69)", src.SECTION_5_3_OVERSHOOT.value,
           lambda: sf.pole_line_overshoot(src.EQ69_DESIGN_POLE.value),
           "The red line is the line of constant damping csi for 10 % overshoot, and Eq. (69)'s P_d "
           "(the black asterisk) lies on it.", unit="%", tolerance=Tolerance(abs=0.01)),
        _c("twip.figure.fig28.circle", "Fig. 28",
           "the plotted locus rlocus(feedback(gspd, 1)) has a circular arc, and it passes through P_d",
           True, _fig28_circle,
           "It does: the complex branches lie on a circle about s = -17.16 of radius 14.25, and P_d is on "
           "it at the plotted gain k = K_PD - 1 = 0.785 (the plotted curve starts at gain 1, at +41.7 "
           "and -13.7, which is why the listing's axis runs to +-50)."),
        _c("twip.figure.fig28.as_listed", "Fig. 28",
           "Apêndice IV as printed, its zcd from Apêndice VII's zeroCompensador, draws a locus through P_d",
           True, _fig28_as_listed,
           "No: the printed function returns 353.2 (MATLAB's atan is in radians), and with that zero no "
           "gain puts a root at P_d. The figure matches zcd = 5.3277, what atand gives, so it was not "
           "drawn by the listing as printed.", verdict="differs", cause="typo"),
        _c("twip.figure.fig29.start", "Fig. 29",
           "where the plotted locus rlocus(feedback(Kcd*gspd, 1)) starts (upper branch), against P_d",
           src.EQ69_DESIGN_POLE.value,
           lambda: _upper(sf.locus_summary(sf.listing().gspdmf).start),
           "The curve starts at the closed-loop poles with K_PD, which are P_d.",
           unit="rad/s", tolerance=Tolerance(abs=0.0005)),
        _c("twip.figure.fig29.no_rhp", "Fig. 29",
           "no branch of the plotted locus enters the right half-plane (the text: no poles on the right, "
           "the system is stable)", True,
           lambda: sf.locus_summary(sf.listing().gspdmf).never_unstable,
           "Right for what is drawn: the plotted gains run from K_PD upwards. Below 1/0.8401 = 1.19 the "
           "PD loop is unstable, a limit that a locus drawn from K_PD cannot show (chapter 10's lower "
           "gain margin)."),
        _c("twip.figure.fig31.cancellation", "Fig. 31",
           "the PI's pole at the origin meets the plant's zero there, and its zero is at s = -0.1 "
           "(the text: 'em 0,1')", True, _fig31_cancellation,
           "Both hold; the zero is at s = -0.1. MATLAB's product keeps the pole and the zero at the "
           "origin, so the plotted locus has a branch that sits at s = 0 at every gain."),
        _c("twip.figure.fig31.similar", "Fig. 31",
           "the plotted locus is much like Fig. 28's: its starting points and its poles at the design "
           "gain stay within 5 % of |P_d| of Fig. 28's", True, _fig31_similar,
           "They do: the right-hand start moves from +41.7 to +42.1 (3.3 % of |P_d|) and the poles at the "
           "design gain by 0.9 %, to -8.08 +- j10.82."),
        _c("twip.figure.fig33.eq89", "Fig. 33",
           "where the plotted locus rlocus(feedback(gpid*gs, 1)) starts, besides the origin, against the "
           "roots of Eq. (89)'s denominator", eq89_poles,
           lambda: sorted(sf.locus_summary(sf.listing().gpidgs, drop_origin=True).start, key=lambda c: -c.imag),
           "The curve starts at the closed-loop poles of Eq. (89), -8.08 +- j10.82. (Apêndice IV uses gpid "
           "but defines it only in a comment; Apêndice X has the line that defines it.)",
           unit="rad/s", tolerance=Tolerance(rel=1e-3)),
        _c("twip.figure.fig33.hidden_pole", "Fig. 33",
           "Eq. (89) holds every pole of the loop the listing plots", True,
           lambda: sf.pole_zero_pairs_at_origin(sf.listing().gpidgs) == 0,
           "No: gpid*gs keeps the PID's pole at s = 0 with the plant's zero there, so the plotted loop "
           "is of third order with a pole at s = 0 that a zero hides. Eq. (89) is what is left after the "
           "cancellation; the hidden pole is the wheels' drift (chapters 6 and 10).",
           verdict="differs", cause="method"),
    ]
