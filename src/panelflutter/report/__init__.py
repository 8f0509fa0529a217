"""Plots and reports (the only part of the package, with the CLI, that draws or writes)."""
