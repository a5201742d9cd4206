"""Protégé's "Start reasoner": HermiT (through owlready2) realizes fmea.owl quickly, and what it
infers makes sense (docs/ontology.md, "Reasoning"). fmea.owl imports soap.owl (which imports
soap-core.owl and kitting.owl), so this one run reasons over every axiom of soap.owl too: what
contradicts or runs away in soap.owl alone does so here, and the checks below are of soap.owl's
individuals."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys

import pytest

from .conftest import ONTOLOGIES

SCRIPT = r"""
import json, sys, time
import owlready2 as o
folder, name = sys.argv[1], sys.argv[2]
o.onto_path.append(folder)
world = o.World()
onto = world.get_ontology(f"file://{folder}/{name}").load()
started = time.perf_counter()
with onto:
    o.sync_reasoner(world, infer_property_values=False, debug=0)
seconds = time.perf_counter() - started
soap = "https://kitcomp.org/ontologies/soap#"
kit = "https://kitcomp.org/ontologies/kitting#"
def types(iri):
    return sorted(c.iri for c in world[iri].INDIRECT_is_a if hasattr(c, "iri"))
print(json.dumps({"seconds": seconds,
                  "robot": types(soap + "put-part.robot"),
                  "effect": types(soap + "put-part.eff.part-location-kit")}))
"""

pytestmark = [pytest.mark.skipif(shutil.which("java") is None, reason="HermiT needs Java"),
              pytest.mark.slow]


def test_hermit_realizes_the_ontologies() -> None:
    # a guard, not a timing: before the pairs were modelled it ran for more than 200 s
    done = subprocess.run([sys.executable, "-c", SCRIPT, str(ONTOLOGIES), "fmea.owl"],
                          capture_output=True, text=True, timeout=180)
    assert done.returncode == 0, done.stderr[-1500:]
    found = json.loads(done.stdout.strip().splitlines()[-1])
    soap, kit = "https://kitcomp.org/ontologies/soap#", "https://kitcomp.org/ontologies/kitting#"
    # a robot is a robot, not a spatial relation (a complement of everything made it one)
    assert kit + "Robot" in found["robot"]
    assert kit + "RelativeLocation" not in found["robot"]
    # an effect "the part rests in the kit" is realized through its formula
    assert {soap + "RestsIn", soap + "InContactWith", soap + "X-Connected"} <= set(
        found["effect"])
