"""G1 reference clips (data only; loaded by ``mushroom_loco.environments.motion.g1_clips``)."""
