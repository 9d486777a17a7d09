"""The cache of module objects, shared by every application and output folder.

build.ninja runs each module source's compile through this file, as a
script (standard library only, so that it starts fast):

    python3 -S objcache.py OUT -- CC FLAGS... -MD -MF OUT.d -c SOURCE -o OUT

An object is found by what it is made from:

    key      = SHA-256(compiler, its command line, the source's bytes)
    manifest = CACHE/objects/KE/KEY.json: the headers each stored object was
               compiled with (from the compiler's depfile), with the SHA-256
               of each header's bytes, and the object's name
    object   = CACHE/objects/OB/OBJECT.o

The compiler is named by its resolved path, size and modification time (a
new compiler package changes them). The command line holds relative paths
only where they are the same in every output folder (build.ninja runs in
the output folder: `-I include`, `obj/MODULE/x.o`), so the ports header,
generated per module, is the same file content in every application whose
module has the same descriptor, and two applications that share a module
compile it once. A hit copies the object to OUT and writes the depfile for
ninja; a miss compiles, then stores the object and the manifest. Files are
written under a temporary name and renamed, so concurrent builds never see
half a file (two that miss at once both compile; the last manifest wins).
A cache that cannot be read or written is skipped, never a failed build.

It prints one line for onika build to count: `onika-cache: hit OUT` or
`onika-cache: miss OUT`.

CACHE is $ONIKA_CACHE, else $XDG_CACHE_HOME/onika, else ~/.cache/onika.
Nothing is ever evicted: remove the folder to empty it.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import subprocess
import sys
import tempfile

FORMAT = "onika-objcache 1"   # changes when the key's recipe changes
KEEP = 8                       # entries per manifest: the newest header sets of one source


def cache_dir() -> str:
    """The cache's folder (not created)."""
    d = os.environ.get("ONIKA_CACHE")
    if d:
        return d
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return os.path.join(base, "onika")


def _sha(path: str) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def compiler_id(cc: str) -> str:
    found = shutil.which(cc)
    if found is None:
        return cc
    real = os.path.realpath(found)
    st = os.stat(real)
    return f"{real}:{st.st_size}:{st.st_mtime_ns}"


def read_depfile(path: str) -> list[str]:
    """The prerequisites of a Make rule as gcc -MD writes it."""
    with open(path, encoding="utf-8", errors="surrogateescape") as f:
        text = f.read().replace("\\\n", " ")
    _, _, rest = text.partition(": ")
    deps, word, i = [], "", 0
    while i < len(rest):
        c = rest[i]
        if c == "\\" and i + 1 < len(rest) and rest[i + 1] == " ":
            word, i = word + " ", i + 2
            continue
        if c.isspace():
            if word:
                deps.append(word)
            word = ""
        else:
            word += c
        i += 1
    if word:
        deps.append(word)
    return deps


def _write(path: str, data: bytes) -> None:
    """Write a whole file: a temporary file beside it, renamed over it."""
    folder = os.path.dirname(path) or "."
    os.makedirs(folder, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=".onika-")
    try:
        with open(fd, "wb") as f:
            f.write(data)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def _copy(src: str, dst: str) -> None:
    with open(src, "rb") as f:
        _write(dst, f.read())


def _escape(path: str) -> str:
    return path.replace(" ", "\\ ")


def main(argv: list[str]) -> int:
    if len(argv) < 4 or argv[1] != "--":
        sys.stderr.write("usage: objcache.py OUT -- COMPILER ARGS...\n")
        return 2
    out, cmd = argv[0], argv[2:]
    source = cmd[cmd.index("-c") + 1]
    depfile = cmd[cmd.index("-MF") + 1]
    if os.path.lexists(out):
        os.unlink(out)   # never write through a link left there
    root = os.path.join(cache_dir(), "objects")
    try:
        h = hashlib.sha256(f"{FORMAT}\0{compiler_id(cmd[0])}\0".encode())
        h.update("\0".join(cmd).encode("utf-8", "surrogateescape") + b"\0")
        with open(source, "rb") as f:
            h.update(f.read())
        key = h.hexdigest()
        manifest = os.path.join(root, key[:2], key + ".json")
        entries = []
        if os.path.exists(manifest):
            with open(manifest, encoding="utf-8") as f:
                entries = json.load(f)["entries"]
        seen: dict[str, str] = {}

        def same(path: str, digest: str) -> bool:
            if path not in seen:
                try:
                    seen[path] = _sha(path)
                except OSError:
                    seen[path] = ""
            return seen[path] == digest

        for e in entries:
            obj = os.path.join(root, e["object"][:2], e["object"] + ".o")
            if all(same(p, d) for p, d in e["deps"]) and os.path.exists(obj):
                _copy(obj, out)
                deps = " ".join(_escape(p) for p in [source] + [p for p, _ in e["deps"]])
                _write(depfile, f"{_escape(out)}: {deps}\n".encode("utf-8", "surrogateescape"))
                print(f"onika-cache: hit {out}", flush=True)
                return 0
    except (OSError, ValueError, KeyError, TypeError) as e:
        print(f"onika-cache: unusable ({e})", flush=True)
        key = None
    rc = subprocess.run(cmd).returncode
    if rc != 0 or key is None:
        return rc
    try:
        deps = [[p, _sha(p)] for p in read_depfile(depfile) if p != source]
        obj = hashlib.sha256((key + json.dumps(deps)).encode("utf-8", "surrogateescape")).hexdigest()
        _copy(out, os.path.join(root, obj[:2], obj + ".o"))
        kept = [e for e in entries if e.get("object") != obj][:KEEP - 1]
        _write(manifest, json.dumps({"entries": [{"deps": deps, "object": obj}] + kept}).encode())
    except (OSError, ValueError) as e:
        print(f"onika-cache: not stored ({e})", flush=True)
    print(f"onika-cache: miss {out}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
