"""Deployment on the vehicle computer: systemd units, the numba cache, log and bag rotation, the checks.

``baja-deploy`` (:mod:`baja_control.deploy.cli`) is the command; the modules are pure:
:mod:`.params` (deploy.yaml: the unit settings and the CAN interfaces), :mod:`.unit_values`
(every value that reaches a unit checked and quoted), :mod:`.units` (rendering the templates
in ``config/systemd``), :mod:`.owned` (writing only files this tool wrote), :mod:`.prewarm`
(compiling the car-side numba kernels into the cache), :mod:`.rotate` (log and bag budgets,
only the recorder's and the stack's own files), :mod:`.can_buses` (config/can.yaml's buses
against deploy.yaml's), :mod:`.check` (what real time needs, on the target machine).
"""
