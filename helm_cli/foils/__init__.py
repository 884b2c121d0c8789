"""Foil generation: plans a user could propose that the robot's model refutes."""
