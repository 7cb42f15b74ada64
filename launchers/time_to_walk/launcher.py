"""Issue 16's grids: our fast batched configuration of the thesis study, its one-change-at-a-time
ablations, and the zoo's training runs, over seeds with experiment_launcher
(``mushroom_loco.experiments.fast_imitation``). The thesis code's own configuration is the a1_irl
launcher's ``faithful`` grid.

    python launchers/time_to_walk/launcher.py --grid fast --local --seeds 3
    python launchers/time_to_walk/launcher.py --grid ablation --test

Grids: ``fast`` (FAST: AMP's discriminator beside a velocity task reward with its own critic, PD
control, 64 worlds), ``ablation`` (each row of docs/results/time_to_walk's table: the pure
imitation runs that stand or fall, and the changes that led to FAST), ``zoo`` (the straight and
8-direction A1 policies of the model zoo). ``--quick`` shrinks the schedule for a smoke run.
"""

from __future__ import annotations

import sys
from functools import partial
from pathlib import Path

if not __package__:  # run as a file: make the repository's ``launchers`` package importable
    sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from launchers.common import Study  # noqa: E402
from launchers.common import build_launcher as build_study_launcher  # noqa: E402
from launchers.common import main as study_main  # noqa: E402
from mushroom_loco.experiments.fast_imitation import FAST  # noqa: E402
from mushroom_loco.registry import Registry  # noqa: E402

EXPERIMENT_MODULE = "mushroom_loco.experiments.fast_imitation"
FULL = dict(n_epochs=50, n_iterations_per_epoch=10, n_envs=64, n_steps_per_env=32, expert_samples=10_000)
QUICK = dict(
    n_epochs=2,
    n_iterations_per_epoch=2,
    n_envs=8,
    n_steps_per_env=16,
    n_eval_envs=2,
    n_eval_steps=50,
    expert_samples=2_000,
)

STRONG_DISC = dict(
    disc_lr=3e-4, disc_fit_every=1, disc_n_epochs=4, disc_grad_penalty=1.0, disc_grad_penalty_on="both"
)
GRIDS: Registry[list[dict]] = Registry("grid")
GRIDS.register("fast", [dict(config__="fast", **FAST)])
GRIDS.register(
    "ablation",
    [
        dict(config__="gailfo_torque", env_name="UnitreeA1.straight.torque", algorithm="GAILfO"),
        dict(
            config__="gailfo_strong_disc",
            env_name="UnitreeA1.straight.torque",
            algorithm="GAILfO",
            **STRONG_DISC,
        ),
        dict(
            config__="gailfo_strong_disc_std02",
            env_name="UnitreeA1.straight.torque",
            algorithm="GAILfO",
            ppo_init_std=0.2,
            **STRONG_DISC,
        ),
        dict(
            config__="dac_logit",
            env_name="UnitreeA1.straight.torque",
            algorithm="GAILfO",
            absorbing=True,
            disc_reward="logit",
            ppo_init_std=0.2,
            **STRONG_DISC,
        ),
        dict(config__="amp_torque", env_name="UnitreeA1.straight.torque", algorithm="AMP"),
        dict(config__="amp_pd", env_name="UnitreeA1.straight.pd_actuator", algorithm="AMP"),
        dict(
            config__="gailfo_pd_task",
            env_name="UnitreeA1.straight.pd_actuator",
            algorithm="GAILfO",
            task_reward=1.0,
        ),
        dict(
            config__="amp_torque_task", env_name="UnitreeA1.straight.torque", algorithm="AMP", task_reward=1.0
        ),
        dict(config__="fast", **FAST),
    ],
)
GRIDS.register(
    "zoo",
    [
        dict(config__="a1_straight", **FAST),
        dict(config__="a1_8dir", **{**FAST, "env_name": "UnitreeA1.8dir.pd_actuator"}),
    ],
)

STUDY = Study(
    name="time_to_walk",
    module=EXPERIMENT_MODULE,
    grids=GRIDS,
    full=FULL,
    quick=QUICK,
    n_cores=2,
    memory_per_core=3000,
    days=0,
    hours=4,
)

grid = STUDY.grid
build_launcher = partial(build_study_launcher, STUDY)
main = partial(study_main, STUDY, __doc__)


if __name__ == "__main__":
    main()
