"""``StateView``: what observation and reward terms read, for N live worlds or for dataset rows.

Terms never touch ``MjData`` themselves: they read (N, ...) arrays from a view. A live view is
built by the core after each step from the worlds' ``MjData``; a dataset view from arrays of
(qpos, qvel, goal, ...). Derived quantities (roll/pitch/yaw, rotations, forward kinematics,
contacts) are computed once per view, on first use, so a term that nobody asks for costs nothing.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

from mushroom_loco.kinematics.layout import StateLayout, as_index
from mushroom_loco.robots import RobotSpec
from mushroom_loco.rotations import quat_to_rpy


@dataclass(frozen=True)
class LayoutSlices:
    """``StateLayout`` indices as slices where contiguous (cheaper to index with)."""

    z: slice | np.ndarray
    base_pos: slice | np.ndarray
    quat: slice | np.ndarray
    joint_pos: slice | np.ndarray
    joint_vel: slice | np.ndarray
    lin_vel: slice | np.ndarray
    ang_vel: slice | np.ndarray

    @classmethod
    def of(cls, layout: StateLayout) -> LayoutSlices:
        return cls(
            z=as_index(layout.base_pos[2:3]),
            base_pos=as_index(layout.base_pos),
            quat=as_index(layout.base_quat),
            joint_pos=as_index(layout.joint_pos),
            joint_vel=as_index(layout.joint_vel),
            lin_vel=as_index(layout.base_lin_vel),
            ang_vel=as_index(layout.base_ang_vel),
        )


class MissingStateError(ValueError):
    """A term needs a quantity this view does not have (e.g. contacts of a dataset without them)."""


class StateView:
    """States of N worlds (or dataset rows) as (N, ...) arrays, with lazily derived quantities.

    Args:
        layout (StateLayout): where base and joints live in qpos/qvel;
        robot (RobotSpec): names of feet, default pose;
        model (MjModel): the robot's model (forward kinematics, contact queries);
        qpos, qvel (np.ndarray): (N, nq), (N, nv);
        goal (np.ndarray, None): (N, goal_dim) goals or commands;
        action, previous_action (np.ndarray, None): (N, n_act) the last two actions applied;
        phase (np.ndarray, None): (N,) gait/reference phase in [0, 1);
        datas (Sequence[MjData], None): the worlds' data (live views): kinematics, contacts, forces;
        contacts (np.ndarray, None): (N, n_feet) foot contact flags, for dataset views;
        idx (LayoutSlices, None): ``LayoutSlices.of(layout)``, passed in by callers that keep one;
        hook_state (Mapping[str, object], None): what hooks published for terms, by name (live
            views: ``LocoWorlds.hook_state``, e.g. the tracked reference); see ``published``.
    """

    def __init__(
        self,
        layout: StateLayout,
        robot: RobotSpec,
        model: mujoco.MjModel,
        qpos: np.ndarray,
        qvel: np.ndarray,
        goal: np.ndarray | None = None,
        action: np.ndarray | None = None,
        previous_action: np.ndarray | None = None,
        phase: np.ndarray | None = None,
        datas: Sequence[mujoco.MjData] | None = None,
        contacts: np.ndarray | None = None,
        idx: LayoutSlices | None = None,
        hook_state: Mapping[str, object] | None = None,
    ) -> None:
        self.layout, self.robot, self.model = layout, robot, model
        self.idx = idx if idx is not None else LayoutSlices.of(layout)
        self.qpos, self.qvel, self.goal = qpos, qvel, goal
        self._action, self._previous_action, self._phase = action, previous_action, phase
        self.datas = datas
        self._contacts = contacts
        self._hook_state = hook_state or {}
        self._cache: dict[str, np.ndarray] = {}

    @property
    def n(self) -> int:
        return self.qpos.shape[0]

    def require(self, name: str, value):
        if value is None:
            raise MissingStateError(
                f"this view has no {name}; a term that reads it needs a live env or a dataset field for it"
            )
        return value

    @property
    def terrain(self):
        """The env's terrain (a ``Terrain``: ``height_at(xy)``), None on flat ground or dataset rows."""
        return self._hook_state.get("terrain")

    @property
    def base_height(self) -> np.ndarray:
        """(N,) base z above the ground under the base: the world z on flat ground (the very
        array), ``z − terrain.height_at(xy)`` where the env has a terrain (published as "terrain")."""
        z = self.qpos[:, self.layout.base_pos[2]]
        terrain = self.terrain
        if terrain is None:
            return z
        return self.cached(
            "base_height", lambda: z - terrain.height_at(self.qpos[:, self.layout.base_pos[:2]])
        )

    @property
    def action(self) -> np.ndarray:
        return self.require("action", self._action)

    @property
    def previous_action(self) -> np.ndarray:
        return self.require("previous action", self._previous_action)

    @property
    def phase(self) -> np.ndarray:
        return self.require("phase (set by a phase hook)", self._phase)

    def published(self, name: str):
        """What a hook published under ``name`` (live views; e.g. ``ReferenceTracking``)."""
        return self.require(f"{name!r} (published by a hook of a live env)", self._hook_state.get(name))

    def cached(self, key: str, compute) -> np.ndarray:
        if key not in self._cache:
            self._cache[key] = compute()
        return self._cache[key]

    # orientation ------------------------------------------------------------------------------
    @property
    def rpy(self) -> np.ndarray:
        """Roll, pitch, yaw (N, 3), intrinsic z-y-x (computed once per view: obs and fall check)."""
        rpy = self._cache.get("rpy")
        if rpy is None:
            quats = self.qpos[:, self.idx.quat]
            rpy = self._cache["rpy"] = quat_to_rpy(quats[0])[None] if len(quats) == 1 else quat_to_rpy(quats)
        return rpy

    @property
    def base_rotation(self) -> np.ndarray:
        """Base-to-world rotation matrices (N, 3, 3)."""

        def compute() -> np.ndarray:
            quats = self.qpos[:, self.idx.quat]
            out = np.empty((len(quats), 9))
            for i, quat in enumerate(quats):
                mujoco.mju_quat2Mat(out[i], quat)
            return out.reshape(-1, 3, 3)

        return self.cached("base_rotation", compute)

    @property
    def heading_rotation(self) -> np.ndarray:
        """Yaw-only (heading) frame to world rotations (N, 3, 3)."""

        def compute() -> np.ndarray:
            yaw = self.rpy[:, 2]
            c, s = np.cos(yaw), np.sin(yaw)
            out = np.zeros((len(yaw), 3, 3))
            out[:, 0, 0], out[:, 0, 1], out[:, 1, 0], out[:, 1, 1], out[:, 2, 2] = c, -s, s, c, 1.0
            return out

        return self.cached("heading_rotation", compute)

    def to_base(self, world_vectors: np.ndarray) -> np.ndarray:
        """World vectors (N, ..., 3) in the base frame."""
        return np.einsum("nji,n...j->n...i", self.base_rotation, world_vectors)

    def to_heading(self, world_vectors: np.ndarray) -> np.ndarray:
        """World vectors (N, ..., 3) in the heading (yaw-aligned) frame."""
        return np.einsum("nji,n...j->n...i", self.heading_rotation, world_vectors)

    # kinematics ------------------------------------------------------------------------------
    def site_positions(self, names: tuple[str, ...]) -> np.ndarray:
        """World positions (N, len(names), 3) of sites, by MuJoCo forward kinematics of qpos."""
        ids = [self.model.site(name).id for name in names]
        return self.cached(f"sites:{','.join(names)}", lambda: self._kinematics()[0][:, ids])

    def body_positions(self, names: tuple[str, ...]) -> np.ndarray:
        """World positions (N, len(names), 3) of bodies, by forward kinematics of qpos."""
        ids = [self.model.body(name).id for name in names]
        return self.cached(f"bodies:{','.join(names)}", lambda: self._kinematics()[1][:, ids])

    def _kinematics(self) -> tuple[np.ndarray, np.ndarray]:
        """Sites and bodies of the view's qpos. Live worlds run ``mj_kinematics`` on their own data
        (after ``mj_step`` its positions are a substep old; the next step recomputes them anyway);
        dataset rows go through one scratch ``MjData``."""

        def compute() -> tuple[np.ndarray, np.ndarray]:
            sites = np.empty((self.n, self.model.nsite, 3))
            bodies = np.empty((self.n, self.model.nbody, 3))
            scratch = None if self.datas is not None else mujoco.MjData(self.model)
            for i, qpos in enumerate(self.qpos):
                data = scratch if scratch is not None else self.datas[i]
                if scratch is not None:
                    data.qpos[:] = qpos
                mujoco.mj_kinematics(self.model, data)
                sites[i], bodies[i] = data.site_xpos, data.xpos
            return sites, bodies

        if "kinematics" not in self._cache:
            self._cache["kinematics"] = compute()
        return self._cache["kinematics"]

    # contacts --------------------------------------------------------------------------------
    @property
    def foot_contacts(self) -> np.ndarray:
        """(N, n_feet) whether each foot geom touches something."""
        if self._contacts is not None:
            return np.asarray(self._contacts, dtype=bool)
        datas = self.require("contacts (a live env or a dataset with 'contacts')", self.datas)

        def compute() -> np.ndarray:
            foot_of_geom = self._foot_of_geom()
            out = np.zeros((len(datas), len(self.robot.foot_geoms)), dtype=bool)
            for i, data in enumerate(datas):
                n = data.ncon
                if n:
                    hits = foot_of_geom[np.concatenate((data.contact.geom1[:n], data.contact.geom2[:n]))]
                    out[i, hits[hits >= 0]] = True
            return out

        return self.cached("foot_contacts", compute)

    @property
    def foot_forces(self) -> np.ndarray:
        """(N, n_feet, 3) world-frame contact forces on the feet, summed over their contacts."""
        datas = self.require("contact forces (a live env)", self.datas)
        return self.cached("foot_forces", lambda: self._live_foot_forces(datas))

    @property
    def foot_velocities(self) -> np.ndarray:
        """(N, n_feet, 3) world-frame linear velocities of the feet sites (live views)."""
        datas = self.require("foot velocities (a live env)", self.datas)

        def compute() -> np.ndarray:
            sites = [self.model.site(name).id for name in self.robot.feet]
            out = np.empty((len(datas), len(sites), 3))
            twist = np.zeros(6)
            for i, data in enumerate(datas):
                for k, site in enumerate(sites):
                    mujoco.mj_objectVelocity(self.model, data, mujoco.mjtObj.mjOBJ_SITE, site, twist, 0)
                    out[i, k] = twist[3:]
            return out

        return self.cached("foot_velocities", compute)

    def _foot_of_geom(self) -> np.ndarray:
        """(ngeom,) the foot index of each geom, −1 for geoms that are no foot."""
        foot_of_geom = np.full(self.model.ngeom, -1)
        for k, name in enumerate(self.robot.foot_geoms):
            foot_of_geom[self.model.geom(name).id] = k
        return foot_of_geom

    def _live_foot_forces(self, datas: Sequence[mujoco.MjData]) -> np.ndarray:
        """Only the contacts that touch a foot are asked for their force (found with numpy over the
        contact arrays); each adds to its foot in contact order, geom1 (−) before geom2 (+)."""
        foot_of_geom = self._foot_of_geom()
        forces = np.zeros((len(datas), len(self.robot.foot_geoms), 3))
        local = np.zeros(6)
        for i, data in enumerate(datas):
            n = data.ncon
            if not n:
                continue
            first, second = foot_of_geom[data.contact.geom1[:n]], foot_of_geom[data.contact.geom2[:n]]
            frames = data.contact.frame[:n]
            for c in np.flatnonzero((first >= 0) | (second >= 0)):
                mujoco.mj_contactForce(self.model, data, int(c), local)
                world = frames[c].reshape(3, 3).T @ local[:3]  # frame rows: normal, tangents (world)
                if first[c] >= 0:
                    forces[i, first[c]] += -1.0 * world
                if second[c] >= 0:
                    forces[i, second[c]] += world
        return forces
