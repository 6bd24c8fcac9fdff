"""Deployment on the vehicle computer: systemd units, the numba cache, log and bag rotation.

``baja-deploy`` (:mod:`baja_control.deploy.cli`) is the command; the modules are pure:
:mod:`.params` (the unit settings), :mod:`.units` (rendering the templates in
``config/systemd``), :mod:`.owned` (writing only files this tool wrote), :mod:`.prewarm`
(compiling the car-side numba kernels into the cache), :mod:`.rotate` (log and bag budgets).
"""
