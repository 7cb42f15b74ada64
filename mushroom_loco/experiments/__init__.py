"""Experiment functions (one per study family), run by experiment_launcher grids in ``launchers/``."""
