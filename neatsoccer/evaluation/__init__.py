"""Judging controllers on held-out scenarios: scoring rates with their confidence intervals."""
