"""A labelling study that people join from their own computers: ``adverbs study``.

A study is a folder: its study file ``study.toml`` (:mod:`~adverbs.skills.study.config`, written
with commented defaults by :mod:`~adverbs.skills.study.init`), its store ``study.sqlite3``
(:mod:`~adverbs.skills.study.store`: participants, assignments, every answer and rejected
attempt, in SQLite's write-ahead-log mode) and its pictures, drawn once
(:mod:`~adverbs.skills.study.pictures`).

- :mod:`~adverbs.skills.study.plan`: which pairs a participant gets (balanced across
  participants) and what they are shown next (practice, pairs, known-answer checks, repeats);
- :mod:`~adverbs.skills.study.platforms`: the participant ids a platform's link carries
  (Prolific, MTurk, or a private link of one's own);
- :mod:`~adverbs.skills.study.participants`: joining, answering and undoing, one store
  transaction each;
- :mod:`~adverbs.skills.study.app` and :mod:`~adverbs.skills.study.server`: the pages and calls
  as an ASGI application (Starlette) on uvicorn, with its limits;
- :mod:`~adverbs.skills.study.status` and :mod:`~adverbs.skills.study.export`: the researcher's
  view of the progress, and the label files (through the project's label-file writer) and CSV
  tables a study ends with.
"""
