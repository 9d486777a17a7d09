"""The robot models that onika check has read, kept across runs, so that a
rebuild does not parse the URDF again (yourdfpy, and the trimesh and SciPy
it imports, are most of a check's second).

robot_model.read_model is pure given the file's bytes, its folder, the tip,
ROS_PACKAGE_PATH and whether each mesh is where it is looked for. A model
read without a problem is kept in CACHE/models/KEY.json (CACHE as for the
object cache, objcache.cache_dir), KEY the SHA-256 of robot_model.py's own
source (a changed rule reads every model again), the file's absolute path
and bytes, the tip and ROS_PACKAGE_PATH; beside it, each mesh's candidate
paths and the one found. It is used only while the same candidate is still
the first that exists. A model with problems is read every time (its
diagnostics are the point). A cache that cannot be read or written is
skipped.
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from dataclasses import fields
from pathlib import Path
from typing import Optional

from . import robot_model
from .objcache import cache_dir
from .robot_model import ModelJoint, Problem, RobotModel

_RULES = Path(robot_model.__file__)


def _key(path: str, data: bytes, env: dict, tip: str) -> str:
    h = hashlib.sha256(b"onika-models 1\0")
    h.update(hashlib.sha256(_RULES.read_bytes()).digest())
    for part in (os.path.abspath(path), tip, env.get(robot_model.PACKAGE_PATH_VAR) or ""):
        h.update(part.encode("utf-8", "surrogateescape") + b"\0")
    h.update(data)
    return h.hexdigest()


def _meshes(path: str, env: dict) -> Optional[list]:
    """[[candidates, found]] for each mesh the file names, or None when it is not XML lxml reads."""
    from lxml import etree
    try:
        root = etree.parse(path, etree.XMLParser(resolve_entities=False, no_network=True)).getroot()
    except (etree.XMLSyntaxError, OSError):
        return None
    out = []
    for el in root.iter("mesh"):
        fn = el.get("filename")
        if fn is not None:
            found, looked = robot_model.find_mesh(path, fn, env)
            out.append([looked, found])
    return out


def _still(meshes: list) -> bool:
    return all(next((p for p in looked if os.path.isfile(p)), None) == found for looked, found in meshes)


def read_model(path: str, env: Optional[dict] = None, tip: str = "") -> tuple[Optional[RobotModel],
                                                                             tuple[Problem, ...]]:
    """robot_model.read_model, through the cache."""
    env = os.environ if env is None else env
    try:
        with open(path, "rb") as f:
            data = f.read()
        key = _key(path, data, env, tip)
    except OSError:
        return robot_model.read_model(path, env, tip)
    file = os.path.join(cache_dir(), "models", key + ".json")
    try:
        with open(file, encoding="utf-8") as f:
            kept = json.load(f)
        if _still(kept["meshes"]):
            m = kept["model"]
            m["joints"] = tuple(ModelJoint(**j) for j in m["joints"])
            m["held"] = tuple(m["held"])
            return RobotModel(**m), ()
    except (OSError, ValueError, KeyError, TypeError):
        pass
    model, problems = robot_model.read_model(path, env, tip)
    if model is not None and not problems:
        meshes = _meshes(path, env)
        if meshes is not None:
            m = {f.name: getattr(model, f.name) for f in fields(RobotModel)}
            m["joints"] = [{f.name: getattr(j, f.name) for f in fields(ModelJoint)} for j in model.joints]
            try:
                os.makedirs(os.path.dirname(file), exist_ok=True)
                fd, tmp = tempfile.mkstemp(dir=os.path.dirname(file), prefix=".onika-")
                with open(fd, "w", encoding="utf-8") as f:
                    json.dump({"model": m, "meshes": meshes}, f)
                os.replace(tmp, file)
            except (OSError, TypeError, ValueError):
                pass
    return model, problems
