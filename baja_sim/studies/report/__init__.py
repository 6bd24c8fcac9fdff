"""``baja report study``: the Ch. 5 study of the dissertation "Controllable suspension design
using magnetorheological fluid" (University of Pretoria) reproduced on our model, one job per
module:

- :mod:`.dissertation`: the dissertation's figures (Table 5-1, Ch. 5.2-5.4) with where they stand;
- :mod:`.records`: picking records out of a grid (by point, best by a metric), formatting;
- :mod:`.run`: the study grids and :func:`~.run.run_studies` (resumable, under ``out/sweeps``);
- :mod:`.checks`: the trend checks, computed from the results (:class:`~.checks.Check`);
- :mod:`.table`: the Table 5-1 rows, the dissertation's figure beside ours (:class:`~.table.TableRow`);
- :mod:`.render`: the Markdown report and the answer to the open question;
- :mod:`.ensemble`: the identified vehicle and its calibration ensemble as parameter sets;
- :mod:`.member_runs`: one small grid for many vehicles in the batch kernel;
- :mod:`.conclusions`: the conclusions a user acts on, verdict per ensemble member, the spread;
- :mod:`.settle`: the measurement on the car that would settle each one that does not hold;
- :mod:`.held_out`: the controlled results beside the dissertation's, with the ensemble's spread;
- :mod:`.report`: :func:`~.report.run_report`, the command's whole job, and its summary.
"""
