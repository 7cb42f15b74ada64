"""Go2 reference clips (data only; loaded by ``mushroom_loco.environments.motion.go2_clips``)."""
