"""``adverbs study init DIR --task TASK``: a study file with every key, its default and why.

The practice pairs and the known-answer checks are drawn here, once, so the researcher sees
them in the file (and can change them): pairs drawn from the study's seed (apart from the pool)
and described by the task's own simulated person without noise. A check is a pair with an
obvious difference: every axis the simulated person mentions is at the grammar's largest degree
("much higher"); a practice pair is any pair the simulated person has words for.
"""

from __future__ import annotations

import secrets
import string
from pathlib import Path

import numpy as np

from adverbs.io.atomic import write_text
from adverbs.skills.core.protocols import Task
from adverbs.skills.study.config import PLATFORMS, STUDY_FILE, StudyError

__all__ = ["write_study_file", "draw_known_answers", "study_file_text"]

CANDIDATES = 60
PRACTICE_PAIRS, CHECKS = 2, 2


def _rounded(space, tau) -> list[float]:
    return [float(v) for v in space.clip(np.round(np.asarray(tau, dtype=float), 4))]


def draw_known_answers(
    task: Task, grammar, seed: int, practice: int = PRACTICE_PAIRS, checks: int = CHECKS
) -> tuple[list, list]:
    """``(practice, checks)``: lists of ``(τ, τ', phrase)`` (see the module docstring)."""
    space = task.task_space
    skill = task.make_skill()
    labeller = task.make_labeller(0.0, np.random.default_rng([seed, 5]))
    largest = abs(grammar.parse(grammar.realise([3] + [0] * (len(grammar.axes) - 1))).raw[0])
    rng = np.random.default_rng([seed, 3])
    drawn_practice: list[tuple] = []
    drawn_checks: list[tuple] = []
    for _ in range(CANDIDATES):
        if len(drawn_practice) >= practice and len(drawn_checks) >= checks:
            break
        tau, tau_prime = _rounded(space, space.sample(rng)), _rounded(space, space.sample(rng))
        phrase = labeller.describe(skill.execute(tau).result, skill.execute(tau_prime).result)
        if phrase is None:
            continue
        raw = [abs(v) for v in grammar.parse(phrase).raw]
        obvious = all(v in (0, largest) for v in raw)
        if obvious and len(drawn_checks) < checks and phrase not in {c[2] for c in drawn_checks}:
            drawn_checks.append((tau, tau_prime, phrase))
        elif len(drawn_practice) < practice:
            drawn_practice.append((tau, tau_prime, phrase))
    return drawn_practice, drawn_checks


def _code() -> str:
    alphabet = string.ascii_uppercase + string.digits
    return "".join(secrets.choice(alphabet) for _ in range(8))


def _numbers(values) -> str:
    return "[" + ", ".join(repr(float(v)) for v in values) + "]"


def _known(table: str, answers: list, note: str) -> str:
    if not answers:
        return f'# [[{table}]]\n# tau = [...]\n# tau_prime = [...]\n# expect = "..."\n'
    blocks = []
    for tau, tau_prime, phrase in answers:
        blocks.append(
            f"[[{table}]]\n{note}tau = {_numbers(tau)}\ntau_prime = {_numbers(tau_prime)}\n"
            f'expect = "{phrase}"\n'
        )
        note = ""
    return "\n".join(blocks)


def study_file_text(task: Task, platform: str, practice: list, checks: list) -> str:
    """The commented study file of a new study."""
    participant, study, session, submit = PLATFORMS[platform]
    redirect = (
        'redirect_url = "https://app.prolific.com/submissions/complete?cc={code}"'
        if platform == "prolific"
        else '# redirect_url = "https://example.org/done?code={code}"'
    )
    names = "\n".join(
        f'{"" if value else "# "}{key} = "{value}"'
        for key, value in (
            ("participant_parameter", participant),
            ("study_parameter", study),
            ("session_parameter", session),
            ("submit_parameter", submit),
        )
    )
    return f'''# A labelling study: `adverbs study serve DIR` runs it, `adverbs study status DIR`
# shows its progress, `adverbs study export DIR --out OUT` writes its label files.
#
# The keys that decide who sees which pairs (task, seed, pairs, pairs_per_participant,
# assignment, order, repeat_every, the practice pairs and the checks, the platform) cannot
# change once a participant has joined: begin a new study in another folder instead. The
# texts, codes, limits and the redirect can change between two runs of the server.

# The task, as `adverbs tasks` lists it.
task = "{task.name}"
# The pool: pairs 0 .. pairs-1 drawn from this seed, as `adverbs label --seed` draws them.
seed = 0
pairs = 50
# How many pairs of the pool each participant answers ("same" is an answer too).
pairs_per_participant = 10
# "balanced": each new participant gets the pairs held by the fewest participants so far, so
# every pair gets about the same number of labels (50 pairs over N participants);
# "same": every participant answers pairs 0 .. pairs_per_participant-1.
assignment = "balanced"
# "shuffled": each participant sees their pairs in an order of their own; "seed": in order.
order = "shuffled"
# After every repeat_every-th label a pair labelled before is shown again, unannounced: a
# consistency check (`adverbs agreement` compares the two answers). 0: none.
repeat_every = 10
# The code a participant is given at the end (and the platform asks for).
completion_code = "{_code()}"
# The executions' numbers under the picture (the paper's crowd workers saw pictures only).
show_numbers = false
title = "Labelling study"

[completion]
# Where the finished page sends the participant, {{code}} replaced by their code; "" stays.
{redirect}
redirect_after_seconds = 5
# The code for a participant excluded by the checks below ("": the completion code).
excluded_code = ""

[platform]
# Where participants come from: "prolific", "mturk" or "link" (whoever opens the study's
# address gets a participant of their own and a private link).
name = "{platform}"
# The names of the link's parameters, as the platform sends them.
{names}

[limits]
# Participants the study takes at most; new participants from one address per minute.
max_participants = 500
joins_per_minute = 30
# A participant who stopped answering this long ago holds no pairs for the balance (they can
# still come back and finish).
abandon_after_minutes = 60
# Calls one participant's page may make: per second, and in a burst.
requests_per_second = 10
burst = 40
# Longer phrases are refused (and kept, cut to this length, as rejected attempts).
max_phrase_length = 200
# Seconds a request's head, its body and an idle connection may take.
header_timeout_seconds = 10
body_timeout_seconds = 10
keep_alive_seconds = 5

[checks]
# A participant who fails more than max_failed known-answer checks is excluded: their label
# file is exported apart, and the pairs they held are given to others. A check is passed when
# the answer moves every axis its expected phrase moves, the same way.
max_failed = 0

# Known-answer checks: pairs with an obvious difference, shown among the participant's pairs
# (evenly spread); drawn by `adverbs study init` with the task's simulated person.
{_known("checks.pair", checks, "")}
# Practice pairs, shown first (after the consent), with the phrase that fits them as feedback.
{_known("practice", practice, "")}
[text]
# Shown before anything else; the participant agrees or not. Replace it with the text your
# ethics board approved.
consent = """
You are invited to a study of how people describe a robot's movements in words. You will see
pairs of pictures of a robot's skill and say in a few words how the second differs from the
first. It takes about 10 minutes. Your answers are kept under a study code, with the id your
platform gives you, and used for research only. You may stop at any time by closing the page.
"""
# The instructions shown with the consent ("": the standard ones).
instructions = ""
# Shown with the completion code ("": a standard thank-you).
thanks = ""
'''


def write_study_file(folder: str | Path, task: Task, grammar, platform: str = "prolific") -> Path:
    """Write ``folder/study.toml`` for a new study (the folder is made).

    Raises
    ------
    StudyError
        ``folder`` holds a study file already (it is never overwritten).
    """
    path = Path(folder) / STUDY_FILE
    if path.exists():
        raise StudyError(f"{path} exists already; a study file is never overwritten")
    practice, checks = draw_known_answers(task, grammar, 0)
    path.parent.mkdir(parents=True, exist_ok=True)
    write_text(path, study_file_text(task, platform, practice, checks))
    return path
