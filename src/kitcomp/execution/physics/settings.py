"""The numbers of the physics twin, in one place (SI units: metres, seconds, kilograms)."""

from __future__ import annotations

from dataclasses import dataclass, field, fields


def positive(default: float) -> float:
    """A setting that must be a finite number above 0 (checked when the settings are made)."""
    return field(default=default, metadata={"positive": True})


@dataclass(frozen=True)
class Settings:
    """How the twin models a cell and drives its robot (docs/twin.md says why each is so)."""

    #: Simulated seconds per physics step.
    timestep: float = positive(0.002)
    #: The tool point's top speed (m/s) and acceleration (m/s^2) along a motion.
    speed: float = positive(0.5)
    acceleration: float = positive(2.0)
    #: Mass per volume (kg/m^3) of an object whose file gives no mass (a plastic).
    density: float = positive(1000.0)
    #: Thickness of an open container's floor and walls (m); at most 0.4 tolerance of the scene.
    wall: float = positive(0.002)
    #: Sliding friction coefficient of every contact.
    friction: float = 0.8
    #: A vacuum cup or gripper grasps an object whose top face is this close to it (m).
    grasp_reach: float = positive(0.01)
    #: A tool changer takes an end effector whose top is this far below the tool point (m).
    attach_reach: float = positive(0.05)
    #: A joint move (MoveStraight false) goes up to this much above the highest object it
    #: could hit, across, and down (m): the twin has no arm and plans no collision-free path.
    clearance: float = 0.05
    #: Slip (a fault; otherwise a grasp holds whatever the motion asks of it): the cup holds
    #: only this many times the weight, so an acceleration of the tool beyond (factor - 1) g
    #: lets the object go.
    slip_factor: float = 1.1
    #: At rest: no free body faster than this (m/s; rad/s over 10) for `rest_steps` steps.
    rest_speed: float = positive(0.002)
    rest_steps: int = 25
    #: Bodies slower than this (m/s) for a while sleep (MuJoCo's islands: not simulated until
    #: something touches them), which is most of the speed of a run; well below `rest_speed`,
    #: so that nothing sleeps while it still settles on what carries it.
    sleep_speed: float = positive(1e-4)
    #: The longest a cell is given to come to rest after a step (simulated seconds).
    settle_time: float = positive(3.0)

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            finite_positive = isinstance(value, float) and 0.0 < value < float("inf")
            if f.metadata.get("positive") and not finite_positive:
                raise ValueError(f"twin setting {f.name} must be a finite number > 0")
        if not self.slip_factor > 1.0:
            raise ValueError("twin setting slip_factor must be more than 1 (the weight)")
