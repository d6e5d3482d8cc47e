"""The adverb phrase toolkit."""
