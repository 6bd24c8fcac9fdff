"""Shared synthetic data for the damper tests (SYNTHETIC, generated from the models)."""

from __future__ import annotations

import numpy as np
import pytest

from baja_sim.damper_lab import excitation


@pytest.fixture(scope="session")
def sin2s():
    """30 mm amplitude, 2 Hz sinusoid, 2 s at 500 Hz: (t, x, v)."""
    return excitation.sinusoid(0.030, 2.0, 2.0)


@pytest.fixture(scope="session")
def rand4s():
    return excitation.random_displacement("random1", 4.0)


@pytest.fixture
def rng():
    return np.random.default_rng(12345)
