"""Identification of the unknown vehicle parameters against the seed's MEASURED figures.

- :mod:`.space`: the table of fitted parameters (one YAML line each: key, range, source);
- :mod:`.targets`: the measured targets (value, tolerance, source);
- :mod:`.experiments`: ride / slalom / static runs of candidates on the batch kernel;
- :mod:`.fit`: differential evolution + least-squares polish, Jacobian, ensemble of good
  fits, flat directions;
- :mod:`.fragment`: the identified set as a vehicle config fragment (atomic, no overwrite);
- :mod:`.validation`: the seed's simulated Ch. 5 results as the validation (Table 5-1
  figures on the batch kernel for the base, identified and ensemble sets, sensitivities).

The seed's simulated (ADAMS) results are never targets: they are what the identified
model is checked against.
"""

from __future__ import annotations

from pathlib import Path


def config_file(name: str) -> Path:
    """A shipped configuration file (source tree, $BAJA_CONFIG_DIR or the installed share)."""
    from baja_control.params.paths import resolve_config

    return resolve_config(name)


def __getattr__(name: str) -> Path:  # the default files, resolved when asked for
    files = {
        "DEFAULT_PARAMETERS": "calibration/parameters.yaml",
        "DEFAULT_TARGETS": "calibration/targets.yaml",
        "DEFAULT_VEHICLE": "vehicle.yaml",
    }
    if name in files:
        return config_file(files[name])
    raise AttributeError(name)
