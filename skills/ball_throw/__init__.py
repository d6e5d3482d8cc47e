"""The Ball-Throw skill (Spiegel & Konidaris 2022, section 4.1): throw a ball so that it meets
a wall at a chosen height and time.

Importing this package registers the Gymnasium environment ``adverbs/BallThrow-v0``.
"""

from __future__ import annotations

from adverbs.skills.ball_throw.skill import TASK_SPACE, BallThrowSkill, launch_velocity

__all__ = ["TASK_SPACE", "BallThrowSkill", "launch_velocity", "ENV_ID", "register_env"]

ENV_ID = "adverbs/BallThrow-v0"
"""The Gymnasium id of the Ball-Throw environment."""


def register_env() -> None:
    """Register ``adverbs/BallThrow-v0`` with Gymnasium (once)."""
    try:
        import gymnasium
    except ImportError:
        return
    if ENV_ID not in gymnasium.registry:
        gymnasium.register(id=ENV_ID, entry_point="adverbs.skills.ball_throw.env:BallThrowEnv")


register_env()
