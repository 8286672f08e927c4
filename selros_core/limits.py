"""Limits on what SeLRoS reads, so oversized or hostile input ends in one clear error instead of
exhausting memory or time; and the readers of input files that enforce them.

Every limit has a default and is set by an environment variable (worker processes inherit it);
docs/limits.md lists them.
"""

from __future__ import annotations

import json
import os
import stat
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .errors import SelrosError


@dataclass(frozen=True)
class Limit:
    """One limit: the environment variable that sets it, its default and what it bounds."""

    variable: str
    default: int
    bounds: str


LIMITS = {
    "map_pixels": Limit("SELROS_MAX_MAP_PIXELS", 40_000_000, "pixels (width x height) of a map or label image, "
                        "checked in the image header before decoding"),
    "segments": Limit("SELROS_MAX_SEGMENTS", 500, "segments of a segmentation (a segmenter's output, a given "
                      "segmentation or a merger's output)"),
    "file_bytes": Limit("SELROS_MAX_FILE_BYTES", 64 * 1024 * 1024, "bytes of a map, label image, recipe, map "
                        "YAML, object list or replay cassette"),
    "document_values": Limit("SELROS_MAX_DOCUMENT_VALUES", 1_000_000, "values in one YAML or JSON document, "
                             "YAML aliases counted each time they are used"),
    "nesting_depth": Limit("SELROS_MAX_NESTING_DEPTH", 64, "nesting depth of one YAML or JSON document"),
    "homes": Limit("SELROS_MAX_HOMES", 100_000, "homes of one dataset (any kind: generated:COUNT, a folder, a file)"),
}


def limit(name: str) -> int:
    """The current value of a limit: its environment variable if set, else its default."""
    entry = LIMITS[name]
    raw = os.environ.get(entry.variable, "").strip()
    if not raw:
        return entry.default
    try:
        value = int(raw.replace("_", ""))
    except ValueError:
        value = 0
    if value < 1:
        raise SelrosError(f"environment variable {entry.variable}={raw!r} must be a whole number of at least 1 "
                          f"(the limit on {entry.bounds}; default {entry.default})")
    return value


def over_limit(name: str, what: str) -> SelrosError:
    """The error for input beyond a limit, saying how to raise it."""
    entry = LIMITS[name]
    return SelrosError(f"{what}, more than the limit of {limit(name):,}; raise it with the environment "
                       f"variable {entry.variable} if this is intended")


def check_map_pixels(width: int, height: int, what: str) -> None:
    """Refuse a map or label image of more than ``SELROS_MAX_MAP_PIXELS`` pixels."""
    if width * height > limit("map_pixels"):
        raise over_limit("map_pixels", f"{what} has {width}x{height} = {width * height:,} pixels")


def check_input_file(path: str | os.PathLike, what: str) -> int:
    """Refuse anything but an existing regular file within the size limit; return its size in bytes.

    Directories, FIFOs, devices, sockets, dangling symlinks and symlink loops are refused
    before they are opened (a FIFO or /dev/zero would block or never end).
    """
    path = Path(path)
    try:
        info = os.stat(path)
    except FileNotFoundError:
        if os.path.islink(path):
            raise SelrosError(f"{what} {path} is a symbolic link to a file that does not exist") from None
        raise SelrosError(f"{what} {path} does not exist") from None
    except OSError as error:
        raise SelrosError(f"{what} {path} cannot be read: {error.strerror or error}") from None
    if stat.S_ISDIR(info.st_mode):
        raise SelrosError(f"{what} {path} is a directory; expected a file")
    if not stat.S_ISREG(info.st_mode):
        raise SelrosError(f"{what} {path} is not a regular file (a pipe, device or socket); expected a file")
    if info.st_size > limit("file_bytes"):
        raise over_limit("file_bytes", f"{what} {path} has {info.st_size:,} bytes")
    return info.st_size


def read_input_bytes(path: str | os.PathLike, what: str) -> bytes:
    """The bytes of an input file, after :func:`check_input_file`."""
    check_input_file(path, what)
    try:
        return Path(path).read_bytes()
    except OSError as error:
        raise SelrosError(f"{what} {path} cannot be read: {error.strerror or error}") from None


def read_input_text(path: str | os.PathLike, what: str) -> str:
    """The UTF-8 text of an input file, after :func:`check_input_file`."""
    data = read_input_bytes(path, what)
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as error:
        raise SelrosError(f"{what} {path} is not UTF-8 text (byte {error.start} cannot be decoded)") from None


def check_document(value: Any, source: str) -> Any:
    """Refuse a parsed YAML / JSON value beyond the value-count or nesting-depth limit.

    YAML aliases share one object; the walk counts every use, so an alias bomb stops at the
    limit after a bounded number of steps instead of being expanded by later code.
    """
    max_values, max_depth = limit("document_values"), limit("nesting_depth")
    seen = 0
    stack = [(value, 1)]
    while stack:
        item, depth = stack.pop()
        seen += 1
        if seen > max_values:
            raise over_limit("document_values", f"{source} holds too many values (each use of a YAML "
                                                "alias counts)")
        if isinstance(item, (dict, list, tuple)):
            if depth > max_depth:
                raise over_limit("nesting_depth", f"{source} is nested too deeply (levels)")
            children = [*item.keys(), *item.values()] if isinstance(item, dict) else item
            stack.extend((child, depth + 1) for child in children)
    return value


def parse_yaml(text: str, source: str) -> Any:
    """Parse YAML safely (no tags that run code) and within the document limits."""
    import yaml

    try:
        value = yaml.safe_load(text)
    except yaml.YAMLError as error:
        raise SelrosError(f"{source} is not valid YAML: {' '.join(str(error).split())}") from None
    except RecursionError:
        raise over_limit("nesting_depth", f"{source} is nested too deeply (levels)") from None
    return check_document(value, source)


def parse_json(text: str, source: str) -> Any:
    """Parse JSON within the document limits (NaN and Infinity are refused: they are not JSON)."""
    def refuse_constant(name: str) -> Any:
        raise ValueError(f"{name} is not a JSON number")

    if not text.strip():
        raise SelrosError(f"{source} is empty; expected a JSON document")
    try:
        value = json.loads(text, parse_constant=refuse_constant)
    except RecursionError:
        raise over_limit("nesting_depth", f"{source} is nested too deeply (levels)") from None
    except ValueError as error:
        raise SelrosError(f"{source} is not valid JSON: {error}") from None
    return check_document(value, source)
