"""The Fetch Slide environment with a fixed puck start and a goal chosen by the caller.

Built on gymnasium-robotics' ``FetchSlideDense-v4``: the model, its initial state and its
action semantics are the env's own. An episode is stepped on the env's MuJoCo model and data
directly, performing exactly what ``env.step`` does to the simulation (mocap target = gripper
position + 0.05 * action, fixed gripper rotation, 20 physics sub-steps, the blocked fingers
reset after each step), so positions are bit-identical to stepping the wrapped env while the
wrapper's observation, reward and checker overhead is skipped. ``tests/test_fetch_slide_env.py``
checks the identity.

One env per process: MuJoCo data are not shared between processes, and each process keeps its
numerical libraries to one thread (:func:`adverbs.skills.runtime.fetch_robot.pin_threads`, called
by :func:`process_env`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from adverbs.skills.runtime.fetch_robot import FetchObjectEnv, move_mocap, one_per_thread

PUCK_START = (1.113, 0.749)
"""Where every episode's puck starts: 10 cm ahead of the gripper's start, along +x."""

TABLE_X = (0.69941906, 1.94941906)
TABLE_Y = (0.30018422, 1.20018422)
TABLE_TOP = 0.4
PUCK_RADIUS = 0.025
SUCCESS_RADIUS = 0.05
"""The env's own ``distance_threshold``."""

ENV_ID = "FetchSlideDense-v4"
_FINGER_JOINTS = ("robot0:l_gripper_finger_joint", "robot0:r_gripper_finger_joint")


@dataclass
class Episode:
    """What one episode did.

    Attributes
    ----------
    puck : ndarray, shape (n_steps + 1, 3)
        Puck positions at the control instants, the start included.
    gripper : ndarray, shape (n_steps + 1, 3)
        Gripper positions at the same instants.
    goal : ndarray, shape (3,)
    off_table : bool
        The puck left the table top (pushed off an edge).
    """

    puck: np.ndarray
    gripper: np.ndarray
    goal: np.ndarray
    off_table: bool = False
    info: dict = field(default_factory=dict)

    @property
    def final_puck(self) -> np.ndarray:
        """Where the puck rests at the end of the episode (its position at the last step)."""
        return self.puck[-1]

    @property
    def distance(self) -> float:
        """The env's distance between the puck and the goal (its dense reward negated)."""
        return float(np.linalg.norm(self.puck[-1] - self.goal))

    @property
    def success(self) -> bool:
        return self.distance < SUCCESS_RADIUS


def puck_off_table(position: np.ndarray) -> bool:
    """The puck is off the table when its centre has left the top's outline or dropped below it."""
    x, y, z = position
    return bool(
        z < TABLE_TOP - 0.005
        or not (TABLE_X[0] <= x <= TABLE_X[1])
        or not (TABLE_Y[0] <= y <= TABLE_Y[1])
    )


class FetchSlide(FetchObjectEnv):
    """``FetchSlideDense-v4`` with the puck always starting at ``puck_start``.

    Parameters
    ----------
    puck_start : tuple of float
        The puck's start on the table (x, y) in metres.
    max_steps : int
        Control steps per episode (the env truncates at 50).
    """

    def __init__(self, puck_start: tuple[float, float] = PUCK_START, max_steps: int = 50):
        super().__init__(ENV_ID, puck_start, max_steps)
        mujoco, m = self._mujoco, self.model
        self.puck_start = self.object_start
        self.goal_height = self.rest_height
        name2id = mujoco.mj_name2id
        self._finger_qpos = [
            int(m.jnt_qposadr[name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n)]) for n in _FINGER_JOINTS
        ]
        self.goal = np.array([*self.puck_start, self.goal_height])

    # ------------------------------------------------------------------ state
    def reset(self, goal: np.ndarray) -> np.ndarray:
        """Put the arm at its start and the puck at ``puck_start`` at rest; set the goal (x, y).

        Does to the simulation what ``env.reset`` does, with the puck placed instead of drawn.
        Returns the gripper position.
        """
        goal = np.asarray(goal, dtype=float)
        if goal.shape not in ((2,), (3,)) or not np.all(np.isfinite(goal)):
            raise ValueError(f"a goal is an (x, y) position on the table, got {goal!r}")
        self._reset_simulation()
        self.goal = np.array([goal[0], goal[1], self.goal_height])
        self.env.unwrapped.goal = self.goal.copy()
        return self.gripper_position()

    def puck_position(self) -> np.ndarray:
        return self.object_position()

    def step(self, action: np.ndarray) -> None:
        """One control step with the env's action semantics (``a[:3]`` moves the gripper target)."""
        mujoco, m, d = self._mujoco, self.model, self.data
        move_mocap(d, self._mocap, self._welded_body, np.asarray(action, dtype=float)[:3])
        mujoco.mj_step(m, d, nstep=self.n_substeps)
        for q in self._finger_qpos:
            d.qpos[q] = 0.0
        mujoco.mj_forward(m, d)

    # ---------------------------------------------------------------- episodes
    def run(
        self,
        goal: np.ndarray,
        controller: Callable[[int, np.ndarray], np.ndarray],
        n_steps: int | None = None,
    ) -> Episode:
        """Reset with ``goal`` and run ``controller(step, gripper_position) -> action``.

        The puck's last position is its resting place; an episode whose puck left the table top
        at any step reports ``off_table``.
        """
        n = self.max_steps if n_steps is None else int(n_steps)
        d = self.data
        grip_site, puck_site = self._grip_site, self._object_site
        gripper = np.empty((n + 1, 3))
        puck = np.empty((n + 1, 3))
        gripper[0] = self.reset(goal)
        puck[0] = d.site_xpos[puck_site]
        for k in range(n):
            self.step(controller(k, gripper[k]))
            gripper[k + 1] = d.site_xpos[grip_site]
            puck[k + 1] = d.site_xpos[puck_site]
        off = puck_off_table(puck[-1]) or bool(np.any(puck[:, 2] < TABLE_TOP - 0.005))
        return Episode(puck=puck, gripper=gripper, goal=self.goal.copy(), off_table=off)


def process_env(puck_start: tuple[float, float] = PUCK_START) -> FetchSlide:
    """The one :class:`FetchSlide` of this process and thread (built on first use): a Dask
    worker may run several searches in threads, and two must never step one simulator."""
    start = (float(puck_start[0]), float(puck_start[1]))
    return one_per_thread(lambda: FetchSlide(puck_start=start), *start)
