"""Watching a policy walk: MuJoCo's interactive viewer with keyboard commands, or an MP4 headless.

``play(agent, env_name)`` runs world 0 of the env in real time with the action prior off (weight 0,
deployment), the agent's mean action by default. With a display it opens
``mujoco.viewer.launch_passive`` and the keys below steer the goal; without one (no ``DISPLAY`` /
``WAYLAND_DISPLAY``), or with ``video=``, it renders offscreen (``env.render()``, EGL unless
``MUJOCO_GL`` says otherwise) into an MP4 (``rendering.write_video``).

How the keys reach the policy: the goal is part of the observation, and ``LocoWorlds.set_goal``
sets it. Each env has its own source of goals, which the keys override while they are in charge:

- A1 (``DirectionSpeedGoal``, a world-frame walking direction θ and speed v, drawn at reset): the
  arrows turn θ by 22.5° (left: counter-clockwise) and change v by 0.05 m/s within the task's range.
- Go2 ``velocity`` (``VelocityCommand`` (vx, vy, ωz) in the heading frame, resampled every 5 s): up /
  down change vx by 0.1 m/s, ``,`` / ``.`` vy (left / right), left / right the yaw rate by 0.1 rad/s.
- Go2 reference tasks (``trot``, ``pace``, ...): the clip sets the command at every step
  (``ReferenceMotion.commands_from_clip``) together with the phase, and the policy was trained on that
  clip's command only. The keys can still override the observed command (vx, vy, ωz as above), which
  mostly shows how little the policy reads it; on ``gaits``, page down / up hold the next / previous
  gait (``MultiGaitReference.hold_phase`` at its interval's midpoint) and End releases it.

Always: Home gives the goal back to the env, Delete restarts the episode, Space pauses. The goal is
printed in the terminal and shown in the viewer's overlay; an arrow above the trunk points along the
commanded velocity. (MuJoCo's viewer keeps its own keys: letters toggle visualization, Tab the
panels, ``[`` ``]`` cameras; the arrow, page and Home/End/Delete keys do nothing in a passive viewer.)
"""

from __future__ import annotations

import math
import queue
import time
from collections.abc import Iterator
from pathlib import Path

import numpy as np

# GLFW key codes, as MuJoCo's viewer hands them to key_callback
KEY_SPACE, KEY_COMMA, KEY_PERIOD = 32, 44, 46
KEY_DELETE, KEY_RIGHT, KEY_LEFT, KEY_DOWN, KEY_UP = 261, 262, 263, 264, 265
KEY_PAGE_UP, KEY_PAGE_DOWN, KEY_HOME, KEY_END = 266, 267, 268, 269

DIRECTION_STEP = math.pi / 8  # rad per key press (A1 walking direction)
SPEED_STEP = 0.05  # m/s per key press (A1 speed)
VELOCITY_STEP = 0.1  # m/s or rad/s per key press (velocity commands)
VIDEO_FPS = 50.0  # at most; faster control rates skip frames


class PlayError(ValueError):
    """A request the env cannot serve: an agent of another env (other sizes), a goal of the wrong size."""


class GoalKeys:
    """Keyboard control of world 0's goal (see the module docstring for what each key does).

    While ``manual`` holds a goal, ``apply`` writes it over whatever the env set (drawn goal,
    resampled command, the clip's command) and returns the observation recomputed with it.
    """

    def __init__(self, env) -> None:
        from mushroom_loco.environments.mdp.commands import VelocityCommand
        from mushroom_loco.environments.mdp.goals import DirectionSpeedGoal

        self.env, self.core, self.space = env, env.core, env.goal_space
        if isinstance(self.space, DirectionSpeedGoal):
            self.kind = "direction"
        elif isinstance(self.space, VelocityCommand):
            self.kind = "velocity"
        else:
            self.kind = "fixed"  # no keys for goal spaces this viewer does not know
        self.reference = getattr(env, "reference", None)
        self.gaits: tuple[str, ...] = tuple(getattr(self.reference, "names", ()))
        self.manual: np.ndarray | None = None
        self.paused = False
        self.restart = False

    def help(self) -> str:
        """The keys that do something on this env, one line each."""
        lines = []
        if self.kind == "direction":
            lines += ["up / down      speed ± 0.05 m/s", "left / right   walking direction ± 22.5°"]
        elif self.kind == "velocity":
            lines += [
                "up / down      vx ± 0.1 m/s",
                ", / .          vy ± 0.1 m/s (left / right)",
                "left / right   yaw rate ± 0.1 rad/s",
            ]
        if self.reference is not None and self.reference.commands_from_clip:
            lines.append(
                "               (the clip sets the command each step; keys override what the policy sees)"
            )
        if len(self.gaits) > 1:
            lines.append(f"page down / up next / previous gait of {', '.join(self.gaits)}; End: release")
        lines += [
            "Home           the env's own goal again",
            "Delete         restart the episode",
            "Space          pause",
        ]
        return "\n".join(lines)

    def press(self, key: int) -> None:
        if key == KEY_SPACE:
            self.paused = not self.paused
        elif key == KEY_DELETE:
            self.restart = True
        elif key == KEY_HOME:
            self.manual = None
        elif key in (KEY_PAGE_DOWN, KEY_PAGE_UP, KEY_END) and len(self.gaits) > 1:
            self._gait_key(key)
        elif self.kind == "direction":
            self._direction_key(key)
        elif self.kind == "velocity":
            self._velocity_key(key)

    def hold(self, goal) -> None:
        """Hold ``goal`` (a vector of the env's goal layout) from now on, as if set by keys."""
        goal = np.asarray(goal, dtype=float)
        if goal.shape != (self.space.dim,):
            raise PlayError(
                f"a goal of {self.env.__class__.__name__} has {self.space.dim} entries, got {goal}"
            )
        self.manual = goal

    def apply(self, obs: np.ndarray) -> np.ndarray:
        """The observation to act on: ``obs``, or with the held goal written into world 0."""
        if self.manual is None:
            return obs
        self.core.set_goal(np.array([0]), self.manual[None])
        return self.core.observation(self.core.view())[0]

    def status(self) -> str:
        goal = self._current()
        source = "keys" if self.manual is not None else self._env_source()
        if self.kind == "direction":
            text = f"direction {math.degrees(math.atan2(goal[1], goal[0])):.1f} deg, speed {goal[2]:.2f} m/s"
        else:
            names = getattr(self.space, "names", [f"g{i}" for i in range(len(goal))])
            text = ", ".join(f"{name} {value:.2f}" for name, value in zip(names, goal))
        gait = ""
        if self.gaits:
            held = self.reference.held
            name = self.gaits[self.reference.gait[0]]
            gait = f" | gait {name}" + (" (held)" if held is not None else "")
        return f"goal ({source}): {text}{gait}" + (" | paused" if self.paused else "")

    # keys ------------------------------------------------------------------------------------
    def _current(self) -> np.ndarray:
        return (self.manual if self.manual is not None else self.core.goal[0]).copy()

    def _direction_key(self, key: int) -> None:
        goal = self._current()
        theta, speed = math.atan2(goal[1], goal[0]), goal[2]
        if key == KEY_LEFT:
            theta += DIRECTION_STEP
        elif key == KEY_RIGHT:
            theta -= DIRECTION_STEP
        elif key == KEY_UP:
            speed += SPEED_STEP
        elif key == KEY_DOWN:
            speed -= SPEED_STEP
        else:
            return
        speed = float(np.clip(speed, 0.0, self.space.high[2]))
        self.manual = np.array([math.cos(theta), math.sin(theta), speed])

    def _velocity_key(self, key: int) -> None:
        steps = {
            KEY_UP: (0, VELOCITY_STEP),
            KEY_DOWN: (0, -VELOCITY_STEP),
            KEY_COMMA: (1, VELOCITY_STEP),
            KEY_PERIOD: (1, -VELOCITY_STEP),
            KEY_LEFT: (2, VELOCITY_STEP),
            KEY_RIGHT: (2, -VELOCITY_STEP),
        }
        if key not in steps:
            return
        goal = self._current()
        index, step = steps[key]
        goal[index] = round(goal[index] + step, 6)
        self.manual = goal

    def _gait_key(self, key: int) -> None:
        if key == KEY_END:
            self.reference.hold_phase(None)
            return
        current = int(self.reference.gait[0])
        new = (current + (1 if key == KEY_PAGE_DOWN else -1)) % len(self.gaits)
        self.reference.hold_phase(self.reference.midpoint(new))

    def _env_source(self) -> str:
        if self.reference is not None and self.reference.commands_from_clip:
            return "clip"
        return "env"


def load_agent(path: str | Path):
    """An agent from a checkpoint: ``BatchedPPO`` (``.pt``, the APEX study), a SAC-family agent
    (``.pt``, the off-policy study) or a GAIL-family agent (``.msh``, the thesis study), its class read
    from the file, checked against what its run folder recorded of it (``verify_agent_file``)."""
    from mushroom_loco.algorithms import load_agent_file
    from mushroom_loco.experiments.common.checkpoints import verify_agent_file

    return load_agent_file(verify_agent_file(path))


def make_env(env_name: str, seed: int = 0, prior_weight: float = 0.0, **env_options):
    """World 0 of ``env_name`` for watching: one world, the action prior at ``prior_weight``."""
    from mushroom_loco.environments import LocoEnv

    env = LocoEnv.make(env_name, seed=seed, **env_options)
    env.set_training_progress(action_prior_weight=prior_weight)
    return env


def check_agent_fits(agent, env, env_name: str) -> None:
    want = env.info.observation_space.shape[0], env.info.action_space.shape[0]
    got = agent.mdp_info.observation_space.shape[0], agent.mdp_info.action_space.shape[0]
    if want != got:
        raise PlayError(
            f"the agent observes {got[0]} and acts in {got[1]} dimensions, {env_name} gives {want[0]} and "
            f"takes {want[1]}: pick the env it was trained on (env_name in its run's config.json)"
        )


def play(
    agent,
    env_name: str,
    video: str | Path | None = None,
    n_steps: int | None = None,
    seed: int = 0,
    deterministic: bool = True,
    prior_weight: float = 0.0,
    goal=None,
    width: int = 640,
    height: int = 360,
    env_options: dict | None = None,
) -> Path | None:
    """Run ``agent`` on world 0 of ``env_name``: in the interactive viewer when a display is there and
    ``video`` is None, else into the MP4 ``video`` (default ``play.mp4``), which is returned.

    Args:
        agent: a mushroom-rl agent whose ``draw_action`` takes one observation (``BatchedPPO``,
            the GAIL family); ``deterministic`` is set on it when it has that attribute;
        env_name: a registered env name, the one the agent was trained on;
        video: MP4 path; given, or without a display, nothing opens and the run is recorded;
        n_steps: control steps to run (viewer: until the window closes; video: 500);
        seed: the env's seed (start states, drawn goals, randomization);
        deterministic: the policy's mean action (True) or samples;
        prior_weight: weight of the action prior (0: deployment; only envs with a prior use it);
        goal: a goal vector held throughout (the env's goal layout, see ``mushroom-loco envs``);
        width, height: video frame size;
        env_options: further keyword arguments of ``LocoEnv.make``.
    """
    from mushroom_loco.utils.command_line import has_display

    env = make_env(env_name, seed, prior_weight, **(env_options or {}))
    check_agent_fits(agent, env, env_name)
    if hasattr(agent, "deterministic"):
        agent.deterministic = deterministic
    keys = GoalKeys(env)
    if goal is not None:
        keys.hold(goal)
    try:
        if video is None and has_display():
            _interactive(agent, env, keys, n_steps)
            return None
        path = Path(video) if video is not None else Path("play.mp4")
        return record(agent, env, keys, path, 500 if n_steps is None else n_steps, width, height)
    finally:
        env.stop()
        env.core.close()


def record(agent, env, keys: GoalKeys, path: Path, n_steps: int, width: int, height: int) -> Path:
    """``n_steps`` control steps of world 0 as an MP4 of at most ``VIDEO_FPS`` frames per second."""
    from mushroom_loco.environments.core.rendering import write_video

    dt = env.info.dt
    every = max(1, round(1.0 / (dt * VIDEO_FPS)))

    def frames() -> Iterator[np.ndarray]:
        for step, _ in enumerate(_rollout(agent, env, keys, n_steps)):
            if step % every == 0:
                yield env.render(width=width, height=height)

    return write_video(path, frames(), fps=1.0 / (dt * every))


def _rollout(agent, env, keys: GoalKeys, n_steps: int | None) -> Iterator[dict]:
    """Step world 0 (``n_steps`` times, or forever), restarting episodes at falls and time-outs;
    yields each step's info. Keys pressed in between take effect at the next step."""
    obs = keys.apply(env.reset())
    agent.episode_start()
    step, episode_step = 0, 0
    while n_steps is None or step < n_steps:
        if keys.paused:
            yield {}
            continue
        action = agent.draw_action(obs)
        obs, _, absorbing, info = env.step(action)
        step, episode_step = step + 1, episode_step + 1
        if absorbing or episode_step >= env.info.horizon or keys.restart:
            info = {**info, "episode_end": "fall" if absorbing else "restart" if keys.restart else "time-out"}
            keys.restart = False
            obs = env.reset()
            agent.episode_start()
            episode_step = 0
        obs = keys.apply(obs)
        yield info


def _interactive(agent, env, keys: GoalKeys, n_steps: int | None) -> None:
    import mujoco
    import mujoco.viewer

    pressed: queue.SimpleQueue[int] = queue.SimpleQueue()  # the viewer calls back from its own thread
    dt = env.info.dt
    print(keys.help(), "\n", sep="")
    with mujoco.viewer.launch_passive(env.model, env.data, key_callback=pressed.put) as viewer:
        shown = ""
        next_time = time.perf_counter()
        for info in _rollout(agent, env, keys, n_steps):
            while not pressed.empty():
                keys.press(pressed.get())
            if not viewer.is_running():
                break
            status = keys.status()
            if "episode_end" in info:
                print(f"\nepisode ended: {info['episode_end']}")
            if status != shown:
                print(f"\r{status:<100}", end="", flush=True)
                if hasattr(viewer, "set_texts"):  # MuJoCo >= 3.3; it locks by itself, so not under lock()
                    viewer.set_texts((None, mujoco.mjtGridPos.mjGRID_TOPLEFT, status, None))
                shown = status
            with viewer.lock():
                _draw_command(viewer.user_scn, env)
            viewer.sync()
            next_time += dt
            time.sleep(max(0.0, next_time - time.perf_counter()))
            next_time = max(next_time, time.perf_counter() - dt)  # after a stall, do not race to catch up
    print()


def _draw_command(scene, env) -> None:
    """An arrow above the trunk along the commanded world-frame velocity (the only user geom)."""
    import mujoco

    core = env.core
    velocity = np.zeros(3)
    velocity[:2] = core.target_velocity[0]
    if getattr(core.goal_space, "frame", "world") == "heading":
        yaw = core.view().rpy[0, 2]
        c, s = math.cos(yaw), math.sin(yaw)
        velocity[:2] = (c * velocity[0] - s * velocity[1], s * velocity[0] + c * velocity[1])
    scene.ngeom = 0
    if not np.linalg.norm(velocity) > 1e-6 or scene.maxgeom < 1:
        return
    start = env.data.xpos[env.model.body(env.robot.base_body).id] + np.array([0.0, 0.0, 0.25])
    geom = scene.geoms[0]
    rgba = np.array([0.95, 0.45, 0.05, 1.0], dtype=np.float32)
    mujoco.mjv_initGeom(geom, mujoco.mjtGeom.mjGEOM_ARROW, np.zeros(3), np.zeros(3), np.eye(3).ravel(), rgba)
    mujoco.mjv_connector(geom, mujoco.mjtGeom.mjGEOM_ARROW, 0.012, start, start + 0.5 * velocity)
    scene.ngeom = 1
