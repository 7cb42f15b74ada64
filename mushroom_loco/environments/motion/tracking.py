"""Reference tracking (DeepMimic, Peng et al. 2018; ADD, Zhang et al. 2025): each world's reference
as a pose in the world, what the policy, a differential discriminator and the rewards see of it,
and the pose-error termination.

``ReferenceMotion`` says where in its clip each world's reference stands (``frame``);
``ReferenceTracking``, a hook after it, places that reference in the world:

- at reset (with RSI or without) the reference root is put at the world's start xy; its height
  and orientation are the clip's at the frame. Yaw: the clip's own heading is kept, the reference
  is not turned to the robot's heading. RSI starts the robot in the clip's state, so the two agree;
  a start from the default pose begins with the clip's heading at that frame (≈ −0.08 rad at frame
  0 of the Go2 clips), an error the policy has to correct;
- as the frame advances, the reference root's xy follows the clip's own displacement. Where the
  clip jumps (the loop from its last frame back to its first, the joins between the trajectories
  of a clip of several) the reference is re-anchored so that it moves on by one step of the clip's
  velocity, dt·v_xy at the frame before the join. A loop thus adds the clip's net displacement
  (plus that one step) and the reference root's xy stays continuous; its height, orientation and
  joints jump where the clip's do. Loops are translated, not turned: a clip whose heading drifts
  over the loop (the Go2 clips turn by up to 1.9 rad) restarts at its first heading.

What reads the published state (``StateView.published(TRACKING_STATE)``, live views only):

  reference_next_frames     policy term: the next K frames (``TrackingOptions.next_frames``)
                            relative to the robot, per frame k = 1..K (9 + n_joints + 3·n_feet):
                              [0:3]   p_ref − p, root positions, in the robot's heading frame
                              [3:9]   H⁻¹R_ref, the reference root rotation relative to the
                                      robot's heading, first two columns (R00 R10 R20 R01 R11 R21)
                              [9:9+J] reference joint positions
                              [...]   reference feet sites relative to the reference root, in the
                                      reference's heading frame, xyz per foot
  reference_diff_*          ADD's differential vector, reference − robot at the same time (group
                            ``REFERENCE_DIFF_TERMS``): root height (1), root rotation as above but
                            in the world (6), root linear velocity in each one's heading frame (3),
                            root angular velocity in each one's base frame (3), feet relative to
                            the root in each one's heading frame (3·n_feet), joint positions and
                            velocities (n_joints each). Zero on the reference.
  PoseErrorTermination      absorbing when max ‖p_ref − p‖ over the base, the feet sites and
                            ``key_bodies`` (world positions) exceeds a threshold
  deepmimic_*               DeepMimic's imitation reward terms (see ``DEEPMIMIC_REWARDS``)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import mujoco
import numpy as np

from mushroom_loco.environments.mdp.hooks import Hook
from mushroom_loco.environments.mdp.observation import ObsSizes, feet_pos_heading, observation_term
from mushroom_loco.environments.mdp.rewards import REWARD_TERMS, RewardContext, RewardTerm
from mushroom_loco.environments.motion.multi_gait import MultiGaitReference
from mushroom_loco.environments.motion.reference import ReferenceMotion
from mushroom_loco.kinematics.view import StateView
from mushroom_loco.rotations import quat_conjugate, quat_multiply, quat_to_rotvec

if TYPE_CHECKING:
    from mushroom_loco.environments.core.worlds import LocoWorlds

TRACKING_STATE = "reference_tracking"  # the name under which ReferenceTracking publishes itself
REFERENCE_DIFF_TERMS = (
    "reference_diff_height",
    "reference_diff_rotation",
    "reference_diff_lin_vel",
    "reference_diff_ang_vel",
    "reference_diff_feet",
    "reference_diff_joint_pos",
    "reference_diff_joint_vel",
)


@dataclass(frozen=True)
class TrackingOptions:
    """What reference tracking adds to a reference task."""

    next_frames: int = 2  # K: future reference frames in the policy observation
    max_pose_error: float | None = 0.5  # m; beyond it the episode ends (ADD: Go2 0.5, G1 1.0); None: never
    key_bodies: tuple[str, ...] = ()  # bodies the pose error tracks besides the base and the feet sites

    def __post_init__(self) -> None:
        if not (isinstance(self.next_frames, int) and self.next_frames >= 1):
            raise ValueError(f"TrackingOptions.next_frames must be an int >= 1, got {self.next_frames!r}")
        limit = self.max_pose_error
        if limit is not None and not (math.isfinite(limit) and limit > 0):
            raise ValueError(
                f"TrackingOptions.max_pose_error must be a positive distance in m or None, got {limit}"
            )


def six_d(rotation: np.ndarray) -> np.ndarray:
    """The first two columns of rotation matrices (..., 3, 3) as (..., 6): R00 R10 R20 R01 R11 R21."""
    return np.swapaxes(rotation[..., :, :2], -1, -2).reshape(rotation.shape[:-2] + (6,))


def _end_effectors(view: StateView) -> np.ndarray:
    """DeepMimic's end-effector positions (N, n_feet, 3): the feet sites relative to the root in the
    heading frame (x, y) and their height above the (flat) ground (z)."""
    feet = view.site_positions(view.robot.feet)
    relative = view.to_heading(feet - view.qpos[:, view.idx.base_pos][:, None, :])
    relative[..., 2] = feet[..., 2]
    return relative


class ReferenceTracking(Hook):
    """Each world's reference as a pose in the world (see the module docstring), published for the
    tracking terms under ``TRACKING_STATE``.

    Args:
        reference (ReferenceMotion): the clip and each world's frame in it; must come before this
            hook among the env's hooks (it advances the frame first). A ``MultiGaitReference`` is
            refused: its gait switches leave no continuous reference to track;
        options (TrackingOptions, TrackingOptions()): K, the pose-error limit, extra tracked bodies.

    After ``bind``, per clip frame: ``root_pos`` (L, 3), ``rotation`` (L, 3, 3), ``quat`` (L, 4),
    ``lin_vel`` (L, 3, world), ``lin_vel_heading`` (L, 3), ``ang_vel`` (L, 3, base frame),
    ``joint_pos`` and ``joint_vel`` (L, n_joints), ``feet_heading`` (L, n_feet, 3),
    ``end_effectors`` (L, n_feet, 3), ``points`` (L, P, 3: base, feet sites, key bodies, in the
    clip's coordinates) and ``shift`` (L, 2: the re-anchoring after a frame, 0 but at joins); per
    world: ``offset`` (N, 2), the reference root's xy minus the clip's at the world's frame.
    """

    def __init__(self, reference: ReferenceMotion, options: TrackingOptions = TrackingOptions()) -> None:
        if isinstance(reference, MultiGaitReference):
            raise ValueError(
                "ReferenceTracking follows one clip; a MultiGaitReference switches between clips "
                "(use a single-clip task, e.g. UnitreeGo2 'trot' or 'multi')"
            )
        self.reference, self.options = reference, options

    def observation_sizes(self) -> dict[str, int]:
        return {"reference_frames": self.options.next_frames}

    def bind(self, worlds: LocoWorlds) -> None:
        hooks = list(worlds.hooks)
        if self.reference not in hooks or hooks.index(self.reference) > hooks.index(self):
            raise ValueError("ReferenceTracking needs its ReferenceMotion among the env's hooks, before it")
        if TRACKING_STATE in worlds.hook_state:
            raise ValueError("an env takes one ReferenceTracking hook")
        model, robot, layout = worlds.model, worlds.robot, worlds.layout
        bodies = {model.body(b).name for b in range(model.nbody)}
        unknown = [name for name in self.options.key_bodies if name not in bodies]
        if unknown:
            raise ValueError(f"unknown key bodies {unknown}; the model's bodies are {sorted(bodies)}")
        clip, reference = self.reference.clip, self.reference
        view = StateView(layout, robot, model, clip.qpos, clip.qvel)
        self.root_pos = clip.qpos[:, layout.base_pos]
        self.rotation = view.base_rotation
        self.quat = clip.qpos[:, layout.base_quat]
        self.lin_vel = clip.qvel[:, layout.base_lin_vel]
        self.lin_vel_heading = view.to_heading(self.lin_vel)
        self.ang_vel = clip.qvel[:, layout.base_ang_vel]
        self.joint_pos, self.joint_vel = reference.joint_pos, clip.qvel[:, layout.joint_vel]
        self.feet_heading = reference.feet_heading
        self.end_effectors = _end_effectors(view)
        self._base = layout.base_pos
        self._site_ids = [model.site(name).id for name in robot.feet]
        self._body_ids = [model.body(name).id for name in self.options.key_bodies]
        self._scratch: mujoco.MjData | None = mujoco.MjData(model)
        self.points = self._points(model, clip.qpos)
        # re-anchoring at the last frame of each trajectory (the clip's last frame among them)
        self.shift = np.zeros((len(clip.qpos), 2))
        ends = np.asarray(clip.split_points[1:]) - 1
        following = self.root_pos[(ends + 1) % len(clip.qpos), :2]
        self.shift[ends] = self.root_pos[ends, :2] + worlds.dt * self.lin_vel[ends, :2] - following
        self.offset = np.zeros((worlds.n_worlds, 2))
        self._xy = layout.base_pos[:2]
        worlds.hook_state[TRACKING_STATE] = self

    def __getstate__(self) -> dict:
        state = self.__dict__.copy()
        state["_scratch"] = None  # rebuilt on first use
        return state

    def on_reset(self, worlds: LocoWorlds, ids: np.ndarray) -> None:
        self.offset[ids] = worlds.qpos[ids][:, self._xy] - self.root_pos[self.reference.frame[ids], :2]

    def after_step(self, worlds: LocoWorlds, ids: np.ndarray) -> None:
        previous = (self.reference.frame[ids] - 1) % self.reference.length  # it advanced one frame
        self.offset[ids] += self.shift[previous]

    # the reference in the world ------------------------------------------------------------------
    def advance(self, frame: np.ndarray, offset: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """One step on from clip rows ``frame`` with root offsets ``offset``: the next rows and offsets."""
        return (frame + 1) % self.reference.length, offset + self.shift[frame]

    def frames(self, ahead: int = 0) -> tuple[np.ndarray, np.ndarray]:
        """(N,) clip rows of every world's reference ``ahead`` steps from now and (N, 2) its offsets."""
        frame, offset = self.reference.frame, self.offset
        for _ in range(ahead):
            frame, offset = self.advance(frame, offset)
        return frame, offset

    def root_position(self, frame: np.ndarray, offset: np.ndarray) -> np.ndarray:
        """(N, 3) world positions of the reference root at clip rows ``frame`` with ``offset``."""
        position = self.root_pos[frame].copy()
        position[:, :2] += offset
        return position

    def state(self) -> tuple[np.ndarray, np.ndarray]:
        """Every world's reference state now, (N, nq) qpos and (N, nv) qvel: the clip's at the frame
        with the root's xy moved to the world's reference (to put a world on it, or to draw it)."""
        frame = self.reference.frame
        qpos = self.reference.clip.qpos[frame].copy()
        qpos[:, self._xy] = self.root_position(frame, self.offset)[:, :2]
        return qpos, self.reference.clip.qvel[frame].copy()

    def pose_error(self, view: StateView) -> np.ndarray:
        """(N,) max over the tracked points (base, feet sites, key bodies) of ‖p_ref − p‖ (world)."""
        target = self.points[self.reference.frame].copy()
        target[:, :, :2] += self.offset[:, None, :]
        return np.linalg.norm(target - self._points(view.model, view.qpos), axis=-1).max(axis=1)

    def _points(self, model: mujoco.MjModel, qpos: np.ndarray) -> np.ndarray:
        """(n, P, 3) world positions of the base, the feet sites and the key bodies of states ``qpos``
        (n, nq), by forward kinematics on the hook's own scratch data. The termination runs before
        the rewards: kinematics on the live data there would change what ``feet_slip`` reads
        (``mj_objectVelocity``: site positions of the new state with the velocities of mj_step's
        last substep), so that tracking would alter the task reward."""
        if self._scratch is None:
            self._scratch = mujoco.MjData(model)
        data, n_sites = self._scratch, len(self._site_ids)
        points = np.empty((len(qpos), 1 + n_sites + len(self._body_ids), 3))
        for i, row in enumerate(qpos):
            data.qpos[:] = row
            mujoco.mj_kinematics(model, data)
            points[i, 0] = row[self._base]
            points[i, 1 : 1 + n_sites] = data.site_xpos[self._site_ids]
            points[i, 1 + n_sites :] = data.xpos[self._body_ids]
        return points


class PoseErrorTermination:
    """Absorbing once the reference is lost: max over the base, the feet sites and the key bodies of
    ‖p_ref − p‖ (world positions) above ``threshold`` m (ADD: 0.5 Go2, 1.0 G1); NaN counts as lost.
    Reads the ``ReferenceTracking`` of the view; for ``LocoEnv(terminations=...)``."""

    def __init__(self, threshold: float) -> None:
        if not (math.isfinite(threshold) and threshold > 0):
            raise ValueError(f"PoseErrorTermination needs a positive threshold in m, got {threshold}")
        self.threshold = float(threshold)

    def __call__(self, view: StateView) -> np.ndarray:
        return ~(view.published(TRACKING_STATE).pose_error(view) <= self.threshold)


# observation terms ---------------------------------------------------------------------------------
def _next_frames_size(sizes: ObsSizes) -> int:
    if sizes.reference_frames < 1:
        raise ValueError("reference_next_frames needs a ReferenceTracking hook among the env's hooks")
    return sizes.reference_frames * (9 + sizes.n_joints + 3 * sizes.n_feet)


@observation_term("reference_next_frames", _next_frames_size)
def reference_next_frames(view: StateView) -> np.ndarray:
    tracking = view.published(TRACKING_STATE)
    base = view.qpos[:, view.idx.base_pos]
    frame, offset = tracking.frames()
    blocks = []
    for _ in range(tracking.options.next_frames):
        frame, offset = tracking.advance(frame, offset)
        relative = np.einsum("nji,njk->nik", view.heading_rotation, tracking.rotation[frame])
        blocks += [
            view.to_heading(tracking.root_position(frame, offset) - base),
            six_d(relative),
            tracking.joint_pos[frame],
            tracking.feet_heading[frame].reshape(view.n, -1),
        ]
    return np.concatenate(blocks, axis=1)


def _now(view: StateView) -> tuple[ReferenceTracking, np.ndarray]:
    tracking = view.published(TRACKING_STATE)
    return tracking, tracking.reference.frame


@observation_term("reference_diff_height", lambda s: 1)
def reference_diff_height(view: StateView) -> np.ndarray:
    tracking, frame = _now(view)
    return tracking.root_pos[frame, 2:3] - view.qpos[:, view.idx.z]


@observation_term("reference_diff_rotation", lambda s: 6)
def reference_diff_rotation(view: StateView) -> np.ndarray:
    tracking, frame = _now(view)
    return six_d(tracking.rotation[frame]) - six_d(view.base_rotation)


@observation_term("reference_diff_lin_vel", lambda s: 3)
def reference_diff_lin_vel(view: StateView) -> np.ndarray:
    tracking, frame = _now(view)
    return tracking.lin_vel_heading[frame] - view.to_heading(view.qvel[:, view.idx.lin_vel])


@observation_term("reference_diff_ang_vel", lambda s: 3)
def reference_diff_ang_vel(view: StateView) -> np.ndarray:
    tracking, frame = _now(view)
    return tracking.ang_vel[frame] - view.qvel[:, view.idx.ang_vel]


@observation_term("reference_diff_feet", lambda s: 3 * s.n_feet)
def reference_diff_feet(view: StateView) -> np.ndarray:
    tracking, frame = _now(view)
    return tracking.feet_heading[frame].reshape(view.n, -1) - feet_pos_heading(view)


@observation_term("reference_diff_joint_pos", lambda s: s.n_joints)
def reference_diff_joint_pos(view: StateView) -> np.ndarray:
    tracking, frame = _now(view)
    return tracking.joint_pos[frame] - view.qpos[:, view.idx.joint_pos]


@observation_term("reference_diff_joint_vel", lambda s: s.n_joints)
def reference_diff_joint_vel(view: StateView) -> np.ndarray:
    tracking, frame = _now(view)
    return tracking.joint_vel[frame] - view.qvel[:, view.idx.joint_vel]


# DeepMimic reward terms ----------------------------------------------------------------------------
class TrackingReward(RewardTerm):
    """exp(−scale · error) of the robot against its time-aligned reference (DeepMimic, eq. 6-10);
    ``scale`` (float, None): None keeps the term's DeepMimic scale."""

    scale = 1.0

    def __init__(self, scale: float | None = None) -> None:
        if scale is not None:
            self.scale = float(scale)

    def __call__(self, ctx: RewardContext) -> np.ndarray:
        tracking, frame = _now(ctx.view)
        return np.exp(-self.scale * self.error(ctx.view, tracking, frame))

    def error(self, view: StateView, tracking: ReferenceTracking, frame: np.ndarray) -> np.ndarray:
        raise NotImplementedError


class DeepMimicPose(TrackingReward):
    """Σ_j (q̂_j − q_j)² over the hinges (DeepMimic sums squared joint-rotation differences)."""

    scale = 2.0

    def error(self, view: StateView, tracking: ReferenceTracking, frame: np.ndarray) -> np.ndarray:
        return np.sum((tracking.joint_pos[frame] - view.qpos[:, view.idx.joint_pos]) ** 2, axis=-1)


class DeepMimicVelocity(TrackingReward):
    """Σ_j (q̂̇_j − q̇_j)² over the hinges."""

    scale = 0.1

    def error(self, view: StateView, tracking: ReferenceTracking, frame: np.ndarray) -> np.ndarray:
        return np.sum((tracking.joint_vel[frame] - view.qvel[:, view.idx.joint_vel]) ** 2, axis=-1)


class DeepMimicEndEffector(TrackingReward):
    """mean_e ‖ê_e − e_e‖² over the feet, e relative to the root in the heading frame with its height
    above the ground as z (DeepMimic's code averages over the end effectors)."""

    scale = 40.0

    def error(self, view: StateView, tracking: ReferenceTracking, frame: np.ndarray) -> np.ndarray:
        return np.mean(np.sum((tracking.end_effectors[frame] - _end_effectors(view)) ** 2, axis=-1), axis=-1)


class DeepMimicRoot(TrackingReward):
    """‖p̂ − p‖² + 0.1·θ², root position in the world and θ the angle between the root orientations
    (DeepMimic's root error; its 0.01·‖Δv‖² and 0.001·‖Δω‖² parts are left to the velocity term)."""

    scale = 5.0

    def error(self, view: StateView, tracking: ReferenceTracking, frame: np.ndarray) -> np.ndarray:
        position = tracking.root_position(frame, tracking.offset) - view.qpos[:, view.idx.base_pos]
        turn = quat_multiply(quat_conjugate(tracking.quat[frame]), view.qpos[:, view.idx.quat])
        return np.sum(position**2, axis=-1) + 0.1 * np.sum(quat_to_rotvec(turn) ** 2, axis=-1)


class DeepMimicRootVelocity(TrackingReward):
    """0.1·‖v̂ − v‖², the base's world linear velocity in place of DeepMimic's centre-of-mass velocity
    (its code keeps the 0.1 inside the error: exp(−10 · 0.1 · ‖Δv‖²))."""

    scale = 10.0

    def error(self, view: StateView, tracking: ReferenceTracking, frame: np.ndarray) -> np.ndarray:
        return 0.1 * np.sum((tracking.lin_vel[frame] - view.qvel[:, view.idx.lin_vel]) ** 2, axis=-1)


DEEPMIMIC_TERMS = {
    "deepmimic_pose": DeepMimicPose,
    "deepmimic_velocity": DeepMimicVelocity,
    "deepmimic_end_effector": DeepMimicEndEffector,
    "deepmimic_root": DeepMimicRoot,
    "deepmimic_root_velocity": DeepMimicRootVelocity,
}
for _name, _factory in DEEPMIMIC_TERMS.items():
    REWARD_TERMS.register(_name, _factory)

# DeepMimic's weights (its code: pose 0.5, velocity 0.05, end effector 0.15, root 0.2, centre of mass
# 0.1, normalized by their sum, which is 1), per control step, not per second
DEEPMIMIC_REWARDS = {
    "deepmimic_pose": 0.5,
    "deepmimic_velocity": 0.05,
    "deepmimic_end_effector": 0.15,
    "deepmimic_root": 0.2,
    "deepmimic_root_velocity": 0.1,
}


def deepmimic_reward_groups() -> dict[str, dict[str, float]]:
    """DeepMimic's imitation reward as the one group "imitation" (a multi-critic PPO's group)."""
    return {"imitation": dict(DEEPMIMIC_REWARDS)}
