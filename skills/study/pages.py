"""What a participant's page shows, as the JSON its script renders.

``screen`` is one of ``consent`` (the consent text and the instructions, with "I agree" and "I
do not agree"), ``declined``, ``practice`` or ``pair`` (the picture, the question, the progress,
Same and Undo), and ``done`` (the completion code, the redirect or MTurk's submit form). The
page puts every text it is given into the page as text, never as markup.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from adverbs.skills.human.label import QUESTION
from adverbs.skills.study.config import StudyConfig
from adverbs.skills.study.pictures import Shelf
from adverbs.skills.study.plan import PAIR, PRACTICE

__all__ = ["page_state", "INSTRUCTIONS"]

INSTRUCTIONS = (
    "Each picture shows two executions of a robot's skill, the first on the left and the "
    "second on the right. Say in a few words how the second differs from the first, with the "
    "words shown under the picture, such as 'a little higher' or 'much more to the left and "
    "lower', and press Enter. Press Same when you see no difference worth a word, and Undo to "
    "take back your last answer. The first pairs are practice."
)


def page_state(
    config: StudyConfig,
    grammar,
    shelf: Shelf,
    progress,
    address: Callable[[str], str],
    message: str = "",
) -> dict:
    """The page of ``progress`` (a :class:`~adverbs.skills.study.participants.Progress`);
    ``address(digest)`` is the address of a picture for this participant."""
    row, item = progress.row, progress.item
    pairs_answered = sum(1 for s in progress.standing if s.item.kind == PAIR)
    state: dict[str, Any] = {
        "title": config.title,
        "shown": row["version"],
        "question": QUESTION,
        "instructions": config.instructions or INSTRUCTIONS,
        "poles": [list(pair) for pair in grammar.poles.values()],
        "progress": {"answered": pairs_answered, "of": config.pairs_per_participant},
        "can_undo": bool(progress.standing) and item is not None,
        "message": message,
    }
    if row["consent"] is None:
        return {**state, "screen": "consent", "consent": config.consent}
    if row["consent"] == "declined":
        return {
            **state,
            "screen": "declined",
            "message": "You did not agree to take part, so nothing of yours is kept but that. "
            "You can close this page (on a platform, return the study there).",
        }
    if item is None:
        return {**state, "screen": "done", "can_undo": False, "done": _done(config, row)}
    name = item.picture
    state.update(
        screen="practice" if item.kind == PRACTICE else "pair",
        picture=None if (digest := shelf.drawn(name)) is None else address(digest),
        summaries=shelf.summaries.get(name) if config.show_numbers else None,
    )
    if item.kind == PRACTICE:
        state["practice"] = {"number": item.number + 1, "of": len(config.practice)}
    return state


def _done(config: StudyConfig, row) -> dict[str, Any]:
    code = config.code_for(bool(row["excluded"]))
    done: dict[str, Any] = {
        "code": code,
        "thanks": config.thanks or "Thank you: every answer of yours is saved.",
        "redirect": config.redirect_for(code),
        "after": config.redirect_after_seconds,
        "mturk": None,
    }
    if config.platform.name == "mturk" and row["submit_to"]:
        done["mturk"] = {
            "action": f"{row['submit_to']}/mturk/externalSubmit",
            "assignmentId": row["session_id"],
        }
    return done
