"""Studies over the 12-DOF model (Ch. 5 of the dissertation): passive factor x gain sweeps, the study report,
the combined ride-and-handling decision-strategy study.

- :mod:`.grid`: ``START:STOP:STEP`` axes (STOP inclusive), :class:`~.grid.SweepPoint`;
- :mod:`.sweep`: :func:`~.sweep.evaluate_points` of a :class:`baja_sim.api.SweepSpec` (batched
  kernel for ideal forces on true states, else the single run of :mod:`baja_sim.api` per point);
- :mod:`.batch_control`: the jitted hybrid law + ideal MR plant in a numba ``prange`` batch;
- :mod:`.runner`: resumable :func:`~.runner.run_sweep` (local or Dask), CSV/JSON output;
- :mod:`.figures`: Fig. 5-6..5-9 style surfaces, Fig. 5-18..5-22 style time traces;
- :mod:`.combined`: Belgian block + lane change scenarios, candidates, Pareto fronts;
- :mod:`.report`: ``baja report study`` (Table 5-1 side by side, computed trend checks, the conclusions
  across an identified vehicle's ensemble); :mod:`.seed_report` re-exports its checks and figures.
"""
