"""Writing a recorded episode as an animation (GIF through Pillow, MP4 through ffmpeg) or as a still strip
of its key moments (PNG/SVG), with matplotlib. The same recording gives the same bytes on every run:
no dates or random ids in the files, frames chosen by rule."""

from __future__ import annotations

import math
import os
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from kat.replay.draw import FieldPainter, field_figure
from kat.replay.record import Recording

ANIMATION_FORMATS = (".gif", ".mp4")
STILL_FORMATS = (".png", ".svg")
# ffmpeg without encoder/version tags or timestamps, so equal frames give equal files
_FFMPEG_BITEXACT = ["-fflags", "+bitexact", "-flags:v", "+bitexact", "-map_metadata", "-1",
                    "-pix_fmt", "yuv420p"]


def _suffix(path: str | Path, allowed: tuple[str, ...], what: str) -> str:
    suffix = Path(path).suffix.lower()
    if suffix not in allowed:
        raise ValueError(f"{what} {path}: the file name must end in one of {', '.join(allowed)}")
    return suffix


def check_animation_path(path: str | Path) -> str:
    """The animation format of ``path`` (.gif or .mp4); a clear error when it cannot be written here."""
    suffix = _suffix(path, ANIMATION_FORMATS, "animation")
    if suffix == ".mp4":
        from matplotlib import animation

        if not animation.writers.is_available("ffmpeg"):
            raise ValueError(f"{path}: MP4 needs ffmpeg on PATH (not found); write a .gif instead")
    return suffix


def check_still_path(path: str | Path) -> str:
    return _suffix(path, STILL_FORMATS, "frames")


@contextmanager
def _atomic(path: str | Path) -> Iterator[Path]:
    """A temporary file with the same suffix beside ``path``, renamed over it on success."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.stem}.", suffix=path.suffix, dir=path.parent)
    os.close(fd)
    try:
        yield Path(tmp)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def frame_cycles(hold_cycles: int, max_frames: int) -> np.ndarray:
    """The cycles an animation shows: every s-th cycle (s as small as ``max_frames`` allows), always the
    last."""
    if max_frames < 2:
        raise ValueError(f"max_frames must be at least 2, got {max_frames}")
    stride = max(1, math.ceil((hold_cycles + 1) / (max_frames - 1)))
    cycles = np.arange(0, hold_cycles + 1, stride)
    return cycles if cycles[-1] == hold_cycles else np.append(cycles, hold_cycles)


def _end_note(rec: Recording) -> str:
    return f"{rec.end_reason.replace('_', ' ')}\nheld {rec.hold_cycles / 10.0:.1f} s"


def _show(painter: FieldPainter, rec: Recording, cycle: int) -> None:
    holder, pass_pair = rec.moment(cycle)
    note = _end_note(rec) if cycle == rec.last_cycle else ""
    painter.update(rec.trace[cycle], cycle, holder, pass_pair, note)


def write_animation(rec: Recording, path: str | Path, fps: int = 10, max_frames: int = 150,
                    dpi: int = 64) -> Path:
    """Write the episode as a GIF or MP4 of at most ``max_frames`` frames (then 1 s on the last frame);
    at ``fps`` 10 and one frame per cycle it plays in real time."""
    from matplotlib import animation

    suffix = check_animation_path(path)
    fig, painter = field_figure(rec.task.keepers, rec.task.takers, rec.params.half_width,
                                title=f"{rec.task.name}  {rec.label}")
    cycles = frame_cycles(rec.last_cycle, max_frames)
    if suffix == ".gif":
        writer = animation.PillowWriter(fps=fps)
    else:
        writer = animation.FFMpegWriter(fps=fps, codec="libx264", extra_args=_FFMPEG_BITEXACT)
    with _atomic(path) as tmp, writer.saving(fig, str(tmp), dpi):
        for cycle in cycles:
            _show(painter, rec, int(cycle))
            writer.grab_frame()
        for _ in range(fps):  # a second's pause on the end
            writer.grab_frame()
    return Path(path)


def key_moments(rec: Recording, panels: int) -> list[int]:
    """Cycles of a still strip: the first decision, passes spread over the episode (holds when there are
    too few passes), and the end."""
    if panels < 2:
        raise ValueError(f"panels must be at least 2, got {panels}")
    cycles = rec.decision_cycle
    passes = cycles[rec.decision_action > 0]
    middle = passes if len(passes) >= panels - 2 else cycles[1:]
    picks = []
    if len(middle) and panels > 2:
        picks = [int(middle[i]) for i in np.unique(np.linspace(0, len(middle) - 1, panels - 2).round()
                                                   .astype(int))]
    first = [int(cycles[0])] if len(cycles) else [0]
    return sorted(set(first + picks + [rec.last_cycle]))


def _caption(rec: Recording, cycle: int) -> str:
    if cycle == rec.last_cycle:
        return rec.end_reason.replace("_", " ")
    d = int(np.searchsorted(rec.decision_cycle, cycle, side="right")) - 1
    if d < 0 or rec.decision_cycle[d] != cycle:
        return ""
    holder, receiver = int(rec.decision_holder[d]), int(rec.decision_receiver[d])
    return f"#{holder + 1} holds" if receiver < 0 else f"#{holder + 1} passes to #{receiver + 1}"


def write_frames(rec: Recording, path: str | Path, panels: int = 6, dpi: int = 100) -> Path:
    """Write a still strip of the episode's key moments (:func:`key_moments`) as PNG or SVG."""
    import matplotlib
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    suffix = check_still_path(path)
    moments = key_moments(rec, panels)
    width = 2.3
    fig = Figure(figsize=(width * len(moments), width * 1.08 + 0.3), dpi=dpi)
    FigureCanvasAgg(fig)
    fig.suptitle(f"{rec.task.name}  {rec.label}  (seed {rec.seed}, episode {rec.episode})", fontsize=8)
    for i, cycle in enumerate(moments):
        ax = fig.add_axes((i / len(moments), 0.0, 1.0 / len(moments), 0.9))
        painter = FieldPainter(ax, rec.task.keepers, rec.task.takers, rec.params.half_width,
                               title=_caption(rec, cycle), fontsize=6.0)
        holder, pass_pair = rec.moment(cycle)
        painter.update(rec.trace[cycle], cycle, holder, pass_pair)
    metadata = {"Date": None} if suffix == ".svg" else {"Software": None}
    with matplotlib.rc_context({"svg.hashsalt": "kat-replay"}), _atomic(path) as tmp:
        fig.savefig(tmp, format=suffix[1:], metadata=metadata)
    return Path(path)
