"""The ``mushroom-loco`` command line (``python -m mushroom_loco.cli``): see ``main``."""
