"""A reference clip at the policy rate and each world's place in it (APEX-style imitation).

``ReferenceMotion`` is a hook: at reset a world starts at frame 0 or, with reference state
initialization (RSI), at a random frame whose state it is put in; after every step it advances
one frame (looping). It publishes, per world: the phase φ = frame / length (the ``phase`` and
``phase_linear`` observation terms), the reference joint angles as the control law's prior
targets (``PDControl.prior_targets``), and, if asked, the clip's velocity command as the goal.
Imitation reward terms read ``joint_pos``, ``feet_heading``, ``base_quat`` and ``base_height`` at
``scored_frame`` from it: the frame the step was rewarded against, ``reward_frame="next"`` the one
it advanced to (our first reading), ``"prior"`` the one whose joint angles the prior pulled towards
during the step (the APEX authors' code, docs/apex_mdp.md).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from mushroom_loco.environments.mdp.hooks import Hook
from mushroom_loco.kinematics.view import StateView

if TYPE_CHECKING:
    from mushroom_loco.datasets import TrajectoryDataset
    from mushroom_loco.environments.core.worlds import LocoWorlds


REWARD_FRAMES = ("next", "prior")
CONTACT_MARGIN = 0.01  # m above the foot radius within which a clip's foot counts as on the ground


def clip_foot_contacts(
    clip: TrajectoryDataset, view: StateView, robot, margin: float = CONTACT_MARGIN
) -> np.ndarray:
    """(T, n_feet) a clip's foot contacts: its ``contacts`` field, else a foot whose site (FK of the
    clip's qpos in ``view``) is below the foot radius + ``margin`` (the APEX clips' feet_pos are the
    retargeting's IK targets, off the joints' FK; the FK feet are what the imitation terms compare)."""
    if clip.contacts is not None:
        return np.asarray(clip.contacts, dtype=bool)
    radius = robot.legs.foot_radius if robot.legs is not None else 0.0
    return view.site_positions(robot.feet)[..., 2] < radius + margin


class ReferenceMotion(Hook):
    """One clip (a ``TrajectoryDataset`` of the env's robot, at the env's control rate).

    Args:
        clip (TrajectoryDataset): the reference; ``goals`` (if present) hold its velocity commands;
        rsi (bool, True): start episodes at a random frame, in the clip's state;
        commands_from_clip (bool, True): the goal of each step is the clip's command at the frame;
        reward_frame (str, "next"): which frame a step's imitation rewards compare with: "next" (the
            frame the step advanced to) or "prior" (the frame the prior's targets came from).
    """

    def __init__(
        self,
        clip: TrajectoryDataset,
        rsi: bool = True,
        commands_from_clip: bool = True,
        reward_frame: str = "next",
    ) -> None:
        if commands_from_clip and clip.goals is None:
            raise ValueError("commands_from_clip needs a clip with goals (its velocity commands)")
        if reward_frame not in REWARD_FRAMES:
            raise ValueError(f"unknown reward_frame {reward_frame!r}; expected one of {REWARD_FRAMES}")
        self.clip, self.rsi, self.commands_from_clip = clip, rsi, commands_from_clip
        self.reward_frame = reward_frame
        self.length = len(clip.qpos)

    def bind(self, worlds: LocoWorlds) -> None:
        if abs(self.clip.frequency * worlds.dt - 1.0) > 1e-6:
            raise ValueError(
                f"the reference clip runs at {self.clip.frequency} Hz but the env steps at "
                f"{1.0 / worlds.dt} Hz; resample it first (mushroom_loco.datasets.resample)"
            )
        if self.clip.robot != worlds.robot.name:
            raise ValueError(
                f"the reference clip is for {self.clip.robot!r}, the env is {worlds.robot.name!r}"
            )
        layout = worlds.layout
        view = StateView(layout, worlds.robot, worlds.model, self.clip.qpos, self.clip.qvel)
        base = self.clip.qpos[:, layout.base_pos]
        self.joint_pos = self.clip.qpos[:, layout.joint_pos]
        self.feet_heading = view.to_heading(view.site_positions(worlds.robot.feet) - base[:, None, :])
        self.base_quat = self.clip.qpos[:, layout.base_quat]
        self.base_height = base[:, 2].copy()
        self.foot_contacts = clip_foot_contacts(self.clip, view, worlds.robot)
        self.frame = np.zeros(worlds.n_worlds, dtype=int)
        self._previous_frame = np.zeros(worlds.n_worlds, dtype=int)
        self._control = worlds.control if hasattr(worlds.control, "prior_targets") else None
        self._xy = layout.base_pos[:2]

    def on_reset(self, worlds: LocoWorlds, ids: np.ndarray) -> None:
        given = getattr(worlds, "given_start", None)
        placed = []
        for i in ids:
            self.frame[i] = worlds.rngs[i].integers(self.length) if self.rsi else 0
            self._mark_reset(i)
            if self.rsi and not (given is not None and given[i]):  # a state given to reset is used as it is
                self._put_in_clip_state(worlds, i)
                placed.append(i)
        if placed:
            worlds.refresh(np.asarray(placed))
        self._publish(worlds, ids)

    def _mark_reset(self, i: int) -> None:
        if hasattr(self, "_previous_frame"):
            self._previous_frame[i] = self.frame[i]

    def _put_in_clip_state(self, worlds: LocoWorlds, i: int) -> None:
        """RSI: world i in the clip's state at its frame, xy at the origin (call ``refresh`` after)."""
        data = worlds.datas[i]
        data.qpos[:] = self.clip.qpos[self.frame[i]]
        data.qpos[self._xy] = 0.0
        data.qvel[:] = self.clip.qvel[self.frame[i]]

    def after_step(self, worlds: LocoWorlds, ids: np.ndarray) -> None:
        self._previous_frame[ids] = self.frame[ids]
        self.frame[ids] = (self.frame[ids] + 1) % self.length
        self._publish(worlds, ids)

    @property
    def scored_frame(self) -> np.ndarray:
        """(N,) the frame each world's imitation rewards of the last step compare with."""
        if getattr(self, "reward_frame", "next") == "prior":  # snapshots of before the option: "next"
            return self._previous_frame
        return self.frame

    def _publish(self, worlds: LocoWorlds, ids: np.ndarray) -> None:
        frames = self.frame[ids]
        worlds.phase[ids] = frames / self.length
        if self._control is not None:
            self._control.prior_targets[ids] = self.joint_pos[frames]
        if self.commands_from_clip:
            worlds.set_goal(ids, self.clip.goals[frames])
