"""The damper laboratory on the desk (SYNTHETIC data): the test program of Table 3-1
(``excitation``), the laboratory reference damper that "measures" it (``reference_damper``),
the model comparison of Ch. 3.2-3.3 (``study``) and its figures (``plots``). ``baja damper``
(baja_sim/cli/damper_cmd.py) runs them; the models and the fitting they use are car side
(:mod:`baja_control.damper`: the car fits its inverse from its own data).
"""
