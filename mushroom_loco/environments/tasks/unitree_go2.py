"""Unitree Go2 as in APEX (appendix A.9-A.11): 200 Hz physics, 4 substeps, 50 Hz policy,
20 s episodes, PD targets q0 + 0.25·a (kp 20, kd 0.5) computed at every substep with the additive
action prior w·kp(q_ref − q), velocity commands, task and imitation reward groups, domain
randomization and pushes.

Tasks: ``trot``, ``pace``, ``pronk``, ``canter`` (one reference gait each, the APEX authors' clips
converted to our Go2), ``multi`` (their gait-switch clip: amble, pronk, pace, trot, canter as phase
intervals of one clip), ``gaits`` (pace, pronk, trot and canter as four clips in one policy:
``MultiGaitReference`` gives gait k the phase interval [k/4, (k+1)/4), drawn per world at reset;
hold φ in an interval to execute its gait) and ``velocity`` (no reference: commands sampled from
ranges, resampled every 5 s). ``LocoEnv.make("UnitreeGo2.trot")``.

For adversarial and tracking studies: ``discriminator_features`` adds AMP's quadruped features as the
group "disc"; ``tracking`` (reference tasks but ``gaits``) tracks the clip in the world as DeepMimic
and ADD do (tracking.py): the next reference frames join the policy and critic observations, ADD's
reference − robot differences come as the group "disc_diff", a pose error beyond 0.5 m ends the
episode, and ``reward_weights="deepmimic"`` gives DeepMimic's imitation reward.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import mujoco
import numpy as np

from mushroom_loco.environments.core.registry import (
    UnknownEnvironmentError,
    one_part_name,
    register_environment,
)
from mushroom_loco.environments.core.single import LocoEnv
from mushroom_loco.environments.core.worlds import WorldPieces
from mushroom_loco.environments.mdp import locomotion_rewards  # noqa: F401  (registers the reward terms)
from mushroom_loco.environments.mdp.commands import CommandResampler, VelocityCommand
from mushroom_loco.environments.mdp.control import PDControl
from mushroom_loco.environments.mdp.initial_state import DefaultPose
from mushroom_loco.environments.mdp.perturbations import VelocityPush
from mushroom_loco.environments.mdp.randomization import (
    APEX_RANDOMIZATION,
    ModelRandomizer,
    RandomizationRanges,
)
from mushroom_loco.environments.mdp.rewards import Reward
from mushroom_loco.environments.mdp.termination import FallLimits
from mushroom_loco.environments.mdp.terrain import Terrain, TerrainConfig
from mushroom_loco.environments.mdp.terrain_curriculum import LEGGED_GYM_CURRICULUM, terrain_option
from mushroom_loco.environments.motion.go2_clips import reference_clip
from mushroom_loco.environments.motion.multi_gait import MultiGaitReference
from mushroom_loco.environments.motion.reference import ReferenceMotion
from mushroom_loco.environments.motion.tracking import (
    REFERENCE_DIFF_TERMS,
    PoseErrorTermination,
    ReferenceTracking,
    TrackingOptions,
    deepmimic_reward_groups,
)
from mushroom_loco.registry import Registry
from mushroom_loco.robots import RobotSpec, get_robot

# The APEX authors' default joint angles (go2_config.py), in our order FR, FL, RR, RL: the PD centre q0.
APEX_DEFAULT_POSE = (-0.1, 0.8, -1.5, 0.1, 0.8, -1.5, -0.1, 1.0, -1.5, 0.1, 1.0, -1.5)
# Fall: the base or a thigh touches the ground, or the base tilts past 0.8 rad (our choice: APEX ends
# episodes on base/hip contact only; a generous tilt limit catches a roll-over without contact).
GO2_FALL_LIMITS = FallLimits(max_roll=0.8, max_pitch=0.8, min_base_height=0.1)
GO2_FALL_BODIES = ("base", "FR_thigh", "FL_thigh", "RR_thigh", "RL_thigh")

# legged_gym's clip_actions: actions reach the PD law unclipped in practice
LEGGED_GYM_ACTION_CLIP = 100.0
# Observation scales of the APEX authors' code (legged_gym): lin vel 2.0, ang vel 0.25, joint vel 0.05;
# commands scaled as (lin, lin, ang).
POLICY_TERMS = ("projected_gravity", "goal", "joint_pos_rel", "joint_vel", "last_action")
CRITIC_TERMS = ("base_lin_vel_body", "base_ang_vel", *POLICY_TERMS)
# AMP's quadruped discriminator features (AMP_for_hardware's get_amp_observations, 43 for the Go2)
DISCRIMINATOR_TERMS = (
    "joint_pos",
    "feet_pos_base",
    "base_lin_vel_body",
    "base_ang_vel",
    "joint_vel",
    "base_height",
)
# APEX Table 4, Table 4 with the clip's footfalls paid (ours), the APEX authors' code, DeepMimic
REWARD_WEIGHTS = ("paper", "paper_contacts", "code", "deepmimic")
OBS_SCALES = {
    "goal": np.array([2.0, 2.0, 0.25]),
    "joint_vel": 0.05,
    "base_lin_vel_body": 2.0,
    "base_ang_vel": 0.25,
}


@dataclass(frozen=True)
class Go2Task:
    clip: str | None  # reference clip in robots/go2/reference, None: velocity commands only
    gaits: tuple[str, ...] = ()  # several clips, one phase interval each (MultiGaitReference)


GO2_TASKS: Registry[Go2Task] = Registry("UnitreeGo2 task", error=UnknownEnvironmentError)
for _task, _clip in {
    "trot": "trot",
    "pace": "pace",
    "pronk": "pronk",
    "canter": "canter",
    "multi": "gait_switch",
    "velocity": None,
}.items():
    GO2_TASKS.register(_task, Go2Task(_clip))
GO2_TASKS.register("gaits", Go2Task(None, gaits=("pace", "pronk", "trot", "canter")))  # APEX's Fig. 4 order


def standing_height(robot: RobotSpec) -> float:
    """Base height at which the lowest foot of the default pose touches flat ground (FK)."""
    model = mujoco.MjModel.from_xml_path(str(robot.mjcf_path))
    data = mujoco.MjData(model)
    data.qpos[:] = robot.default_qpos
    data.qpos[2] = 0.0
    mujoco.mj_kinematics(model, data)
    feet = [model.site(name).id for name in robot.feet]
    return float(robot.legs.foot_radius - data.site_xpos[feet, 2].min())


def scaled_by(groups: dict[str, dict], factor: float) -> dict[str, dict]:
    """Every weight × ``factor``: legged_gym, on which APEX runs, multiplies each reward scale by the
    control step dt, so Table 4's weights are per second; returns, values and PPO's value clip
    (0.2) then keep the authors' scale."""
    scaled = {}
    for group, terms in groups.items():
        scaled[group] = {
            name: (spec[0] * factor, spec[1]) if isinstance(spec, tuple) else spec * factor
            for name, spec in terms.items()
        }
    return scaled


def reward_groups(weights: str, reference: ReferenceMotion | None) -> dict[str, dict]:
    """APEX Table 4 (``weights="paper"``), the authors' code (``"code"``, go2_config.py), or Table 4
    with the clip's footfalls paid in the imitation group (``"paper_contacts"``, a deviation of ours)."""
    height = (-30.0, {"reference": reference}) if reference is not None else (-30.0, {})
    if weights == "paper_contacts":  # Table 4 plus the clip's footfalls (not the paper's)
        groups = reward_groups("paper", reference)
        if reference is not None:
            groups["imitation"]["imitation_foot_contacts"] = (1.0, {"reference": reference})
        return groups
    if weights == "paper":
        task = {
            "lin_vel_tracking": 1.0,
            "ang_vel_tracking": 0.9,
            "feet_air_time": (1.0, {"threshold": 0.5, "command_threshold": 0.1}),
            "feet_slip": -0.04,
            "torques": -1e-4,
            "action_rate": -0.01,
            "body_height": height,
        }
        imitation = {"imitation_joint_angles": 1.5, "imitation_foot_positions": 1.5}
    elif weights == "code":
        task = {
            "lin_vel_tracking": 2.0,
            "ang_vel_tracking": 1.5,
            "torques": -1e-5,
            "joint_acceleration": -2.5e-7,
            "action_rate": -0.01,
            "feet_slip": -0.04,
            "body_height": (-10.0, height[1]),
            "ang_vel_xy": -0.05,
        }
        imitation = {
            "imitation_joint_angles": 3.5,
            "imitation_foot_positions": 2.5,
            "imitation_orientation": 0.5,
        }
    else:
        raise ValueError(f"unknown reward weights {weights!r}; expected 'paper', 'paper_contacts' or 'code'")
    if reference is None:
        return {"task": task}
    with_reference = {name: (w, {"reference": reference}) for name, w in imitation.items()}
    return {"task": task, "imitation": with_reference}


# the authors' rough_terrain branch of go2_config.py, for every method's task group: no height
# penalty (the ground under the base jumps at every step edge), stumble, a lighter ang_vel_xy
ROUGH_TERRAIN_WEIGHTS = {"stumble": -0.2, "ang_vel_xy": -0.02}
TERRAIN_READINGS = ("flat", "authors")


def rough_terrain_reward_groups(groups: dict[str, dict]) -> dict[str, dict]:
    """``groups`` as the authors' code weights them on rough terrain: the body-height term dropped
    from every group, stumble added to the task group, ang_vel_xy lightened where the weights have
    it (the paper's Table 4 has none; ``ROUGH_TERRAIN_WEIGHTS``)."""
    out = {name: {k: v for k, v in terms.items() if k != "body_height"} for name, terms in groups.items()}
    out["task"]["stumble"] = ROUGH_TERRAIN_WEIGHTS["stumble"]
    if "ang_vel_xy" in out["task"]:
        out["task"]["ang_vel_xy"] = ROUGH_TERRAIN_WEIGHTS["ang_vel_xy"]
    return out


@register_environment
class UnitreeGo2(LocoEnv):
    """The APEX study's Go2 environment.

    Args:
        task (str, "trot"): one of ``GO2_TASKS``;
        reward_weights (str, "paper"): "paper" (Table 4), "paper_contacts" (Table 4 and
            ``imitation_foot_contacts``, weight 1, in the imitation group), "code" (the authors'
            go2_config.py) or "deepmimic" (DeepMimic's imitation terms as the group "imitation",
            per step, beside the paper's task group; needs ``tracking``);
        randomization (RandomizationRanges | None, APEX_RANDOMIZATION): per-world parameters redrawn
            at every reset; None switches domain randomization off;
        pushes (VelocityPush | bool, True): True: APEX's pushes (every 5 s, ±2.0 m/s xy, ±1.5 rad/s
            yaw), a ``VelocityPush`` of your own, or False: off;
        reference_state_init (bool, True): start at a random frame of the clip, in its state;
        policy_phase (bool, True): the policy observes the reference's phase (``phase_linear``; the
            critic always does). The authors' single-gait actor does not (docs/apex_mdp.md);
            multi-gait tasks always observe it (it selects the gait);
        prior_damping (bool, True): the action prior's own −kd·q̇ term (``PDControl``); the
            authors' Go2 code has none;
        reward_frame (str, "next"): the frame imitation rewards compare with (``ReferenceMotion``):
            "next" (the one the step advanced to) or "prior" (the authors': the prior's frame);
        commands (VelocityCommand, None): ranges of the ``velocity`` task (default vx ∈ [0.2, 2],
            ωz ∈ [−1.5, 1.5], resampled every 5 s); reference tasks take the clip's command unless
            ``sampled_commands``;
        sampled_commands (bool, False): reference tasks too draw their commands from ``commands``
            (default vx ∈ [0.2, 2], ωz ∈ [−1.5, 1.5]) instead of the clip's: the style from the clip,
            the velocity from the command (APEX's Figure 14 sweeps a multi-gait policy over them);
        command_interval (float | None, 5.0): seconds between command draws of ``sampled_commands``
            and the ``velocity`` task; None: one command per episode (drawn at reset, or set by
            ``LocoWorlds.set_goal``: an evaluation's fixed commands);
        gait_switch_interval (float, None): ``gaits`` task only: seconds between gait switches
            within an episode (to learn transitions); None: a world's gait is drawn at reset only;
        pd_law (str, "python"): how the PD + prior law runs at each substep: in Python from each
            substep's state (explicit, as APEX's simulator) or as MuJoCo affine actuators (faster; its
            damping term is integrated implicitly under implicitfast, see ``PDControl``);
        discriminator_features (bool, False): add the observation group "disc" (``DISCRIMINATOR_TERMS``,
            unscaled) in ``info["obs_disc"]`` and through ``obs_from_state(..., group="disc")``;
        tracking (bool | TrackingOptions, False): track the reference clip (True: ``TrackingOptions()``):
            ``reference_next_frames`` at the end of the policy and critic observations, the group
            "disc_diff" (``REFERENCE_DIFF_TERMS``) and, unless ``max_pose_error`` is None, the
            pose-error termination; reference tasks only, and not ``gaits``;
        terrain (str | TerrainConfig | Terrain, None): rough ground, slopes, stairs... instead of the
            plane (``TERRAIN_PRESETS``: rough, slopes, stairs, mixed); each world on its own tile, moved
            by a ``TerrainCurriculum`` (``terrain_curriculum=False``: fixed tiles); the critic observes
            the ``height_scan``, the policy too with ``policy_height_scan``;
        terrain_reading (str, "flat"): on terrain, "flat" keeps the flat-ground rewards and our
            curriculum; "authors" is their code's rough_terrain branch: its weights
            (``rough_terrain_reward_groups``: no body-height penalty, stumble −0.2, ang_vel_xy −0.02)
            and legged_gym's curriculum (``LEGGED_GYM_CURRICULUM``: first rows 0-5, the whole
            horizon's distance owed, solvers of the top row sent to a random one);
        timestep (float, 0.005), n_substeps (int, 4): APEX's 200 Hz physics, 50 Hz policy;
        **options: further ``WorldPieces`` fields (horizon, observation_noise ({group: {term: std}},
            none by default), ...).

    Task parts: ``task``, ``reference`` (the task's ``ReferenceMotion`` hook, None for ``velocity``)
    and ``tracking`` (its ``ReferenceTracking``, None unless ``tracking``).
    """

    def __init__(
        self, task: str = "trot", *, seed: int | None = None, backend: str = "mujoco", device=None, **options
    ) -> None:
        super().__init__(self.pieces(task, **options), seed=seed, backend=backend, device=device)

    @classmethod
    def pieces(
        cls,
        task: str = "trot",
        reward_weights: str = "paper",
        randomization: RandomizationRanges | None = APEX_RANDOMIZATION,
        pushes: VelocityPush | bool = True,
        reference_state_init: bool = True,
        policy_phase: bool = True,
        prior_damping: bool = True,
        reward_frame: str = "next",
        commands: VelocityCommand | None = None,
        sampled_commands: bool = False,
        command_interval: float | None = 5.0,
        pd_law: str = "python",
        gait_switch_interval: float | None = None,
        discriminator_features: bool = False,
        tracking: bool | TrackingOptions = False,
        terrain: str | TerrainConfig | Terrain | None = None,
        terrain_curriculum: bool = True,
        policy_height_scan: bool = False,
        terrain_reading: str = "flat",
        timestep: float = 0.005,
        n_substeps: int = 4,
        **options,
    ) -> WorldPieces:
        spec = get_robot("go2")
        spec = replace(spec, default_pose=APEX_DEFAULT_POSE)
        robot = replace(spec, default_base_height=standing_height(spec))
        go2_task = GO2_TASKS.get(task)
        reference = None
        hooks = []
        if gait_switch_interval is not None and not go2_task.gaits:
            raise ValueError(f"gait_switch_interval needs a task of several gaits, not {task!r}")
        if go2_task.gaits:
            clips = [(name, reference_clip(name)) for name in go2_task.gaits]
            # the authors' multi-skill code observes one constant phase per skill, so a held φ is
            # exactly what training showed
            reference = MultiGaitReference(
                clips,
                rsi=reference_state_init,
                switch_interval=gait_switch_interval,
                observed_phase="midpoint",
                reward_frame=reward_frame,
                commands_from_clip=not sampled_commands,
            )
            hooks.append(reference)
        elif go2_task.clip is not None:
            reference = ReferenceMotion(
                reference_clip(go2_task.clip),
                rsi=reference_state_init,
                reward_frame=reward_frame,
                commands_from_clip=not sampled_commands,
            )
            hooks.append(reference)
        elif sampled_commands:
            raise ValueError(
                f"sampled_commands is for reference tasks; the {task!r} task samples them anyway"
            )
        if (reference is None or sampled_commands) and command_interval is not None:
            hooks.append(CommandResampler(interval=command_interval))
        tracker = cls._tracker(task, reference, tracking, reward_weights)
        if tracker is not None:
            hooks.append(tracker)  # after the reference: it reads the advanced frame
        if randomization is not None:
            hooks.append(ModelRandomizer(randomization, redraw="reset"))
        if pushes:
            hooks.append(VelocityPush() if pushes is True else pushes)
        if terrain_reading not in TERRAIN_READINGS:
            raise ValueError(
                f"unknown terrain_reading {terrain_reading!r}; expected one of {TERRAIN_READINGS}"
            )
        rough = terrain_reading == "authors"
        if rough and terrain is None:
            raise ValueError("terrain_reading='authors' is how the authors run terrain: pass terrain= too")
        ground, terrain_hooks = terrain_option(
            terrain,
            terrain_curriculum,
            tracking=tracker is not None,
            **(LEGGED_GYM_CURRICULUM if rough and terrain_curriculum else {}),
        )
        hooks.extend(terrain_hooks)  # last: it moves the start state the others set onto its tile
        observes_phase = reference is not None and (policy_phase or bool(go2_task.gaits))
        policy = POLICY_TERMS + (("phase_linear",) if observes_phase else ())
        critic = CRITIC_TERMS + (("phase_linear",) if reference is not None else ())
        if ground is not None:
            critic += ("height_scan",)
            policy += ("height_scan",) if policy_height_scan else ()
        groups = {"critic": critic}
        terminations = ()
        if discriminator_features:
            groups["disc"] = DISCRIMINATOR_TERMS
        if tracker is not None:
            policy += ("reference_next_frames",)
            groups["critic"] = critic + ("reference_next_frames",)
            groups["disc_diff"] = REFERENCE_DIFF_TERMS
            if tracker.options.max_pose_error is not None:
                terminations = (PoseErrorTermination(tracker.options.max_pose_error),)
        control_dt = timestep * n_substeps
        on_ground = rough_terrain_reward_groups if rough else (lambda groups: groups)
        if reward_weights == "deepmimic":  # APEX's task group (× dt) beside DeepMimic's per-step imitation
            task_group = scaled_by(on_ground(reward_groups("paper", reference)), control_dt)["task"]
            reward = Reward(groups={"task": task_group, **deepmimic_reward_groups()})
        else:
            reward = Reward(groups=scaled_by(on_ground(reward_groups(reward_weights, reference)), control_dt))
        pieces = WorldPieces(
            robot=robot,
            control=PDControl(
                robot,
                action_scale=0.25,
                law=pd_law,
                action_clip=LEGGED_GYM_ACTION_CLIP,
                prior_damping=prior_damping,
            ),
            goal=commands if commands is not None else VelocityCommand(),
            fall_limits=GO2_FALL_LIMITS,
            initial_state=DefaultPose(robot.default_qpos, robot.nv),
            reward=reward,
            observations={"policy": policy, **groups},
            observation_scales={
                "policy": {k: v for k, v in OBS_SCALES.items() if k in policy},
                "critic": {k: v for k, v in OBS_SCALES.items() if k in critic},
            },
            fall_contact_bodies=GO2_FALL_BODIES,
            terminations=terminations,
            hooks=tuple(hooks),
            timestep=timestep,
            n_substeps=n_substeps,
            terrain=ground,
            task_parts={"task": task, "reference": reference, "tracking": tracker},
        )
        return pieces.with_options(**options)

    @staticmethod
    def _tracker(
        task: str, reference: ReferenceMotion | None, tracking: bool | TrackingOptions, reward_weights: str
    ) -> ReferenceTracking | None:
        """The tracking hook the options ask for, or a ValueError that says why there can be none."""
        if reward_weights not in REWARD_WEIGHTS:
            raise ValueError(f"unknown reward weights {reward_weights!r}; expected one of {REWARD_WEIGHTS}")
        if not isinstance(tracking, bool | TrackingOptions):
            raise ValueError(f"tracking must be a bool or TrackingOptions, got {tracking!r}")
        if reward_weights == "deepmimic" and tracking is False:
            raise ValueError(
                "reward_weights='deepmimic' compares the robot with its tracked reference: pass tracking=True"
            )
        if tracking is False:
            return None
        if reference is None:
            raise ValueError(
                f"tracking needs a reference clip; the {task!r} task has none (velocity commands only)"
            )
        if isinstance(reference, MultiGaitReference):
            raise ValueError(f"tracking follows one clip; the {task!r} task switches between several")
        return ReferenceTracking(reference, TrackingOptions() if tracking is True else tracking)

    @classmethod
    def name_options(cls, task: str = "trot", *extra: str) -> dict:
        return one_part_name("UnitreeGo2", GO2_TASKS, task, extra)

    @classmethod
    def registered_names(cls) -> tuple[str, ...]:
        return tuple(f"UnitreeGo2.{task}" for task in GO2_TASKS.names())
