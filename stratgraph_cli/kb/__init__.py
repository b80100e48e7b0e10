"""Knowledge base of object types (``library/objects/*.yaml``): geometry, frames, regions."""

from stratgraph_cli.kb.loader import (
    find_object_files,
    load_knowledge_base,
    load_object_file,
    parse_object_text,
    validate_object_file,
    validate_object_files,
)
from stratgraph_cli.kb.types import KBRegion, KnowledgeBase, ObjectType, Primitive

__all__ = [
    "KBRegion",
    "KnowledgeBase",
    "ObjectType",
    "Primitive",
    "find_object_files",
    "load_knowledge_base",
    "load_object_file",
    "parse_object_text",
    "validate_object_file",
    "validate_object_files",
]
