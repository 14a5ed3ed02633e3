"""The Control tab: the arm under a controller, and the ghost of its reference in the scene."""
