"""The MPC expert's foot heights (the reference for the zoo policies' foot-height plots).

python docs/results/time_to_walk/expert_feet.py EXPERT.npz docs/results/time_to_walk
(EXPERT.npz: outputs/a1_amp/GAILfO/0/expert.npz, the straight MPC data every run here used)
"""

import sys
from pathlib import Path

from mushroom_loco.datasets import load_dataset
from mushroom_loco.plotting.gait import plot_foot_heights
from mushroom_loco.robots import get_robot

dataset = load_dataset(sys.argv[1])
robot = get_robot(dataset.robot)
part = dataset.trajectory_slices()[0]
rows = slice(part.start + 400, part.start + 700)  # 3 s of the trot, after the start from standing
out = Path(sys.argv[2]) / "expert_foot_heights.png"
plot_foot_heights(dataset.feet_pos[rows, :, 2], robot.feet, dataset.dt, out, robot.legs.foot_radius)
