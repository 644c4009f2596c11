"""The validation report (docs/equations.md, paper Sect. 5): our Tables 2 and 4 beside the paper's, the
figures as the paper's Figs. 5 and 11–19, an honesty section, the failed sweep runs and the
wall time of each stage, as ``report.md`` and ``report.html`` (relative links to the PNGs in
``figures/``) in ``--out``. One module per section (`table4`, `table2`, `honesty`, `robustness`, `damper`,
`paper_figures`, `runs`), put together by `build`.

Inputs:

- ``--models``: ``table2.json``, ``<stem>_runs.csv``, ``<stem>_history.csv`` and
  ``<stem>_predictions.csv`` of ``train`` (stems ``anfis``, ``csa_anfis``,
  ``icsa_anfis``);
- ``--damper``: ``summary.json``, ``peak_forces.md``, ``hysteresis_loops.png`` of
  `mrseat.damper_validation`;
- ``--sweep``: ``metrics.csv``, ``summary.json``, ``scenarios.json``,
  ``SeatController.modelDescription.xml`` and ``series/*.csv`` of `mrseat.sweep`; the
  time-series figures need the series of the paper's three ADRC strategies and of the best
  passive current (e.g. ``--series 'v*_s0_*'``);
- ``--robustness``: the output of ``python -m mrseat.sweep --robustness`` (the robustness
  section); ``--noisy-models``: ``train --force-noise`` outputs (Table 2's noise rows);
  ``<models>/closed_loop.json`` of ``train closed-loop`` (Table 2 on the closed loop's demands);
- ``<out>/timings.json``: ``{"stage": seconds}``, written by ``validation/run``.

An input directory or file that does not exist (or holds no run) is an expected missing
input: its parts of the report become "not available" notes, and the report lists them at its
top. Anything else — a file of the wrong shape, a bug in a section — fails the report with a
traceback and a non-zero exit.

Every number in the report is computed from these files, except the paper's own numbers in
`paper.PAPER`. Run::

    python -m mrseat.report --models models --damper validation/out/damper \\
        --sweep validation/out/sweep --out validation/out
"""
