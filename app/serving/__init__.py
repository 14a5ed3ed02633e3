"""The serving infrastructure, below the panels: what stands between viser and the app's views.

viser's private internals are reached from one module only, :mod:`app.serving.viser_private`.
"""
