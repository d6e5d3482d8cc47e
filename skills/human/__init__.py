"""A person in the loop: teach a skill in words, collect labelled pairs, fit groundings on them.

- :mod:`skills.human.teach`: ``adverbs teach``, the paper's correction loop with a person;
- :mod:`skills.human.label`: ``adverbs label``, labelled pairs from a person, resumable;
- :mod:`skills.human.fit`: groundings from any label file;
- :mod:`skills.human.agreement`: ``adverbs agreement``, label files compared pair by pair;
- :mod:`skills.human.prompt`, :mod:`skills.human.answers`, :mod:`skills.human.pictures`:
  reading lines, what they mean, what is shown (what is kept: :mod:`skills.journal`).
"""
