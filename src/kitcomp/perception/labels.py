"""Where a view's labels go: each object's name in a column at one side of the view, joined to
its object by a straight leader line of its own.

A label sits at the height of its object where it can and is moved just enough to keep one line
from the next (a least-squares spread, so a crowd of labels centres on its objects). Each leader
ends at a point of its own object: the centre unless a smaller labelled object covers it, else a
point of its own away from the other leaders' ends. Two leaders that cross exchange their labels
until none does; each exchange makes the leaders shorter in total, so this ends. The labels do
not overlap because each column holds one label per line, and a leader never passes over a label
because the columns lie outside the region the objects are drawn in.

Everything here is in pixels of the view, y up; the caller measures the text and draws.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

Point = tuple[float, float]
#: Pixels kept between the ends of two leaders on one object, where the object has the room.
APART = 5.0
#: Where a leader may end on an object's rectangle, as fractions across and up, centre first.
FRACTIONS = (0.5, 0.35, 0.65, 0.2, 0.8)
SPOTS = sorted(((fx, fy) for fx in FRACTIONS for fy in FRACTIONS),
               key=lambda f: ((f[0] - 0.5) ** 2 + (f[1] - 0.5) ** 2, f))


@dataclass(frozen=True)
class Outline:
    """An object as a view shows it: its rectangle in pixels, clipped to the view; `round`: the
    circle in that rectangle (a vertical cylinder seen from above)."""

    name: str
    x0: float
    y0: float
    x1: float
    y1: float
    round: bool = False

    @property
    def area(self) -> float:
        return (self.x1 - self.x0) * (self.y1 - self.y0)

    def at(self, fx: float, fy: float) -> Point:
        """The point at fractions (fx, fy) of the rectangle (inside the circle for SPOTS)."""
        return self.x0 + fx * (self.x1 - self.x0), self.y0 + fy * (self.y1 - self.y0)

    def covers(self, p: Point) -> bool:
        if not (self.x0 <= p[0] <= self.x1 and self.y0 <= p[1] <= self.y1):
            return False
        if not self.round:
            return True
        cx, cy = (self.x0 + self.x1) / 2, (self.y0 + self.y1) / 2
        r = min(self.x1 - self.x0, self.y1 - self.y0) / 2
        return (p[0] - cx) ** 2 + (p[1] - cy) ** 2 <= r * r


@dataclass(frozen=True)
class Columns:
    """The two label columns of a view: `left` is where the left labels end (right-aligned),
    `right` where the right labels begin; label centres lie in [bottom, top], `line` apart."""

    left: float
    right: float
    bottom: float
    top: float
    line: float

    @property
    def room(self) -> int:
        """How many labels one column holds."""
        return max(0, int((self.top - self.bottom) / self.line) + 1)


@dataclass(frozen=True)
class Label:
    """A name, the point of its object its leader ends at, and where the leader leaves the label
    (the middle of its inner edge); `left`: the label is in the left column."""

    name: str
    anchor: Point
    port: Point
    left: bool


def place(outlines: Sequence[Outline], columns: Columns) -> list[Label]:
    """Labels for as many of `outlines` as the two columns hold, the first ones first, in the
    order of `outlines`."""
    chosen = list(outlines[:2 * columns.room])
    anchors = _anchors(chosen)
    order = sorted(range(len(chosen)), key=lambda i: (anchors[i], chosen[i].name))
    middle = (columns.left + columns.right) / 2
    n_left = sum(1 for i in order if anchors[i][0] < middle)
    n_left = min(max(n_left, len(order) - columns.room), columns.room)
    ports: dict[int, Point] = {}
    for side, x in ((order[:n_left], columns.left), (order[n_left:], columns.right)):
        side.sort(key=lambda i: (anchors[i][1], anchors[i][0], chosen[i].name))
        heights = spread([anchors[i][1] for i in side], columns.line, columns.bottom, columns.top)
        ports.update((i, (x, y)) for i, y in zip(side, heights, strict=True))
    _uncross(anchors, ports)
    return [Label(o.name, anchors[i], ports[i], ports[i][0] == columns.left)
            for i, o in enumerate(chosen)]


def _anchors(chosen: list[Outline]) -> list[Point]:
    """A point of each object for its leader, the smallest objects first (so a container's
    leader ends beside what it holds, not on it)."""
    taken: dict[int, Point] = {}
    for i in sorted(range(len(chosen)), key=lambda i: (chosen[i].area, chosen[i].name)):
        smaller = [p for p in chosen if p.area < chosen[i].area]
        taken[i] = _anchor(chosen[i], smaller, list(taken.values()))
    return [taken[i] for i in range(len(chosen))]


def _anchor(o: Outline, smaller: list[Outline], taken: list[Point]) -> Point:
    """The first spot of `o` (centre first) that no smaller object covers and that is APART
    from every point taken; short of one, the spot farthest from them, uncovered if one is."""
    def badness(spot: Point) -> tuple[bool, float]:
        near = min((_distance(spot, q) for q in taken), default=APART)
        return any(p.covers(spot) for p in smaller), -min(near, APART)

    return min((o.at(fx, fy) for fx, fy in SPOTS), key=badness)


def spread(wanted: Sequence[float], gap: float, low: float, high: float) -> list[float]:
    """Positions in [low, high], at least `gap` apart and in the order of `wanted` (sorted), as
    near `wanted` as can be in the least-squares sense. `high - low` must hold them all.

    With z_i = y_i - i * gap the gaps say only that z does not decrease: an isotonic regression
    (pooling adjacent violators), then clipped to the bounds, which keeps it optimal.
    """
    blocks: list[tuple[float, int]] = []  # (sum, count) of pooled z, means non-decreasing
    for i, w in enumerate(wanted):
        total, count = w - i * gap, 1
        while blocks and blocks[-1][0] / blocks[-1][1] > total / count:
            before, n = blocks.pop()
            total, count = total + before, count + n
        blocks.append((total, count))
    last = high - (len(wanted) - 1) * gap
    z = [min(max(total / count, low), last) for total, count in blocks for _ in range(count)]
    return [v + i * gap for i, v in enumerate(z)]


def _uncross(anchors: list[Point], ports: dict[int, Point]) -> None:
    """Exchange the labels of crossing leaders until no two cross."""
    keys = sorted(ports)
    crossed = True
    while crossed:
        crossed = False
        for k, i in enumerate(keys):
            for j in keys[k + 1:]:
                if crosses(anchors[i], ports[i], anchors[j], ports[j]):
                    ports[i], ports[j] = ports[j], ports[i]
                    crossed = True


def crosses(a: Point, b: Point, c: Point, d: Point) -> bool:
    """Whether segments ab and cd cross at a point inside both."""
    return (_turn(a, b, c) * _turn(a, b, d) < 0) and (_turn(c, d, a) * _turn(c, d, b) < 0)


def _turn(a: Point, b: Point, c: Point) -> float:
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])


def _distance(p: Point, q: Point) -> float:
    return float(((p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2) ** 0.5)
