"""Collecting labelled pairs from a person (Spiegel & Konidaris 2022, §3, with people in it).

The pairs come from the seed alone: pair ``i`` is the ``i``-th draw of two task parameters
``(τ, τ')`` uniformly from the task space with ``numpy.random.default_rng(seed)``
(:func:`adverbs.skills.labels.label_file.pair_sequence`), so every person and every rerun with the
same seed sees the same pairs in the same order. Both are executed, the person sees the two
outcomes side by side and says how the second differs from the first.

The label file is the JSON Lines format of :mod:`adverbs.skills.labels.label_file` (``phrase``,
``tau``, ``tau_prime``, ``delta``, ``grammar``, ``axes``, ``pair``, ``seed``, ``labeller``,
``labelled_at``), written through :class:`~adverbs.skills.human.label_session.LabelSession`:
each label is appended and fsynced the moment it is given, so Ctrl-C or the end of input loses
nothing, and the file is locked while this runs, so a second ``adverbs label`` on it is refused
at once, naming this process (or, with ``wait``, waits for it to end and then goes on).

*Undo.* ``undo`` takes back the last answer (a withdrawal record: every reader then counts it
nowhere) and shows that pair again; each ``undo`` goes one answer further back.

*A study.* Each person sees the pairs in an order of their own and, every
:data:`~adverbs.skills.human.study.REPEAT_EVERY` labels, a pair labelled before again
(:mod:`adverbs.skills.human.study`); each answer records the seconds from showing the pair to
the answer, and each phrase the grammar refused is kept as a ``rejected`` record.

*No difference.* An empty line or ``same`` means the person sees no difference worth a word:
like the simulated labeller's ``None``, the pair gets no phrase and the next pair of the
sequence takes its place, so N labels are N phrases. The decision is kept in the file as a
record of its own kind (``{"kind": "same", "same": true, "pair": 7, ...}``), which a reader of
labelled pairs leaves out, so a rerun does not ask about that pair again. A record of any other
kind (a note a person adds, such as ``{"kind": "note", "pair": 40, "note": "skip this one"}``)
is kept and decides nothing.

*Resuming.* A rerun with the same file reads it, drops a last line that a crash cut short (a
record begun by this command; any other text without a line end is kept and the file refused,
see :mod:`adverbs.skills.storage.journal`), checks that the file is a label file of the same grammar
and seed, and goes on with the first pair of the sequence it holds no answer for, until N labels are
there.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import IO

from adverbs.console.lines import LineReader, UndecodableLineError
from adverbs.skills.core.protocols import Task
from adverbs.skills.human.answers import explain, interpret
from adverbs.skills.human.label_session import LabelSession, Shown
from adverbs.skills.human.pictures import Pictures
from adverbs.skills.labels.label_file import pair_at, pair_sequence

__all__ = ["label", "pair_sequence", "pair_at", "QUESTION", "INSTRUCTIONS", "said_undone"]

QUESTION = "How does the SECOND execution differ from the FIRST?"
INSTRUCTIONS = (
    f"{QUESTION} Answer with a phrase; an empty line or 'same' if you see no "
    f"difference; 'undo' to take back your last answer; 'quit' to stop (a rerun "
    f"goes on where you stopped)."
)


def said_undone(undone) -> str:
    """What ``LabelSession.undo`` took back, in words."""
    if undone is None:
        return "there is no answer to take back yet"
    index, repeat, phrase = undone
    said = "'same'" if phrase is None else repr(phrase)
    return f"took back your answer {said}; that pair is shown again"


def _labels(count: int) -> str:
    return f"{count} label{'' if count == 1 else 's'}"


def label(
    task: Task,
    grammar,
    n: int,
    path: str | Path,
    seed: int,
    reader: LineReader | None,
    labeller=None,
    who: str = "person",
    pictures: bool = True,
    picture_folder: str | Path | None = None,
    stdout: IO[str] | None = None,
    stderr: IO[str] | None = None,
    wait: bool = False,
    order: str | None = None,
    repeat_every: int | None = None,
    defaults: tuple[str, int] = ("seed", 0),
    hide_numbers: bool = False,
) -> tuple[str, int]:
    """Collect labels until ``path`` holds ``n`` of them (and the repeats they call for), or
    the person stops.

    Parameters
    ----------
    wait : bool
        When another process is writing ``path``, wait for it to end (saying so on
        ``stderr``) instead of raising :class:`~adverbs.skills.storage.file_lock.FileLockedError`.
    labeller : Labeller, optional
        A simulated person answering in place of ``reader`` (its ``None`` means "same").
    who : str
        Recorded in each label's ``labeller`` field; with ``order="shuffled"`` it also draws
        the order.
    order, repeat_every, defaults
        The plan of a new file (:meth:`LabelSession.open`).
    hide_numbers : bool
        Show the pictures only, no summary in numbers.

    Returns
    -------
    status : str
        ``"complete"``, ``"quit"``, ``"end of input"`` or ``"interrupted"``.
    labels : int
        How many labels the file holds now.
    """
    stdout = stdout if stdout is not None else sys.stdout
    stderr = stderr if stderr is not None else sys.stderr
    path = Path(path)

    def say(text: str = "") -> None:
        print(text, file=stdout, flush=True)

    def note(text: str) -> None:
        print(text, file=stderr, flush=True)

    with LabelSession.open(
        path,
        grammar,
        task.task_space,
        seed,
        who=who,
        order=order,
        repeat_every=repeat_every,
        block=n,
        defaults=defaults,
        wait=wait,
        waiting=note,
        hint="wait for it to end, or pass --wait",
    ) as session:
        for warning in session.warnings:
            note(f"warning: {warning}")
        return _collect(
            session,
            task,
            grammar,
            n,
            reader,
            labeller,
            pictures,
            picture_folder,
            say,
            stderr,
            hide_numbers,
        )


def _collect(
    session: LabelSession,
    task: Task,
    grammar,
    n: int,
    reader,
    labeller,
    pictures: bool,
    picture_folder,
    say,
    stderr,
    hide_numbers: bool,
) -> tuple[str, int]:
    """The labelling loop over an open session: one pair after another until ``n`` labels."""
    path = session.path
    if session.done(n):
        say(f"{path} already holds {_labels(session.labels)} (asked for {n}).")
        return "complete", session.labels
    if session.history:
        say(
            f"resuming {path}: {session.labels} of {_labels(n)} there, "
            f"{len(session.answered) - session.labels} pair(s) seen as the same."
        )
    folder = Path(picture_folder) if picture_folder else path.with_name(path.stem + "-pictures")
    drawer = Pictures(task, folder, enabled=pictures, stderr=stderr)
    skill = task.make_skill()
    if labeller is None:
        say(INSTRUCTIONS)
    status = "complete"
    try:
        while not session.done(n):
            shown = session.show()
            first, second = skill.execute(shown.tau), skill.execute(shown.tau_prime)
            if labeller is not None:
                phrase = labeller.describe(first.result, second.result)
                _record(session, shown, phrase, timed=False)
                continue
            picture = drawer.pair(first, second, f"pair-{shown.index:03d}", title=QUESTION)
            say(f"pair {shown.index} (label {min(session.labels + 1, n)} of {n}):")
            if not hide_numbers:
                say(f"  first:  {drawer.describe(first)}")
                say(f"  second: {drawer.describe(second)}")
            if picture is not None:
                say(f"  picture: {picture}")
            stop, phrase = _ask(session, shown.restarted(), grammar, reader, say)
            if stop:
                status = stop
                break
    except KeyboardInterrupt:
        status = "interrupted"
        say()
    labels = session.labels
    if status == "complete":
        say(f"{path} holds {_labels(labels)}.")
    else:
        say(
            f"stopped ({status}): {path} holds {labels} of {_labels(n)}; run the same command "
            f"again to go on."
        )
    return status, labels


def _record(session: LabelSession, shown: Shown, phrase: str | None, timed: bool) -> None:
    if timed:
        session.answer(shown, phrase)
    elif shown.repeat:
        session.add_repeat(shown.index, phrase)
    elif phrase is None:
        session.add_same(shown.index, shown.tau, shown.tau_prime)
    else:
        session.add_label(shown.index, shown.tau, shown.tau_prime, phrase)


def _ask(
    session: LabelSession, shown: Shown, grammar, reader: LineReader, say
) -> tuple[str | None, str | None]:
    """Read lines until one answers ``shown`` (recorded; ``(None, phrase or None)``), takes
    the last answer back (``("undo", None)``: the loop shows what comes next) or stops
    (``("quit" or "end of input", None)``)."""
    while True:
        try:
            text = reader.read("second vs first> ")
        except UndecodableLineError as error:
            say(f"  error: {error.message}; say it again in UTF-8")
            session.reject(
                shown,
                error.text,
                {"kind": type(error).__name__, "message": error.message, "column": error.column},
            )
            continue
        if text is None:
            return "end of input", None
        answer = interpret(text, grammar)
        if answer.kind == "quit":
            return "quit", None
        if answer.kind == "undo":
            undone = session.undo()
            say(f"  {said_undone(undone)}.")
            if undone is not None:
                return None, None
            continue
        if answer.kind == "same":
            session.answer(shown, None)
            return None, None
        if answer.kind == "help":
            say(
                f"{QUESTION} A phrase such as 'a little higher', an empty line or 'same' for "
                f"no difference, 'undo' to take back the last answer, 'quit' to stop."
            )
            continue
        if answer.kind == "good":
            say("  'good' ends a teaching session; here say how the second differs, or 'same'.")
            continue
        if answer.error is not None:
            say(explain(text, answer.error))
            session.reject(shown, text, answer.error)
            continue
        session.answer(shown, text.strip())
        return None, text.strip()
