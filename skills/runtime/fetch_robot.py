"""What every body built on gymnasium-robotics' Fetch environments shares: the import of the
library without its unrelated notice, one thread for the numerical libraries of each worker, the
env built by id, the arm's mocap weld, and one simulator per thread.

The Fetch envs move the arm by a mocap body welded to the gripper: each control step sets the
mocap's target to the gripper's position plus ``0.05 * action[:3]`` and the gripper's fixed
rotation, then runs the env's MuJoCo sub-steps. A body that steps the simulation directly, as
both Fetch bodies do (the wrapper's observation, reward and checker overhead skipped, positions
bit-identical), finds the weld with :func:`mocap_weld` and moves it with :func:`move_mocap`;
:class:`FetchObjectEnv` is what both bodies' envs do alike: build the env, find the gripper and
the object on the table, and reset the simulation with the object placed at a fixed start.
"""

from __future__ import annotations

import os
import threading
import warnings
from collections.abc import Callable, Hashable
from typing import Any, TypeVar

import numpy as np

__all__ = [
    "THREAD_VARIABLES",
    "ADROIT_NOTICE",
    "GRIPPER_ROTATION",
    "MOCAP_STEP",
    "pin_threads",
    "import_gymnasium_robotics",
    "make_gym_env",
    "mocap_weld",
    "move_mocap",
    "one_per_thread",
    "FetchObjectEnv",
]

THREAD_VARIABLES = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")

ADROIT_NOTICE = (
    "AdroitHandRelocateDense-v1, AdroitHandHammerDense-v1, AdroitHandDoorDense-v1 "
    "environment's reward functions were updated"
)
"""The start of the notice gymnasium-robotics 1.4 prints on stderr when it is imported, about
environments this toolkit never uses; every Fetch command (and every worker process) would
print it."""

GRIPPER_ROTATION = np.array([1.0, 0.0, 1.0, 0.0])
"""The quaternion increment every Fetch env adds to the mocap each step (a fixed rotation)."""

MOCAP_STEP = 0.05
"""Metres the mocap target moves per unit of ``action[:3]`` in one control step."""

T = TypeVar("T")


def pin_threads() -> None:
    """Keep the BLAS and OpenMP thread pools of this process to one thread.

    Two envs on one core run 2-3x slower when their linear algebra spreads over threads. The
    pools already loaded (numpy's BLAS at least) are limited through ``threadpoolctl``, since
    they read the environment only once, when they load; the environment variables are set
    as well, for libraries loaded later in this process and for its child processes.
    """
    from threadpoolctl import threadpool_limits

    for name in THREAD_VARIABLES:
        os.environ[name] = "1"
    threadpool_limits(1)


def import_gymnasium_robotics():
    """``gymnasium_robotics``, imported without its Adroit notice (:data:`ADROIT_NOTICE`).

    Whatever else the import writes to stderr is passed on unchanged, after the import.
    """
    import contextlib
    import io
    import sys

    captured = io.StringIO()
    try:
        with contextlib.redirect_stderr(captured):
            import gymnasium_robotics
    finally:
        kept = [
            line
            for line in captured.getvalue().splitlines(keepends=True)
            if not line.startswith(ADROIT_NOTICE)
        ]
        if kept:
            sys.stderr.write("".join(kept))
    return gymnasium_robotics


def make_gym_env(env_id: str):
    """``gymnasium.make(env_id)`` for a gymnasium-robotics env, registered quietly."""
    import gymnasium as gym

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        gymnasium_robotics = import_gymnasium_robotics()
        gym.register_envs(gymnasium_robotics)
        return gym.make(env_id)


def mocap_weld(model, env_id: str, actuators: int = 0) -> tuple[int, int]:
    """``(mocap index, welded body)`` of the one mocap weld that moves a Fetch arm.

    Raises ``RuntimeError`` when the model has another shape than the one the direct stepping
    was written for (one weld, one mocap, ``actuators`` actuators), so that a new release of
    the env fails loudly instead of stepping differently.
    """
    import mujoco

    welds = [i for i in range(model.neq) if model.eq_type[i] == mujoco.mjtEq.mjEQ_WELD]
    if len(welds) != 1 or model.nmocap != 1 or model.nu != actuators:
        raise RuntimeError(
            f"{env_id} changed shape (welds {len(welds)}, mocaps {model.nmocap}, actuators "
            f"{model.nu}); its wrapper steps the simulation directly and needs updating"
        )
    a, b = int(model.eq_obj1id[welds[0]]), int(model.eq_obj2id[welds[0]])
    mocap_body = a if model.body_mocapid[a] != -1 else b
    welded = b if mocap_body == a else a
    return int(model.body_mocapid[mocap_body]), welded


def move_mocap(data, mocap: int, welded: int, displacement: np.ndarray) -> None:
    """Set the mocap target as a Fetch env's step does: the welded body's position plus
    ``MOCAP_STEP * displacement`` (clipped to [-1, 1]), its rotation plus the fixed one."""
    data.mocap_pos[mocap] = data.xpos[welded] + MOCAP_STEP * np.clip(displacement, -1.0, 1.0)
    data.mocap_quat[mocap] = data.xquat[welded] + GRIPPER_ROTATION


_PER_THREAD: dict[tuple, Any] = {}
_PER_THREAD_LOCK = threading.Lock()


def one_per_thread(factory: Callable[[], T], *key: Hashable) -> T:
    """The one object ``factory`` builds for ``key`` in this thread (built on first use).

    A simulator is never shared: each process has its own MuJoCo data, and a Dask worker that
    runs several searches in threads gives each thread its own too. The first build in a
    process pins its numerical libraries to one thread (:func:`pin_threads`).
    """
    full = (threading.get_ident(), getattr(factory, "__qualname__", repr(factory)), *key)
    found = _PER_THREAD.get(full)
    if found is None:
        pin_threads()
        found = factory()
        with _PER_THREAD_LOCK:
            _PER_THREAD[full] = found
    return found


class FetchObjectEnv:
    """A gymnasium-robotics Fetch env whose one object (``object0``) always starts at rest at
    ``start``, stepped on its MuJoCo model and data directly.

    A body's env adds its episodes (its ``step`` and ``run``) and its goals.

    Parameters
    ----------
    env_id : str
        The gymnasium-robotics env.
    start : tuple of float
        The object's start on the table (x, y) in metres.
    max_steps : int
        Control steps per episode.
    actuators : int
        The actuators the model must have (see :func:`mocap_weld`).
    """

    def __init__(
        self, env_id: str, start: tuple[float, float], max_steps: int, actuators: int = 0
    ) -> None:
        import mujoco

        self._mujoco = mujoco
        self.env = make_gym_env(env_id)
        self.max_steps = int(max_steps)
        self.object_start = tuple(float(v) for v in start)
        u = self.env.unwrapped
        self.env.reset(seed=0)
        self.model, self.data = u.model, u.data
        m = self.model
        self.dt = float(u.dt)
        self.n_substeps = int(u.n_substeps)
        self.rest_height = float(u.height_offset)
        """The object centre's height when it rests on the table (the env's ``height_offset``)."""
        self.initial_gripper = np.array(u.initial_gripper_xpos, dtype=float)
        self._initial_time = u.initial_time
        self._initial_qpos = np.array(u.initial_qpos)
        self._initial_qvel = np.array(u.initial_qvel)
        name2id = mujoco.mj_name2id
        self._grip_site = name2id(m, mujoco.mjtObj.mjOBJ_SITE, "robot0:grip")
        self._object_site = name2id(m, mujoco.mjtObj.mjOBJ_SITE, "object0")
        joint = name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "object0:joint")
        self._object_qpos = int(m.jnt_qposadr[joint])
        self._object_qvel = int(m.jnt_dofadr[joint])
        self._mocap, self._welded_body = mocap_weld(m, env_id, actuators=actuators)

    def _reset_simulation(self) -> None:
        """Do to the simulation what ``env.reset`` does, with the object placed at its start
        at rest instead of drawn."""
        mujoco, m, d = self._mujoco, self.model, self.data
        mujoco.mj_resetData(m, d)
        d.time = self._initial_time
        d.qpos[:] = self._initial_qpos
        d.qvel[:] = self._initial_qvel
        q = self._object_qpos
        d.qpos[q : q + 2] = self.object_start
        d.qvel[self._object_qvel : self._object_qvel + 6] = 0.0
        mujoco.mj_forward(m, d)

    def gripper_position(self) -> np.ndarray:
        return self.data.site_xpos[self._grip_site].copy()

    def object_position(self) -> np.ndarray:
        return self.data.site_xpos[self._object_site].copy()

    def close(self) -> None:
        self.env.close()
