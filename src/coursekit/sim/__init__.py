"""Sampled-data simulation: a continuous plant, a zero-order hold, a discrete controller.

* :mod:`coursekit.sim.zoh`: the zero-order hold (``control.sample_system``), the
  plant's realization and the sampled plant's polynomials;
* :mod:`coursekit.sim.loops`: the sampled-data loop simulated exactly
  (:func:`~coursekit.sim.loops.sampled_data_loop`), many gain sets at once
  (:func:`~coursekit.sim.loops.sweep`), the all-Tustin loop of cintra2021
  Appendix IX (:func:`~coursekit.sim.loops.tustin_loop`);
* :mod:`coursekit.sim.poles`: the loop's closed-loop poles
  (:func:`~coursekit.sim.poles.loop_poles`), over many sample times, and the
  largest stable sample time.

The numerics underneath (batched roots, the stacked zero-order hold) are in
:mod:`coursekit.numerics`.
"""
