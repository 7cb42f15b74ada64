"""The thesis's experiment grids (chapter 5) over 5 seeds with experiment_launcher.

    python launchers/a1_irl/launcher.py --grid all --local            # joblib on this machine
    python launchers/a1_irl/launcher.py --grid all                    # write + sbatch SLURM scripts
    python launchers/a1_irl/launcher.py --grid all --test             # write scripts, submit nothing
    python launchers/a1_irl/launcher.py --grid control --quick --local

Grids: ``control`` torque vs position (GAILfO, VAILfO; straight), ``state_only`` GAIL/VAIL vs
GAILfO/VAILfO (torque; straight), ``tasks`` straight, 8 directions, 8 directions with random yaw
(GAILfO, VAILfO; torque; I_c 1 for straight, 0.1 otherwise), ``amp`` AMP in both forms (least
squares; MimicKit's BCE) beside GAILfO and VAILfO (straight, torque; the same (s, s') features and
demonstrations, each with its preset discriminator), ``faithful`` the thesis code's VAILfO
configuration (``THESIS_CODE_VAILFO``: 49-D input with foot forces, shared standardizer, …).
``--quick`` shrinks the schedule (5 epochs × 20 k steps) for a smoke run; the default is the
thesis's 300 epochs × 100 k steps.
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
from mushroom_loco.experiments.imitation import THESIS_CODE_VAILFO  # noqa: E402
from mushroom_loco.registry import Registry  # noqa: E402

EXPERIMENT_MODULE = "mushroom_loco.experiments.imitation"
FULL = dict(
    n_epochs=300, n_steps_per_epoch=100_000, n_steps_per_fit=1000, n_eval_episodes=25, expert_samples=50_000
)
QUICK = dict(
    n_epochs=5, n_steps_per_epoch=20_000, n_steps_per_fit=1000, n_eval_episodes=4, expert_samples=5_000
)


# grid name -> its experiment configurations; keys ending in ``__`` become result sub-folders
GRIDS: Registry[list[dict]] = Registry("grid")
GRIDS.register(
    "control",
    [
        dict(control__=c, algorithm__=a, env_name=f"UnitreeA1.straight.{c}")
        for c, a in product(("torque", "position"), ("GAILfO", "VAILfO"))
    ],
)
GRIDS.register(
    "state_only",
    [dict(algorithm__=a, env_name="UnitreeA1.straight.torque") for a in ("GAIL", "VAIL", "GAILfO", "VAILfO")],
)
GRIDS.register(
    "tasks",
    [
        dict(
            task__=t,
            algorithm__=a,
            env_name=f"UnitreeA1.{t}.torque",
            disc_info_constraint=1.0 if t == "straight" else 0.1,
        )
        for t, a in product(("straight", "8dir", "8dir_any_yaw"), ("GAILfO", "VAILfO"))
    ],
)
GRIDS.register(
    "amp",
    [
        dict(algorithm__=a, env_name="UnitreeA1.straight.torque")
        for a in ("AMP", "AMP_BCE", "GAILfO", "VAILfO")
    ],
)

# the thesis code's own VAILfO configuration (issue 16): R >= 980 by ~5 M steps in its runs
GRIDS.register(
    "faithful",
    [dict(config__="thesis_code", env_name="UnitreeA1.straight.torque", **THESIS_CODE_VAILFO)],
)


STUDY = Study(
    name="a1_irl",
    module=EXPERIMENT_MODULE,
    grids=GRIDS,
    full=FULL,
    quick=QUICK,
    n_cores=2,
    memory_per_core=3000,
    days=3,
    hours=0,
)


# the study's API: grid(name), build_launcher(grid_name, quick, base_dir, n_seeds, ...), main()
grid = STUDY.grid
build_launcher = partial(build_study_launcher, STUDY)
main = partial(study_main, STUDY, __doc__)


if __name__ == "__main__":
    main()
