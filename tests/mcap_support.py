"""Read an MCAP file back with ``mcap.reader`` and decode every protobuf message by the
schema the file itself carries (a ``FileDescriptorSet``), into plain dicts.

The decoder is written from the protobuf wire format and descriptor.proto's field numbers,
independent of the writer (``foxglove-sdk`` encodes in Rust) and of the ``protobuf``
package: a message the file's own schema does not describe fails here.
"""

from __future__ import annotations

import struct
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from mcap.reader import make_reader

DOUBLE, FLOAT, BOOL, STRING, MESSAGE, BYTES, ENUM = 1, 2, 8, 9, 11, 12, 14
VARINTS = {3, 4, 5, 8, 13, 14, 17, 18}
REPEATED = 3


def _varint(data: bytes, at: int) -> tuple[int, int]:
    value = shift = 0
    while True:
        byte = data[at]
        at += 1
        value |= (byte & 0x7F) << shift
        shift += 7
        if not byte & 0x80:
            return value, at


def raw_fields(data: bytes) -> Iterator[tuple[int, int, Any]]:
    """(field number, wire type, raw value) of each field in ``data``."""
    at = 0
    while at < len(data):
        tag, at = _varint(data, at)
        number, wire = tag >> 3, tag & 7
        if wire == 0:
            value, at = _varint(data, at)
        elif wire == 1:
            value, at = data[at:at + 8], at + 8
        elif wire == 2:
            size, at = _varint(data, at)
            value, at = data[at:at + size], at + size
        elif wire == 5:
            value, at = data[at:at + 4], at + 4
        else:
            raise ValueError(f"wire type {wire} is not protobuf 3")
        yield number, wire, value


def _strings(data: bytes, wanted: dict[int, str]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for number, _, value in raw_fields(data):
        if number in wanted:
            out.setdefault(wanted[number], []).append(value)
    return out


class Schemas:
    """The message types of one ``FileDescriptorSet``, by full name (``foxglove.Pose``)."""

    def __init__(self, descriptor_set: bytes) -> None:
        self.types: dict[str, dict[int, tuple[str, int, int, str]]] = {}
        for file in _strings(descriptor_set, {1: "file"}).get("file", []):
            parts = _strings(file, {2: "package", 4: "message"})
            package = parts.get("package", [b""])[0].decode()
            for message in parts.get("message", []):
                self._add(package, message)

    def _add(self, prefix: str, message: bytes) -> None:
        parts = _strings(message, {1: "name", 2: "field", 3: "nested"})
        name = f"{prefix}.{parts['name'][0].decode()}".lstrip(".")
        fields: dict[int, tuple[str, int, int, str]] = {}
        for field in parts.get("field", []):
            f: dict[int, Any] = {n: v for n, _, v in raw_fields(field)}
            fields[f[3]] = (f[1].decode(), f.get(4, 1), f[5], f.get(6, b"").decode().lstrip("."))
        self.types[name] = fields
        for nested in parts.get("nested", []):
            self._add(name, nested)

    def decode(self, type_name: str, data: bytes) -> dict[str, Any]:
        """The message ``data`` of type ``type_name`` as a dict (repeated fields: lists)."""
        fields = self.types[type_name]
        out: dict[str, Any] = {name: [] for name, label, _, _ in fields.values()
                               if label == REPEATED}
        for number, wire, value in raw_fields(data):
            if number not in fields:
                raise ValueError(f"{type_name}: field {number} is not in the schema")
            name, label, kind, sub = fields[number]
            values = self._values(kind, wire, value, sub)
            if label == REPEATED:
                out[name].extend(values)
            else:
                out[name] = values[-1]
        return out

    def _values(self, kind: int, wire: int, value: Any, sub: str) -> list[Any]:
        if kind == DOUBLE:
            return list(struct.unpack(f"<{len(value) // 8}d", value))  # packed or one
        if kind == FLOAT:
            return list(struct.unpack(f"<{len(value) // 4}f", value))
        if kind in VARINTS:
            if wire == 2:  # packed
                found, at = [], 0
                while at < len(value):
                    v, at = _varint(value, at)
                    found.append(v)
                return found
            return [value]
        if kind == STRING:
            return [value.decode("utf-8")]
        if kind == BYTES:
            return [value]
        if kind == MESSAGE:
            return [self.decode(sub, value)]
        raise ValueError(f"field type {kind} is not handled")


def read_messages(path: Path) -> list[tuple[str, str, int, dict[str, Any]]]:
    """(topic, schema name, log time ns, decoded message) of every message, in log order."""
    out = []
    decoders: dict[int, Schemas] = {}
    with open(path, "rb") as stream:
        for schema, channel, message in make_reader(stream).iter_messages(log_time_order=True):
            assert schema is not None and schema.encoding == "protobuf"
            assert channel.message_encoding == "protobuf"
            if schema.id not in decoders:
                decoders[schema.id] = Schemas(schema.data)
            decoded = decoders[schema.id].decode(schema.name, message.data)
            out.append((channel.topic, schema.name, message.log_time, decoded))
    return out
