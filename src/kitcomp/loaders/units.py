"""Units of length a kitting workstation file may be written in (its LengthUnit)."""

from __future__ import annotations

#: Metres per LengthUnit.
LENGTH_UNITS = {
    "meter": 1.0, "metre": 1.0, "meters": 1.0, "metres": 1.0, "m": 1.0,
    "millimeter": 0.001, "millimetre": 0.001, "millimeters": 0.001, "mm": 0.001,
    "centimeter": 0.01, "centimetre": 0.01, "cm": 0.01,
    "inch": 0.0254, "inches": 0.0254, "foot": 0.3048, "feet": 0.3048,
}
