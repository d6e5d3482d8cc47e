"""Bodies and searchers: the skills the language corrects, installed as ``adverbs.skills``.

The language (the rest of :mod:`adverbs`) never imports this package; its commands reach the
command line through the ``adverbs.commands`` entry points.
"""
