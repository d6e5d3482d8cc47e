"""Grammar files (``*.ccg``): reading them with their includes, and assembling one skill's
lexicon from the shared core, the skill's axes and extra files."""
