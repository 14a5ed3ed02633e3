"""The Arm, Motion and Parameters tabs and the 3D arm they move: joint sliders, motions, parameters."""
