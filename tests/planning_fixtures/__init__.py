"""Shared fixtures of the planning-core tests: part catalogue, strategies, oracle."""
