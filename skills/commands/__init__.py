"""The sub-commands that :mod:`adverbs.skills` adds to the ``adverbs`` command line through the
``adverbs.commands`` entry points: ``experiment``, ``build-skill``, ``teach``, ``fit``,
``agreement``, ``label``, ``study`` and ``tasks``. Nothing else in :mod:`adverbs.skills` imports
the command line."""
