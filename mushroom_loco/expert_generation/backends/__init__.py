"""Simulator backends for the expert controller: each converts its simulator into ``RobotState``."""
