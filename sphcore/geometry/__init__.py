"""Particle lattices at dp for the scene's shapes, and the assembly of a scene's particles."""
