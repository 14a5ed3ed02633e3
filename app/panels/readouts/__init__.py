"""The readouts' tabs: the torques and their equations, Newton–Euler, the properties of H and C."""
