"""Drawing one keepaway moment with matplotlib: the field, keepers (numbered), takers, the ball, the keeper
with the ball, the pass in flight and the clock. One :class:`FieldPainter` is reused for every frame."""

from __future__ import annotations

import numpy as np

KEEPER_COLOUR = "#1f5fbf"
TAKER_COLOUR = "#c8102e"
HOLDER_COLOUR = "#ffd400"
PASS_COLOUR = "#ffd400"
FIELD_COLOUR = "#3d8b3d"
PLAYER_RADIUS = 0.55  # m, drawn (the simulated body is 0.3 m)
BALL_RADIUS = 0.3


class FieldPainter:
    """The artists of one keepaway field in the matplotlib axes ``ax``; :meth:`update` moves them."""

    def __init__(self, ax, keepers: int, takers: int, half_width: float = 10.0, title: str = "",
                 fontsize: float = 7.0) -> None:
        from matplotlib.patches import Circle, Rectangle

        self.keepers, self.takers, self.half = keepers, takers, half_width
        self.ax = ax
        margin = 1.5
        ax.set_xlim(-half_width - margin, half_width + margin)
        ax.set_ylim(-half_width - margin, half_width + margin + 2.0)  # a band above the field for text
        ax.set_aspect("equal")
        ax.set_axis_off()
        ax.add_patch(Rectangle((-half_width - margin, -half_width - margin), 2 * (half_width + margin),
                               2 * (half_width + margin) + 2.0, color="#2f6f2f", zorder=0))
        ax.add_patch(Rectangle((-half_width, -half_width), 2 * half_width, 2 * half_width,
                               facecolor=FIELD_COLOUR, edgecolor="white", linewidth=1.5, zorder=1))
        (self.pass_line,) = ax.plot([], [], linestyle="--", color=PASS_COLOUR, linewidth=1.5, zorder=2)
        self.holder_ring = Circle((0, 0), PLAYER_RADIUS + 0.35, facecolor="none", edgecolor=HOLDER_COLOUR,
                                  linewidth=2.0, zorder=3, visible=False)
        ax.add_patch(self.holder_ring)
        self.players = []
        self.labels = []
        for i in range(keepers + takers):
            keeper = i < keepers
            circle = Circle((0, 0), PLAYER_RADIUS, facecolor=KEEPER_COLOUR if keeper else TAKER_COLOUR,
                            edgecolor="white", linewidth=0.8, zorder=4)
            ax.add_patch(circle)
            self.players.append(circle)
            self.labels.append(ax.text(0, 0, str(i + 1) if keeper else "", color="white",
                                       fontsize=fontsize * 0.8, ha="center", va="center", zorder=5))
        self.ball = Circle((0, 0), BALL_RADIUS, facecolor="white", edgecolor="black", linewidth=0.8,
                           zorder=6)
        ax.add_patch(self.ball)
        top = half_width + margin + 1.0
        self.title = ax.text(-half_width - margin + 0.3, top, title, color="white", fontsize=fontsize,
                             va="center", ha="left")
        self.clock = ax.text(half_width + margin - 0.3, top, "", color="white", fontsize=fontsize + 1,
                             va="center", ha="right", family="monospace")
        self.note = ax.text(0, 0, "", color="white", fontsize=fontsize + 4, ha="center", va="center",
                            zorder=7, fontweight="bold")

    def update(self, world: np.ndarray, cycle: int, holder: int = -1,
               pass_pair: tuple[int, int] | None = None, note: str = "") -> None:
        """Show the world array ``world`` (players then ball; x, y first) at ``cycle``; ``holder`` gets a
        ring, ``pass_pair`` (kicker, receiver) a dashed line, ``note`` (e.g. "turnover") a banner."""
        for i, circle in enumerate(self.players):
            circle.center = (world[i, 0], world[i, 1])
            self.labels[i].set_position((world[i, 0], world[i, 1]))
        n = self.keepers + self.takers
        self.ball.center = (world[n, 0], world[n, 1])
        self.holder_ring.set_visible(holder >= 0)
        if holder >= 0:
            self.holder_ring.center = (world[holder, 0], world[holder, 1])
        if pass_pair is not None:
            a, b = pass_pair
            self.pass_line.set_data([world[n, 0], world[b, 0]], [world[n, 1], world[b, 1]])
        else:
            self.pass_line.set_data([], [])
        self.clock.set_text(f"{cycle / 10.0:6.1f} s")
        self.note.set_text(note)



def field_figure(keepers: int, takers: int, half_width: float = 10.0, title: str = "",
                 size_inches: float = 4.0, dpi: int = 64):
    """A figure holding one field: (figure, painter); the figure has its own Agg canvas (no pyplot)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(size_inches, size_inches * 1.08), dpi=dpi)
    FigureCanvasAgg(fig)
    ax = fig.add_axes((0.0, 0.0, 1.0, 1.0))
    return fig, FieldPainter(ax, keepers, takers, half_width, title)


def figure_rgb(fig) -> np.ndarray:
    """The figure's current picture as an (H, W, 3) uint8 array."""
    fig.canvas.draw()
    return np.asarray(fig.canvas.buffer_rgba())[..., :3].copy()
