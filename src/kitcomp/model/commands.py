"""Robot commands (the seed's Robot Language, section 2.4), as CRCL knows them."""

from __future__ import annotations

from dataclasses import dataclass

KINDS = ("InitCanon", "EndCanon", "SetLengthUnits", "Message", "MoveTo", "SetEndEffector",
         "CloseToolChanger", "OpenToolChanger", "Dwell", "RunProgram")

Vec3 = tuple[float, float, float]


@dataclass(frozen=True)
class ToolPose:
    """Where the tool point goes: a point and the tool's X and Z axes (world frame)."""

    point: Vec3
    x_axis: Vec3 = (1.0, 0.0, 0.0)
    z_axis: Vec3 = (0.0, 0.0, -1.0)


@dataclass(frozen=True)
class Command:
    """One low-level command, and the plan step (1-based; 0: none) it carries out."""

    kind: str
    step: int = 0
    pose: ToolPose | None = None
    straight: bool = False
    setting: float | None = None
    text: str = ""
    #: A Dwell's time, in seconds.
    seconds: float | None = None

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"unknown command kind {self.kind!r}")
        if self.kind == "MoveTo" and self.pose is None:
            raise ValueError("a MoveTo needs a pose")
        if self.kind == "SetEndEffector" and (self.setting is None or
                                              not 0.0 <= self.setting <= 1.0):
            raise ValueError("a SetEndEffector needs a setting from 0 to 1")
        if self.kind == "Dwell" and (self.seconds is None or not 0.0 <= self.seconds < 1e9):
            raise ValueError("a Dwell needs a number of seconds, at least 0")
        if self.kind == "RunProgram" and not self.text:
            raise ValueError("a RunProgram needs its program text")
