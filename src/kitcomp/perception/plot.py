"""Pictures of a checked scene: a top view and a side view, drawn to scale.

Both views are orthographic (top: x-y, side: x-z), in metres, with equal scales, so a gap is
as long as it is. Boxes and meshes are drawn as the bounds the checks use, cylinders as circles
seen from above and rectangles from the side. The objects of the checked predicates are
coloured (red: a failed check, green: a check that holds); the view is framed on them. Every
object a view shows is named in a label column at its left or right (perception/labels.py: no
two labels overlap, each has its own leader line, no two leaders cross); where a crowd outnumbers
the lines, the objects of failed checks are named first, and the caption says how many are not.
The caption names each failed predicate and the measured gap that failed it, and the gap is
drawn as a dimension line where the view shows its axis.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Any

from kitcomp.model.scene import Scene, SceneObject
from kitcomp.perception.checks import Check
from kitcomp.perception.explain import Explanation
from kitcomp.perception.labels import Columns, Label, Outline, place

FAILED, HELD, OTHER = "#d62728", "#2ca02c", "#7f7f7f"
#: The names of other objects (darker than their outlines, to be read) and the label columns.
LABEL_GREY, COLUMN = "#555555", "#f4f4f4"
#: Labels: font size (points), white box around the text (font sizes), and the pixels between a
#: label column and the drawing, where the leaders start.
LABEL_POINTS, LABEL_PAD, LEAD = 8, 0.15, 8.0
#: The two views: title and the world axes drawn across and up.
VIEWS = (("top view (looking down -z)", 0, 1), ("side view (looking along +y)", 0, 2))
AXES = "xyz"


def _colours(scene: Scene, checks: Sequence[Check]) -> dict[str, str]:
    colour = {name: OTHER for name in scene.names}
    for c in checks:
        if c.holds is not None and c.ok:
            for a in c.args:
                colour[a] = HELD
    for c in checks:
        if c.holds is not None and not c.ok:
            for a in c.args:
                colour[a] = FAILED
    return colour


def failing_gaps(node: Explanation | None) -> Iterator[Explanation]:
    """The axis tests that failed in an explanation tree, deepest first, with their gaps."""
    if node is None:
        return
    for child in node.children:
        yield from failing_gaps(child)
    if not node.holds and node.actual and node.gap is not None:
        yield node


def caption(checks: Sequence[Check]) -> str:
    """One line per failed check: the predicate, what was expected, the gap that failed it."""
    lines = []
    for c in checks:
        if c.holds is None or c.ok:
            continue
        atom = c.atom.text()
        why = next(failing_gaps(c.detail), None)
        measured = f" — {why.relation}({', '.join(why.pair)}): {why.actual}" if why else ""
        lines.append(f"FAILED {atom}: expected {'true' if c.expected else 'false'}{measured}")
    return "\n".join(lines) or "every checked predicate holds as expected"


def _frame(scene: Scene, colour: dict[str, str]) -> tuple[list[float], list[float]]:
    """Bounds to show: the coloured objects with a margin (the whole scene if none is)."""
    chosen = [o for o in scene.objects if colour[o.name] != OTHER] or list(scene.objects)
    lo = [min(o.lo[k] for o in chosen) for k in range(3)]
    hi = [max(o.hi[k] for o in chosen) for k in range(3)]
    margin = 0.06 * max(h - low for low, h in zip(lo, hi, strict=True)) + 0.02
    return [v - margin for v in lo], [v + margin for v in hi]


def _round(obj: SceneObject, up: int) -> bool:
    return obj.shape == "cylinder" and up == 1  # a vertical cylinder seen from above


def _patch(obj: SceneObject, across: int, up: int, colour: str) -> Any:
    from matplotlib.patches import Circle, Rectangle

    x0, x1, y0, y1 = obj.lo[across], obj.hi[across], obj.lo[up], obj.hi[up]
    mine = colour != OTHER
    style: dict[str, Any] = {"facecolor": colour, "alpha": 0.35 if mine else 0.08,
                             "edgecolor": colour, "linewidth": 1.8 if mine else 0.6,
                             "linestyle": "--" if obj.shape == "mesh" else "-",
                             "gid": f"object:{obj.name}"}
    if _round(obj, up):
        return Circle(((x0 + x1) / 2, (y0 + y1) / 2), min(x1 - x0, y1 - y0) / 2, **style)
    return Rectangle((x0, y0), x1 - x0, y1 - y0, **style)


def _dimension(ax: Any, scene: Scene, gap: Explanation, across: int, up: int) -> None:
    """The failing gap as a double arrow between the two objects, with its length."""
    axis = AXES.index(gap.actual.split(":")[0].strip())
    if axis not in (across, up) or not all(scene.has(n) for n in gap.pair):
        return
    a, b = (scene.get(n) for n in gap.pair)
    first, second = (a, b) if a.hi[axis] <= b.lo[axis] else (b, a)
    start, end = first.hi[axis], second.lo[axis]
    other = up if axis == across else across
    mid = (max(a.lo[other], b.lo[other]) + min(a.hi[other], b.hi[other])) / 2
    points = ((start, mid), (end, mid)) if axis == across else ((mid, start), (mid, end))
    ax.annotate("", points[1], xytext=points[0],
                arrowprops={"arrowstyle": "<->", "color": "black", "lw": 1.2})
    label = f"{abs(gap.gap or 0.0):.3f} m"
    centre = ((points[0][0] + points[1][0]) / 2, (points[0][1] + points[1][1]) / 2)
    ax.annotate(label, centre, xytext=(0, 6), textcoords="offset points", ha="center",
                fontsize=9, fontweight="bold", zorder=4,  # over the labels' leaders
                bbox={"boxstyle": "square,pad=0.1", "facecolor": "white", "edgecolor": "none",
                      "alpha": 0.7})


def _view(ax: Any, scene: Scene, colour: dict[str, str], gaps: list[Explanation],
          view: tuple[str, int, int], frame: tuple[list[float], list[float]]) -> list[Any]:
    """Draw a view's objects and gaps (on the frame, to be widened for the labels); its patches."""
    title, across, up = view
    lo, hi = frame
    objs = sorted(scene.objects, key=lambda o: -((o.hi[across] - o.lo[across])
                                                  * (o.hi[up] - o.lo[up])))
    patches = [_patch(obj, across, up, colour[obj.name]) for obj in objs]
    for patch in patches:  # the largest at the back, so a table does not hide what stands on it
        ax.add_artist(patch)  # not add_patch: the limits are set, not fitted to 1,000 patches
    for gap in gaps:
        _dimension(ax, scene, gap, across, up)
    ax.set_xlim(lo[across], hi[across])
    ax.set_ylim(lo[up], hi[up])
    ax.set_xlabel(f"{AXES[across]} (m)")
    ax.set_ylabel(f"{AXES[up]} (m)")
    ax.set_title(title, fontsize=10)
    ax.grid(True, linewidth=0.3, alpha=0.5)
    return patches


@dataclass(frozen=True)
class _Sheet:
    """A view's pixels: `width` by `height`, `scale` pixels a metre, `origin` the world point at
    its lower left; the objects are drawn between the label columns, `column` pixels wide."""

    width: float
    height: float
    column: float
    scale: float
    origin: tuple[float, float]

    @staticmethod
    def of(box: Any, frame: tuple[list[float], list[float]], across: int, up: int,
           column: float) -> _Sheet:
        """The largest scale at which the frame fits between the columns, centred on it; the
        columns take at most 70 % of the width."""
        lo, hi = frame
        inner = max(box.width - 2 * column, 0.3 * box.width)
        scale = min(inner / (hi[across] - lo[across]), box.height / (hi[up] - lo[up]))
        centre = ((lo[across] + hi[across]) / 2, (lo[up] + hi[up]) / 2)
        return _Sheet(box.width, box.height, (box.width - inner) / 2, scale,
                      (centre[0] - box.width / 2 / scale, centre[1] - box.height / 2 / scale))

    def world(self, p: tuple[float, float]) -> tuple[float, float]:
        return self.origin[0] + p[0] / self.scale, self.origin[1] + p[1] / self.scale

    @cached_property
    def drawing(self) -> tuple[float, float, float, float]:
        """The world rectangle the objects are drawn in: x0, y0, x1, y1."""
        (x0, y0), (x1, y1) = self.world((self.column, 0)), self.world((self.width - self.column,
                                                                        self.height))
        return x0, y0, x1, y1

    def outline(self, obj: SceneObject, across: int, up: int) -> Outline | None:
        """The object's rectangle in pixels, clipped to the drawing; None when not in it."""
        x0, y0, x1, y1 = self.drawing
        lo = max(obj.lo[across], x0), max(obj.lo[up], y0)
        hi = min(obj.hi[across], x1), min(obj.hi[up], y1)
        if lo[0] >= hi[0] or lo[1] >= hi[1]:
            return None
        whole = lo == (obj.lo[across], obj.lo[up]) and hi == (obj.hi[across], obj.hi[up])
        (a, b), (c, d) = ((self.scale * (v - o) for v, o in zip(p, self.origin, strict=True))
                          for p in (lo, hi))
        return Outline(obj.name, a, b, c, d, whole and _round(obj, up))


class _Measure:
    """Label sizes in pixels, from the figure's renderer."""

    def __init__(self, fig: Any) -> None:
        from matplotlib.font_manager import FontProperties

        self.renderer = fig.canvas.get_renderer()
        self.font = FontProperties(size=LABEL_POINTS)
        self.pad = float(LABEL_PAD * LABEL_POINTS * fig.dpi / 72)
        probe = fig.text(0, 0, "lp", fontsize=LABEL_POINTS)
        self.line = float(probe.get_window_extent(self.renderer).height) + 2 * self.pad + 2
        probe.remove()
        self.base = LEAD + 2 * self.pad + 2  # a column's width beside its longest name
        self.widths: dict[str, float] = {}

    def column(self, names: Iterator[str]) -> float:
        """The width of a label column holding these names."""
        return self.base + max((self.width(n) for n in names), default=0.0)

    def fitted(self, name: str, room: float) -> str:
        """The name, or where it is wider than `room` (a column kept to 30 % of the view),
        its two ends around an ellipsis."""
        keep = len(name)
        text = name
        while keep > 2 and self.width(text) > room:
            keep -= 1
            text = f"{name[:(keep + 1) // 2]}…{name[len(name) - keep // 2:]}"
        return text

    def width(self, name: str) -> float:
        if name not in self.widths:
            w, _, _ = self.renderer.get_text_width_height_descent(name, self.font, ismath=False)
            self.widths[name] = float(w)
        return self.widths[name]


def _fit(box: Any, measure: _Measure, scene: Scene, frame: tuple[list[float], list[float]],
         view: tuple[str, int, int]) -> tuple[_Sheet, list[tuple[SceneObject, Outline]]]:
    """The view with the narrowest label columns (to a pixel) that hold the name of every object
    it then shows, and those objects. A column as wide as the scene's longest name always does;
    narrower ones are tried by bisection (a narrower column can show more or fewer objects)."""
    _, across, up = view

    def layout(column: float) -> tuple[_Sheet, list[tuple[SceneObject, Outline]]]:
        sheet = _Sheet.of(box, frame, across, up, column)
        return sheet, [(o, out) for o in scene.objects if (out := sheet.outline(o, across, up))]

    low, high = measure.base, measure.column(o.name for o in scene.objects)
    best = layout(high)
    while high - low > 1:
        middle = (low + high) / 2
        tried = layout(middle)
        if measure.column(o.name for o, _ in tried[1]) <= middle:
            high, best = middle, tried
        else:
            low = middle
    return best


def _label_view(ax: Any, measure: _Measure, scene: Scene, colour: dict[str, str],
                view: tuple[str, int, int], frame: tuple[list[float], list[float]],
                patches: list[Any]) -> tuple[int, int]:
    """Widen the view for a label column at each side, label what it shows (the objects of
    failed checks first, then of checks that hold, then the rest, larger first), and say how
    many objects it shows and how many of them got a label."""
    from matplotlib.transforms import Bbox, TransformedBbox

    sheet, shown = _fit(ax.bbox, measure, scene, frame, view)
    rank = {FAILED: 0, HELD: 1, OTHER: 2}
    shown.sort(key=lambda s: (rank[colour[s[0].name]], -round(s[1].area), _natural(s[0].name)))
    x0, y0, x1, y1 = sheet.drawing
    ax.set_xlim(sheet.origin[0], sheet.world((sheet.width, 0))[0])
    ax.set_ylim(sheet.origin[1], sheet.world((0, sheet.height))[1])
    ax.set_aspect("equal", adjustable="datalim")  # the limits already are
    _columns_drawn(ax, sheet, (x0, y0, x1, y1))
    clip = TransformedBbox(Bbox([[x0, y0], [x1, y1]]), ax.transData)
    for patch in patches:
        patch.set_clip_box(clip)
    columns = Columns(sheet.column - LEAD, sheet.width - sheet.column + LEAD, measure.line / 2 + 1,
                      sheet.height - measure.line / 2 - 1, measure.line)
    labels = place([out for _, out in shown], columns)
    for label in labels:
        text = measure.fitted(label.name, sheet.column - measure.base)
        _draw_label(ax, sheet, label, text, colour[label.name])
    return len(shown), len(labels)


def _natural(name: str) -> tuple[tuple[int, str, int], ...]:
    """A name's sort key with its numbers as numbers: part_2 before part_10."""
    import re

    return tuple((0, p, 0) if not p.isdigit() else (1, "", int(p))
                 for p in re.split(r"(\d+)", name) if p)


def _columns_drawn(ax: Any, sheet: _Sheet, drawing: tuple[float, float, float, float]) -> None:
    """The label columns shaded, the drawing between them framed, ticks only under the drawing
    (what the view shows ends at the frame, not where a clipped object seems to end)."""
    from matplotlib.patches import Rectangle

    x0, y0, x1, y1 = drawing
    share = sheet.column / sheet.width
    for left in (0.0, 1 - share):
        ax.add_patch(Rectangle((left, 0), share, 1, transform=ax.transAxes, facecolor=COLUMN,
                               edgecolor="none", zorder=0.8))
    ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, facecolor="none", edgecolor="#999999",
                           linewidth=0.8, zorder=2.5))
    ax.set_axisbelow(True)
    ax.set_xticks([t for t in ax.get_xticks() if x0 <= t <= x1])


def _draw_label(ax: Any, sheet: _Sheet, label: Label, text: str, colour: str) -> None:
    ink = LABEL_GREY if colour == OTHER else colour
    ax.annotate(text, sheet.world(label.anchor), xytext=sheet.world(label.port),
                ha="right" if label.left else "left", va="center", fontsize=LABEL_POINTS,
                color=ink, gid=f"label:{label.name}", parse_math=False,
                bbox={"boxstyle": f"square,pad={LABEL_PAD}", "facecolor": "white",
                      "edgecolor": "none", "alpha": 0.85},
                arrowprops={"arrowstyle": "-", "color": ink, "lw": 0.7, "shrinkA": 0,
                            "shrinkB": 0, "relpos": (1.0 if label.left else 0.0, 0.5),
                            "patchA": None})  # it starts at the label's edge: nothing to clip


def unlabelled(counts: Sequence[tuple[str, int, int]]) -> str:
    """The caption's line on objects left without a label for want of room ('' when none)."""
    parts = [f"{shown - labelled:,} of {shown:,} objects in the {name}"
             for name, shown, labelled in counts if labelled < shown]
    return f"not labelled for want of room: {', '.join(parts)}" if parts else ""


def plot_scene(scene: Scene, checks: Sequence[Check], out: Path, title: str = "") -> None:
    """Write a PNG of `scene` in a top and a side view, coloured and captioned by `checks`."""
    from kitcomp.fileio import write_bytes

    write_bytes(out, scene_png(scene, checks, title))  # whole or not at all, folder made


def scene_png(scene: Scene, checks: Sequence[Check], title: str = "") -> bytes:
    """The PNG bytes of the picture `plot_scene` writes."""
    return figure_png(scene_figure(scene, checks, title))  # it says when matplotlib is missing


def figure_png(fig: Any) -> bytes:
    """The PNG bytes of a matplotlib figure, which is closed (its memory freed) either way."""
    import io

    import matplotlib.pyplot as plt

    buffer = io.BytesIO()
    try:
        fig.savefig(buffer, format="png")
    finally:
        plt.close(fig)
    return buffer.getvalue()


def scene_figure(scene: Scene, checks: Sequence[Check], title: str = "") -> Any:
    """The matplotlib figure of the picture (close it with matplotlib.pyplot.close)."""
    from kitcomp.resources import optional_import

    matplotlib = optional_import("matplotlib", "plot", "--plot")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch

    colour = _colours(scene, checks)
    gaps = [g for c in checks if c.holds is not None and not c.ok
            for g in list(failing_gaps(c.detail))[:1]]
    frame = _frame(scene, colour)
    fig, axes = plt.subplots(1, 2, figsize=(13, 6.4), dpi=110)
    patches = [_view(ax, scene, colour, gaps, view, frame)
               for ax, view in zip(axes, VIEWS, strict=True)]
    fig.legend(handles=[Patch(facecolor=FAILED, alpha=0.5, label="in a failed check"),
                        Patch(facecolor=HELD, alpha=0.5, label="in a check that holds"),
                        Patch(facecolor=OTHER, alpha=0.2, label="other objects")],
               loc="upper right", fontsize=8, frameon=False)
    fig.suptitle(title or scene.source, fontsize=11, x=0.02, ha="left")
    fig.tight_layout(rect=(0, 0.08, 1, 0.94))
    measure = _Measure(fig)
    counts = [(view[0].split(" (")[0], *_label_view(ax, measure, scene, colour, view, frame, p))
              for ax, view, p in zip(axes, VIEWS, patches, strict=True)]
    note = unlabelled(counts)
    if note:
        fig.text(0.02, 0.012, note, fontsize=9, va="bottom", ha="left")
    fig.text(0.02, 0.04 if note else 0.02, caption(checks), fontsize=9, va="bottom", ha="left",
             color=FAILED if any(c.holds is not None and not c.ok for c in checks) else "black")
    return fig
