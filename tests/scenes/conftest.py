"""Fixtures of the scene tests (defined in scene_support.py)."""

from scene_support import built, media_dir, rendered

__all__ = ["built", "media_dir", "rendered"]
