"""Panels of the app, one concern each; each reads a Readout and shows it."""
