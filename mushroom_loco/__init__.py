"""mushroom_loco: imitation learning of legged locomotion in MuJoCo, on top of mushroom-rl."""

__version__ = "0.1.0"

from mushroom_loco import _moved_modules

_moved_modules.install()  # old module paths (before the 0.2 layout) stay importable
