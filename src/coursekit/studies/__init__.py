"""Each chapter's data: numbers, arrays and tables-as-data, never figures.

One module per chapter (or part of a chapter); :mod:`coursekit.views` draws and
lays out what they return, :mod:`coursekit.claimsets` checks the sources with them.

* :mod:`coursekit.studies.open_closed_loop`: chapter 4's ending, the thesis's
  discrete PID on every version of the robot's plant;
* :mod:`coursekit.studies.discrete_pid`: chapter 6, one loop (the discrete PID
  on a plant behind a zero-order hold, the continuous design, Apêndice IX's
  all-Tustin loop, the Section 5.3 design unrounded, the Section 5.4 derivation);
* :mod:`coursekit.studies.sample_time`: chapter 6, the sample-time study (the
  stability limit and its reason, the rule of thumb, the propeller's rate);
* :mod:`coursekit.studies.firmware`: chapter 6, what cintra2021's firmware runs;
* :mod:`coursekit.studies.propeller_tuning`: chapter 12, every tuning method of
  teles2019 on its plant, the report's designs and the course's.

This package imports only lower layers (``sim``, ``design``, ``plants``, ...),
never ``views`` or ``claimsets``.
"""
