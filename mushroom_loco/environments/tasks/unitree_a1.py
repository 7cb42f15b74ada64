"""Unitree A1 as in the thesis (chapter 4): 1 kHz physics, 100 Hz control, torque
(±34 N·m) or PD position control (kp 100), the walking-direction goal, fall check at 16° roll,
11° pitch or a trunk below 0.19 m, horizon 1000, γ 0.99.

Tasks: ``straight`` (forward at 0.51 m/s), ``8dir`` (the eight compass directions at 85 % of
the speed ellipse, start yaw 0) and ``8dir_any_yaw`` (the same, start yaw uniform in (−π, π]).
"""

from __future__ import annotations

from dataclasses import dataclass

from mushroom_loco.environments.core.registry import UnknownEnvironmentError, register_environment
from mushroom_loco.environments.core.single import LocoEnv
from mushroom_loco.environments.core.worlds import WorldPieces
from mushroom_loco.environments.mdp.control import CONTROL_MODES, make_control
from mushroom_loco.environments.mdp.foot_forces import ContactForceWindow
from mushroom_loco.environments.mdp.goals import EIGHT_DIRECTIONS, DirectionSpeedGoal
from mushroom_loco.environments.mdp.initial_state import DatasetStates, DefaultPose
from mushroom_loco.environments.mdp.observation import DEFAULT_PARTS
from mushroom_loco.environments.mdp.rewards import Reward
from mushroom_loco.environments.mdp.termination import FallLimits
from mushroom_loco.environments.mdp.terrain_curriculum import terrain_option
from mushroom_loco.environments.tasks.a1_reference import imitation_reward_groups, reference_hook
from mushroom_loco.registry import Registry
from mushroom_loco.robots import get_robot

THESIS_FALL_LIMITS = FallLimits(max_roll=0.2793, max_pitch=0.192, min_base_height=0.19)
"""The thesis's fall check (4.3), as its code runs it: LocoMuJoCo 0.4's UnitreeA1
``_has_fallen`` ends an episode when |trunk_list| > 0.2793 rad (16°), |trunk_tilt| > 0.192 rad
(11°) or ``trunk_tz < -0.24``. ``trunk_tz`` is a slide joint whose zero puts the trunk at 0.43 m,
so the thesis text's "−0.24" is an absolute trunk height of 0.19 m, not a drop of 0.24 m (which
let a robot lying on its belly, trunk at ~0.12 m, live for a whole episode). Standing: 0.27 m."""


HEADING_FRAME_PARTS = (
    "base_height",
    "base_rp",
    "joint_pos",
    "base_lin_vel_heading",
    "base_ang_vel",
    "joint_vel",
    "goal_heading",
)
"""The thesis's observation with nothing that depends on the yaw (its future work, section 6): roll
and pitch without the yaw, the base velocity and the goal's direction in the heading frame (36-D).
On ``8dir_any_yaw`` a policy then sees one start yaw as any other."""


@dataclass(frozen=True)
class WalkTask:
    directions: tuple[float, ...]
    random_yaw: bool


A1_TASKS: Registry[WalkTask] = Registry("UnitreeA1 task", error=UnknownEnvironmentError)
A1_TASKS.register("straight", WalkTask(directions=(0.0,), random_yaw=False))
A1_TASKS.register("8dir", WalkTask(directions=EIGHT_DIRECTIONS, random_yaw=False))
A1_TASKS.register("8dir_any_yaw", WalkTask(directions=EIGHT_DIRECTIONS, random_yaw=True))


@register_environment
class UnitreeA1(LocoEnv):
    """The thesis's A1 environment: ``UnitreeA1(task, control, seed=..., **options)``.

    Options (``UnitreeA1.pieces``):
        task (str, "straight"): one of ``A1_TASKS``;
        control (str, "torque"): "torque" or "position";
        dataset (TrajectoryDataset, None): demonstrations to start episodes from (first 45 %
            of a random trajectory, their goal included unless ``goal`` is given); None starts at
            the default pose;
        init_fraction (float, 0.45): fraction of each trajectory start states are drawn from;
        reward (dict, None): weights of environment reward terms (none by default);
        fall_limits (FallLimits, THESIS_FALL_LIMITS): when an episode ends in a fall;
        reference (TrajectoryDataset, None): MPC demonstrations to track (APEX-style motion imitation,
            ``a1_reference``): loopable gait cycles of each trajectory as reference clips, reference
            state initialization from them, the phase observed, and the reward groups "imitation"
            (joint angles, feet, orientation) and "task" (velocity); replaces ``dataset`` starts;
        foot_forces (bool, False): append the thesis code's 12 foot-force features to the policy
            observation (49-D; ``foot_forces.ContactForceWindow``); the 37-D thesis observation stays
            available as the group "disc" (what its discriminator and dataset rows see);
        heading_frame (bool, False): the policy observes ``HEADING_FRAME_PARTS`` (no yaw; velocity
            and goal direction in the heading frame) instead of the thesis's world-frame 37-D;
        terrain (str | TerrainConfig | Terrain, None): ground instead of the plane (as ``UnitreeGo2``'s;
            the fall check's 0.19 m is then a height above the ground under the trunk);
        terrain_curriculum (bool, True): move the worlds' tiles by the distance they walk;
        **options: ``WorldPieces`` fields (horizon, gamma, n_substeps, timestep, hooks,
            observation_parts, contact_model ("fast" or "thesis": the thesis model's elliptic cone,
            impratio 100, Euler, soft feet), ...).

    Task parts: ``task`` (its name) and ``reference`` (the tracked ``ReferenceMotion`` or None).
    """

    def __init__(
        self,
        task: str = "straight",
        control: str = "torque",
        *,
        seed: int | None = None,
        backend: str = "mujoco",
        device: str | None = None,
        **options,
    ) -> None:
        super().__init__(self.pieces(task, control, **options), seed=seed, backend=backend, device=device)

    @classmethod
    def pieces(
        cls,
        task: str = "straight",
        control: str = "torque",
        dataset=None,
        init_fraction: float = 0.45,
        reward: dict[str, float] | None = None,
        fall_limits: FallLimits = THESIS_FALL_LIMITS,
        foot_forces: bool = False,
        heading_frame: bool = False,
        reference=None,
        terrain=None,
        terrain_curriculum: bool = True,
        **options,
    ) -> WorldPieces:
        robot = get_robot("a1")
        walk = A1_TASKS.get(task)
        if control not in CONTROL_MODES:
            raise UnknownEnvironmentError(
                f"unknown control mode {control!r} for UnitreeA1; "
                f"expected one of: {', '.join(sorted(CONTROL_MODES))}"
            )
        if dataset is not None:
            if dataset.robot != robot.name:
                raise ValueError(f"dataset is for robot {dataset.robot!r}, UnitreeA1 needs 'a1'")
            # a goal of the caller's is every episode's, not the start trajectory's own
            initial_state = DatasetStates(
                dataset, fraction=init_fraction, random_yaw=walk.random_yaw, with_goals="goal" not in options
            )
        else:
            initial_state = DefaultPose(robot.default_qpos, robot.nv, random_yaw=walk.random_yaw)
        if reference is not None and (reward is not None or "observation_parts" in options):
            raise ValueError(
                "reference sets the rewards and the observation; pass neither reward nor observation_parts"
            )
        if foot_forces and "observation_parts" in options:
            raise ValueError("pass either foot_forces=True or observation_parts, not both")
        if heading_frame and (foot_forces or reference is not None or "observation_parts" in options):
            raise ValueError(
                "heading_frame=True sets the policy observation; pass none of foot_forces, reference "
                "or observation_parts with it"
            )
        policy, groups, hooks = (HEADING_FRAME_PARTS if heading_frame else DEFAULT_PARTS), {}, ()
        env_reward = Reward(reward)
        tracked = None
        if reference is not None:
            tracked = reference_hook(reference)
            hooks += (tracked,)
            policy = DEFAULT_PARTS + ("phase",)
            env_reward = Reward(groups=imitation_reward_groups(tracked))
        if foot_forces:
            policy = DEFAULT_PARTS + ("foot_forces_window",)
            groups["disc"] = DEFAULT_PARTS
            hooks += (ContactForceWindow(),)
        ground, terrain_hooks = terrain_option(terrain, terrain_curriculum)
        hooks += terrain_hooks
        pieces = WorldPieces(
            robot=robot,
            control=make_control(control, robot),
            goal=DirectionSpeedGoal(walk.directions),
            fall_limits=fall_limits,
            initial_state=initial_state,
            reward=env_reward,
            observations={"policy": policy, **groups},
            hooks=hooks,
            terrain=ground,
            task_parts={"task": task, "reference": tracked},
        )
        return pieces.with_options(**options)

    @classmethod
    def name_options(cls, task: str = "straight", control: str = "torque", *extra: str) -> dict:
        if extra:
            raise UnknownEnvironmentError(
                f"expected a name 'UnitreeA1.<task>.<control>' (tasks: {', '.join(A1_TASKS.names())}; "
                f"controls: {', '.join(sorted(CONTROL_MODES))}), got extra parts {extra}"
            )
        return {"task": task, "control": control}
