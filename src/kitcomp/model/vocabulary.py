"""The few Kitting class names kitcomp's own code relies on to find a cell's roles, in one place.

Everything else (predicates, functions, actions, spatial formulas, primitives, containers, kit
designs, failure modes) is read from the ontologies and the cell's files as data: which classes are
placed *in* is the ontology's kit:isContainer (Knowledge.is_container), what an action does to the
world is its primitive kind (soap:PrimitiveKind), where a part goes in a kit is its kit design's
slot. The names here only say which object plays which role; a class below one of them plays it.
"""

from __future__ import annotations

#: Interchangeable things the lifted formulation counts (kitcomp.planning.lifted).
PART = "Part"
#: The robot of a cell: its tool volume carries end effectors and held objects (the kinematic
#: and physics twins move it; a NIST robot without a shape gets a tool volume).
ROBOT = "Robot"
#: What a robot wears to grasp: the parameter a tool-on / tool-off primitive puts on or off.
END_EFFECTOR = "EndEffector"
#: End effectors that grasp by suction: the CRCL program and the twins power them to grasp
#: instead of closing them.
VACUUM_EFFECTOR = "VacuumEffector"
#: The intermediate relations a file's declaration (NIST's PoseLocationIn/On, RelativeLocationIn/On)
#: stands for: where the file is trusted, the first the ontology defines is made to hold; the
#: geometry bears the declaration out when any of them holds.
DECLARED_AS = {"In": ("RestsIn", "ContainedIn", "PartiallyIn"), "On": ("OnTopWithContact",)}
