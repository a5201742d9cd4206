"""The monitor's report as one self-contained HTML page (OUT/report.html).

A table of the steps (number, action, where each phase was checked, pre and post results,
failure modes, decision), then a picture of each failed step, embedded as data: URIs so that the
page opens anywhere, offline, and can be mailed as one file.
"""

from __future__ import annotations

import base64
from collections.abc import Callable
from html import escape
from typing import TYPE_CHECKING

from kitcomp.cli.render import failed_literals

if TYPE_CHECKING:
    from kitcomp.execution.records import PhaseRecord, Report, StepRecord

STYLE = """body{font-family:sans-serif;margin:1.5em;color:#222}
table{border-collapse:collapse;font-size:13px}td,th{border:1px solid #ccc;padding:3px 6px;
vertical-align:top;text-align:left}tr.failed{background:#fde8e8}tr.twin td.on{font-style:italic}
.ok{color:#2ca02c}.bad{color:#d62728;font-weight:bold}img{max-width:100%;border:1px solid #ccc}
code{font-size:12px}"""


def _phase_cell(phase: PhaseRecord | None) -> str:
    if phase is None:
        return "<td>—</td>"
    if not phase.failed:
        return '<td class="ok">ok</td>'
    literals = "<br>".join(escape(text) for text in failed_literals(phase.failed))
    return f'<td class="bad">FAILED<br>{literals}</td>'


def _row(r: StepRecord) -> str:
    phases = [p for p in (r.pre, r.post) if p is not None]
    on = " / ".join(dict.fromkeys(p.checked_on for p in phases)) or "—"
    failed = any(p.failed for p in phases)
    modes = "<br>".join(escape(f"{m['name']} (RPN {m['rpn']}): {m['description']}")
                        for m in r.failure_modes) or "—"
    decision = escape(r.decision + (f": {r.message}" if r.message else ""))
    if r.remedy:
        decision += "<br>" + "<br>".join(f"<code>{escape(s.text())}</code>" for s in r.remedy)
    classes = " ".join(c for c, yes in (("failed", failed), ("twin", "twin" in on)) if yes)
    return (f'<tr class="{classes}" data-step="{r.number}"><td>{r.number}</td>'
            f"<td><code>{escape(r.action)}</code></td><td class=\"on\">{escape(on)}</td>"
            f"{_phase_cell(r.pre)}{_phase_cell(r.post)}<td>{modes}</td><td>{decision}</td></tr>")


def report_html(report: Report, title: str,
                picture: Callable[[StepRecord], tuple[list[bytes], str]]) -> str:
    """The page; `picture(record)` gives a failed step's PNGs (the cell before and after it,
    say; none when it cannot be drawn) and a note."""
    head = ("<tr><th>step</th><th>action</th><th>checked on</th><th>before (pre)</th>"
            "<th>after (post)</th><th>failure mode</th><th>decision</th></tr>")
    rows = "\n".join(_row(r) for r in report.steps)
    goal = "".join(f"<li class=\"{'ok' if g['holds'] else 'bad'}\">"
                   f"{'holds' if g['holds'] else 'does not hold'}: {escape(g['condition'])}</li>"
                   for g in report.goal)
    figures = []
    for r in report.steps:
        if not any(p is not None and p.failed for p in (r.pre, r.post)):
            continue
        pngs, note = picture(r)
        body = "".join(f'<img alt="step {r.number}" src="data:image/png;base64,'
                       f'{base64.b64encode(png).decode()}">' for png in pngs)
        figures.append(f'<figure id="step-{r.number}">{body}<figcaption>step {r.number} '
                       f"<code>{escape(r.action)}</code>: {escape(note)}</figcaption></figure>")
    return (f"<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<title>{escape(title)}</title><style>{STYLE}</style></head><body>\n"
            f"<h1>{escape(title)}</h1>\n<p>status: <b>{escape(report.status)}</b> — "
            f"{escape(report.message)}; {len(report.steps)} steps, {len(report.plans)} plan(s)"
            f"</p>\n<table>\n{head}\n{rows}\n</table>\n<h2>goal</h2><ul>{goal}</ul>\n"
            f"<h2>failed steps</h2>\n{''.join(figures) or '<p>none</p>'}\n</body></html>\n")
