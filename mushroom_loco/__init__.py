"""mushroom_loco: imitation learning of legged locomotion in MuJoCo, on top of mushroom-rl."""

__version__ = "0.1.0"
