"""The stable diagnostic codes of the strategy language, with a one-line title each.

Codes never change meaning once released; the table is printed in the docs
(``docs/readme/lang.md``) and every code is exercised by the bad-input corpus.
"""

from __future__ import annotations

# -- input and syntax
SYNTAX_TOKEN = "E001"
SYNTAX_CHARACTER = "E002"
SYNTAX_EOF = "E003"
NOT_UTF8 = "E004"
NO_STRATEGY = "W001"
# -- names
UNKNOWN_OBJECT_TYPE = "E101"
UNKNOWN_IMPORTED_STRATEGY = "E102"
BAD_USE_SOURCE = "E103"
DUPLICATE_STRATEGY = "E104"
DUPLICATE_PARAMETER = "E105"
UNKNOWN_PARAMETER_TYPE = "E106"
DUPLICATE_NODE = "E107"
UNKNOWN_NODE = "E108"
UNKNOWN_SUBJECT = "E109"
UNKNOWN_FRAME = "E110"
UNKNOWN_NAMED_REGION = "E111"
BAD_CONSTRAINED_OBJECT = "E112"
DUPLICATE_IMPORT = "E113"
BAD_SELECTION = "E114"
IMPORT_CYCLE = "E115"
# -- graph structure
MISSING_START = "E201"
REPEATED_START = "E202"
MISSING_TARGET = "E203"
REPEATED_TARGET = "E204"
NODE_OFF_PATH = "E205"
CYCLE = "E206"
COND_TARGET_NOT_CUT = "E207"
BAD_PRIORITY = "E208"
TARGET_UNREACHABLE = "E209"
# -- time
BAD_INTERVAL = "E301"
NEGATIVE_TIME = "E302"
INFINITE_LOWER_BOUND = "E303"
TEMPORALLY_INCONSISTENT = "E310"
OVERLAPPING_INTERVALS = "W301"
TEMPORAL_UNDECIDED = "W310"
# -- units
UNKNOWN_UNIT = "E401"
WRONG_DIMENSION = "E402"
MISSING_UNIT = "E403"
NUMBER_TOO_LARGE = "E404"
# -- regions
UNKNOWN_REGION_TYPE = "E501"
MISSING_REGION_PARAMETER = "E502"
UNKNOWN_REGION_PARAMETER = "E503"
PARAMETER_OUT_OF_RANGE = "E504"
SPACE_MISMATCH = "E505"
BAD_VALUE_SHAPE = "E506"
PLACED_JOINT_REGION = "E507"
CLEARANCE_SUBJECT = "E508"
PLACED_CLEARANCE = "E509"
# -- sub-strategy calls
UNKNOWN_STRATEGY = "E601"
MISSING_ARGUMENT = "E602"
UNKNOWN_ARGUMENT = "E603"
WRONG_ARGUMENT_TYPE = "E604"
RECURSION = "E605"
DUPLICATE_ARGUMENT = "E606"
ARGUMENT_NOT_A_NAME = "E607"
EXPANSION_LIMIT = "E608"

#: code → title, in table order.
TITLES: dict[str, str] = {
    SYNTAX_TOKEN: "syntax error: unexpected word or symbol",
    SYNTAX_CHARACTER: "syntax error: a character the language does not use",
    SYNTAX_EOF: "syntax error: input ends too early",
    NOT_UTF8: "the file is not UTF-8 text",
    NO_STRATEGY: "(warning) the file defines no strategy",
    UNKNOWN_OBJECT_TYPE: "`use` names an object type the knowledge base does not have",
    UNKNOWN_IMPORTED_STRATEGY: "`use` names a strategy the used .sg file does not define",
    BAD_USE_SOURCE: "the source of a `use` cannot be read or has errors",
    DUPLICATE_STRATEGY: "two strategies with one name",
    DUPLICATE_PARAMETER: "two parameters with one name",
    UNKNOWN_PARAMETER_TYPE: "a parameter's type is not imported by a `use`",
    DUPLICATE_NODE: "a node declared twice",
    UNKNOWN_NODE: "a node that is not declared",
    UNKNOWN_SUBJECT: "a subject that is neither a parameter nor a manipulator (H1, G1, F1)",
    UNKNOWN_FRAME: "a frame the subject's object type does not have",
    UNKNOWN_NAMED_REGION: "a named region the subject's object type does not have",
    BAD_CONSTRAINED_OBJECT: "not a constrained object (X.r, X.q, X.v, X.f, X.frame.r, H1.theta, or X for a Clearance)",
    DUPLICATE_IMPORT: "a name imported twice",
    BAD_SELECTION: "a bad index selection such as H1.theta[3..1]",
    IMPORT_CYCLE: "files that use each other in a cycle",
    MISSING_START: "no start node",
    REPEATED_START: "more than one start node",
    MISSING_TARGET: "no target node",
    REPEATED_TARGET: "more than one target node",
    NODE_OFF_PATH: "a node on no path from start to target",
    CYCLE: "a cycle through normal arcs",
    COND_TARGET_NOT_CUT: "a conditional arc whose target is not a cut node",
    BAD_PRIORITY: "a priority that is not a non-negative integer",
    TARGET_UNREACHABLE: "no path of normal arcs from start to target",
    BAD_INTERVAL: "an empty or reversed interval",
    NEGATIVE_TIME: "a negative time",
    INFINITE_LOWER_BOUND: "an interval that starts at inf",
    TEMPORALLY_INCONSISTENT: "no assignment of times satisfies the windows and arcs",
    OVERLAPPING_INTERVALS: "(warning) intervals of a disjunction overlap",
    TEMPORAL_UNDECIDED: "(warning) temporal consistency could not be decided",
    UNKNOWN_UNIT: "a unit the language does not know",
    WRONG_DIMENSION: "a unit of the wrong kind (a length where an angle belongs)",
    MISSING_UNIT: "a dimensioned number without a unit",
    NUMBER_TOO_LARGE: "a number too large to represent (use inf for no bound)",
    UNKNOWN_REGION_TYPE: "a region type other than Sphere, Cube, Cone, Cylinder, Clearance",
    MISSING_REGION_PARAMETER: "a region parameter is missing",
    UNKNOWN_REGION_PARAMETER: "an unknown or repeated region or pose parameter",
    PARAMETER_OUT_OF_RANGE: "a region parameter outside Table I's range",
    SPACE_MISMATCH: "the region's space does not fit the constrained object",
    BAD_VALUE_SHAPE: "a vector where a number belongs or the other way round; a bad pose",
    PLACED_JOINT_REGION: "a joint-space region placed in a frame",
    CLEARANCE_SUBJECT: "a Clearance on a value (cup.r), a whole subject (cup) in another region, a sensor's or a condition's clearance",
    PLACED_CLEARANCE: "a Clearance placed in a frame (it is measured to the scene's obstacles)",
    UNKNOWN_STRATEGY: "a call of a strategy that is not defined or used",
    MISSING_ARGUMENT: "a call that does not bind every parameter",
    UNKNOWN_ARGUMENT: "a call that binds a parameter the strategy does not have",
    WRONG_ARGUMENT_TYPE: "an argument whose type differs from the parameter's",
    RECURSION: "a strategy that calls itself, directly or through others",
    DUPLICATE_ARGUMENT: "a parameter bound twice in one call",
    ARGUMENT_NOT_A_NAME: "an argument that is not the name of a parameter",
    EXPANSION_LIMIT: "sub-strategy calls nested too deep or expanding to too large a graph",
}
