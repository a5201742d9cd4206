"""IRIs of NIST's SOAP and Kitting ontologies (usnistgov/el-robotics-core) the NIST reader reads.

NIST names its properties after the class that has them (`hasTakePart_Precondition`,
`hasPreconditionTakePart_KitExists`), so the reader classifies what a property points at by the
class of that individual, and uses property names only where NIST's classes do not tell
(which function of a comparison is the first, `_F1`, and which the second, `_F2`).
"""

from __future__ import annotations

SOAP = "http://www.nist.gov/el/ontologies/soapClasses.owl#"
KTW = "http://www.nist.gov/el/ontologies/kittingWorkstationClasses.owl#"

#: The roots of NIST's Kitting tree (kittingWorkstationClasses.owl).
KITTING_ROOTS = (KTW + "SolidObject", KTW + "DataThing")
#: The class a predicate group names for "every other object" (seed 4.2.2).
ANY_OBJECT = "SolidObject"

DOMAIN = SOAP + "Domain"
ACTION = SOAP + "ActionBase"
PARAMETER_SET = SOAP + "ActionParameterSet"
PRECONDITION = SOAP + "Precondition"
EFFECT = SOAP + "Effect"
POSITIVE = SOAP + "PositivePredicate"
NEGATIVE = SOAP + "NegativePredicate"
FUNCTION = SOAP + "Function"
OPERATION = SOAP + "FunctionOperation"
TO_FUNCTION = SOAP + "FunctionToFunctionBool"
TO_DECIMAL = SOAP + "FunctionToDecimalBool"
GROUP = SOAP + "PredicateGroupElement"
GROUP_OR = SOAP + "PredicateGroupElementOR"
RELATION = SOAP + "StateRelation"
NEGATIVE_RELATION = SOAP + "NegativeStateRelation"

#: The comparator of a FunctionBool, from the class above its own (FunctionToFunctionLess, ...).
COMPARATORS = {
    SOAP + f"FunctionTo{side}{name}": op
    for side in ("Function", "Decimal")
    for name, op in (("Equal", "="), ("GreaterOrEqual", ">="), ("Greater", ">"),
                     ("LessOrEqual", "<="), ("Less", "<"))
}

PARAMETER_CLASS = SOAP + "hasActionParameterSet_ActionParameter"
PARAMETER_POSITION = SOAP + "hasActionParameterSet_ActionParameterPosition"
PREDICATE_REFERENCE = SOAP + "hasPositivePredicate_ReferenceParameter"
PREDICATE_TARGET = SOAP + "hasPositivePredicate_TargetParameter"
PREDICATE_DESCRIPTION = SOAP + "hasPositivePredicate_Description"
FUNCTION_REFERENCE = SOAP + "hasFunction_ReferenceParameter"
FUNCTION_TARGET = SOAP + "hasFunction_TargetParameter"
FUNCTION_DESCRIPTION = SOAP + "hasFunction_Description"
OPERATION_EXPRESSION = SOAP + "hasFunctionOperation_Expression"
OPERATION_VALUE = SOAP + "hasFunctionOperation_Value"
DECIMAL = SOAP + "hasFunctionToDecimalBool_DecimalNumber"
GROUP_REFERENCE = SOAP + "hasPredicateGroupElement_GroupReferenceParameter"
GROUP_TARGET = SOAP + "hasPredicateGroupElement_GroupTargetParameter"
RCC8_SET = SOAP + "hasPositiveStateRelation_RCC8Set"
#: How the two functions of a comparison are told apart: the ends of the property names.
FIRST_FUNCTION, SECOND_FUNCTION = "_F1", "_F2"
#: The end of an action's description property (hasTakePart_Description).
DESCRIPTION = "_Description"
