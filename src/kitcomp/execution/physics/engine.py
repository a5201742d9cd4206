"""MuJoCo, behind a small interface of names and numpy arrays (no MuJoCo object leaves here).

mujoco is imported when an Engine is made, not when this module is: `kitcomp --help` and every
command that does not simulate stay free of it. Without the `sim` extra, making an Engine raises
MissingExtra (one line: pip install 'kitcomp[sim]').
"""

from __future__ import annotations

import os
import sys
from typing import Any

import numpy as np
from numpy.typing import NDArray

from kitcomp.errors import ModelError
from kitcomp.execution.physics.mjcf import HELD, ORDINARY
from kitcomp.resources import optional_import


def load_mujoco(feature: str) -> Any:
    """The mujoco module, or MissingExtra naming the `sim` extra and what needed it.

    MuJoCo picks its OpenGL back end when it is first imported: where none is named (MUJOCO_GL)
    and there is no display, EGL, which renders without one.
    """
    if "mujoco" not in sys.modules and not os.environ.get("MUJOCO_GL") \
            and not os.environ.get("DISPLAY"):
        os.environ["MUJOCO_GL"] = "egl"
    return optional_import("mujoco", "sim", feature)


class Engine:
    """One simulated cell: its model and state, stepped in time."""

    def __init__(self, mjcf: str, feature: str = "the physics twin") -> None:
        self._mj = mj = load_mujoco(feature)
        try:
            self._model = mj.MjModel.from_xml_string(mjcf)
        except ValueError as e:  # mujoco reports a bad model as a ValueError
            raise ModelError(f"the cell cannot be built as a MuJoCo model: {e}") from None
        self._data = mj.MjData(self._model)
        self._body = {self._name("mjOBJ_BODY", i): i for i in range(self._model.nbody)}
        self._geom_object = [self._name("mjOBJ_GEOM", i).split("/")[0]
                             for i in range(self._model.ngeom)]
        self._weld = {self._name("mjOBJ_EQUALITY", i).partition("/")[2]: i
                      for i in range(self._model.neq)}
        self._data.eq_active[:] = 0
        self._dofs: dict[tuple[str, ...], NDArray[np.int64]] = {}
        model = self._model
        self._free = tuple(n for n, i in self._body.items()
                           if model.body_jntnum[i] == 1 and model.body_mocapid[i] < 0)
        mj.mj_forward(self._model, self._data)

    def _name(self, kind: str, index: int) -> str:
        mj = self._mj
        return str(mj.mj_id2name(self._model, getattr(mj.mjtObj, kind), index) or "")

    # -- state -----------------------------------------------------------------------------------
    @property
    def time(self) -> float:
        """Simulated seconds since the start."""
        return float(self._data.time)

    @property
    def timestep(self) -> float:
        """Simulated seconds per step."""
        return float(self._model.opt.timestep)

    def bodies(self) -> tuple[str, ...]:
        """The free bodies, by name."""
        return self._free

    def pose(self, body: str) -> NDArray[np.float64]:
        """The 4x4 world transform of `body` (its frame, not its centre of mass)."""
        i = self._body[body]
        m = np.eye(4)
        m[:3, :3] = self._data.xmat[i].reshape(3, 3)
        m[:3, 3] = self._data.xpos[i]
        return m

    def mass(self, body: str) -> float:
        """The mass of `body` (kg)."""
        return float(self._model.body_mass[self._body[body]])

    def set_pose(self, body: str, transform: NDArray[np.float64]) -> None:
        """Put free body `body` at `transform`, at rest."""
        mj, model, i = self._mj, self._model, self._body[body]
        q, v = model.jnt_qposadr[model.body_jntadr[i]], model.jnt_dofadr[model.body_jntadr[i]]
        quat = np.zeros(4)
        mj.mju_mat2Quat(quat, np.ascontiguousarray(transform[:3, :3]).ravel())
        self._data.qpos[q:q + 3] = transform[:3, 3]
        self._data.qpos[q + 3:q + 7] = quat
        self._data.qvel[v:v + 6] = 0.0
        mj.mj_forward(model, self._data)

    def move_mocap(self, body: str, transform: NDArray[np.float64]) -> None:
        """Drive mocap body `body` to `transform` (it is there from the next step on)."""
        k = self._model.body_mocapid[self._body[body]]
        self._data.mocap_pos[k] = transform[:3, 3]
        self._mj.mju_mat2Quat(self._data.mocap_quat[k],
                              np.ascontiguousarray(transform[:3, :3]).ravel())

    def speed(self, bodies: tuple[str, ...]) -> float:
        """The largest linear speed (m/s) or angular speed / 10 of free bodies `bodies`."""
        if not bodies:
            return 0.0
        if bodies not in self._dofs:
            model = self._model
            starts = [model.jnt_dofadr[model.body_jntadr[self._body[b]]] for b in bodies]
            self._dofs[bodies] = np.add.outer(np.array(starts), np.arange(6))
        vel = self._data.qvel[self._dofs[bodies]]
        return float(max(np.linalg.norm(vel[:, :3], axis=1).max(),
                         np.linalg.norm(vel[:, 3:], axis=1).max() / 10.0))

    # -- holding ---------------------------------------------------------------------------------
    def hold(self, holder: str, body: str, relative: NDArray[np.float64] | None = None,
             not_touching: bool = False) -> None:
        """Weld `body` to `holder` where it is now, or at `relative` (its pose in holder's frame):
        the weld named hold/`body`; `not_touching`: it no longer touches end effectors."""
        mj = self._mj
        if relative is None:
            relative = np.linalg.inv(self.pose(holder)) @ self.pose(body)
        k = self._weld[body]
        data = self._model.eq_data[k]
        data[0:3] = 0.0
        data[3:6] = relative[:3, 3]
        mj.mju_mat2Quat(data[6:10], np.ascontiguousarray(relative[:3, :3]).ravel())
        data[10] = 1.0
        self._data.eq_active[k] = 1
        if not_touching:
            self._contacts(body, held=True)

    def let_go(self, body: str) -> None:
        """Turn the weld of `body` off (it touches its holder's tool again)."""
        self._data.eq_active[self._weld[body]] = 0
        self._contacts(body, held=False)

    def _contacts(self, body: str, held: bool) -> None:
        """Switch the geoms of `body` to (from) the HELD contact bit of mjcf.py."""
        i = self._body[body]
        start, count = int(self._model.body_geomadr[i]), int(self._model.body_geomnum[i])
        self._model.geom_contype[start:start + count] = HELD if held else ORDINARY
        self._model.geom_conaffinity[start:start + count] = 0 if held else ORDINARY | HELD

    def held(self) -> tuple[str, ...]:
        """The bodies whose welds are on."""
        return tuple(sorted(b for b, k in self._weld.items() if self._data.eq_active[k]))

    # -- motion and time -------------------------------------------------------------------------
    def turn(self, start: NDArray[np.float64], end: NDArray[np.float64],
             share: float) -> NDArray[np.float64]:
        """The rotation `share` (0 to 1) of the way from rotation matrix `start` to `end`."""
        mj = self._mj
        a, b = np.zeros(4), np.zeros(4)
        mj.mju_mat2Quat(a, np.ascontiguousarray(start).ravel())
        mj.mju_mat2Quat(b, np.ascontiguousarray(end).ravel())
        velocity = np.zeros(3)
        mj.mju_subQuat(velocity, b, a)
        mj.mju_quatIntegrate(a, velocity, share)
        out = np.zeros(9)
        mj.mju_quat2Mat(out, a)
        return out.reshape(3, 3)

    def step(self, count: int = 1) -> None:
        """Advance `count` steps."""
        self._mj.mj_step(self._model, self._data, count)
