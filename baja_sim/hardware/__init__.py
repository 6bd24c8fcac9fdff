"""Simulated hardware for the car-side drivers (desk side): boards that answer on a python-can bus."""
