"""Stage 2: structural validation of a Node tree against schemas/*.schema.json.

The schemas are the single description of each document's shape; they also
serve editors through yaml-language-server. jsonschema does the validating;
this module turns its errors into diagnostics at the right place:
E002 (document kind), E003 (unknown key), E004 (missing key), E005 (wrong
type or value).
"""

from __future__ import annotations

import json
from functools import lru_cache
from typing import Optional

from jsonschema import Draft7Validator
from jsonschema.exceptions import ValidationError, best_match
from referencing import Registry, Resource
from referencing.jsonschema import DRAFT7

from . import resources
from .diagnostics import Reporter, suggest
from .source import Node

SCHEMA_DIR = resources.SCHEMAS

# document kind -> (schema file, file-name suffix)
KINDS = {
    "module": ("module.schema.json", ".module.yaml"),
    "types": ("types.schema.json", ".types.yaml"),
    "job": ("job.schema.json", ".job.yaml"),
    "application": ("application.schema.json", ".app.yaml"),
    "project": ("project.schema.json", "onika.yaml"),
}


ID_BASE = "https://onika.invalid/schemas/"  # each schema's $id is ID_BASE + its file name: stable, never fetched


@lru_cache(maxsize=None)
def _registry() -> Registry:
    """Every schema, under its file name and under its $id (a $ref between
    schemas, 'common.schema.json#/...', resolves against either)."""
    pairs = []
    for path in sorted(SCHEMA_DIR.glob("*.schema.json")):
        contents = json.loads(path.read_text(encoding="utf-8"))
        resource = Resource.from_contents(contents, default_specification=DRAFT7)
        pairs += [(path.name, resource), (resource.id() or ID_BASE + path.name, resource)]
    return Registry().with_resources(pairs)


@lru_cache(maxsize=None)
def validator(kind: str) -> Draft7Validator:
    """The validator of a kind, with common.schema.json's definitions bundled
    in (the same schema; only the $ref lookups across files are saved)."""
    return Draft7Validator(_bundled(KINDS[kind][0]))


def _bundled(name: str) -> dict:
    import copy
    schema = copy.deepcopy(_registry().contents(name))
    common = _registry().contents("common.schema.json")["definitions"]
    prefix = "common.schema.json#/definitions/"

    def walk(node):
        if isinstance(node, dict):
            ref = node.get("$ref")
            if isinstance(ref, str) and ref.startswith(prefix):
                node["$ref"] = "#/definitions/common__" + ref[len(prefix):]
            for v in node.values():
                walk(v)
        elif isinstance(node, list):
            for v in node:
                walk(v)

    def walk_common(node):  # refs inside common.schema.json point at its own definitions
        if isinstance(node, dict):
            ref = node.get("$ref")
            if isinstance(ref, str) and ref.startswith("#/definitions/"):
                node["$ref"] = "#/definitions/common__" + ref[len("#/definitions/"):]
            for v in node.values():
                walk_common(v)
        elif isinstance(node, list):
            for v in node:
                walk_common(v)

    walk(schema)
    defs = schema.setdefault("definitions", {})
    for k, v in common.items():
        defs["common__" + k] = copy.deepcopy(v)
        walk_common(defs["common__" + k])
    return schema


def schema_of(kind: str) -> dict:
    return _registry().contents(KINDS[kind][0])


def document_kind(root: Node, rep: Reporter, expected: Optional[str] = None) -> Optional[str]:
    """The document's kind, from its 'kind' key; reports E002 when there is none."""
    if not root.is_map:
        rep.error("E002", root.pos, f"an Onika document is a mapping with a 'kind' key, not {_describe(root.plain())}",
                  help="start the document with 'kind: module', 'kind: types', 'kind: job' or 'kind: application'")
        return None
    kind_node = root.get("kind")
    kinds = [k for k in KINDS if k != "project"] if expected != "project" else ["project"]
    if kind_node is None:
        rep.error("E002", root.pos, "document has no 'kind' key",
                  help=f"add 'kind: {expected or 'job'}' (one of: {', '.join(kinds)})")
        return None
    k = kind_node.value
    if not isinstance(k, str) or k not in kinds:
        rep.error("E002", kind_node.pos, f"unknown document kind {k!r}{suggest(str(k), kinds)}",
                  help=f"the kinds are: {', '.join(kinds)}")
        return None
    return k


@lru_cache(maxsize=None)
def fast_validator(kind: str):
    """fastjsonschema's compiled validator of the same schema: a quick yes for
    valid documents. jsonschema stays the reference, and gives the diagnostics."""
    import fastjsonschema
    return fastjsonschema.compile(_bundled(KINDS[kind][0]))


def fast_valid(kind: str, data) -> bool:
    import fastjsonschema
    try:
        fast_validator(kind)(data)
        return True
    except fastjsonschema.JsonSchemaException:
        return False


def validate(kind: str, root: Node, rep: Reporter) -> bool:
    """Report every schema violation; True when there were none."""
    data = root.plain()
    if not root.bad and fast_valid(kind, data):
        return True
    ok = True
    for err in validator(kind).iter_errors(data):
        ok = False
        if rep.full(root.pos.file):
            break
        _report(err, root, rep)
    return ok


_TYPE_NAMES = {"object": "a mapping", "array": "a list", "string": "a string", "number": "a number",
               "integer": "an integer", "boolean": "true or false", "null": "nothing"}


def _describe(value) -> str:
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, dict):
        return "a mapping"
    if isinstance(value, list):
        return "a list"
    if isinstance(value, str):
        return f"the string {value!r}" if len(value) < 40 else "a string"
    if value is None:
        return "nothing (null)"
    if isinstance(value, int):
        return f"the integer {value}"
    if isinstance(value, float):
        return f"the number {value!r}"
    return type(value).__name__


def _where(path) -> str:
    """A readable name for the place: the last key in the path, and the item."""
    path = list(path)
    if not path:
        return "the document"
    if isinstance(path[-1], int):
        key = next((p for p in reversed(path) if isinstance(p, str)), None)
        return f"item {path[-1] + 1} of '{key}'" if key else f"item {path[-1] + 1}"
    return f"'{path[-1]}'"


def _report(err: ValidationError, root: Node, rep: Reporter) -> None:
    path = list(err.absolute_path)
    node = root.at(path)
    v = err.validator
    if node.bad and v not in ("required", "additionalProperties"):
        return  # the value was reported when it was read (a tag, a non-finite number)
    custom = err.schema.get("errorMessage") if isinstance(err.schema, dict) else None
    if v == "additionalProperties" and isinstance(err.instance, dict):
        allowed = set((err.schema.get("properties") or {}).keys())
        if allowed:
            for key in err.instance:
                if rep.full(root.pos.file):
                    return
                if key not in allowed:
                    rep.error("E003", node.key_pos(key), f"unknown key '{key}' in {_where(path)}{suggest(key, allowed)}",
                              help=f"the keys here are: {', '.join(sorted(allowed))}")
            return
        # additionalProperties with a schema (a mapping of free keys): a value is wrong
    if v == "required" and isinstance(err.instance, dict):
        for key in err.validator_value:
            if key not in err.instance:
                rep.error("E004", node.pos, f"missing required key '{key}' in {_where(path)}",
                          help=_key_help(err.schema, key))
        return
    if v in ("oneOf", "anyOf") and not custom and err.context:
        inner = best_match(err.context)
        _report(inner, root, rep)
        return
    what = _where(path)
    if custom:
        msg = (f"{what} {custom}, not {_describe(err.instance)}" if custom.startswith("must")
               else f"{what}: {custom}")
    elif v == "type":
        want = err.validator_value if isinstance(err.validator_value, list) else [err.validator_value]
        msg = f"{what} must be {' or '.join(_TYPE_NAMES.get(w, w) for w in want)}, not {_describe(err.instance)}"
    elif v == "enum":
        opts = [str(o) for o in err.validator_value]
        msg = (f"{what} must be one of {', '.join(opts)}, not {_describe(err.instance)}"
               f"{suggest(str(err.instance), opts)}")
    elif v == "const":
        msg = f"{what} must be {err.validator_value!r}, not {_describe(err.instance)}"
    elif v in ("minimum", "exclusiveMinimum", "maximum", "exclusiveMaximum"):
        rel = {"minimum": "at least", "exclusiveMinimum": "greater than",
               "maximum": "at most", "exclusiveMaximum": "less than"}[v]
        msg = f"{what} must be {rel} {err.validator_value}, not {_describe(err.instance)}"
    elif v == "minItems":
        msg = f"{what} needs at least {err.validator_value} item{'s' if err.validator_value != 1 else ''}"
    elif v == "maxItems":
        msg = f"{what} has more than {err.validator_value} items"
    elif v in ("minLength", "maxLength"):
        msg = f"{what} is too {'short' if v == 'minLength' else 'long'}"
    elif v == "pattern":
        msg = f"{what} has the wrong form: {_describe(err.instance)}"
    else:
        msg = f"{what}: {err.message}"
    rep.error("E005", node.pos, msg, help=_key_help(err.schema, None) if not custom else None)


def _key_help(schema: dict, key: Optional[str]) -> Optional[str]:
    if key is not None:
        sub = (schema.get("properties") or {}).get(key) or {}
    else:
        sub = schema
    desc = sub.get("description") if isinstance(sub, dict) else None
    if not desc and isinstance(sub, dict) and "$ref" in sub:
        try:
            desc = _registry().resolver().lookup(sub["$ref"]).contents.get("description")
        except Exception:  # a help text is optional; never fail a check over it
            desc = None
    return f"{key}: {desc}" if desc and key else desc
