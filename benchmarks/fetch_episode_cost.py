"""Cost of one Fetch Slide skill episode against stepping the bare gymnasium env as long.

The skill's episode is everything ``FetchSlideSkill.execute(tau)`` does: the KNN lookup, the
DMP rollout, the reset with the fixed puck, 50 control steps with the DMP-tracking controller,
and the outcome. The bare env's episode is ``env.reset()`` and 50 ``env.step(action)`` calls of
``gymnasium.make("FetchSlideDense-v4")`` with the actions the skill's episodes took (so both
simulate the same contacts). Run with ``OMP_NUM_THREADS=1`` on an otherwise idle core::

    OMP_NUM_THREADS=1 python benchmarks/fetch_episode_cost.py [--episodes 40] [--repeats 5]

Prints the median per-episode time of each and their ratio (skill / bare env).
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--episodes", type=int, default=40, help="episodes per repeat (40)")
    parser.add_argument("--repeats", type=int, default=5, help="timed repeats (5)")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)

    from adverbs.skills.fetch_slide.env import ENV_ID
    from adverbs.skills.fetch_slide.skill import STEP_REACH, FetchSlideSkill
    from adverbs.skills.runtime.fetch_robot import make_gym_env

    skill = FetchSlideSkill.load()
    env = skill.policy.env
    rng = np.random.default_rng(args.seed)
    taus = skill.task_space.sample(rng, args.episodes)

    # The actions each skill episode takes, replayed on the bare env.
    actions = []
    for tau in taus:
        outcome = skill.execute(tau)
        plan = skill.policy.trajectory(outcome.info["theta"])
        gripper = outcome.info["trajectory"]["gripper"]
        a = np.zeros((env.max_steps, 4))
        a[:, :2] = (plan[1:] - gripper[:-1, :2]) / STEP_REACH
        a[:, 2] = (env.initial_gripper[2] - gripper[:-1, 2]) / STEP_REACH
        actions.append(np.clip(a, -1, 1))
    bare = make_gym_env(ENV_ID)
    bare.reset(seed=args.seed)

    def skill_run():
        for tau in taus:
            skill.execute(tau)

    def bare_run():
        for episode in actions:
            bare.reset()
            for a in episode:
                bare.step(a)

    timings = {"skill": [], "bare": []}
    for _ in range(args.repeats):
        for name, run in (("skill", skill_run), ("bare", bare_run)):
            started = time.perf_counter()
            run()
            timings[name].append((time.perf_counter() - started) / args.episodes)
    skill_cost = float(np.median(timings["skill"]))
    bare_cost = float(np.median(timings["bare"]))
    steps = env.max_steps
    print(f"episodes of {steps} steps, {args.episodes} episodes x {args.repeats} repeats (median)")
    print(f"skill episode (FetchSlideSkill.execute): {1000 * skill_cost:7.2f} ms")
    print(f"bare env (reset + {steps} x env.step):      {1000 * bare_cost:7.2f} ms")
    print(f"ratio skill / bare env:                   {skill_cost / bare_cost:7.3f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
