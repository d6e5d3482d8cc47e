"""The Fetch pick-and-place environment with a fixed block start and a goal chosen by the caller.

Built on gymnasium-robotics' ``FetchPickAndPlace-v4``: the model, its initial state and its
action semantics are the env's own. An episode is stepped on the env's MuJoCo model and data
directly, performing exactly what ``env.step`` does to the simulation (mocap target = gripper
position + 0.05 * action[:3], fixed gripper rotation, each finger's position actuator set to
its joint's position + action[3], 20 physics sub-steps), so positions are bit-identical to
stepping the wrapped env while the wrapper's observation, reward and checker overhead is
skipped. ``tests/test_fetch_place_env.py`` checks the identity.

A :class:`Snapshot` keeps the whole simulation state at one step of an episode (every field of
MuJoCo's data, the derived ones included, so that an episode continued from it is
bit-identical to one that never stopped there): the skill grasps the block once, since the
grasp is the same for every goal, and carries it from there for each goal.

One env per process and thread (:func:`process_env`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from adverbs.skills.runtime.fetch_robot import FetchObjectEnv, move_mocap, one_per_thread

ENV_ID = "FetchPickAndPlace-v4"

BLOCK_START = (1.342, 0.649)
"""Where every episode's block starts on the table: 10 cm to the robot's right of the gripper's
start (world -y), so that every place asks for a carry."""

TABLE_X = (1.05, 1.55)
TABLE_Y = (0.40, 1.10)
TABLE_TOP = 0.4
"""The table's top (the env's ``table0`` box: centre (1.3, 0.75), half sizes 0.25 by 0.35)."""

BLOCK_HALF = 0.025
"""Half the block's edge: it is a 5 cm cube, its centre 2.5 cm above the table at rest."""

SUCCESS_RADIUS = 0.05
"""The env's own ``distance_threshold``."""

_FINGER_JOINTS = ("robot0:l_gripper_finger_joint", "robot0:r_gripper_finger_joint")


@dataclass
class Episode:
    """What one episode did.

    Attributes
    ----------
    block : ndarray, shape (n_steps + 1, 3)
        Block positions at the control instants (as the env observes them), the start included.
    gripper : ndarray, shape (n_steps + 1, 3)
        Gripper positions at the same instants.
    goal : ndarray, shape (3,)
    """

    block: np.ndarray
    gripper: np.ndarray
    goal: np.ndarray
    info: dict = field(default_factory=dict)

    @property
    def final_block(self) -> np.ndarray:
        """Where the block is at the end of the episode (the env's achieved goal)."""
        return self.block[-1]

    @property
    def distance(self) -> float:
        """The env's distance between the block and the goal (its dense reward negated)."""
        return float(np.linalg.norm(self.block[-1] - self.goal))

    @property
    def success(self) -> bool:
        return self.distance < SUCCESS_RADIUS


@dataclass(frozen=True)
class Snapshot:
    """The simulation at one control step of an episode, and the positions seen up to it."""

    data: object
    step: int
    block: np.ndarray
    gripper: np.ndarray


class FetchPlace(FetchObjectEnv):
    """``FetchPickAndPlace-v4`` with the block always starting at ``block_start``.

    Parameters
    ----------
    block_start : tuple of float
        The block's start on the table (x, y) in metres.
    max_steps : int
        Control steps per episode (the env truncates at 50).
    """

    def __init__(self, block_start: tuple[float, float] = BLOCK_START, max_steps: int = 50):
        super().__init__(ENV_ID, block_start, max_steps, actuators=2)
        mujoco, m = self._mujoco, self.model
        self.block_start = self.object_start
        self.table_height = self.rest_height
        """The block centre's height when it rests on the table (the env's ``height_offset``)."""
        name2id = mujoco.mj_name2id
        finger_joints = {name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n) for n in _FINGER_JOINTS}
        if {int(m.actuator_trnid[i, 0]) for i in range(m.nu)} != finger_joints or any(
            m.actuator_biastype[i] == 0 for i in range(m.nu)
        ):
            raise RuntimeError(f"{ENV_ID}: the actuators are no longer the fingers' positions")
        self._finger_qpos = np.array(
            [int(m.jnt_qposadr[m.actuator_trnid[i, 0]]) for i in range(m.nu)]
        )
        self.goal = np.array([*self.block_start, self.table_height])

    # ------------------------------------------------------------------ state
    def reset(self, goal) -> np.ndarray:
        """Put the arm at its start and the block at ``block_start`` at rest; set the goal.

        Does to the simulation what ``env.reset`` does, with the block placed instead of drawn.
        Returns the gripper position.
        """
        goal = np.asarray(goal, dtype=float)
        if goal.shape != (3,) or not np.all(np.isfinite(goal)):
            raise ValueError(f"a goal is a place (x, y, z) in metres, got {goal!r}")
        self._reset_simulation()
        self.goal = goal.copy()
        self.env.unwrapped.goal = self.goal.copy()
        return self.gripper_position()

    def block_position(self) -> np.ndarray:
        return self.object_position()

    def step(self, action: np.ndarray) -> None:
        """One control step with the env's action semantics: ``a[:3]`` moves the gripper's
        target, ``a[3]`` opens (+1) or closes (-1) the fingers."""
        m, d = self.model, self.data
        a = np.clip(np.asarray(action, dtype=float), -1.0, 1.0)
        d.ctrl[:] = d.qpos[self._finger_qpos] + a[3]
        move_mocap(d, self._mocap, self._welded_body, a[:3])
        self._mujoco.mj_step(m, d, nstep=self.n_substeps)

    def snapshot(self, step: int, block: np.ndarray, gripper: np.ndarray) -> Snapshot:
        """The simulation now, at control step ``step``, with the positions seen so far."""
        copy = self._mujoco.MjData(self.model)
        self._mujoco.mj_copyData(copy, self.model, self.data)
        return Snapshot(copy, int(step), np.array(block[: step + 1]), np.array(gripper[: step + 1]))

    # ---------------------------------------------------------------- episodes
    def run(
        self,
        goal,
        controller: Callable[[int, np.ndarray, np.ndarray], np.ndarray],
        n_steps: int | None = None,
        start: Snapshot | None = None,
    ) -> Episode:
        """Reset with ``goal`` (or continue from ``start``) and run
        ``controller(step, gripper_position, block_position) -> action`` to step ``n_steps``.

        ``start`` must come from this env (its :meth:`snapshot`); the episode then holds the
        positions before it too, as if it had run from the reset.
        """
        n = self.max_steps if n_steps is None else int(n_steps)
        d = self.data
        gripper = np.empty((n + 1, 3))
        block = np.empty((n + 1, 3))
        if start is None:
            first = 0
            gripper[0] = self.reset(goal)
            block[0] = d.site_xpos[self._object_site]
        else:
            self.reset(goal)
            self._mujoco.mj_copyData(d, self.model, start.data)
            first = start.step
            gripper[: first + 1] = start.gripper
            block[: first + 1] = start.block
        grip_site, block_site = self._grip_site, self._object_site
        for k in range(first, n):
            self.step(controller(k, gripper[k], block[k]))
            gripper[k + 1] = d.site_xpos[grip_site]
            block[k + 1] = d.site_xpos[block_site]
        return Episode(block=block, gripper=gripper, goal=self.goal.copy())


def process_env(block_start: tuple[float, float] = BLOCK_START) -> FetchPlace:
    """The one :class:`FetchPlace` of this process and thread (built on first use)."""
    start = (float(block_start[0]), float(block_start[1]))
    return one_per_thread(lambda: FetchPlace(block_start=start), *start)
