"""A rendered cell as a PNG: the picture, each labelled object named in the margin beside it with
a leader line to it, labels never over one another, and a title and caption.

Labels go to the margin on their object's side, sorted top to bottom and spaced at least a line
apart, so that no two collide and each has its own line. Needs the `plot` extra (matplotlib)
besides the `sim` extra that renders.
"""

from __future__ import annotations

from collections.abc import Sequence

from kitcomp.execution.physics.mjcf import GHOST
from kitcomp.execution.physics.render import Picture, View, render
from kitcomp.model.knowledge import Knowledge
from kitcomp.model.scene import Scene, SceneObject
from kitcomp.perception.plot import figure_png
from kitcomp.resources import optional_import

#: Height of a label line, as a share of the picture's height.
LINE = 0.045


def spread(wanted: Sequence[float], gap: float, low: float = 0.0, high: float = 1.0) -> list[float]:
    """Positions as near `wanted` (sorted) as they can be while at least `gap` apart and within
    [low, high]: pushed down in order, then back up from the bottom where they ran over."""
    out: list[float] = []
    for w in wanted:
        out.append(max(w, low, out[-1] + gap if out else low))
    for i in range(len(out) - 1, -1, -1):
        ceiling = high if i == len(out) - 1 else out[i + 1] - gap
        out[i] = min(out[i], ceiling)
    return out


def _placements(anchors: dict[str, tuple[float, float]], width: float,
                height: float) -> list[tuple[str, float, float, str]]:
    """(label, anchor x, label y, side) for every anchor: left or right margin by the side of
    the picture it is on; y in pixels, spread so that labels do not collide."""
    out = []
    for side in ("left", "right"):
        names = sorted((n for n, (x, _) in anchors.items() if (x < width / 2) == (side == "left")),
                       key=lambda n: (anchors[n][1], n))
        ys = spread([anchors[n][1] / height for n in names], LINE, LINE, 1.0 - LINE)
        out += [(n, anchors[n][0], y * height, side) for n, y in zip(names, ys, strict=True)]
    return out


def picture_png(picture: Picture, title: str = "", caption: str = "") -> bytes:
    """The PNG bytes of `picture` with its labels (see the module docstring)."""
    matplotlib = optional_import("matplotlib", "plot", "a 3-D picture")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    height, width = picture.image.shape[:2]
    margin = 0.28 * width
    fig = plt.figure(figsize=((width + 2 * margin) / 100.0, height / 100.0 + 0.9), dpi=100)
    ax = fig.add_axes((0.0, 0.6 / (height / 100.0 + 0.9), 1.0, height / (height + 90.0)))
    ax.imshow(picture.image, extent=(0, width, height, 0))
    ax.set_xlim(-margin, width + margin)
    ax.set_ylim(height, 0)
    ax.axis("off")
    for name, x, y, side in _placements(picture.anchors, width, height):
        ax_y = picture.anchors[name][1]
        text_x = -margin * 0.05 if side == "left" else width + margin * 0.05
        label = ("where " + name[len(GHOST):] + " should be") if name.startswith(GHOST) else name
        ax.annotate(label, xy=(x, ax_y), xytext=(text_x, y), fontsize=10,
                    ha="right" if side == "left" else "left", va="center",
                    arrowprops={"arrowstyle": "-", "color": "0.25", "linewidth": 0.8})
    if title:
        fig.suptitle(title, fontsize=12, x=0.01, ha="left")
    if caption:
        fig.text(0.01, 0.01, caption, fontsize=9, ha="left", va="bottom")
    return figure_png(fig)


def cell_png(scene: Scene, knowledge: Knowledge, *, highlight: Sequence[str] = (),
             ghosts: Sequence[SceneObject] = (), title: str = "", caption: str = "",
             view: View | None = None, size: tuple[int, int] = (1200, 800)) -> bytes:
    """A labelled 3-D picture of `scene` as PNG bytes: the `highlight`ed objects in colour and
    named, `ghosts` (where objects should have been) translucent and named. For a report:
    NoRenderer (no OpenGL) or MissingExtra (no mujoco, no matplotlib) say why there is none."""
    shot = render(scene, knowledge, highlight=highlight, ghosts=ghosts, view=view, size=size)
    return picture_png(shot, title, caption)
