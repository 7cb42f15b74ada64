"""The MuJoCo Warp physics of ``LocoWorlds(backend="warp")``: all N worlds in one ``mjw.Data``.

First slice of the GPU backend (issue 26): Warp steps the physics of every world at once; the
worlds' ``MjData`` stay the host mirror that observation, reward and termination terms, hooks and
snapshots read, refreshed after every control step (qpos, qvel, act, time, the warm start, then
``mj_forward`` for contacts, actuator forces and body positions). So every term, hook and exact
resume work unchanged; what this slice does not do yet is keep the data on the device (the
per-step host round trip is the price, measured in docs/results/warp_spike/). Worlds outside a
step's mask are restored from their mirrors after the batched step, so they do not advance.
``actuator_force`` is Warp's (the last substep's, as ``mj_step`` leaves it in C), ``time`` is
Warp's float32 clock; contacts come
from ``mj_forward`` of the new state, where C MuJoCo's ``mj_step`` leaves those of the last
substep's start: a contact that begins or ends within that substep can differ (foot-contact terms).

Per-world models (domain randomization) reach the device through Warp's batched model fields
(``BATCHED_MODEL_FIELDS``), copied from the worlds' host models where they changed. A per-substep
control law runs on the device when it is linear (``PDControl.linear_law``: APEX's PD law with the
action prior, τ = clip(A − B·q − C·q̇) before every substep, ``pd_torques``); other per-substep laws
are refused with a clear error.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import mujoco
import numpy as np

if TYPE_CHECKING:
    from collections.abc import Sequence

# the state a world carries between control steps, mirrored both ways
_STATE_FIELDS = ("qpos", "qvel", "act", "qacc_warmstart")
# per-world model fields (Warp's batched model arrays): what the randomizer draws per world
# (ModelRandomizer) and what control modes rewrite between steps (the actuator PD law's prior weight)
BATCHED_MODEL_FIELDS = (
    "body_mass",
    "body_inertia",
    "body_ipos",
    "geom_friction",
    "actuator_gainprm",
    "actuator_biasprm",
)
# contacts and constraint rows reserved per world (standing or walking, our robots have 4-8 contacts)
CONTACTS_PER_WORLD = 64
CONSTRAINTS_PER_WORLD = 256


def _pd_kernel(wp):
    """The kernel of the linear per-substep law, built on first use (Warp compiles it then)."""

    @wp.kernel
    def pd_torques(
        qpos: wp.array2d(dtype=wp.float32),
        qvel: wp.array2d(dtype=wp.float32),
        qpos_ids: wp.array(dtype=wp.int32),
        qvel_ids: wp.array(dtype=wp.int32),
        a: wp.array2d(dtype=wp.float32),
        b: wp.array2d(dtype=wp.float32),
        c: wp.array2d(dtype=wp.float32),
        limit: wp.array(dtype=wp.float32),
        ctrl: wp.array2d(dtype=wp.float32),
    ):
        world, joint = wp.tid()
        tau = a[world, joint] - b[world, joint] * qpos[world, qpos_ids[joint]]
        tau = tau - c[world, joint] * qvel[world, qvel_ids[joint]]
        ctrl[world, joint] = wp.clamp(tau, -limit[joint], limit[joint])

    return pd_torques


class WarpBackendError(ValueError):
    """An option the warp backend does not run (yet), or mujoco-warp missing."""


def _import_warp():
    try:
        import mujoco_warp as mjw
        import warp as wp
    except ImportError as error:  # pragma: no cover - depends on the installation
        raise WarpBackendError(
            "backend='warp' needs mujoco-warp and warp-lang: pip install 'mushroom_loco[warp]'"
        ) from error
    return wp, mjw


class WarpPhysics:
    """N worlds of ``model`` on one Warp device, mirrored into the host ``datas``.

    Args:
        model (MjModel): the shared model of the worlds;
        datas (list[MjData]): the worlds' host mirrors (their state is loaded now);
        device (str, None): "cuda", "cuda:1", "cpu"; None: CUDA when there is one, else the CPU;
        joints (tuple, None): the qpos and qvel indices of the actuated joints (what a linear
            per-substep law reads).
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        datas: Sequence[mujoco.MjData],
        device: str | None = None,
        joints: tuple[np.ndarray, np.ndarray] | None = None,
    ):
        wp, mjw = _import_warp()
        self._wp, self._mjw = wp, mjw
        self.n_worlds = len(datas)
        name = device or ("cuda" if wp.is_cuda_available() else "cpu")
        try:
            self.device = wp.get_device(name)
        except Exception as error:  # warp raises RuntimeError/ValueError for unknown devices
            raise WarpBackendError(f"no Warp device {name!r}: {error}") from error
        n = self.n_worlds
        with wp.ScopedDevice(self.device):
            self.model = mjw.put_model(model, batch_sizes={name: n for name in BATCHED_MODEL_FIELDS})
            self.data = mjw.put_data(
                model,
                datas[0],
                nworld=n,
                nconmax=CONTACTS_PER_WORLD * n,
                njmax=CONSTRAINTS_PER_WORLD * n,
            )
        self._written = {name: np.stack([getattr(model, name)] * n) for name in BATCHED_MODEL_FIELDS}
        self._kernel = None
        self._joint_ids = [
            wp.array(np.asarray(j, dtype=np.int32), dtype=wp.int32, device=self.device) for j in joints or ()
        ]
        self.load(datas, np.arange(n))

    @property
    def device_name(self) -> str:
        return str(self.device)

    def load(self, datas: Sequence[mujoco.MjData], ids: np.ndarray) -> None:
        """Copy the host state of worlds ``ids`` (after a reset or a hook's edit) to the device."""
        ids = np.asarray(ids, dtype=int)
        if not len(ids):
            return
        for name in (*_STATE_FIELDS, "time"):
            rows = getattr(self.data, name).numpy()
            for i in ids:
                rows[i] = getattr(datas[i], name)
            self._assign(name, rows)

    def step(
        self,
        models: Sequence[mujoco.MjModel],
        datas: Sequence[mujoco.MjData],
        ctrl: np.ndarray,
        n_substeps: int,
        active: np.ndarray | None,
        law: tuple | None = None,
    ) -> None:
        """``n_substeps`` physics steps of every world under ``ctrl`` (N, nu) — or, with ``law``
        (A, B, C, limits of ``PDControl.linear_law``), under τ = clip(A − B·q − C·q̇) of the joints
        given at construction, recomputed before every substep — with the
        mirrors' ``xfrc_applied`` and the worlds' models; worlds outside ``active`` are put back."""
        wp = self._wp
        self._sync_models(models)
        if law is None:
            self._assign("ctrl", np.asarray(ctrl, dtype=float))
        else:
            a, b, c, limit = (
                wp.array(np.ascontiguousarray(x), dtype=wp.float32, device=self.device) for x in law
            )
            kernel = self._kernel or _pd_kernel(wp)
            self._kernel = kernel
        self._assign("xfrc_applied", np.stack([data.xfrc_applied for data in datas]))
        with wp.ScopedDevice(self.device):
            for _ in range(n_substeps):
                if law is not None:
                    wp.launch(
                        kernel,
                        dim=(self.n_worlds, a.shape[1]),
                        inputs=[self.data.qpos, self.data.qvel, *self._joint_ids, a, b, c, limit],
                        outputs=[self.data.ctrl],
                    )
                self._mjw.step(self.model, self.data)
        if law is not None:
            ctrl = self.data.ctrl.numpy()  # the last substep's torques, as the C path leaves ctrl
        stepped = np.arange(self.n_worlds) if active is None else np.flatnonzero(active)
        state = {name: getattr(self.data, name).numpy() for name in (*_STATE_FIELDS, "time")}
        forces = self.data.actuator_force.numpy()
        for i in stepped:
            data = datas[i]
            for name, rows in state.items():
                if name == "time":
                    data.time = float(rows[i])
                else:
                    getattr(data, name)[:] = rows[i]
            data.ctrl[:] = ctrl[i]
            mujoco.mj_forward(models[i], data)  # contacts and kinematics of the new state
            # as mj_step leaves it: the force of the last substep, not one of the new state
            data.actuator_force[:] = forces[i]
        if active is not None and not active.all():
            self.load(datas, np.flatnonzero(~active))  # the masked-out worlds did not step

    def _sync_models(self, models: Sequence[mujoco.MjModel]) -> None:
        """The worlds' host model fields that changed (a randomizer's draw, a control mode's rewrite)
        onto the device's batched fields; one shared model counts for every world."""
        shared = models[0] is models[-1]
        for name, written in self._written.items():
            now = (
                np.broadcast_to(getattr(models[0], name), written.shape)
                if shared
                else np.stack([getattr(m, name) for m in models])
            )
            if not np.array_equal(now, written):
                target = getattr(self.model, name)
                target.assign(
                    self._wp.array(np.ascontiguousarray(now), dtype=target.dtype, device=self.device)
                )
                written[...] = now

    def _assign(self, name: str, values: np.ndarray) -> None:
        target = getattr(self.data, name)
        if target.size == 0:
            return
        target.assign(self._wp.array(np.ascontiguousarray(values), dtype=target.dtype, device=self.device))
