"""Physics of collisions on a line: the tested core behind every lesson video."""
