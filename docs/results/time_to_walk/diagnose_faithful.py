"""Why does the faithful (thesis-code) VAILfO run stand? Score its discriminator on three kinds of
(s, s') pairs and find the features that separate the expert from robots in our env.

Pairs: the expert's (the run's demonstrations), the run's own policy (deterministic, and
stochastic as it trains) in the training env, and a policy that walks in our env (the zoo's
``a1_straight``: PD control, its own start states). All pairs go through one
``obs_from_state(group="disc")``: the 37-D states the discriminator sees. Written per agent
(JSON with ``--out``): the mean imitation reward −log(1 − D) and the share scored expert-like
(D > 0.5) of each kind, and per robot kind the features whose AUC against the expert is farthest
from 0.5 and a linear probe's held-out accuracy on the 37 state features
(``mushroom_loco.evaluation.separability``). If the discriminator pays the walker about what it
pays the expert, the reward points at walking and the stall lies with the policy optimizer.

Usage: python docs/results/time_to_walk/diagnose_faithful.py RUN_DIR/agent_epoch_{3,10,19}.msh \
    --dataset outputs/a1_amp/GAILfO/0/expert.npz --out docs/results/time_to_walk/faithful_diagnosis.json
"""

import argparse
import json
from pathlib import Path

import numpy as np

from mushroom_loco.algorithms.gail import AdversarialImitation
from mushroom_loco.datasets import load_dataset
from mushroom_loco.datasets.transitions import to_transitions
from mushroom_loco.environments.core.single import LocoEnv
from mushroom_loco.environments.core.batched import BatchedLocoEnv
from mushroom_loco.evaluation.separability import discriminator_scores, linear_probe, most_separating
from mushroom_loco.zoo import load_policy

ENV_NAME = "UnitreeA1.straight.torque"


def rollout_pairs(env: BatchedLocoEnv, agent, n_steps: int, to_obs, deterministic: bool = True) -> np.ndarray:
    """(s, s') pairs of 37-D disc states along rollouts; a world restarts after a fall or a
    time-out, and the pair of that last step is left out (it is the one a reset could touch)."""
    core = env.core
    agent.deterministic = deterministic
    obs, _ = env.reset()
    before = to_obs(core.qpos, core.qvel, core.goal)
    pairs = []
    for _ in range(n_steps):
        obs, _, absorbing, info = env.step(np.asarray(agent.draw_action(obs)).reshape(env.n_worlds, -1))
        after = to_obs(core.qpos, core.qvel, core.goal)
        ended = np.asarray(absorbing) | np.asarray(info["timeout"])
        keep = ~ended
        pairs.append(np.concatenate([before[keep], after[keep]], axis=1))
        if ended.any():
            obs, _ = env.reset(mask=ended)
            after = to_obs(core.qpos, core.qvel, core.goal)
        before = after
    return np.concatenate(pairs).astype(np.float32)


def feature_names(env: LocoEnv) -> list[str]:
    names = []
    for part, cut in env.core.observations["disc"].slices.items():
        names += [f"{part}[{i}]" for i in range(cut.stop - cut.start)]
    return names


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("agents", type=Path, nargs="+")
    parser.add_argument("--dataset", type=Path, required=True)
    parser.add_argument("--zoo", default="a1_straight")
    parser.add_argument("--n_envs", type=int, default=8)
    parser.add_argument("--n_steps", type=int, default=500)
    parser.add_argument("--out", type=Path)
    args = parser.parse_args()

    env = LocoEnv.make(ENV_NAME, foot_forces=True)
    dataset = load_dataset(args.dataset, robot=env.robot)

    def to_obs(qpos, qvel, goal):
        return env.obs_from_state(qpos, qvel, goal, group="disc")

    states, next_states = to_transitions(dataset, to_obs)
    kinds = {"expert": np.concatenate([states, next_states], axis=1).astype(np.float32)}

    faithful_env = BatchedLocoEnv(ENV_NAME, args.n_envs, seed=1, dataset=dataset, foot_forces=True)
    zoo = load_policy(args.zoo)
    zoo_pairs = rollout_pairs(zoo.make_env(args.n_envs, seed=1), zoo.agent, args.n_steps, to_obs)
    names = feature_names(env)
    pair_names = [f"s.{n}" for n in names] + [f"s'.{n}" for n in names]
    expert = kinds["expert"]
    report: dict = {"zoo": args.zoo, "agents": {}}
    for path in args.agents:
        agent = AdversarialImitation.load(path)
        kinds["policy (deterministic)"] = rollout_pairs(faithful_env, agent, args.n_steps, to_obs)
        kinds["policy (stochastic)"] = rollout_pairs(
            faithful_env, agent, args.n_steps, to_obs, deterministic=False
        )
        kinds[f"zoo {args.zoo}"] = zoo_pairs
        entry = {}
        for kind, pairs in kinds.items():
            entry[kind] = {
                **discriminator_scores(agent.reward_model, pairs),
                "forward_speed": float(pairs[:, names.index("base_lin_vel[0]")].mean()),
                "base_height": float(pairs[:, names.index("base_height[0]")].mean()),
            }
            if kind != "expert":
                s_only = slice(0, len(names))  # the pair's first state: the 37 features once
                entry[kind]["linear_probe_accuracy_s"] = linear_probe(expert[:, s_only], pairs[:, s_only])
                entry[kind]["most_separating"] = most_separating(expert, pairs, pair_names, top=6)
        entry["policy_std"] = np.exp(agent.optimizer.policy._log_sigma.detach().numpy()).round(3).tolist()
        report["agents"][str(path)] = entry
        scores = {k: (round(entry[k]["reward"], 3), round(entry[k]["share_expert_like"], 3)) for k in kinds}
        print(path, "(reward, share expert-like):", scores)
    if args.out:
        tmp = args.out.with_suffix(".tmp")
        tmp.write_text(json.dumps(report, indent=1))
        tmp.replace(args.out)


if __name__ == "__main__":
    main()
