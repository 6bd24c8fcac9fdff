"""The report's checks and figures under the import path :mod:`baja_sim.calibrate.validation`
reads; the modules are in :mod:`baja_sim.studies.report`."""

from __future__ import annotations

from baja_sim.studies.report.checks import Check, trend_checks
from baja_sim.studies.report.dissertation import FIGURES as SEED
from baja_sim.studies.report.dissertation import PER_WHEEL_FIGURES as SEED_PER_WHEEL
from baja_sim.studies.report.records import at as _at
from baja_sim.studies.report.records import best as _best

__all__ = ["SEED", "SEED_PER_WHEEL", "Check", "_at", "_best", "trend_checks"]
