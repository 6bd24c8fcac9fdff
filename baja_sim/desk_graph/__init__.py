"""Desk-side graph tooling: bringup of the simulated graph, scenarios, simulator node parameters."""
