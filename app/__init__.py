"""The browser app: a viser server showing the 2R arm, its torques and the equations behind them.

``python -m app`` starts it. Panels each own one concern (scene, joint controls, parameters, torques,
equations, motion, presets, identification, lessons); ``app.server`` composes them. Every number and
every equation comes from ``dynamics``: the app holds no physics of its own.
"""
