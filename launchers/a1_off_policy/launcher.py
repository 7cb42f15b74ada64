"""The thesis's sections by off-policy adversarial imitation (DAC's forms: SAC on a discriminator of
(s, s') or (s, a), DAC's absorbing state, no task reward), over seeds with experiment_launcher.

    python launchers/a1_off_policy/launcher.py --grid control --local --n_parallel 2
    python launchers/a1_off_policy/launcher.py --grid all --test        # write scripts, submit nothing

Grids: ``control`` (section 5.1) torque vs position control on the straight task; ``algorithms``
(section 5.2) the off-policy counterparts of GAIL, VAIL, GAILfO, VAILfO: DAC, VDAC (on (s, a), the
MPC expert's torques), DACfO, VDACfO (on (s, s')), torque, straight; ``tasks`` (section 5.3)
straight, 8 directions, 8 directions regardless of yaw (torque); all DACfO with DAC's learned
absorbing value (the configuration that reached R ≥ 980) unless the grid says otherwise;
``absorbing`` that value against its closed form (torque, straight: docs/results/thesis_off_policy);
``heading`` DAC (s, a) on 8 directions regardless of yaw in the thesis's world-frame observation and
in the heading frame (``heading_frame``: no yaw, the goal relative to the heading).
Schedule: 50 epochs × 20 k steps (1 M), SAC updating every 4 transitions, 10 evaluation episodes
per policy; ``--quick`` is a smoke run.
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
from mushroom_loco.registry import Registry  # noqa: E402

EXPERIMENT_MODULE = "mushroom_loco.experiments.off_policy_imitation"
FULL = dict(
    n_epochs=50,
    n_steps_per_epoch=20_000,
    n_steps_per_fit=50,
    n_eval_episodes=10,
    sac_updates_per_step=0.25,
    checkpoint_every=1,
)
QUICK = dict(
    n_epochs=2,
    n_steps_per_epoch=400,
    n_steps_per_fit=50,
    n_eval_episodes=1,
    sac_updates_per_step=0.25,
    sac_warmup=200,
    expert_samples=1000,
    expert_noise_seeds=1,
    checkpoint_every=1,
)

GRIDS: Registry[list[dict]] = Registry("grid")
GRIDS.register(
    "control",
    [dict(control__=c, env_name=f"UnitreeA1.straight.{c}") for c in ("torque", "position")],
)
GRIDS.register(
    "algorithms",
    [dict(algorithm__=a, env_name="UnitreeA1.straight.torque") for a in ("DAC", "VDAC", "DACfO", "VDACfO")],
)
GRIDS.register(
    "tasks",
    [dict(task__=t, env_name=f"UnitreeA1.{t}.torque") for t in ("straight", "8dir", "8dir_any_yaw")],
)
GRIDS.register(
    "absorbing",
    [
        dict(absorbing__=v, env_name="UnitreeA1.straight.torque", sac_absorbing_value=v)
        for v in ("learned", "exact")
    ],
)

# the final-goal task in the thesis's world-frame observation and in the heading frame (no yaw: the
# thesis's future work), DAC (s, a) as the configuration that walked the straight task
GRIDS.register(
    "heading",
    [
        dict(
            observation__=name,
            env_name="UnitreeA1.8dir_any_yaw.torque",
            algorithm="DAC",
            heading_frame=name == "heading",
        )
        for name in ("world", "heading")
    ],
)

STUDY = Study(
    name="a1_off_policy",
    module=EXPERIMENT_MODULE,
    grids=GRIDS,
    full=FULL,
    quick=QUICK,
    n_cores=1,
    cores_per_experiment=True,
    memory_per_core=4000,
    hours=6,
)

grid = STUDY.grid
build_launcher = partial(build_study_launcher, STUDY)
main = partial(study_main, STUDY, __doc__)


if __name__ == "__main__":
    main()
