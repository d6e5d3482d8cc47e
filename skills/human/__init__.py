"""A person in the loop: teach a skill in words, collect labelled pairs, fit groundings on them.

- :mod:`adverbs.skills.human.teach`: ``adverbs teach``, the paper's correction loop with a person,
  its session kept (and continued) in :mod:`adverbs.skills.human.transcript`;
- :mod:`adverbs.skills.human.label`: ``adverbs label``, labelled pairs from a person, resumable,
  written through :mod:`adverbs.skills.human.label_session` (a locked label file any front end
  can append answers to), in each person's order and with the repeats of
  :mod:`adverbs.skills.human.study`;
- :mod:`adverbs.skills.human.web`: both as web pages (``--web``), one participant or a study's
  many at once;
- :mod:`adverbs.skills.human.fit`: groundings from any label file;
- :mod:`adverbs.skills.human.agreement`: ``adverbs agreement``, label files compared pair by pair;
- :mod:`adverbs.skills.human.answers`, :mod:`adverbs.skills.human.pictures`: what a person's
  lines mean, what is shown (lines are read through :mod:`adverbs.console.lines`, what is kept is
  written through :mod:`adverbs.skills.storage.journal`).
"""
