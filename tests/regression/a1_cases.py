"""The A1 behaviour that refactors must keep bit for bit (issue 11), recorded after the issue-10
fall-check fix. ``python tests/regression/a1_cases.py`` rewrites ``tests/data/a1_regression.npz``
and ``tests/data/a1_expert_small.npz``; run it only when a change of behaviour is intended (or
on a new machine type, where MuJoCo/numpy rounding may differ), and say so in the commit.

Each case drives one env name with seeded random actions for ``N_STEPS`` steps (uniform in
[-1.2, 1.2], clipping included, which falls often; or small noise about the standing pose in
position control, which reaches the time-out), resetting on absorbing and at the horizon, and
stores observations, rewards, absorbing flags and the info values.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from mushroom_loco.datasets import load_dataset, save_dataset
from mushroom_loco.environments import LocoEnv

DATA = Path(__file__).resolve().parents[1] / "data"
EXPERT = DATA / "a1_expert_small.npz"
RECORD = DATA / "a1_regression.npz"
CURVE = DATA / "a1_experiment_curve.csv"
EXPERIMENT = dict(  # a tiny thesis experiment: GAILfO-TRPO on 2 worlds, 3 epochs
    env_name="UnitreeA1.straight.torque",
    n_epochs=3,
    n_steps_per_epoch=1000,
    n_steps_per_fit=500,
    n_eval_episodes=2,
    n_envs=2,
    policy_actor_hidden="32",
    policy_critic_hidden="32",
    disc_hidden="32",
    disc_batch_size=128,
    disc_fit_every=1,
    # the discriminator as before issue 14 (adversarial.LEGACY): the record predates its fixes
    disc_max_steps=0,
    disc_statistics="every_fit",
    disc_clip_actions=False,
    seed=4,
)
N_STEPS = 250
HORIZON = 120
REWARD = {"velocity_tracking": 1.0, "alive": 0.1, "action_magnitude": -0.01}
CASES = {  # name: (env name, seed, uses the expert dataset, reward terms)
    "straight_torque": ("UnitreeA1.straight.torque", 0, False, None),
    "straight_torque_dataset": ("UnitreeA1.straight.torque", 1, True, REWARD),
    "8dir_position": ("UnitreeA1.8dir.position", 2, False, REWARD),
    "8dir_any_yaw_torque_dataset": ("UnitreeA1.8dir_any_yaw.torque", 3, True, None),
}


def case_actions(case: str, n_worlds: int = 0) -> np.ndarray:
    """The actions a case was recorded with (stored with the record, so a replay uses exactly
    them): (N_STEPS, 12), or (N_STEPS, n_worlds, 12) for the batched record."""
    name, seed, _, _ = CASES[case]
    rng = np.random.default_rng(1000 + seed + 100 * n_worlds)
    shape = (N_STEPS, n_worlds, 12) if n_worlds else (N_STEPS, 12)
    if name.endswith(".position"):
        env = LocoEnv.make(name)
        return env.control.action_for_pose(env.robot.default_pose) + rng.normal(0.0, 0.05, shape)
    return rng.uniform(-1.2, 1.2, shape)


def env_kwargs(case: str) -> dict:
    _, _, with_dataset, reward = CASES[case]
    kwargs = {"horizon": HORIZON}
    if with_dataset:
        kwargs["dataset"] = load_dataset(EXPERT)
    if reward:
        kwargs["reward"] = reward
    return kwargs


def run_single(case: str, actions: np.ndarray) -> dict[str, np.ndarray]:
    """Observations after each reset and step, rewards, absorbing flags and info of one env."""
    name, seed, _, _ = CASES[case]
    env = LocoEnv.make(name, seed=seed, **env_kwargs(case))
    obs, rewards, absorbing, resets = [env.reset()], [], [], []
    info_rows: dict[str, list] = {}
    episode_step = 0
    for t, action in enumerate(actions):
        o, r, a, info = env.step(action)
        episode_step += 1
        obs.append(o)
        rewards.append(r)
        absorbing.append(a)
        for key, value in info.items():
            info_rows.setdefault(key, []).append(value)
        if a or episode_step >= HORIZON:
            obs.append(env.reset())
            resets.append(t)
            episode_step = 0
    out = {
        "obs": np.array(obs),
        "reward": np.array(rewards, dtype=float),
        "absorbing": np.array(absorbing),
        "resets": np.array(resets, dtype=int),
    }
    out.update({f"info_{key}": np.array(values) for key, values in info_rows.items()})
    return out


def run_batched(case: str, actions: np.ndarray) -> dict[str, np.ndarray]:
    """The same for ``BatchedLocoEnv`` (worlds seeded seed + i): (T, N, ...) arrays after each
    step, with the observations of worlds reset after that step in ``reset_obs``."""
    from mushroom_loco.environments.core.batched import BatchedLocoEnv

    name, seed, _, _ = CASES[case]
    n = actions.shape[1]
    env = BatchedLocoEnv(name, n, seed=seed, **env_kwargs(case))
    first, _ = env.reset()
    obs, reset_obs, rewards, absorbing, info_rows = [], [], [], [], {}
    episode_step = np.zeros(n, dtype=int)
    for action in actions:
        o, r, a, info = env.step(action)
        episode_step += 1
        obs.append(o)
        rewards.append(r)
        absorbing.append(a)
        for key, value in info.items():
            info_rows.setdefault(key, []).append(value)
        done = a | (episode_step >= HORIZON)
        reset_obs.append(env.reset(mask=done)[0] if done.any() else o)
        episode_step[done] = 0
    env.close()
    out = {
        "first_obs": first,
        "obs": np.array(obs),
        "reset_obs": np.array(reset_obs),
        "reward": np.array(rewards, dtype=float),
        "absorbing": np.array(absorbing),
    }
    out.update({f"info_{key}": np.array(values) for key, values in info_rows.items()})
    return out


def run_experiment(results_dir: str, **changes) -> list[dict]:
    """The metrics rows of the tiny experiment (with ``changes`` to its options), without wall time
    (the one column that varies)."""
    from mushroom_loco.experiments.imitation import experiment, read_metrics

    experiment(dataset_path=str(EXPERT), results_dir=results_dir, **{**EXPERIMENT, **changes})
    rows = read_metrics(Path(results_dir) / str(EXPERIMENT["seed"]))
    return [{key: value for key, value in row.items() if key != "wall_time"} for row in rows]


def record() -> None:
    from mushroom_loco.expert_generation.pipeline import GenerationConfig, generate

    dataset, _ = generate(
        GenerationConfig(directions=(0.0, np.pi / 2), n_noise_seeds=1, samples_per_trajectory=1500, seed=7),
        quiet=True,
    )
    save_dataset(dataset, EXPERT)
    arrays = {}
    for case in CASES:
        actions = case_actions(case)
        arrays[f"{case}/actions"] = actions
        for key, value in run_single(case, actions).items():
            arrays[f"{case}/{key}"] = value
        actions = case_actions(case, n_worlds=3)
        arrays[f"{case}/batched/actions"] = actions
        for key, value in run_batched(case, actions).items():
            arrays[f"{case}/batched/{key}"] = value
    import csv
    import tempfile

    with tempfile.TemporaryDirectory() as folder:
        rows = run_experiment(folder)
    with CURVE.open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows({key: repr(value) for key, value in row.items()} for row in rows)
    tmp = RECORD.with_suffix(".tmp.npz")
    np.savez_compressed(tmp, **arrays)
    tmp.replace(RECORD)
    for case in CASES:
        print(
            case,
            "absorbing:",
            int(arrays[f"{case}/absorbing"].sum()),
            "resets:",
            len(arrays[f"{case}/resets"]),
        )


if __name__ == "__main__":
    record()
