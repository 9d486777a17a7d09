"""The schemas are valid JSON Schema (draft-07, which yaml-language-server
reads), and they are the same description that the checker uses: every
example validates against them when read by a plain YAML loader."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from jsonschema import Draft7Validator
from referencing import Registry, Resource
from referencing.jsonschema import DRAFT7
from ruamel.yaml import YAML

from conftest import ROOT

SCHEMAS = sorted((ROOT / "schemas").glob("*.schema.json"))
KIND_SCHEMA = {"module": "module", "types": "types", "job": "job", "application": "application",
               "project": "project"}


@pytest.mark.parametrize("path", SCHEMAS, ids=lambda p: p.name)
def test_schema_is_valid_draft7(path: Path):
    schema = json.loads(path.read_text())
    Draft7Validator.check_schema(schema)
    assert schema["$schema"] == "http://json-schema.org/draft-07/schema#"
    assert schema.get("title") and schema.get("description")


def _documents():
    docs = sorted((ROOT / "examples").rglob("*.yaml")) + sorted((ROOT / "modules").rglob("*.yaml"))
    return docs + [ROOT / "onika.yaml"]


@pytest.mark.parametrize("path", _documents(), ids=lambda p: str(p.relative_to(ROOT)))
def test_documents_validate_independently(path: Path):
    registry = Registry().with_resources(
        (p.name, Resource.from_contents(json.loads(p.read_text()), default_specification=DRAFT7)) for p in SCHEMAS)
    data = YAML(typ="safe", pure=True).load(path.read_text())
    schema = registry.contents(f"{KIND_SCHEMA[data['kind']]}.schema.json")
    errors = list(Draft7Validator(schema, registry=registry).iter_errors(data))
    assert not errors, [e.message for e in errors]
    # each document names its schema for yaml-language-server, and the path resolves
    first = path.read_text().splitlines()[0]
    assert first.startswith("# yaml-language-server: $schema=")
    target = (path.parent / first.split("=", 1)[1]).resolve()
    assert target.name == f"{KIND_SCHEMA[data['kind']]}.schema.json" and target.is_file()


def test_fast_validator_agrees_with_jsonschema_on_the_corpus():
    """The quick path (fastjsonschema) says 'valid' exactly when jsonschema does."""
    from onika import schema
    from onika.check import Workspace
    corpus = sorted((ROOT / "tests" / "check").rglob("*.yaml")) + _documents()
    compared = 0
    for path in corpus:
        try:
            data = YAML(typ="safe", pure=True).load(path.read_bytes().decode("utf-8"))
        except Exception:  # not YAML: the loader's own diagnostics cover it
            continue
        if not isinstance(data, dict) or not isinstance(data.get("kind"), str) or data["kind"] not in schema.KINDS:
            continue
        kind = data["kind"]
        ref = not list(schema.validator(kind).iter_errors(data))
        assert schema.fast_valid(kind, data) == ref, path
        compared += 1
    assert compared > 100
