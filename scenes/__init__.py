"""Manim Community scenes for the collision lessons."""
