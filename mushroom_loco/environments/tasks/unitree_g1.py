"""Unitree G1 (29 DoF) as in the MAP study (section 4): 120 Hz physics, 30 Hz policy, PD
position control with the spec's gains, 10 s episodes, a fall (any body but the feet touching the
ground) absorbing; MimicKit's humanoid observation (humanoid_observation.py); reference state
initialization from a walking clip; wrist forces with a curriculum (wrist_forces.py) and a steering
task (steering.py).

Tasks (``G1_TASKS``, ``LocoEnv.make("UnitreeG1.walk")``):
  walk        our generated straight 0.5 m/s walk in the box-carrying pose (robots/g1/reference,
              ``walk_0.5``), AMP/ADD's reference; no task reward (the style reward is the whole
              reward, as MAP's section 5.1)
  walk_swing  the same walk with counter-swinging arms (``walk_0.5_swing_arms``)
  steering    MAP's section 3.4: target direction and speed that change within an episode,
              r_task = w_tar·r_vel + w_face·r_face; the swinging-arm walk is the style reference

Observation groups: "policy" = "critic" (MimicKit's: root height, root rotation relative to the
heading, joint positions and velocities, key bodies, root velocities in the heading frame, the
previous action; + the steering goal; + the next reference frames when tracking), "disc" (AMP's
features: the same without the action), and with ``tracking`` "disc_diff" (ADD: reference − robot).
The PD centre q0 is the reference clip's mean joint pose (the box pose for the arms), so a zero action
holds the carrying posture.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, replace

import mujoco
import numpy as np

from mushroom_loco.datasets import load_dataset, resample
from mushroom_loco.environments.core.registry import (
    UnknownEnvironmentError,
    one_part_name,
    register_environment,
)
from mushroom_loco.environments.core.single import LocoEnv
from mushroom_loco.environments.core.worlds import WorldPieces
from mushroom_loco.environments.mdp.commands import VelocityCommand
from mushroom_loco.environments.mdp.control import PDControl
from mushroom_loco.environments.mdp.goals import DirectionSpeedGoal
from mushroom_loco.environments.mdp.initial_state import DefaultPose
from mushroom_loco.environments.mdp.rewards import Reward
from mushroom_loco.environments.mdp.termination import FallLimits
from mushroom_loco.environments.mdp.terrain_curriculum import terrain_option
from mushroom_loco.environments.motion.g1_clips import reference_clip
from mushroom_loco.environments.motion.reference import ReferenceMotion
from mushroom_loco.environments.motion.tracking import (
    REFERENCE_DIFF_TERMS,
    PoseErrorTermination,
    ReferenceTracking,
    TrackingOptions,
    deepmimic_reward_groups,
)
from mushroom_loco.environments.tasks import humanoid_observation  # noqa: F401  (registers the terms)
from mushroom_loco.environments.tasks.steering import MIMICKIT_WEIGHTS, SteeringCommand
from mushroom_loco.environments.tasks.wrist_forces import CONFIGURATIONS, ForceCurriculum, WristForces
from mushroom_loco.registry import Registry
from mushroom_loco.robots import RobotSpec, get_robot
from mushroom_loco.robots.spec import FREE_NQ

PHYSICS_TIMESTEP = 1.0 / 120.0
N_SUBSTEPS = 4  # 30 Hz policy
HORIZON = 300  # 10 s
ACTION_SCALE = 0.25  # rad per unit action around q0
ACTION_CLIP = 100.0  # as legged_gym / MimicKit: the PD targets are not boxed in by the action space
# The contact check is the fall; these limits only catch what slips through (e.g. a NaN state).
G1_FALL_LIMITS = FallLimits(max_roll=1.2, max_pitch=1.2, min_base_height=0.3)
G1_POSE_ERROR = 1.0  # m: ADD's G1 pose-error termination (MimicKit)

POLICY_TERMS = (
    "base_height",
    "root_rotation_heading_6d",
    "joint_pos",
    "joint_vel",
    "key_bodies_heading",
    "base_lin_vel_heading",
    "base_ang_vel_heading",
    "last_action",
)
DISCRIMINATOR_TERMS = tuple(t for t in POLICY_TERMS if t != "last_action")
G1_DIFF_TERMS = REFERENCE_DIFF_TERMS + ("reference_diff_hands",)
# steering turns away from the clip's heading: the root rotation is compared relative to each heading
STEERING_DIFF_TERMS = tuple(
    "reference_diff_rotation_heading" if t == "reference_diff_rotation" else t for t in G1_DIFF_TERMS
)


@dataclass(frozen=True)
class G1Task:
    clip: str  # reference clip in robots/g1/reference
    steering: bool = False


G1_TASKS: Registry[G1Task] = Registry("UnitreeG1 task", error=UnknownEnvironmentError)
G1_TASKS.register("walk", G1Task("walk_0.5"))
G1_TASKS.register("walk_swing", G1Task("walk_0.5_swing_arms"))
G1_TASKS.register("steering", G1Task("walk_0.5_swing_arms", steering=True))


def robot_for_clip(clip) -> RobotSpec:
    """The G1 spec with the clip's mean joint pose as default pose (the PD centre) and the pelvis
    height at which that pose's lowest sole point touches the ground."""
    spec = get_robot("g1")
    layout_joints = slice(FREE_NQ, FREE_NQ + spec.n_joints)
    pose = tuple(float(v) for v in np.mean(clip.qpos[:, layout_joints], axis=0))
    robot = replace(spec, default_pose=pose)
    model = mujoco.MjModel.from_xml_path(str(robot.mjcf_path))
    data = mujoco.MjData(model)
    data.qpos[:] = robot.default_qpos
    data.qpos[2] = 0.0
    mujoco.mj_kinematics(model, data)
    lowest = min(_geom_bottom(model, data, model.geom(name).id) for name in _sole_geoms(robot))
    return replace(robot, default_base_height=float(-lowest))


def _sole_geoms(robot: RobotSpec) -> tuple[str, ...]:
    return tuple(robot.foot_geoms) + tuple(f"{name}_inner" for name in robot.foot_geoms)


def _geom_bottom(model: mujoco.MjModel, data: mujoco.MjData, geom: int) -> float:
    """Lowest z of a capsule geom (its two end points minus the radius)."""
    centre, axis = data.geom_xpos[geom], data.geom_xmat[geom].reshape(3, 3)[:, 2]
    half, radius = model.geom_size[geom, 1], model.geom_size[geom, 0]
    return float(min(centre[2] + half * axis[2], centre[2] - half * axis[2]) - radius)


def fall_bodies(robot: RobotSpec) -> tuple[str, ...]:
    """Every body with a collision geom except the feet: MAP ends an episode when one touches the ground."""
    model = mujoco.MjModel.from_xml_path(str(robot.mjcf_path))
    with_geoms = {int(b) for b in model.geom_bodyid if b != 0}
    feet = {model.body(name).id for name in robot.foot_bodies}
    return tuple(model.body(b).name for b in sorted(with_geoms - feet))


def load_clip(clip):
    """A clip by name from robots/g1/reference, a path to a dataset ``.npz``, or a ``TrajectoryDataset``."""
    if isinstance(clip, str | os.PathLike):
        if str(clip).endswith(".npz"):
            return load_dataset(clip, robot=get_robot("g1"))
        return reference_clip(str(clip))
    return clip


@register_environment
class UnitreeG1(LocoEnv):
    """The MAP study's G1 environment.

    Args:
        task (str, "walk"): one of ``G1_TASKS``;
        clip (str | TrajectoryDataset, None): the reference instead of the task's (a clip name of
            ``robots.g1.reference``, a dataset ``.npz`` path or a G1 dataset; resampled to 30 Hz if
            it is not);
        reference_state_init (bool, True): start at a random frame of the clip, in its state;
        forces (str | WristForces | None, None): wrist forces: a name of ``wrist_forces.CONFIGURATIONS``
            ("down30", "down100", "multi", "none") or a ``WristForces`` of your own;
        force_mode (str, "constant"): "constant" (drawn per episode, MAP section 4) or "random"
            (MAP eq. 4-5); named configurations only;
        force_curriculum (tuple[int, int] | None, (3000, 6000)): (start, ramp) in iterations of MAP's
            eq. 6, read from the training progress; None: full force from the start;
        tracking (bool | TrackingOptions, False): ADD's tracking: the next reference frames observed,
            the group "disc_diff", and (not for steering) the pose-error termination at 1 m;
        steering (dict, None): options of ``SteeringCommand`` for the steering task;
        style_weight: not here (the style reward is the runner's, ``experiments.map_g1``);
        pd_law (str, "actuator"): see ``PDControl`` ("python": explicit, slower);
        terrain (str | TerrainConfig | Terrain, None): ground instead of the plane (as ``UnitreeGo2``'s:
            each world on its tile, moved by a ``TerrainCurriculum`` unless ``terrain_curriculum=False``;
            the root height observed and the fall limit are heights above the ground under the
            pelvis; the critic observes the ``height_scan``). Not with ``tracking``: the reference's
            root positions are flat-ground ones;
        terrain_curriculum (bool, True): move the worlds' tiles by the distance they walk;
        reward_weights (str | None, None): "deepmimic": DeepMimic's imitation reward (pose, joint
            velocity, feet, root, root velocity against the tracked reference) as the group
            "imitation" — a tracking policy that shows whether a clip can be walked at all (needs
            ``tracking``; not for steering, whose reference does not steer); None: no env reward
            on the walk tasks (the style reward is the runner's);
        **settings: ``WorldPieces`` fields (timestep, n_substeps, horizon, ...).

    Task parts: ``task``, ``reference`` (the clip's ``ReferenceMotion``), ``tracking`` (its
    ``ReferenceTracking``, always there: the MAP metrics compare every method with it), ``tracks``
    (whether the policy tracks it) and ``wrist_forces`` (the ``WristForces`` hook or None).
    """

    def __init__(
        self, task: str = "walk", *, seed: int | None = None, backend: str = "mujoco", device=None, **options
    ) -> None:
        super().__init__(self.pieces(task, **options), seed=seed, backend=backend, device=device)

    @classmethod
    def pieces(
        cls,
        task: str = "walk",
        clip=None,
        reference_state_init: bool = True,
        forces=None,
        force_mode: str = "constant",
        force_curriculum: tuple[int, int] | None = (3000, 6000),
        tracking: bool | TrackingOptions = False,
        steering: dict | None = None,
        pd_law: str = "actuator",
        terrain=None,
        terrain_curriculum: bool = True,
        reward_weights: str | None = None,
        **settings,
    ) -> WorldPieces:
        g1_task = G1_TASKS.get(task)
        cls._check_reward_weights(reward_weights, tracking, g1_task)
        reference_clip = load_clip(clip if clip is not None else g1_task.clip)
        reference_clip = cls._at_policy_rate(reference_clip)
        robot = robot_for_clip(reference_clip)
        commands_from_clip = not g1_task.steering and reference_clip.goals is not None
        reference = ReferenceMotion(
            reference_clip, rsi=reference_state_init, commands_from_clip=commands_from_clip
        )
        if not isinstance(tracking, bool | TrackingOptions):
            raise ValueError(f"tracking must be a bool or TrackingOptions, got {tracking!r}")
        options = tracking if isinstance(tracking, TrackingOptions) else TrackingOptions()
        if isinstance(tracking, bool):
            options = replace(options, key_bodies=robot.hand_bodies, max_pose_error=G1_POSE_ERROR)
        if g1_task.steering:
            options = replace(options, max_pose_error=None)  # the reference does not steer
        # the tracked reference is always published: the MAP metrics compare every method with it
        tracker = ReferenceTracking(reference, options)
        hooks: list = [reference, tracker]
        policy = POLICY_TERMS
        reward = None
        if g1_task.steering:
            # MimicKit's steering weights: r_task = 0.7 r_vel + 0.3 r_face (MAP gives none)
            hooks.append(SteeringCommand(**(steering or {})))
            policy = policy + ("goal",)
            reward = Reward(groups={"task": dict(MIMICKIT_WEIGHTS)})
            goal = DirectionSpeedGoal(max_speed=2.0)
        else:
            goal = VelocityCommand()
            if reward_weights == "deepmimic":
                reward = Reward(groups=deepmimic_reward_groups())
        wrist_forces = cls._forces(forces, force_mode, force_curriculum)
        if wrist_forces is not None:
            hooks.append(wrist_forces)
        ground, terrain_hooks = terrain_option(terrain, terrain_curriculum, tracking=tracking is not False)
        hooks.extend(terrain_hooks)  # last: it moves the start state the others set onto its tile
        groups = {"disc": DISCRIMINATOR_TERMS}
        terminations = ()
        if tracking is not False:
            policy = policy + ("reference_next_frames",)
            groups["disc_diff"] = STEERING_DIFF_TERMS if g1_task.steering else G1_DIFF_TERMS
            if options.max_pose_error is not None:
                terminations = (PoseErrorTermination(options.max_pose_error),)
        groups["critic"] = policy + (("height_scan",) if ground is not None else ())
        pieces = WorldPieces(
            robot=robot,
            control=PDControl(robot, action_scale=ACTION_SCALE, law=pd_law, action_clip=ACTION_CLIP),
            goal=goal,
            fall_limits=G1_FALL_LIMITS,
            initial_state=DefaultPose(robot.default_qpos, robot.nv),
            reward=reward,
            observations={"policy": policy, **groups},
            fall_contact_bodies=fall_bodies(robot),
            terminations=terminations,
            hooks=tuple(hooks),
            terrain=ground,
            timestep=PHYSICS_TIMESTEP,
            n_substeps=N_SUBSTEPS,
            horizon=HORIZON,
            task_parts={
                "task": task,
                "reference": reference,
                "tracking": tracker,
                "tracks": tracking is not False,
                "wrist_forces": wrist_forces,
            },
        )
        return pieces.with_options(**settings)

    @staticmethod
    def _check_reward_weights(reward_weights, tracking, g1_task: G1Task) -> None:
        if reward_weights not in (None, "deepmimic"):
            raise ValueError(f"UnitreeG1 reward_weights must be None or 'deepmimic', got {reward_weights!r}")
        if reward_weights == "deepmimic" and (tracking is False or g1_task.steering):
            raise ValueError(
                "reward_weights='deepmimic' compares the robot with its tracked reference: it needs "
                "tracking=True and a walk task (the steering reference does not steer)"
            )

    @staticmethod
    def _at_policy_rate(clip):
        rate = 1.0 / (PHYSICS_TIMESTEP * N_SUBSTEPS)
        if clip.robot != "g1":
            raise ValueError(f"the G1 env needs a G1 reference clip, got one for {clip.robot!r}")
        return clip if abs(clip.frequency - rate) < 1e-9 else resample(clip, rate)

    @staticmethod
    def _forces(forces, mode: str, curriculum: tuple[int, int] | None):
        if forces is None:
            return None
        if isinstance(forces, WristForces):
            return forces
        if not isinstance(forces, str) or forces not in CONFIGURATIONS:
            raise ValueError(f"unknown wrist forces {forces!r}; expected one of {sorted(CONFIGURATIONS)}")
        if forces == "none":
            return None
        schedule = ForceCurriculum(*curriculum) if curriculum is not None else None
        return WristForces(CONFIGURATIONS[forces], mode=mode, curriculum=schedule)

    @classmethod
    def name_options(cls, task: str = "walk", *extra: str) -> dict:
        return one_part_name("UnitreeG1", G1_TASKS, task, extra)

    @classmethod
    def registered_names(cls) -> tuple[str, ...]:
        return tuple(f"UnitreeG1.{task}" for task in G1_TASKS.names())
