"""Expert demonstrations from a convex-MPC quadruped controller with a PID velocity overlay,
run in PyBullet (the thesis's setting) or MuJoCo, written as validated trajectory datasets."""
