"""Recognises LCM messages by their 8-byte fingerprint and decodes them to plain dicts, for the log
tools and the live view. The table is built from every class of the lcm-gen Python packages given
(by default `pigeon_msgs`, generated from lcmtypes/*.lcm), so it needs no list of types: a new .lcm
file is known as soon as the package is rebuilt. Works with the code of lcm-gen 1.3 (Debian) and
1.4+ (PyPI), which differ in details (byte arrays, __typenames__), by relying only on what both
have: __slots__, decode() and _get_packed_fingerprint().

Decoded values are plain Python: dicts for structs, lists for arrays, bytes for byte arrays, str,
int, float, bool. `json_compatible` turns them into what json.dumps accepts; `FlatLayout` turns
them into one row of named columns (arrays flattened, nested structs joined with '.')."""

from __future__ import annotations

import importlib
import json
import math
import os
import pkgutil
import struct
import sys
from functools import cache
from typing import Any, Dict, Iterable, Iterator, List, Optional, Sequence, Tuple

DEFAULT_PACKAGES = ("pigeon_msgs",)
FINGERPRINT_SIZE = 8


# LCM's udpm provider publishes this on start-up to check that multicast loops back; loggers record it.
LCM_SELF_TEST_CHANNEL = "LCM_SELF_TEST"
LCM_SELF_TEST_LABEL = "lcm self-test"


def is_lcm_self_test(channel: str, data: bytes) -> bool:
    """LCM's own self-test packet: not a message of any type, and not worth a warning."""
    return channel == LCM_SELF_TEST_CHANNEL and bytes(data[:13]) == b"lcm self test"


class MessageDecodeError(ValueError):
    """The message has a known fingerprint but its bytes do not decode as that type."""


def is_lcm_class(candidate: Any) -> bool:
    return (
        isinstance(candidate, type)
        and hasattr(candidate, "__slots__")
        and callable(getattr(candidate, "_get_packed_fingerprint", None))
        and callable(getattr(candidate, "decode", None))
    )


def message_to_dict(message: Any) -> Dict[str, Any]:
    """A decoded lcm-gen object as nested plain values."""
    return {name: _plain(getattr(message, name)) for name in message.__slots__}


def _plain(value: Any) -> Any:
    if isinstance(value, (list, tuple)):
        # lcm-gen arrays hold one type: an array of numbers or strings is copied as it is (fast).
        if value and isinstance(value[0], (int, float, str)):
            return list(value)
        return [_plain(item) for item in value]
    if isinstance(value, (bytes, bytearray)):
        return bytes(value)
    if hasattr(value, "__slots__") and hasattr(value, "_get_packed_fingerprint"):
        return message_to_dict(value)
    return value


def json_compatible(value: Any) -> Any:
    """Plain decoded values as json.dumps(allow_nan=False) accepts them: bytes as lowercase hex,
    non-finite floats as the strings "nan", "inf", "-inf"."""
    if isinstance(value, dict):
        return {key: json_compatible(item) for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_compatible(item) for item in value]
    if isinstance(value, (bytes, bytearray)):
        return bytes(value).hex()
    if isinstance(value, float) and not math.isfinite(value):
        return "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf")
    return value


class FlatLayout:
    """The columns of one message type: fixed-size arrays become one column per element
    (`position_0`), nested structs `outer.inner`, byte arrays one hex column, and arrays whose
    length varies from message to message one column holding their JSON text."""

    SCALAR, HEX, JSON = "scalar", "hex", "json"

    def __init__(self, template: Dict[str, Any]) -> None:
        self.columns: List[str] = []
        self._steps: List[Tuple[Tuple[Any, ...], str]] = []
        self._plan(template, (), "")

    def _plan(self, value: Any, path: Tuple[Any, ...], name: str) -> None:
        if isinstance(value, dict):
            for key, item in value.items():
                self._plan(item, path + (key,), f"{name}.{key}" if name else key)
        elif isinstance(value, bytes):
            self._add(path, name, self.HEX)
        elif isinstance(value, list):
            if not value or _has_variable_part(value):
                self._add(path, name, self.JSON)
            else:
                for index, item in enumerate(value):
                    self._plan(item, path + (index,), f"{name}_{index}")
        else:
            self._add(path, name, self.SCALAR)

    def _add(self, path: Tuple[Any, ...], name: str, kind: str) -> None:
        self.columns.append(name)
        self._steps.append((path, kind))

    def row(self, message: Dict[str, Any]) -> List[Any]:
        """The values of a decoded message in the order of `columns` (hex and JSON as text)."""
        values = []
        for path, kind in self._steps:
            value: Any = message
            for key in path:
                value = value[key]
            if kind == self.HEX:
                value = bytes(value).hex()
            elif kind == self.JSON:
                value = json.dumps(json_compatible(value), allow_nan=False)
            values.append(value)
        return values


def _fixed_byte_arrays(template: Any, path: Tuple[Any, ...]) -> Iterator[Tuple[Tuple[Any, ...], int]]:
    if isinstance(template, dict):
        for key, item in template.items():
            yield from _fixed_byte_arrays(item, path + (key,))
    elif isinstance(template, list):
        for index, item in enumerate(template):
            yield from _fixed_byte_arrays(item, path + (index,))
    elif isinstance(template, bytes) and template:
        yield path, len(template)


def _has_variable_part(value: Any) -> bool:
    if isinstance(value, list):
        return not value or any(_has_variable_part(item) for item in value)
    if isinstance(value, dict):
        return any(_has_variable_part(item) for item in value.values())
    return False


class MessageType:
    """One lcm-gen class: its full name, fingerprint, a decoder to plain dicts and the shape of its
    fields (from decoding an all-zero message: fixed arrays at full length, variable ones empty)."""

    def __init__(self, message_class: Any) -> None:
        self.message_class = message_class
        module = message_class.__module__
        package = module.rsplit(".", 1)[0] if "." in module else module
        self.short_name = message_class.__name__
        self.name = f"{package}.{self.short_name}" if package != self.short_name else self.short_name
        self.fingerprint: bytes = message_class._get_packed_fingerprint()
        self._template: Optional[Dict[str, Any]] = None
        self._layout: Optional[FlatLayout] = None
        self._byte_arrays: Optional[List[Tuple[Tuple[Any, ...], int]]] = None

    @property
    def field_names(self) -> Tuple[str, ...]:
        return tuple(self.message_class.__slots__)

    def decode_object(self, data: bytes) -> Any:
        try:
            return self.message_class.decode(data)
        except (ValueError, struct.error, IndexError, TypeError, UnicodeDecodeError) as error:
            raise MessageDecodeError(f"{self.name}: {error or type(error).__name__}") from None

    def decode(self, data: bytes) -> Dict[str, Any]:
        """The message as a plain dict; MessageDecodeError when the bytes are not one (lcm-gen's
        decoders read a byte array at the end of a short message without complaint: checked here)."""
        return self._checked_dict(self.decode_object(data))

    def decode_exact(self, data: bytes) -> Dict[str, Any]:
        """Like decode, and also MessageDecodeError when bytes are left over after the message
        (found by encoding it again: slower, for integrity checks)."""
        decoded = self.decode_object(data)
        message = self._checked_dict(decoded)
        try:
            size = len(decoded.encode())
        except Exception:  # re-encoding is only a size check; its failure says nothing about the data
            return message
        if size != len(data):
            raise MessageDecodeError(f"{self.name}: {len(data) - size} bytes after the message")
        return message

    def _checked_dict(self, decoded: Any) -> Dict[str, Any]:
        message = message_to_dict(decoded)
        if self._byte_arrays is None:
            self._byte_arrays = list(_fixed_byte_arrays(self.template, ()))
        for path, length in self._byte_arrays:
            value: Any = message
            for key in path:
                value = value[key]
            if len(value) != length:
                raise MessageDecodeError(f"{self.name}: the message ends early (in {'.'.join(map(str, path))})")
        return message

    @property
    def template(self) -> Dict[str, Any]:
        if self._template is None:
            self._template = message_to_dict(self.decode_object(self.fingerprint + bytes(_template_size(self))))
        return self._template

    @property
    def layout(self) -> FlatLayout:
        if self._layout is None:
            self._layout = FlatLayout(self.template)
        return self._layout

    def __repr__(self) -> str:
        return f"MessageType({self.name}, fingerprint={self.fingerprint.hex()})"


class TypeRegistry:
    """Message types by fingerprint. `problems` lists what could not be imported (a package or one
    of its modules), so that a tool can say why a type is unknown."""

    def __init__(self) -> None:
        self._by_fingerprint: Dict[bytes, MessageType] = {}
        self.problems: List[str] = []
        self.collisions: List[Tuple[str, str]] = []

    @classmethod
    def from_packages(cls, packages: Iterable[str] = DEFAULT_PACKAGES) -> "TypeRegistry":
        registry = cls()
        for package in packages:
            registry.add_package(package)
        return registry

    @property
    def types(self) -> List[MessageType]:
        return sorted(self._by_fingerprint.values(), key=lambda message_type: message_type.name)

    def __len__(self) -> int:
        return len(self._by_fingerprint)

    def add_class(self, message_class: type) -> MessageType:
        message_type = MessageType(message_class)
        known = self._by_fingerprint.get(message_type.fingerprint)
        if known is None:
            self._by_fingerprint[message_type.fingerprint] = message_type
            return message_type
        if known.message_class is not message_class and known.name != message_type.name:
            self.collisions.append((known.name, message_type.name))
        return known

    def add_module(self, module: Any) -> int:
        added = 0
        for value in list(vars(module).values()):
            if is_lcm_class(value):
                self.add_class(value)
                added += 1
        return added

    def add_package(self, name_or_directory: str) -> int:
        """Adds every lcm-gen class of an importable package (or of the package directory given
        by path); returns how many were found. Import failures go to `problems`."""
        name = name_or_directory
        if os.sep in name_or_directory or os.path.isdir(name_or_directory):
            directory = os.path.abspath(name_or_directory.rstrip(os.sep))
            if not os.path.isdir(directory):
                self.problems.append(f"{name_or_directory}: not a directory")
                return 0
            parent, name = os.path.split(directory)
            if parent not in sys.path:
                sys.path.insert(0, parent)
        try:
            package = importlib.import_module(name)
        except Exception as error:  # an lcm-gen package that does not import is a problem to report
            self.problems.append(f"cannot import message package {name!r}: {error}")
            return 0
        added = self.add_module(package)
        for module_info in pkgutil.iter_modules(getattr(package, "__path__", [])):
            try:
                module = importlib.import_module(f"{package.__name__}.{module_info.name}")
            except Exception as error:
                self.problems.append(f"cannot import {package.__name__}.{module_info.name}: {error}")
                continue
            added += self.add_module(module)
        return added

    def lookup(self, data: bytes) -> Optional[MessageType]:
        """The type whose fingerprint starts data, or None."""
        return self._by_fingerprint.get(bytes(data[:FINGERPRINT_SIZE]))

    def by_name(self, name: str) -> Optional[MessageType]:
        for message_type in self._by_fingerprint.values():
            if name in (message_type.name, message_type.short_name):
                return message_type
        return None


@cache
def _cached_registry(packages: Tuple[str, ...]) -> TypeRegistry:
    return TypeRegistry.from_packages(packages)


def default_registry(extra_packages: Sequence[str] = ()) -> TypeRegistry:
    """The registry of pigeon_msgs (plus extra packages), built once per process."""
    return _cached_registry(tuple(DEFAULT_PACKAGES) + tuple(extra_packages))


def fingerprint_hex(data: bytes) -> str:
    return bytes(data[:FINGERPRINT_SIZE]).hex()


_INTEGER_LIMITS = (2**63 - 1, 2**31 - 1, 2**15 - 1, 2**7 - 1)


def filled_example(message_class: type, variant: int = 0) -> Any:
    """An instance of an lcm-gen class with every field away from its default, for round-trip tests:
    integers near the limits of their width (found by trying to encode), doubles that a float would
    not hold exactly, non-ASCII strings, booleans true, byte arrays of distinct bytes. Shapes come
    from decoding an all-zero message, so arrays of variable length cannot be filled (ValueError)."""
    message_type = MessageType(message_class)
    root = message_type.decode_object(message_type.fingerprint + bytes(_template_size(message_type)))
    counter = [variant * 7]

    def encodes() -> bool:
        try:
            root.encode()
        except (struct.error, OverflowError):
            return False
        return True

    def fill_object(target: Any, where: str) -> None:
        for name in target.__slots__:
            current = getattr(target, name)
            path = f"{where}.{name}"
            if hasattr(_first_leaf(current), "__slots__"):
                for index, item in enumerate(_flatten(current)):
                    fill_object(item, f"{path}[{index}]")
                continue
            counter[0] += 1
            setattr(
                target,
                name,
                _filled_like(current, path, counter[0], lambda value, name=name: _probe(target, name, value)),
            )

    def _probe(target: Any, name: str, value: Any) -> bool:
        previous = getattr(target, name)
        setattr(target, name, value)
        ok = encodes()
        setattr(target, name, previous)
        return ok

    fill_object(root, message_type.name)
    return root


def _template_size(message_type: MessageType) -> int:
    size = 1024
    while True:
        try:
            message_type.decode_object(message_type.fingerprint + bytes(size))
            return size
        except MessageDecodeError:
            if size >= 1 << 26:
                raise
            size *= 8


def _filled_like(template: Any, path: str, number: int, probe) -> Any:
    """A value shaped like template; probe(value) tells whether the field encodes with it."""
    leaves = _leaf_kind(template, path)
    if leaves is bool:
        return _map_leaves(template, lambda index: True)
    if leaves is str:
        return _map_leaves(template, lambda index: f"{path.rsplit('.', 1)[-1]}-{number}-{index}-é")
    if leaves is bytes:
        return _map_leaves(
            template,
            lambda index: bytes(
                (number * 31 + 7 * position + index) % 256 for position in range(len(_first_leaf(template)))
            ),
        )
    if leaves is int:
        for limit in _INTEGER_LIMITS:
            value = _map_leaves(template, lambda index, limit=limit: _integer_near(limit, number + index))
            if probe(value):
                return value
        raise ValueError(f"{path}: no integer width encodes")
    wide = _map_leaves(template, lambda index: 1e300)
    if probe(wide):  # a double: a value no float holds exactly
        return _map_leaves(template, lambda index: number + index + 0.1)
    return _map_leaves(template, lambda index: (number + index) % 1000 + 0.25)


def _integer_near(limit: int, number: int) -> int:
    value = limit - number % 50
    return value if number % 2 == 0 else -value


def _leaf_kind(template: Any, path: str) -> type:
    leaf = _first_leaf(template)
    if isinstance(template, (list, tuple)) and (not template or _has_variable_part(_plain(template))):
        raise ValueError(f"{path}: an array of variable length; filled_example cannot size it")
    if isinstance(leaf, bytes) and not leaf:
        raise ValueError(f"{path}: a byte array of variable length; filled_example cannot size it")
    for kind in (bool, int, float, str, bytes):
        if isinstance(leaf, kind):
            return kind
    raise ValueError(f"{path}: unexpected value {leaf!r}")


def _first_leaf(template: Any) -> Any:
    while isinstance(template, (list, tuple)) and template:
        template = template[0]
    return template


def _flatten(value: Any) -> Iterable[Any]:
    if isinstance(value, (list, tuple)):
        for item in value:
            yield from _flatten(item)
    else:
        yield value


def _map_leaves(template: Any, make) -> Any:
    counter = iter(range(1 << 30))

    def build(value: Any) -> Any:
        if isinstance(value, (list, tuple)):
            return [build(item) for item in value]
        return make(next(counter))

    return build(template)
