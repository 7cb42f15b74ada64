import json, sys
from mushroom_loco.experiments.apex import experiment
try:
    from mushroom_loco.experiments.common.runner import read_metrics
except ImportError:
    from mushroom_loco.experiments.runner import read_metrics
out = sys.argv[1]
cfg = dict(env_name="UnitreeGo2.trot", method="apex", n_epochs=3, n_iterations_per_epoch=1, n_envs=4,
           n_steps_per_env=8, n_eval_envs=2, n_eval_steps=10, checkpoint_every=1, seed=3, results_dir=out,
           ppo_actor_hidden="16", ppo_critic_hidden="16")
experiment(**cfg)
rows = read_metrics(f"{out}/3")
print(json.dumps([{k: v for k, v in r.items() if not k.endswith("_time") and "per_s" not in k} for r in rows]))
