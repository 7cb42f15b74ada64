"""The APEX study on the Unitree Go2 (Table 2 and appendix A.6) over 5 seeds.

    python launchers/apex_go2/launcher.py --grid table2 --local --n_parallel 2   # joblib here
    python launchers/apex_go2/launcher.py --grid all                             # write + sbatch SLURM
    python launchers/apex_go2/launcher.py --grid all --test                      # write, submit nothing
    python launchers/apex_go2/launcher.py --grid table2 --quick --local --seeds 1
    python launchers/apex_go2/launcher.py --grid table2 --local --only gait=trot --no-timestamp

Grids: ``table2`` the gaits trot, pace, pronk, canter × APEX, motion imitation (no prior), the
single-critic ablation (A.6) and AMP (Table 2's AMP row: same clips, DR and task/regularization
rewards, the prior off), under the authors' reading of the MDP (``mdp="authors"``,
docs/apex_mdp.md; agent_best by Table 2's forward error); ``table2_v1`` the same under our first
reading (``mdp="v1"``: what docs/results/apex_go2's first tables ran); ``adversarial`` trot and
pace × APEX, AMP (least squares), AMP
(MimicKit's BCE), ADD and the DeepMimic tracking baseline (same clips, DR and task/regularization
rewards: the paper's fair AMP); ``schedules`` the action prior's decay (exponential, cosine,
discrete; APEX, trot); ``multi_gait`` the task ``UnitreeGo2.gaits`` × APEX and motion imitation;
``multi_gait_commands`` the same with sampled velocity commands (Figure 14's sweep); ``dr_code``
APEX on the four gaits with the authors' code's randomization and pushes (``dr_reading="code"``).

Schedule: the default is our CPU budget, not the paper's 1 k iterations × 4096 worlds: 60 epochs ×
25 PPO iterations × 64 worlds × 64 steps (6.1 M samples, 25-45 min per run on one core; every
epoch ends with a 16-world × 500-step evaluation, prior off); ``table2`` and ``dr_code`` run 30 epochs (3.07 M
samples, the budget of docs/results/apex_go2/authors), ``multi_gait_commands`` 40 (4.1 M).
``--paper`` runs the paper's sizes (4096 worlds × 24 steps × 1000 iterations; a GPU's budget,
with ``--backend warp``). ``--quick`` is a smoke run (2 epochs × 2 iterations × 8 worlds × 16
steps, evaluation 4 worlds × 50 steps).

Results: ``<base-dir>/apex_go2_<grid>[_<timestamp>]/grid___<grid>/gait___<gait>/method___<method>/
<seed>/`` (``schedules`` adds ``prior_kind___<kind>`` after the gait); ``--no-timestamp`` reuses the
folder, so a relaunch resumes. Plots and the Table 2-style tables:
``python -m mushroom_loco.plotting <base-dir>/apex_go2_table2/grid___table2``.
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
from mushroom_loco.registry import Registry  # noqa: E402

EXPERIMENT_MODULE = "mushroom_loco.experiments.apex"
GAITS = ("trot", "pace", "pronk", "canter")
METHODS = ("apex", "motion_imitation", "single_critic", "amp")
# the adversarial baselines (AMP in both forms, ADD) and the DeepMimic tracking baseline, beside APEX
ADVERSARIAL_METHODS = ("apex", "amp", "amp_bce", "add", "deepmimic")
PRIOR_KINDS = ("exponential", "cosine", "discrete")
FULL = dict(
    n_epochs=60, n_iterations_per_epoch=25, n_envs=64, n_steps_per_env=64, n_eval_envs=16, n_eval_steps=500
)
# the paper's sizes (4096 worlds × 24 steps × 1000 iterations, 98 M samples): ``--paper --backend warp``
PAPER = dict(
    n_epochs=40, n_iterations_per_epoch=25, n_envs=4096, n_steps_per_env=24, n_eval_envs=256, n_eval_steps=500
)
QUICK = dict(
    n_epochs=2, n_iterations_per_epoch=2, n_envs=8, n_steps_per_env=16, n_eval_envs=4, n_eval_steps=50
)

# grid name -> its configurations; ``method__`` and ``prior_kind__`` are experiment arguments,
# ``gait__`` only a label (the gait is in env_name)
GRIDS: Registry[list[dict]] = Registry("grid")
GRIDS.register(
    "table2",
    [
        dict(gait__=g, method__=m, env_name=f"UnitreeGo2.{g}", best_metric="vel_x_rms")
        for g, m in product(GAITS, METHODS)
    ],
)
GRIDS.register(
    "table2_v1",
    [
        dict(gait__=g, method__=m, env_name=f"UnitreeGo2.{g}", mdp="v1")
        for g, m in product(GAITS, METHODS[:3])  # what the v1 tables ran (no AMP row)
    ],
)
GRIDS.register(
    "adversarial",
    [
        dict(gait__=g, method__=m, env_name=f"UnitreeGo2.{g}")
        for g, m in product(("trot", "pace"), ADVERSARIAL_METHODS)
    ],
)
GRIDS.register(
    "schedules",
    [dict(gait__="trot", prior_kind__=k, method__="apex", env_name="UnitreeGo2.trot") for k in PRIOR_KINDS],
)
GRIDS.register(
    "multi_gait",
    [dict(gait__="gaits", method__=m, env_name="UnitreeGo2.gaits") for m in ("apex", "motion_imitation")],
)
# Figure 14's policy: the four gaits with commands from the velocity ranges, not the clips' speeds
GRIDS.register(
    "multi_gait_commands",
    [
        dict(
            gait__="gaits",
            method__=m,
            env_name="UnitreeGo2.gaits",
            sampled_commands=True,
            best_metric="vel_x_rms",
        )
        for m in ("apex", "motion_imitation")
    ],
)

# APEX on the four gaits with the authors' code's domain randomization and pushes (docs/apex_mdp.md
# §9, item 8) instead of Table 5's: the pace's short stance under ±2 m/s lateral kicks is the question
GRIDS.register(
    "dr_code",
    [
        dict(
            gait__=g, method__="apex", env_name=f"UnitreeGo2.{g}", best_metric="vel_x_rms", dr_reading="code"
        )
        for g in GAITS
    ],
)

# one core per run: physics and torch run single-threaded (the experiment's defaults)
STUDY = Study(
    name="apex_go2",
    module=EXPERIMENT_MODULE,
    grids=GRIDS,
    full=FULL,
    quick=QUICK,
    n_cores=1,
    cores_per_experiment=True,
    memory_per_core=4000,
    hours=4,
    # the budgets docs/results/apex_go2/authors was measured at (3.07 M and 4.1 M samples per run)
    full_by_grid={
        "table2": dict(n_epochs=30),
        "dr_code": dict(n_epochs=30),
        "multi_gait_commands": dict(n_epochs=40),
    },
    paper=PAPER,
)


# the study's API: grid(name), build_launcher(grid_name, quick, base_dir, n_seeds, ...), main()
grid = STUDY.grid
build_launcher = partial(build_study_launcher, STUDY)
main = partial(study_main, STUDY, __doc__)


if __name__ == "__main__":
    main()
