"""Labelled pairs ``(l, τ, τ', δτ)``: which pairs a seed draws, how a simulated person words a
difference, label files, and fitting a grounding on them."""
