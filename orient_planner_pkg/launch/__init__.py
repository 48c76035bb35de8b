"""Bringing the cell up and running jobs on it: child-process supervision, readiness, trials."""
