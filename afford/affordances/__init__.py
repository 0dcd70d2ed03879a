"""Affordances: the two samplers the methods differ in, and how the learned ones are learned."""
