"""Pictures worth looking at: two orthographic views to scale, true shapes, a caption with the gap;
and the monitor's self-contained report page."""

from __future__ import annotations

import json
import re
from collections import Counter
from html.parser import HTMLParser
from itertools import pairwise
from pathlib import Path
from typing import Any

import pytest
from benchmarks.scenes import kitting_scene
from click.testing import CliRunner

from kitcomp.cli import main
from kitcomp.loaders import load_knowledge
from kitcomp.loaders.plan import parse_step
from kitcomp.loaders.scene import read_scene, scene_from_doc
from kitcomp.model import Atom, Literal
from kitcomp.model.scene import Scene
from kitcomp.perception.checks import action_literals, fact_checks, run_checks, spatial_facts
from kitcomp.perception.evaluate import Evaluator
from kitcomp.perception.labels import Columns, Outline, crosses, place, spread
from kitcomp.perception.plot import FAILED, VIEWS, _patch, caption, scene_figure, scene_png

from .conftest import EXAMPLE, needs_java

SCENES = EXAMPLE / "scenes"
RUN = EXAMPLE / "runs" / "part-dropped"
PUT_B = "put-part robot_1 part_b_1 kit_a2b2c1 work_table_1 part_b_tray"


def _failed_checks() -> tuple:
    knowledge = load_knowledge()
    scene = read_scene(SCENES / "90-failed-part-dropped.json", knowledge.class_names())
    checks = run_checks(Evaluator(knowledge, scene),
                        action_literals(knowledge, parse_step(PUT_B), "post"), True)
    return scene, checks


def test_caption_names_the_failed_predicate_and_the_measured_gap() -> None:
    _, checks = _failed_checks()
    assert caption(checks) == ("FAILED (part-location-kit part_b_1 kit_a2b2c1): expected true — "
                               "X-Connected(part_b_1, kit_a2b2c1): x: DC, gap 0.073 m")


def test_cylinders_are_circles_from_above_and_rectangles_from_the_side() -> None:
    from matplotlib.patches import Circle, Rectangle

    scene, _ = _failed_checks()
    cylinder = next(o for o in scene.objects if o.shape == "cylinder")
    box = next(o for o in scene.objects if o.shape == "box")
    (_, ax0, up0), (_, ax1, up1) = VIEWS
    assert isinstance(_patch(cylinder, ax0, up0, "red"), Circle)
    assert isinstance(_patch(cylinder, ax1, up1, "red"), Rectangle)
    assert isinstance(_patch(box, ax0, up0, "red"), Rectangle)


def test_the_picture_has_a_top_and_a_side_view(runner: CliRunner, tmp_path: Path) -> None:
    png = tmp_path / "failed.png"
    result = runner.invoke(main, ["check-predicates", str(SCENES / "90-failed-part-dropped.json"),
                                  "--action", PUT_B, "--phase", "post", "--plot", str(png)])
    assert result.exit_code == 1
    # no matplotlib chatter: only where the picture went
    assert result.stderr == f"kitcomp: {png}: the scene drawn, coloured by the checks\n"
    data = png.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    import matplotlib.image

    height, width = matplotlib.image.imread(str(png)).shape[:2]
    assert width > 1.8 * height  # two views side by side
    scene, checks = _failed_checks()
    assert scene_png(scene, checks)[:8] == data[:8]


def _listing(scene: Scene) -> list:
    """The checks of the listing mode (no --action, no --predicate): every spatial fact."""
    ev = Evaluator(load_knowledge(), scene)
    return fact_checks(ev, spatial_facts(ev)[0], False)


def _segment_meets_box(a: Any, b: Any, box: Any) -> bool:
    from matplotlib.path import Path as MplPath

    return bool(MplPath([a, b]).intersects_bbox(box, filled=True))


def _read_labels(fig: Any) -> list[dict[str, Any]]:
    """Draw the figure, then read back, per view, the objects it shows (a patch visible inside
    its clip box), each label's rendered box and its leader's two ends, in display pixels; and
    check what must hold of them all: no two labels overlap, each is inside its view, each
    object has at most one label, each label its own leader, which ends on its own object and
    crosses no other leader and no other label."""
    from matplotlib.text import Text
    from matplotlib.transforms import Bbox

    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    views, boxes = [], []
    for ax in fig.axes:
        shown = {}
        for patch in ax.patches:
            gid = patch.get_gid() or ""
            seen = Bbox.intersection(patch.get_window_extent(renderer), patch.get_clip_box())
            if gid.startswith("object:") and seen is not None and seen.width > 0 < seen.height:
                shown[gid.removeprefix("object:")] = seen
        labels = [t for t in ax.texts if (t.get_gid() or "").startswith("label:")]
        names = [t.get_gid().removeprefix("label:") for t in labels]
        for name, t in zip(names, labels, strict=True):  # the name, or its two ends
            head, _, tail = t.get_text().partition("…")
            assert t.get_text() == name or (name.startswith(head) and name.endswith(tail))
        assert max(Counter(names).values(), default=1) == 1  # one label per object
        assert set(names) <= set(shown)
        leaders = []
        for name, t in zip(names, labels, strict=True):
            box = Text.get_window_extent(t, renderer)  # the text's own (an Annotation's
            # get_window_extent is the union of its text and its leader)
            assert t.get_fontsize() >= 8 and box.width > 0
            assert (ax.bbox.x0 <= box.x0 and box.x1 <= ax.bbox.x1  # inside its view: not clipped
                    and ax.bbox.y0 <= box.y0 and box.y1 <= ax.bbox.y1)
            arrow = t.arrow_patch
            assert arrow is not None  # a leader of its own
            ends = arrow.get_transform().transform_path(arrow.get_path()).vertices
            start, end = tuple(ends[0]), tuple(ends[-1])
            assert box.padded(3).contains(*start)  # it leaves its label ...
            assert shown[name].padded(0.5).contains(*end)  # ... and ends on its object
            leaders.append((start, end, box))
            boxes.append(box)
        for i, (a, b, _) in enumerate(leaders):
            for c, d, _ in leaders[i + 1:]:
                assert not crosses(a, b, c, d)
                assert abs(b[0] - d[0]) + abs(b[1] - d[1]) > 0.5  # no two share an end
            others = leaders[:i] + leaders[i + 1:]
            assert not any(_segment_meets_box(a, b, box) for *_, box in others)  # over no label
        views.append({"shown": set(shown), "labelled": names})
    for i, a in enumerate(boxes):
        assert not any(a.overlaps(b) for b in boxes[i + 1:])
    return views


def _caption(fig: Any) -> str:
    """The lines under the views, top to bottom."""
    lines = sorted((t for t in fig.texts if t.get_position()[1] < 0.06),
                   key=lambda t: -t.get_position()[1])
    return "\n".join(t.get_text() for t in lines)


def test_listing_labels_every_object_once_apart_with_its_own_leader() -> None:
    import matplotlib.pyplot as plt

    scene = read_scene(SCENES / "00-initial.json", load_knowledge().class_names())
    fig = scene_figure(scene, _listing(scene))
    try:
        views = _read_labels(fig)
        for view in views:  # the whole cell in each view, every object named
            assert view["shown"] == set(scene.names)
            assert sorted(view["labelled"]) == sorted(scene.names)
        assert "not labelled" not in _caption(fig)
    finally:
        plt.close(fig)


def test_a_name_too_long_for_its_column_is_shortened_in_the_middle() -> None:
    import matplotlib.pyplot as plt

    doc = json.loads((SCENES / "00-initial.json").read_text())
    long = "part_a_1_" + "_".join(["of_a_supplier_who_names_parts_at_length"] * 2)
    for o in doc["objects"]:
        o["name"] = long if o["name"] == "part_a_1" else o["name"]
    scene = scene_from_doc(doc, "long", None, load_knowledge().class_names())
    fig = scene_figure(scene, _listing(scene))
    try:
        views = _read_labels(fig)  # inside its view, over no other label
        assert all(long in v["labelled"] for v in views)
        texts = {t.get_text() for ax in fig.axes for t in ax.texts
                 if t.get_gid() == f"label:{long}"}
        assert texts and all(t.startswith("part_a_1_of") and "…" in t and t.endswith("length")
                             for t in texts)
    finally:
        plt.close(fig)


@pytest.fixture(scope="module")
def big_scene() -> Scene:
    return scene_from_doc(kitting_scene(1000), "generated", None,
                          load_knowledge().class_names())


@pytest.mark.slow
def test_a_thousand_objects_get_as_many_labels_as_fit_and_the_caption_counts_the_rest(
        big_scene: Scene) -> None:
    import matplotlib.pyplot as plt

    fig = scene_figure(big_scene, _listing(big_scene))
    try:
        views = _read_labels(fig)
        counts = [(len(v["shown"]), len(v["labelled"])) for v in views]
        assert all(40 <= labelled < shown for shown, labelled in counts), counts
        assert _caption(fig).endswith(
            "not labelled for want of room: "
            f"{counts[0][0] - counts[0][1]:,} of {counts[0][0]:,} objects in the top view, "
            f"{counts[1][0] - counts[1][1]:,} of {counts[1][0]:,} objects in the side view")
    finally:
        plt.close(fig)


@pytest.mark.slow
def test_among_a_thousand_objects_the_checked_ones_are_labelled(big_scene: Scene) -> None:
    import matplotlib.pyplot as plt

    literals = [Literal(Atom("part-location-kit", ("part_20_5", "kit_1")))]
    checks = run_checks(Evaluator(load_knowledge(), big_scene), literals, True)
    assert not checks[0].ok
    fig = scene_figure(big_scene, checks)
    try:
        views = _read_labels(fig)
        assert all(len(v["labelled"]) < len(v["shown"]) for v in views)  # a crowd
        for ax, view in zip(fig.axes, views, strict=True):
            assert {"part_20_5", "kit_1"} <= set(view["labelled"])
            red = {t.get_text() for t in ax.texts if t.get_color() == FAILED}
            assert {"part_20_5", "kit_1"} <= red
        assert re.search(r"not labelled for want of room: [\d,]+ of [\d,]+ objects in the top",
                         _caption(fig))
    finally:
        plt.close(fig)


def test_labels_spread_as_little_as_they_must() -> None:
    assert spread([5.0, 50.0], 10, 0, 100) == [5.0, 50.0]  # room: where wanted
    assert spread([20.0, 20.0, 20.0], 10, 0, 100) == [10.0, 20.0, 30.0]  # centred on them
    assert spread([0.0, 0.0, 1.0], 10, 5, 100) == [5.0, 15.0, 25.0]  # kept within bounds
    assert spread([99.0, 99.0], 10, 0, 100) == [90.0, 100.0]


def test_objects_one_behind_another_get_leaders_of_their_own() -> None:
    same = [Outline(f"part_{k}", 100, 100, 104, 104) for k in range(6)]  # one square, six names
    tray = Outline("tray", 80, 80, 160, 130)
    columns = Columns(left=50, right=250, bottom=10, top=190, line=14)
    labels = place([tray, *same], columns)
    assert sorted(label.name for label in labels) == sorted(["tray", *(o.name for o in same)])
    anchors = {label.anchor for label in labels}
    assert len(anchors) == len(labels)  # no two leaders end at one point
    assert not any(same[0].covers(label.anchor) for label in labels if label.name == "tray")
    for i, a in enumerate(labels):
        assert all(not crosses(a.anchor, a.port, b.anchor, b.port) for b in labels[i + 1:])
        assert a.port[0] in (columns.left, columns.right)
    heights = sorted(label.port[1] for label in labels if label.port[0] == columns.left)
    assert all(b - a >= columns.line - 1e-9 for a, b in pairwise(heights))


def test_labels_beyond_the_columns_room_are_left_out() -> None:
    many = [Outline(f"o{k}", 60 + k, 60, 61 + k, 61) for k in range(50)]
    columns = Columns(left=50, right=250, bottom=10, top=80, line=14)
    assert columns.room == 6
    assert [label.name for label in place(many, columns)] == [f"o{k}" for k in range(12)]


class _Page(HTMLParser):
    def __init__(self) -> None:
        super().__init__()
        self.rows: list[str] = []
        self.images: list[str] = []
        self.external: list[str] = []
        self.cells: list[list[str]] = []
        self._in_cell = False

    def handle_starttag(self, tag: str, attrs: list) -> None:
        a = dict(attrs)
        if tag == "tr" and "data-step" in a:
            self.rows.append(a["data-step"])
            self.cells.append([])
        if tag == "td":
            self._in_cell = True
            self.cells[-1].append("")
        if tag == "img":
            self.images.append(a.get("src", ""))
        for key in ("src", "href"):
            if a.get(key, "").startswith(("http:", "https:", "file:", "//")):
                self.external.append(a[key])
        if tag in ("link", "script"):
            self.external.append(tag)

    def handle_endtag(self, tag: str) -> None:
        if tag == "td":
            self._in_cell = False

    def handle_data(self, data: str) -> None:
        if self._in_cell and self.cells:
            self.cells[-1][-1] += data


@needs_java
def test_monitor_writes_a_self_contained_report_page(runner: CliRunner, tmp_path: Path) -> None:
    result = runner.invoke(main, ["monitor", str(EXAMPLE), "--scenes", str(RUN), "--plan",
                                  str(RUN / "plan.txt"), "--simulate", "-o", str(tmp_path)])
    assert result.exit_code == 0, result.output
    report = json.loads((tmp_path / "report.json").read_text())
    page = _Page()
    page.feed((tmp_path / "report.html").read_text())
    assert page.rows == [str(s["number"]) for s in report["steps"]]  # every step, in order
    assert page.external == []
    failed = [s for s in report["steps"] if not (s["pre"]["ok"] and s["post"]["ok"])]
    assert len(page.images) == len(failed) == 1
    assert page.images[0].startswith("data:image/png;base64,iVBOR")  # a PNG, embedded
    nine = page.cells[8]
    assert nine[2] == "snapshot" and "FAILED" in nine[4] and "part-dropped" in nine[5]
    assert nine[6].startswith("re-planned")
    assert page.cells[-1][2] == "twin"  # after the snapshots ran out, the twin's predictions


def test_the_text_report_and_the_page_write_a_failed_literal_alike() -> None:
    from kitcomp.cli.render import report_table
    from kitcomp.cli.report_page import report_html
    from kitcomp.execution.records import PhaseRecord, Report, StepRecord

    failed = [{"predicate": "part-location-kit", "args": ["part_a_1", "kit_a2b2c1"],
               "expected": True},
              {"predicate": "robot-empty", "args": ["robot_1"], "expected": False}]
    step = StepRecord(9, parse_step("put-part robot_1 part_a_1 kit_a2b2c1 work_table_1 "
                                    "part_a_tray"),
                      PhaseRecord("snapshot", "009.json"),
                      PhaseRecord("snapshot", "009.json", failed), decision="stopped")
    report = Report([step], status="failed", message="step 9 failed")
    written = ["(part-location-kit part_a_1 kit_a2b2c1)", "(not (robot-empty robot_1))"]
    assert f"FAILED: {', '.join(written)}" in report_table(report)
    page = report_html(report, "run", lambda r: ([], "no picture"))
    assert "FAILED<br>" + "<br>".join(written) in page
