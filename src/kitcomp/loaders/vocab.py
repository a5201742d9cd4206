"""IRIs of the Kitting and SOAP vocabulary the loaders read (see docs/ontology.md)."""

from __future__ import annotations

from kitcomp.loaders.graph import OWL, RDFS

KIT = "https://kitcomp.org/ontologies/kitting#"
SOAP = "https://kitcomp.org/ontologies/soap#"

SOLID_OBJECT = KIT + "SolidObject"
DATA_THING = KIT + "DataThing"
KITTING_ROOTS = (SOLID_OBJECT, DATA_THING)

ACTION = SOAP + "Action"
PARAMETER_LIST = SOAP + "ParameterList"
PRECONDITION = SOAP + "Precondition"
EFFECT = SOAP + "Effect"
PREDICATE = SOAP + "Predicate"
FUNCTION = SOAP + "Function"
FUNCTION_BOOL = SOAP + "FunctionBool"
PRIMITIVE_KIND = SOAP + "PrimitiveKind"
PRIMITIVE_PARAMETER_CLASS = SOAP + "PrimitiveParameter"
#: The SOAP classes; they sit under DataThing (seed 4.2.1) but are not Kitting classes.
SOAP_CLASSES = (ACTION, PARAMETER_LIST, PRECONDITION, EFFECT, PREDICATE, FUNCTION, FUNCTION_BOOL,
                PRIMITIVE_KIND, PRIMITIVE_PARAMETER_CLASS)

HAS_PARAMETER_LIST = SOAP + "hasAction_ParameterList"
HAS_PRECONDITION = SOAP + "hasAction_Precondition"
HAS_EFFECT = SOAP + "hasAction_Effect"
HAS_PARAMETER = SOAP + "hasParameterList_Parameter"
PARAMETER_POSITION = SOAP + "hasParameter_Position"
ACTION_PRIMITIVE = SOAP + "hasAction_Primitive"
NOT_OBSERVABLE = SOAP + "isNotObservable"
PRIMITIVE_OPERATION = SOAP + "hasPrimitiveKind_Operation"
PRIMITIVE_PARAMETER = SOAP + "hasPrimitiveKind_Parameter"
PRIMITIVE_PARAMETER_POSITION = SOAP + "hasPrimitiveParameter_Position"
PRIMITIVE_PARAMETER_KIND = SOAP + "hasPrimitiveParameter_Kind"
#: On a Kitting class: what is placed on its objects goes in (docs/ontology.md).
IS_CONTAINER = KIT + "isContainer"

PRE_PREDICATE = SOAP + "hasPrecondition_Predicate"
PRE_FUNCTION_BOOL = SOAP + "hasPrecondition_FunctionBool"
EFFECT_PREDICATE = SOAP + "hasEffect_Predicate"
EFFECT_FUNCTION = SOAP + "hasEffect_Function"

PREDICATE_TARGET = SOAP + "hasPredicate_TargetParameter"
PREDICATE_REFERENCE = SOAP + "hasPredicate_ReferenceParameter"
FUNCTION_TARGET = SOAP + "hasFunction_TargetParameter"
FUNCTION_REFERENCE = SOAP + "hasFunction_ReferenceParameter"
FUNCTION_UPDATE = SOAP + "hasFunction_Update"
FUNCTION_VALUE = SOAP + "hasFunction_Value"

BOOL_COMPARATOR = SOAP + "hasFunctionBool_Comparator"
BOOL_LEFT = SOAP + "hasFunctionBool_LeftFunction"
BOOL_RIGHT = SOAP + "hasFunctionBool_RightFunction"

SUBCLASS_OF = RDFS + "subClassOf"
COMMENT = RDFS + "comment"
LABEL = RDFS + "label"
OWL_CLASS = OWL + "Class"
OWL_ONTOLOGY = OWL + "Ontology"
IMPORTS = OWL + "imports"
#: On a domain's owl:Ontology: the rules file for its cells (soap-core.owl).
HAS_RULES = SOAP + "hasOntology_Rules"
ON_PROPERTY = OWL + "onProperty"
ALL_VALUES_FROM = OWL + "allValuesFrom"
NAMED_INDIVIDUAL = OWL + "NamedIndividual"
NEGATIVE_ASSERTION = OWL + "NegativePropertyAssertion"
NPA_SOURCE = OWL + "sourceIndividual"
NPA_PROPERTY = OWL + "assertionProperty"
NPA_TARGET = OWL + "targetIndividual"

INTERMEDIATE_RELATION = SOAP + "Intermediate_State_Relation"
#: Classes of pairs of objects that guard negations and quantifiers in a spatial formula so that
#: a reasoner does not branch on every individual (docs/ontology.md); always true of a pair.
PAIR_GUARDS = (SOAP + "ObjectPair", SOAP + "SelfPair")
RCC8_AXIS = SOAP + "hasRCC8_Axis"
RCC8_RELATION = SOAP + "hasRCC8_Relation"
EQUIVALENT_CLASS = OWL + "equivalentClass"
INTERSECTION_OF = OWL + "intersectionOf"
UNION_OF = OWL + "unionOf"
COMPLEMENT_OF = OWL + "complementOf"
SOME_VALUES_FROM = OWL + "someValuesFrom"
