"""Grammar files shipped with adverbs: the shared core and one file per skill."""
