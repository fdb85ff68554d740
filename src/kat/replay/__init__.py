"""Watching episodes: record one (:func:`record_episode`), write it as an animation
(:func:`write_animation`: GIF, MP4) or a still strip of its key moments (:func:`write_frames`: PNG, SVG).
The command is ``kat replay``."""

from kat.replay.record import Recording, record_episode
from kat.replay.render import write_animation, write_frames

__all__ = ["Recording", "record_episode", "write_animation", "write_frames"]
