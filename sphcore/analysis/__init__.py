"""Measurements on particle states: gauges, free-surface elevation, steady state, errors."""
