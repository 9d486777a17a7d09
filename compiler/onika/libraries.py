"""Module libraries from other sites: onika.yaml's `libraries:`, the cache,
onika.lock, and `onika fetch`.

A library is a git repository (https://, ssh://, git:// or file://) at a
revision (a branch, a tag or a commit). git itself is the transport: every
retrieval is the `git` command, run without a shell.

The cache (ONIKA_CACHE, else $XDG_CACHE_HOME/onika/libraries, else
~/.cache/onika/libraries) holds

    git/NAME-KEY.git        a bare mirror of each library's branches and tags
    NAME-KEY/COMMIT/        the files of one commit, checked out (no .git)

where KEY is the first 16 hex digits of the SHA-256 of the URL, so that two
URLs never share a folder.

onika.lock, beside onika.yaml, holds for each library its URL, the revision
asked for, the commit it resolved to and the hash of its content. The
content hash is SHA-256 over the checked-out files in sorted order of their
paths (see tree_hash): it is what check, build and run compare the cached
folder with, each time they use it, offline (E183).

When things are found out:
  - `onika fetch` contacts each library's site. A library that is not
    locked yet, or whose url or revision in onika.yaml differs from the
    lock, is resolved and locked. One whose revision now resolves to
    another commit than the locked one (a branch or tag that moved
    upstream) is refused (E184) and stays at its locked commit, until
    `onika fetch --update`, which takes the new commits.
  - check, build and run never contact a site: they use the locked
    commit's folder in the cache, after checking its content (E183); a
    missing lock or entry (E181) or folder (E182) says to run onika fetch.
"""

from __future__ import annotations

import hashlib
import os
import re
import shutil
import stat
import subprocess
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Optional

from .diagnostics import Note, Pos, Reporter
from .source import Node, load_file

SCHEMES = ("https://", "ssh://", "git://", "file://")
LOCK_NAME = "onika.lock"
LOCK_VERSION = 1
HASH_PREFIX = "sha256:"
_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_-]*$")
_COMMIT = re.compile(r"^[0-9a-f]{40}$")
# protocols git may use for a library, also when a library's config would
# redirect it (ext:: and fd:: run programs)
_GIT_ENV = {"GIT_ALLOW_PROTOCOL": "https:ssh:git:file", "GIT_TERMINAL_PROMPT": "0", "GIT_ASKPASS": "true",
            "LC_ALL": "C"}


@dataclass(frozen=True)
class Library:
    """An entry of onika.yaml's `libraries:`."""
    name: str
    url: str
    revision: str
    pos: Pos            # the entry (its first key)
    url_pos: Pos
    revision_pos: Pos


@dataclass(frozen=True)
class Locked:
    """An entry of onika.lock."""
    name: str
    url: str
    revision: str
    commit: str         # 40 hex digits
    content: str        # "sha256:" + 64 hex digits, tree_hash of the checked-out commit


@dataclass(frozen=True)
class Use:
    """A locked library on the search path: its entry and its folder."""
    library: Library
    locked: Locked
    folder: Path


# --- onika.yaml ---------------------------------------------------------------------

def read_entries(root: Optional[Node], rep: Reporter) -> list[Library]:
    """The libraries of a project file the schema accepted, each checked
    (E180: a URL of another scheme, a revision that git would read as an
    option, a name given twice)."""
    node = root.get("libraries") if root is not None else None
    if node is None or not node.is_seq:
        return []
    out: list[Library] = []
    seen: dict[str, Pos] = {}
    for n in node.value:
        if not n.is_map or n.bad:
            continue
        name, url, rev = n.get("name"), n.get("url"), n.get("revision")
        if name is None or url is None or rev is None or any(
                x.bad or not isinstance(x.value, str) for x in (name, url, rev)):
            continue  # the schema said why (E004, E005)
        if not _NAME.match(name.value):
            continue  # the schema's pattern said why (E005)
        ok = True
        if not url.value.startswith(SCHEMES) or len(url.value) <= len(url.value.split("://")[0]) + 3:
            rep.error("E180", url.pos, f"library '{name.value}': URL '{url.value}' is not a git repository URL "
                      "Onika fetches", help="give an https://, ssh://, git:// or file:// URL")
            ok = False
        if rev.value.startswith("-") or any(c.isspace() or ord(c) < 32 for c in rev.value) or ".." in rev.value:
            rep.error("E180", rev.pos, f"library '{name.value}': revision '{rev.value}' is not a branch, tag "
                      "or commit name", help="give a branch, a tag or a commit (without spaces, '..' or a "
                      "leading '-')")
            ok = False
        if name.value in seen:
            rep.error("E180", name.pos, f"library name '{name.value}' is given twice",
                      notes=[Note(seen[name.value], "first given here")], help="give each library once")
            ok = False
        seen.setdefault(name.value, name.pos)
        if ok:
            out.append(Library(name.value, url.value, rev.value, n.pos, url.pos, rev.pos))
    return out


# --- the cache ----------------------------------------------------------------------

def cache_root(env) -> Path:
    if env.get("ONIKA_CACHE"):
        return Path(env["ONIKA_CACHE"])
    base = env.get("XDG_CACHE_HOME") or os.path.join(env.get("HOME") or str(Path.home()), ".cache")
    return Path(base) / "onika" / "libraries"


def _key(lib_name: str, url: str) -> str:
    return f"{lib_name}-{hashlib.sha256(url.encode()).hexdigest()[:16]}"


def folder_of(cache: Path, locked: Locked) -> Path:
    return cache / _key(locked.name, locked.url) / locked.commit


def mirror_of(cache: Path, lib: Library) -> Path:
    return cache / "git" / f"{_key(lib.name, lib.url)}.git"


def tree_hash(folder: Path) -> str:
    """SHA-256 over the files under folder, in sorted order of their
    relative paths ('/'-separated): for each, a type letter (f a file, x an
    executable file, l a symbolic link), the path, NUL, the length, NUL and
    the bytes (a link's target). Folders are not hashed (git keeps no empty
    folder). Anything else under folder (a FIFO, a device) makes the hash
    one that no lock holds."""
    h = hashlib.sha256(b"onika-tree-1\0")
    entries: list[tuple[str, Path]] = []
    for top, dirs, files in os.walk(folder):
        dirs.sort()
        for f in files:
            p = Path(top) / f
            entries.append((p.relative_to(folder).as_posix(), p))
        for d in dirs:
            p = Path(top) / d
            if p.is_symlink():  # os.walk does not enter it: hash it as a link
                entries.append((p.relative_to(folder).as_posix(), p))
    for rel, p in sorted(entries):
        st = os.lstat(p)
        if stat.S_ISLNK(st.st_mode):
            kind, data = b"l", os.readlink(p).encode()
        elif stat.S_ISREG(st.st_mode):
            kind, data = (b"x" if st.st_mode & 0o111 else b"f"), p.read_bytes()
        else:
            kind, data = b"?", b""
        h.update(kind + rel.encode() + b"\0" + str(len(data)).encode() + b"\0" + data)
    return HASH_PREFIX + h.hexdigest()


# --- onika.lock ---------------------------------------------------------------------

def lock_path(project_file: Path) -> Path:
    return project_file.parent / LOCK_NAME


def read_lock(path: Path, shown: str, rep: Reporter) -> tuple[Optional[dict[str, Locked]], object]:
    """(the entries by name, the SourceFile) of onika.lock; (None, None)
    when there is no lock; (None, source) when it cannot be read (E186,
    or the loader's own E001/E007)."""
    if not os.path.lexists(path):
        return None, None
    before = rep.error_count
    src = load_file(str(path), shown, rep)
    if rep.error_count > before:
        return None, src
    root = src.root

    def bad(node: Optional[Node], what: str) -> tuple[None, object]:
        rep.error("E186", node.pos if node is not None else Pos(shown, 1, 1), f"onika.lock: {what}",
                  help="onika.lock is written by 'onika fetch': remove it and run 'onika fetch' again")
        return None, src

    if root is None or not root.is_map or (root.get("kind") and root.get("kind").value) != "lock":
        return bad(root, "not a lock file (it should start with 'kind: lock')")
    v = root.get("version")
    if v is None or v.value != LOCK_VERSION:
        return bad(v or root, f"version {v.value if v else '(none)'}: this Onika reads lock version {LOCK_VERSION}")
    libs = root.get("libraries")
    if libs is None or not libs.is_seq:
        return bad(libs or root, "'libraries' should be a list")
    out: dict[str, Locked] = {}
    for n in libs.value:
        fields = {}
        for key in ("name", "url", "revision", "commit", "content"):
            x = n.get(key) if n.is_map else None
            if x is None or not isinstance(x.value, str):
                return bad(x or n, f"entry without a '{key}' string")
            fields[key] = x.value
        if not _COMMIT.match(fields["commit"]):
            return bad(n.get("commit"), f"commit '{fields['commit']}' is not 40 hex digits")
        if not re.match(r"^sha256:[0-9a-f]{64}$", fields["content"]):
            return bad(n.get("content"), f"content '{fields['content']}' is not sha256: and 64 hex digits")
        out[fields["name"]] = Locked(**fields)
    return out, src


def _q(s: str) -> str:
    """A YAML double-quoted scalar (JSON's escapes are YAML's)."""
    import json
    return json.dumps(s)


def lock_text(entries: list[Locked]) -> str:
    lines = ["# onika.lock: written by 'onika fetch' (onika fetch --update to take moved revisions);",
             "# read by onika check, build and run, which use these commits offline. Do not edit.",
             "kind: lock", f"version: {LOCK_VERSION}", "libraries:" + ("" if entries else " []")]
    for e in sorted(entries, key=lambda e: e.name):
        lines += [f"  - name: {_q(e.name)}", f"    url: {_q(e.url)}", f"    revision: {_q(e.revision)}",
                  f"    commit: {_q(e.commit)}", f"    content: {_q(e.content)}"]
    return "\n".join(lines) + "\n"


# --- check, build, run: the locked folders ----------------------------------------------

def locked_folders(libs: list[Library], lock: Optional[dict[str, Locked]], lock_shown: str, cache: Path,
                   rep: Reporter) -> list[Use]:
    """The cached folder of each library, checked against the lock: E181
    (not locked, or locked for another URL or revision), E182 (not in the
    cache), E183 (content differs from the lock). Never contacts a site."""
    out: list[Use] = []
    for lib in libs:
        lk = lock.get(lib.name) if lock is not None else None
        if lk is None:
            rep.error("E181", lib.pos, f"library '{lib.name}' is not locked: "
                      + (f"there is no {lock_shown}" if lock is None else f"{lock_shown} has no entry for it"),
                      help="run 'onika fetch' (it retrieves the libraries and writes onika.lock)")
            continue
        if (lk.url, lk.revision) != (lib.url, lib.revision):
            what = "URL" if lk.url != lib.url else "revision"
            pos = lib.url_pos if what == "URL" else lib.revision_pos
            rep.error("E181", pos, f"library '{lib.name}' is locked for {what} "
                      f"'{lk.url if what == 'URL' else lk.revision}', not this one",
                      help="run 'onika fetch' to lock what onika.yaml asks for")
            continue
        folder = folder_of(cache, lk)
        if not folder.is_dir():
            rep.error("E182", lib.pos, f"library '{lib.name}' (commit {lk.commit[:12]}) is not in the cache "
                      f"({folder})", help="run 'onika fetch' (the cache is ONIKA_CACHE, else "
                      "$XDG_CACHE_HOME/onika/libraries)")
            continue
        try:
            got = tree_hash(folder)
        except OSError as e:
            got = f"unreadable ({e.strerror or e}: {e.filename})"
        if got != lk.content:
            rep.error("E183", lib.pos, f"library '{lib.name}': the cached copy ({folder}) does not match "
                      f"{lock_shown}: its content is {got}, the lock says {lk.content}",
                      help="a file in the cache was changed: run 'onika fetch', which checks the locked commit "
                      "out again (change a library in its own repository, never in the cache)")
            continue
        out.append(Use(lib, lk, folder))
    return out


# --- onika fetch ----------------------------------------------------------------------

class GitError(Exception):
    pass


def _git(args: list[str], *, git_dir: Optional[Path] = None, env_extra: Optional[dict] = None,
         timeout: float = 300) -> str:
    cmd = ["git"] + ([f"--git-dir={git_dir}"] if git_dir else []) + args  # args: options first, then '--end-of-options' or '--'

    env = {**os.environ, **_GIT_ENV, **(env_extra or {})}
    try:
        r = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=timeout, stdin=subprocess.DEVNULL)
    except FileNotFoundError:
        raise GitError("the git command is not installed (Debian: apt-get install git)") from None
    except subprocess.TimeoutExpired:
        raise GitError(f"git {args[0]} took more than {timeout:g} s") from None
    if r.returncode != 0:
        said = [ln.strip() for ln in r.stderr.splitlines() if ln.strip()]
        raise GitError("; ".join(said[-2:]) or f"git {args[0]} failed (exit {r.returncode})")
    return r.stdout


def _resolve(mirror: Path, revision: str) -> Optional[str]:
    """The commit a revision names in the mirror: a branch, then a tag, then
    a commit (in full or abbreviated)."""
    for ref in (f"refs/heads/{revision}", f"refs/tags/{revision}", revision):
        try:
            return _git(["rev-parse", "--verify", "--quiet", "--end-of-options", ref + "^{commit}"],
                        git_dir=mirror).strip()
        except GitError:
            continue
    return None


def _has_commit(mirror: Path, commit: str) -> bool:
    try:
        _git(["cat-file", "-e", commit + "^{commit}"], git_dir=mirror)
        return True
    except GitError:
        return False


def _check_out(mirror: Path, commit: str, dest: Path) -> None:
    """The files of commit into dest (which must not exist), through a
    temporary folder beside it renamed at the end, so that a folder in the
    cache is always complete."""
    dest.parent.mkdir(parents=True, exist_ok=True)
    tmp = dest.parent / f".tmp-{commit}-{os.getpid()}"
    if tmp.exists():
        shutil.rmtree(tmp)
    index = dest.parent / f".index-{commit}-{os.getpid()}"
    try:
        env = {"GIT_INDEX_FILE": str(index)}
        tmp.mkdir()
        tree = [f"--work-tree={tmp}"]   # a work tree of the bare mirror, for these two commands only
        _git(tree + ["read-tree", commit], git_dir=mirror, env_extra=env)
        _git(tree + ["checkout-index", "--all", "--force"], git_dir=mirror, env_extra=env)
        try:
            os.rename(tmp, dest)
        except OSError:
            if not dest.is_dir():
                raise
            # another onika fetch checked the same commit out meanwhile: its folder is checked by the caller
    finally:
        if index.exists():
            index.unlink()
        if tmp.exists():
            shutil.rmtree(tmp)


def fetch(libs: list[Library], lock: Optional[dict[str, Locked]], lock_shown: str, cache: Path, update: bool,
          rep: Reporter, say: Callable[[str], None]) -> list[Locked]:
    """Retrieve every library, and the lock to write: each library at its
    locked commit, or resolved anew when it is not locked for its URL and
    revision, or when update is set. A revision that moved upstream is
    E184 without update, and keeps its locked commit."""
    out: list[Locked] = []
    for lib in libs:
        old = lock.get(lib.name) if lock else None
        if old is not None and (old.url, old.revision) != (lib.url, lib.revision):
            old = None  # onika.yaml asks for something else: lock it anew
        mirror = mirror_of(cache, lib)
        try:
            if not (mirror / "HEAD").exists():
                mirror.parent.mkdir(parents=True, exist_ok=True)
                _git(["init", "--bare", "--quiet", str(mirror)])
            _git(["fetch", "--quiet", "--prune", "--no-tags", "--end-of-options", lib.url,
                  "+refs/heads/*:refs/heads/*", "+refs/tags/*:refs/tags/*"], git_dir=mirror)
            head = _resolve(mirror, lib.revision)
            if head is None and re.match(r"^[0-9a-f]{7,40}$", lib.revision):
                _git(["fetch", "--quiet", "--end-of-options", lib.url, lib.revision], git_dir=mirror)
                head = _resolve(mirror, lib.revision)
            if head is None:
                rep.error("E185", lib.revision_pos, f"library '{lib.name}': {lib.url} has no branch, tag or "
                          f"commit '{lib.revision}'", help="give a revision that the repository has "
                          "(git ls-remote URL lists its branches and tags)")
                if old:
                    out.append(old)
                continue
            commit = head
            if old is not None and old.commit != head:
                if update:
                    say(f"library '{lib.name}': {lib.revision} moved from {old.commit[:12]} to {head[:12]}: updated")
                else:
                    rep.error("E184", lib.revision_pos, f"library '{lib.name}': revision '{lib.revision}' moved "
                              f"upstream since it was locked: {lock_shown} has commit {old.commit}, {lib.url} "
                              f"now has {head}",
                              help="the locked commit stays in use; to take the new one, read what changed and "
                                   "run 'onika fetch --update'")
                    commit = old.commit
            if not _has_commit(mirror, commit):
                _git(["fetch", "--quiet", "--end-of-options", lib.url, commit], git_dir=mirror)
            entry = _ensure_folder(lib, commit, old if old is not None and old.commit == commit else None,
                                   mirror, cache, lock_shown, rep, say)
        except GitError as e:
            rep.error("E185", lib.url_pos, f"library '{lib.name}': git could not fetch {lib.url}: {e}",
                      help="check the URL and that the site can be reached (git ls-remote URL)")
            entry = old
        except OSError as e:
            rep.error("E185", lib.pos, f"library '{lib.name}': cannot write the cache {cache}: "
                      f"{e.strerror or e}", help="make the cache folder writable, or set ONIKA_CACHE")
            entry = old
        if entry is not None:
            out.append(entry)
    return out


def _ensure_folder(lib: Library, commit: str, old: Optional[Locked], mirror: Path, cache: Path, lock_shown: str,
                   rep: Reporter, say: Callable[[str], None]) -> Optional[Locked]:
    """The commit's folder in the cache, checked out again when it does
    not match the lock; its lock entry, or None (E183)."""
    dest = cache / _key(lib.name, lib.url) / commit
    if dest.is_dir():
        got = tree_hash(dest)
        if old is None or got == old.content:
            return Locked(lib.name, lib.url, lib.revision, commit, got) if old is None else old
        say(f"library '{lib.name}': the cached copy did not match {lock_shown} ({got}, the lock says "
            f"{old.content}): checked out again")
        _make_writable(dest)
        shutil.rmtree(dest)
    _check_out(mirror, commit, dest)
    got = tree_hash(dest)
    if old is not None and got != old.content:
        rep.error("E183", lib.pos, f"library '{lib.name}': commit {commit} does not match {lock_shown}: its "
                  f"content is {got}, the lock says {old.content}",
                  help="the lock or the repository was changed by hand: read what the commit holds, remove the "
                  "library's entry from onika.lock and run 'onika fetch' again")
        return old
    if old is None:
        say(f"library '{lib.name}': {lib.revision} is commit {commit[:12]}")
    return Locked(lib.name, lib.url, lib.revision, commit, got)


def _make_writable(folder: Path) -> None:
    for top, dirs, _ in os.walk(folder):
        for d in dirs:
            p = Path(top) / d
            if not p.is_symlink():
                p.chmod(p.stat().st_mode | stat.S_IWUSR | stat.S_IXUSR)
