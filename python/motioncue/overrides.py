"""Tunings: a base engine TOML plus overrides written ``FILE:KEY=VALUE``.

``FILE`` is ``engine`` (the engine configuration itself) or ``cueing`` (the cueing file its
``[files] cueing`` names); ``KEY`` is a dotted TOML key, the table path then the key, with an
optional element index for arrays::

    cueing:translational.x.gain=0.5
    engine:guard.stroke_margin_m=0.03
    cueing:mpc.weights.perception[0]=2.0
    engine:engine.plant=off              # a string needs no quotes

An override must name a key that the file has (an unknown key is refused here, naming the
key, the value and the file, with the nearest keys of that table); the value keeps the key's
type (an integer given for a float key becomes a float). Ranges are the C++ loader's: the
overridden files are written to a folder and loaded by ``motioncue check`` before anything
runs, and its refusals are reported against the override and the original file.

Pure Python (tomllib); nothing here imports the native module.
"""
from __future__ import annotations

import copy
import dataclasses
import difflib
import functools
import hashlib
import json
import math
import os
import pathlib
import re
import subprocess
import tomllib
from typing import Any, Iterable, Sequence

FILES = ("engine", "cueing")
_KEY_RE = re.compile(r"^(?P<path>[A-Za-z0-9_\-]+(?:\.[A-Za-z0-9_\-]+)*)(?P<index>(?:\[\d+\])*)$")


class OverrideError(ValueError):
    """A refused override or tuning: the message names the key, the value and the file."""


@dataclasses.dataclass(frozen=True)
class Override:
    file: str                 # "engine" or "cueing"
    key: str                  # dotted key, e.g. "translational.x.gain"
    index: tuple[int, ...]    # array element, () for the whole value
    value: Any                # the TOML value (after coercion to the key's type)
    text: str                 # as written, "cueing:translational.x.gain=0.5"

    @property
    def name(self) -> str:
        """The column name: FILE:KEY[i]."""
        return f"{self.file}:{self.key}" + "".join(f"[{i}]" for i in self.index)


def parse_value(text: str) -> Any:
    """A TOML value (0.5, 2, true, "a", [1, 2]); anything TOML cannot read is a plain string."""
    try:
        return tomllib.loads("v = " + text)["v"]
    except tomllib.TOMLDecodeError:
        return text


def split_override(text: str) -> tuple[str, str, tuple[int, ...], str]:
    """FILE:KEY=VALUE -> (file, dotted key, index, value text); OverrideError when malformed."""
    head, eq, value = text.partition("=")
    file, colon, key = head.strip().partition(":")
    if not eq or not colon or not key:
        raise OverrideError(f"override '{text}': write it FILE:KEY=VALUE, FILE one of {', '.join(FILES)} "
                            f"(e.g. cueing:translational.x.gain=0.5)")
    file = file.strip()
    if file not in FILES:
        raise OverrideError(f"override '{text}': file '{file}' is not one of {', '.join(FILES)}")
    m = _KEY_RE.match(key.strip())
    if not m:
        raise OverrideError(f"override '{text}': key '{key}' is not a dotted TOML key (table.key or table.key[i])")
    index = tuple(int(i) for i in re.findall(r"\[(\d+)\]", m["index"]))
    return file, m["path"], index, value.strip()


def _describe(file_path: pathlib.Path) -> str:
    try:
        return os.path.relpath(file_path)
    except ValueError:
        return str(file_path)


def _lookup(doc: dict, key: str, index: Sequence[int], text: str, value_text: str, file_path: pathlib.Path):
    parts = key.split(".")
    node: Any = doc
    for depth, p in enumerate(parts):
        if not isinstance(node, dict) or p not in node:
            where = ".".join(parts[:depth]) or "(top level)"
            have = sorted(node) if isinstance(node, dict) else []
            near = difflib.get_close_matches(p, have, n=3)
            hint = f"; did you mean {', '.join(near)}?" if near else (f"; it has {', '.join(have)}" if have else "")
            raise OverrideError(f"{_describe(file_path)}: override '{text}': unknown key '{key}' "
                                f"(value {value_text}): [{where}] has no '{p}'{hint}")
        node = node[p]
    if isinstance(node, dict):
        raise OverrideError(f"{_describe(file_path)}: override '{text}': '{key}' is a table, not a key "
                            f"(value {value_text}); its keys: {', '.join(sorted(node))}")
    for i in index:
        if not isinstance(node, list) or i >= len(node):
            n = len(node) if isinstance(node, list) else 0
            raise OverrideError(f"{_describe(file_path)}: override '{text}': index [{i}] of '{key}' "
                                f"(value {value_text}) is out of range: " +
                                (f"the array has {n} elements" if isinstance(node, list) else "the value is not an array"))
        node = node[i]
    return node


def _coerce(old: Any, new: Any, text: str, value_text: str, file_path: pathlib.Path) -> Any:
    """The override's value in the type of the key it replaces."""
    def kind(v):
        if isinstance(v, bool):
            return "boolean"
        if isinstance(v, (int, float)):
            return "number"
        if isinstance(v, str):
            return "string"
        if isinstance(v, list):
            return "array"
        return type(v).__name__
    if kind(old) != kind(new):
        raise OverrideError(f"{_describe(file_path)}: override '{text}': value {value_text} is a {kind(new)}; "
                            f"the key is a {kind(old)} (now {json.dumps(old)})")
    if isinstance(old, float) and isinstance(new, int) and not isinstance(new, bool):
        return float(new)
    if isinstance(old, int) and not isinstance(old, bool) and isinstance(new, float):
        if not new.is_integer():
            raise OverrideError(f"{_describe(file_path)}: override '{text}': value {value_text} is not an integer; "
                                f"the key takes integers (now {old})")
        return int(new)
    return new


# ---- TOML text -------------------------------------------------------------------------

def toml_value(v: Any) -> str:
    """A TOML literal that reads back as exactly v (floats by repr: shortest round trip)."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        r = repr(v)
        return r if any(c in r for c in ".en") else r + ".0"
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{_toml_key(k)} = {toml_value(x)}" for k, x in v.items()) + "}"
    raise TypeError(f"no TOML literal for {v!r}")


def _toml_key(k: str) -> str:
    return k if re.fullmatch(r"[A-Za-z0-9_\-]+", k) else json.dumps(k)


def dump_toml(doc: dict) -> str:
    """A document as TOML (tables as [a.b] headers; no comments)."""
    out: list[str] = []

    def table(prefix: list[str], d: dict):
        scalars = {k: v for k, v in d.items() if not isinstance(v, dict)}
        if prefix and (scalars or not d):
            out.append("[" + ".".join(_toml_key(p) for p in prefix) + "]")
        for k, v in scalars.items():
            out.append(f"{_toml_key(k)} = {toml_value(v)}")
        if scalars:
            out.append("")
        for k, v in d.items():
            if isinstance(v, dict):
                table(prefix + [k], v)
    table([], doc)
    return "\n".join(out) + "\n"


_HEADER_RE = re.compile(r"^\s*\[\s*([^\[\]]+?)\s*\]\s*(#.*)?$")


def _value_end(text: str, start: int) -> int:
    """Where the TOML value starting at text[start] ends (before a comment or the line's end)."""
    depth, i, n = 0, start, len(text)
    while i < n:
        c = text[i]
        if c in "\"'":
            q3 = text[i:i + 3]
            if q3 in ('"""', "'''"):
                j = text.find(q3, i + 3)
                i = (j + 3) if j >= 0 else n
                continue
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if (c == '"' and text[j] == "\\") else 1
            i = j + 1
            continue
        if c in "[{":
            depth += 1
        elif c in "]}":
            depth -= 1
        elif c == "#" or (c == "\n" and depth == 0):
            if depth == 0:
                return i
            if c == "#":  # a comment inside a multi-line array: skip to the line's end
                j = text.find("\n", i)
                i = n if j < 0 else j
                continue
        i += 1
    return n


@functools.lru_cache(maxsize=64)
def _key_spans(text: str) -> dict[str, tuple[int, int]]:
    """Dotted key -> (start, end) of its value text, for keys written `key = value` under a
    [table] header (the layout the shipped files use)."""
    spans: dict[str, tuple[int, int]] = {}
    table: list[str] = []
    pos = 0
    while pos < len(text):
        le = text.find("\n", pos)
        le = len(text) if le < 0 else le
        line = text[pos:le]
        h = _HEADER_RE.match(line)
        if h and not line.lstrip().startswith("[["):
            table = [p.strip().strip('"') for p in h.group(1).split(".")]
            pos = le + 1
            continue
        m = re.match(r'^\s*("?)([A-Za-z0-9_\-]+)\1\s*=\s*', line)
        if m:
            start = pos + m.end()
            end = _value_end(text, start)
            spans[".".join(table + [m.group(2)])] = (start, end)
            nl = text.find("\n", end)
            pos = len(text) if nl < 0 else nl + 1
            continue
        pos = le + 1
    return spans


def edit_toml_text(text: str, changes: dict[str, Any]) -> str | None:
    """text with each dotted key's value replaced in place (comments and layout kept); None
    when a key is not written as `key = value` under its [table] header (then the caller
    writes the whole document instead)."""
    spans = _key_spans(text)
    if any(k not in spans for k in changes):
        return None
    for key in sorted(changes, key=lambda k: spans[k][0], reverse=True):
        start, end = spans[key]
        old = text[start:end]
        trailing = old[len(old.rstrip()):]
        text = text[:start] + toml_value(changes[key]) + trailing + text[end:]
    return text


def _set(doc: dict, key: str, index: Sequence[int], value: Any) -> None:
    parts = key.split(".")
    node = doc
    for p in parts[:-1]:
        node = node[p]
    if not index:
        node[parts[-1]] = value
        return
    arr = node[parts[-1]]
    for i in index[:-1]:
        arr = arr[i]
    arr[index[-1]] = value


def render(text: str, doc: dict, changes: dict[str, Any]) -> str:
    """The file with `changes` (dotted key -> whole new value) applied: the original text
    edited in place when that reads back as the expected document, else the document
    written out whole."""
    expected = copy.deepcopy(doc)
    for k, v in changes.items():
        _set(expected, k, (), v)
    edited = edit_toml_text(text, changes) if changes else text
    if edited is not None:
        try:
            if tomllib.loads(edited) == expected:
                return edited
        except tomllib.TOMLDecodeError:
            pass
    return dump_toml(expected)


# ---- a tuning -----------------------------------------------------------------------------

@dataclasses.dataclass
class BaseConfig:
    """An engine configuration and its cueing file, read once."""
    engine_path: pathlib.Path
    engine_text: str
    engine_doc: dict
    cueing_path: pathlib.Path
    cueing_text: str
    cueing_doc: dict
    given: str = ""           # the engine file's path as given (the table's label)

    @classmethod
    def load(cls, engine_path: str | os.PathLike) -> "BaseConfig":
        p = pathlib.Path(engine_path).resolve()
        try:
            et = p.read_text()
        except OSError as e:
            raise OverrideError(f"{engine_path}: cannot read the engine configuration: {e.strerror}") from None
        try:
            ed = tomllib.loads(et)
        except tomllib.TOMLDecodeError as e:
            raise OverrideError(f"{engine_path}: not TOML: {e}") from None
        cue = ed.get("files", {}).get("cueing")
        if not isinstance(cue, str):
            raise OverrideError(f"{engine_path}: [files] cueing: missing (the cueing file the overrides 'cueing:' change)")
        cp = (p.parent / cue).resolve()
        try:
            ct = cp.read_text()
            cd = tomllib.loads(ct)
        except OSError as e:
            raise OverrideError(f"{engine_path}: [files] cueing = \"{cue}\": cannot read {cp}: {e.strerror}") from None
        except tomllib.TOMLDecodeError as e:
            raise OverrideError(f"{cp}: not TOML: {e}") from None
        return cls(p, et, ed, cp, ct, cd, str(engine_path))

    def path_of(self, file: str) -> pathlib.Path:
        return self.engine_path if file == "engine" else self.cueing_path

    def doc_of(self, file: str) -> dict:
        return self.engine_doc if file == "engine" else self.cueing_doc


def make_override(base: BaseConfig, text: str) -> Override:
    """Parses FILE:KEY=VALUE and checks it against the base's files (key, index, type)."""
    file, key, index, value_text = split_override(text)
    path = base.path_of(file)
    if file == "engine" and key.split(".")[0] == "files":
        raise OverrideError(f"{_describe(path)}: override '{text}': the [files] of a tuning are its base's; "
                            f"give another engine file (--config) instead")
    old = _lookup(base.doc_of(file), key, index, text, value_text, path)
    value = _coerce(old, parse_value(value_text), text, value_text, path)
    return Override(file, key, index, value, text)


def override_for(base: BaseConfig, name: str, value: Any) -> Override:
    """An override of the column name FILE:KEY[i] to a Python value (the sampler's)."""
    return make_override(base, f"{name}={toml_value(value)}")


@dataclasses.dataclass
class Tuning:
    """A base engine configuration plus overrides; renders the two files of a run."""
    base: BaseConfig
    overrides: tuple[Override, ...] = ()
    _digest: str | None = dataclasses.field(default=None, compare=False, repr=False)

    def changes(self, file: str) -> dict[str, Any]:
        """Dotted key -> new whole value, for one file."""
        out: dict[str, Any] = {}
        doc = self.base.doc_of(file)
        for o in self.overrides:
            if o.file != file:
                continue
            if not o.index:
                out[o.key] = o.value
                continue
            if o.key not in out:
                node = doc
                for p in o.key.split("."):
                    node = node[p]
                out[o.key] = copy.deepcopy(node)
            arr = out[o.key]
            for i in o.index[:-1]:
                arr = arr[i]
            arr[o.index[-1]] = o.value
        return out

    def texts(self, cueing_file: str | os.PathLike) -> tuple[str, str]:
        """(engine TOML, cueing TOML) for a run whose cueing file will be at `cueing_file`:
        the engine's other [files] made absolute so that the files work from any folder."""
        cueing = render(self.base.cueing_text, self.base.cueing_doc, self.changes("cueing"))
        eng_changes = self.changes("engine")
        files = dict(self.base.engine_doc.get("files", {}))
        for k, v in files.items():
            v = eng_changes.get(f"files.{k}", v)
            if isinstance(v, str):
                eng_changes[f"files.{k}"] = str((self.base.engine_path.parent / v).resolve())
        eng_changes["files.cueing"] = str(pathlib.Path(cueing_file).resolve())
        engine = render(self.base.engine_text, self.base.engine_doc, eng_changes)
        return engine, cueing

    def cueing_text(self, header: str = "") -> str:
        """The overridden cueing file as it would be shipped (comments kept), with a header."""
        return header + render(self.base.cueing_text, self.base.cueing_doc, self.changes("cueing"))

    def values(self) -> dict[str, Any]:
        return {o.name: o.value for o in self.overrides}

    def digest(self) -> str:
        """Identifies the tuning's content (its two rendered files), not how it was written."""
        if self._digest is None:
            e, c = self.texts("/cueing.toml")
            self._digest = hashlib.sha256((e + "\0" + c).encode()).hexdigest()[:16]
        return self._digest


def tuning(base: BaseConfig, overrides: Iterable[str | Override]) -> Tuning:
    out = []
    for o in overrides:
        out.append(o if isinstance(o, Override) else make_override(base, o))
    names = [o.name for o in out]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise OverrideError(f"{_describe(base.engine_path)}: a tuning overrides {', '.join(dup)} twice")
    return Tuning(base, tuple(out))


def write_tuning(t: Tuning, folder: str | os.PathLike) -> pathlib.Path:
    """Writes the run's engine.toml and cueing.toml into folder; returns engine.toml's path."""
    folder = pathlib.Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    cue = folder / "cueing.toml"
    engine_text, cueing_text = t.texts(cue)
    cue.write_text(cueing_text)
    eng = folder / "engine.toml"
    eng.write_text(engine_text)
    return eng


_ERR_RE = re.compile(r"^motioncue: error: (?P<file>[^:]+?)(?::(?P<line>\d+))?: (?P<msg>.*)$")


def check_tunings(motioncue: str, tunings: Sequence[Tuning], folder: str | os.PathLike) -> None:
    """Writes every tuning into folder/<k>/ and lets `motioncue check` load them all (the C++
    loader's ranges and the engine's own checks); raises OverrideError listing every refusal
    against the overrides and the original files."""
    folder = pathlib.Path(folder)
    paths = [write_tuning(t, folder / f"check{k}") for k, t in enumerate(tunings)]
    errors: list[str] = []
    # in chunks: a command line has a length limit
    for lo in range(0, len(paths), 200):
        chunk = paths[lo:lo + 200]
        cmd = [motioncue, "check", "--quiet"]
        for p in chunk:
            cmd += ["--config", str(p)]
        try:
            r = subprocess.run(cmd, capture_output=True, text=True)
        except OSError as e:
            raise OverrideError(f"cannot run {motioncue}: {e.strerror} (build it: scripts/setup.sh)") from None
        if r.returncode not in (0, 2):
            raise OverrideError(f"{motioncue} check failed (exit {r.returncode}): {r.stderr.strip()}")
        for line in r.stderr.splitlines():
            errors.append(_explain(line, tunings, paths, folder))
    if errors:
        raise OverrideError("refused before anything ran:\n  " + "\n  ".join(dict.fromkeys(errors)))


def _explain(line: str, tunings: Sequence[Tuning], paths: Sequence[pathlib.Path], folder: pathlib.Path) -> str:
    """A loader message about a written file, told against the override and the original file."""
    m = _ERR_RE.match(line.strip())
    if not m:
        return line.strip()
    file = pathlib.Path(m["file"])
    try:
        k = int(file.resolve().relative_to(folder.resolve()).parts[0][len("check"):])
    except (ValueError, IndexError):
        return line.strip()
    t = tunings[k]
    which = "cueing" if file.name == "cueing.toml" else "engine"
    original = t.base.path_of(which)
    msg = m["msg"]
    # the override the message is about: its table and key appear in the message
    hits = [o for o in t.overrides if o.file == which and _mentions(msg, o)]
    if hits:
        return f"{_describe(original)}: {'; '.join(h.text for h in hits)}: {msg}"
    given = ", ".join(o.text for o in t.overrides) or "no overrides"
    return f"{_describe(original)} (with {given}): {msg}"


def _mentions(msg: str, o: Override) -> bool:
    parts = o.key.split(".")
    table, leaf = ".".join(parts[:-1]), parts[-1]
    return re.search(r"\b" + re.escape(leaf) + r"\b", msg) is not None and (not table or table in msg)
