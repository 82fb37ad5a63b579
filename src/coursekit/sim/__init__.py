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

The digital twin of the robot (chapter 7):

* :mod:`coursekit.sim.body`: the corrected nonlinear body with a kinematic wheel input and a push;
* :mod:`coursekit.sim.imu`: the MPU-6050 as the firmware configures it (filter, quantization, noise);
* :mod:`coursekit.sim.firmware`: the Arduino program of cintra2021 Apêndices XI-XVII, routine by routine;
* :mod:`coursekit.sim.twin`: one scenario, tick by tick (:func:`~coursekit.sim.twin.run`);
* :mod:`coursekit.sim.laws`: the course's controllers as balance laws inside the firmware's loop;
* :mod:`coursekit.sim.twin_batch`: the same scenario for many gain sets at once, member by member
  identical to :func:`~coursekit.sim.twin.run`.

The numerics underneath (batched roots, the stacked zero-order hold) are in
:mod:`coursekit.numerics`.
"""
