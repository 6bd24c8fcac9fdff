"""Vehicle overlays for the tests of ``--vehicle`` (a car's file laid over config/vehicle.yaml)."""

from __future__ import annotations

from pathlib import Path


def mass_fragment(path: Path, mass_kg: float, inertia: float | None = None) -> Path:
    """Write a vehicle overlay setting the sprung mass [kg] (and ``inertia``, the roll inertia [kg m^2]) to ``path``."""
    lines = ["/vehicle_simulator:", "  ros__parameters:", "    mass:", f"      sprung_mass_kg: {mass_kg}"]
    if inertia is not None:
        lines.append(f"      roll_inertia_kgm2: {inertia}")
    path.write_text("\n".join(lines) + "\n")
    return path
