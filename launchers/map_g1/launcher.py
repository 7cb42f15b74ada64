"""The MAP study on the Unitree G1 (Table 1, Figures 1-2 and 7) over 5 seeds.

    python launchers/map_g1/launcher.py --grid forces --local --n_parallel 2     # joblib here
    python launchers/map_g1/launcher.py --grid all                               # write + sbatch SLURM
    python launchers/map_g1/launcher.py --grid all --test                        # write, submit nothing
    python launchers/map_g1/launcher.py --grid forces --quick --local --seeds 1
    python launchers/map_g1/launcher.py --grid forces --local --only method=add forces=multi --no-timestamp

Grids: ``forces`` {AMP, ADD} × the training force configurations {30 N down, 100 N down,
[10, 10, 30] N} (MAP's Table 1), constant per episode, ramped by MAP's curriculum; ``baseline``
{AMP, ADD} without forces (section 5.1's baseline); ``steering`` ADD on the steering task
(section 3.4); ``tracking`` a DeepMimic tracking policy on every shipped clip (can the reference be
walked at all?); ``lr`` ADD without forces under five learning-rate schedules for the [1024, 512]
nets (8 epochs × 16 iterations each: the comparison of docs/results/map_g1); ``all`` every grid.

Schedule: our CPU budget, not the paper's 20 k iterations × 4096 worlds: 40 epochs × 25 PPO
iterations × 64 worlds × 32 steps (2.0 M samples per run; 1000 iterations), the curriculum
shortened in proportion to start at iteration 150 and reach full force at 450 (the paper: 3000 and
9000 of 20 000). Every epoch ends with a 16-world × 300-step (10 s) evaluation without forces; a
finished run is evaluated under the test forces into test_forces.json. ``--paper``: MAP's sizes
(4096 worlds × 32 steps × 20 k iterations, the curriculum at 3000 / 9000; with ``--backend warp``
on a GPU). ``--quick`` is a smoke run.

Results: ``<base-dir>/map_g1_<grid>[_<timestamp>]/grid___<grid>/method___<m>/forces___<f>/<seed>/``;
``--no-timestamp`` reuses the folder, so a relaunch resumes. Table 1 and the curves:
``python docs/results/map_g1/report.py <folders>``.
"""

from __future__ import annotations

import sys
from functools import partial
from itertools import product
from pathlib import Path

if not __package__:  # run as a file: make the repository's ``launchers`` package importable
    sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from launchers.common import Study  # noqa: E402
from launchers.common import build_launcher as build_study_launcher  # noqa: E402
from launchers.common import main as study_main  # noqa: E402
from mushroom_loco.environments.motion.g1_clips import clip_names  # noqa: E402
from mushroom_loco.registry import Registry  # noqa: E402

EXPERIMENT_MODULE = "mushroom_loco.experiments.map_g1"
METHODS = ("amp", "add")
FORCES = ("down30", "down100", "multi")  # MAP's constant light, constant heavy, multi-directional
CURRICULUM = dict(force_start=150, force_ramp=300)  # MAP's 3000 / 6000 of 20 k, scaled to 1000
FULL = dict(
    n_epochs=40, n_iterations_per_epoch=25, n_envs=64, n_steps_per_env=32, n_eval_envs=16, n_eval_steps=300
)
# MAP's sizes (4096 worlds × 32 steps × 20 k iterations, 2.6 B samples; curriculum at 3000 / +6000):
# ``--paper --backend warp`` on a GPU
PAPER = dict(
    n_epochs=800,
    n_iterations_per_epoch=25,
    n_envs=4096,
    n_steps_per_env=32,
    n_eval_envs=256,
    n_eval_steps=300,
    force_start=3000,
    force_ramp=6000,
)
QUICK = dict(
    n_epochs=2, n_iterations_per_epoch=2, n_envs=8, n_steps_per_env=16, n_eval_envs=4, n_eval_steps=30
)

GRIDS: Registry[list[dict]] = Registry("grid")
GRIDS.register(
    "forces",
    [
        dict(method__=m, forces__=f, env_name="UnitreeG1.walk", **CURRICULUM)
        for m, f in product(METHODS, FORCES)
    ],
)
GRIDS.register("baseline", [dict(method__=m, forces__="none", env_name="UnitreeG1.walk") for m in METHODS])
GRIDS.register(
    "steering", [dict(method__="add", forces__="none", task__="steering", env_name="UnitreeG1.steering")]
)

# the tracking policy learns at a fixed 3e-4 (the ``lr`` grid: the KL-adaptive schedule sinks to its floor)
TRACKING_LR = dict(ppo_schedule="fixed", ppo_lr=3e-4)
GRIDS.register(
    "tracking",
    [
        dict(method__="deepmimic", clip__=clip, forces="none", env_name="UnitreeG1.walk", **TRACKING_LR)
        for clip in clip_names()
    ],
)
LR_SCHEDULES = {
    # MAP's lr under rsl_rl's rule (desired KL 0.01, floor 1e-5): the study's schedule before this grid
    "adaptive1e-4": dict(ppo_lr=1e-4, ppo_desired_kl=0.01, ppo_min_lr=1e-5),
    "fixed1e-4": dict(ppo_schedule="fixed", ppo_lr=1e-4),
    "fixed3e-4": dict(ppo_schedule="fixed", ppo_lr=3e-4),
    "fixed1e-3": dict(ppo_schedule="fixed", ppo_lr=1e-3),
    "adaptive_kl0.05": dict(ppo_lr=3e-4, ppo_desired_kl=0.05, ppo_min_lr=1e-4),
}
GRIDS.register(
    "lr",
    [
        dict(method__="add", lr__=name, forces="none", env_name="UnitreeG1.walk", **schedule)
        for name, schedule in LR_SCHEDULES.items()
    ],
)

STUDY = Study(
    name="map_g1",
    module=EXPERIMENT_MODULE,
    grids=GRIDS,
    full=FULL,
    quick=QUICK,
    n_cores=1,
    cores_per_experiment=True,
    memory_per_core=4000,
    hours=6,
    paper=PAPER,
    full_by_grid={"lr": dict(n_epochs=8, n_iterations_per_epoch=16)},
)

grid = STUDY.grid
build_launcher = partial(build_study_launcher, STUDY)
main = partial(study_main, STUDY, __doc__)


if __name__ == "__main__":
    main()
