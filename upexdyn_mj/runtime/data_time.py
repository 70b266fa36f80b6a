"""Where ``mjData.time`` sits in the struct, so compiled callbacks can read the simulation time.

A numba callback gets the ``mjData`` pointer and nothing else; the Python bindings expose ``time`` as
a property, not as an array. The byte offset of ``time`` is the same for every ``mjData`` of one
MuJoCo build, so it is found once per process: two sentinel times are written to a scratch
``MjData`` and the struct is searched for them, 8 bytes at a time from its start, no further than
where they are (the field lies inside the struct, so the search never reads past it). The offset is
checked on each data it is used for.
"""

from __future__ import annotations

import ctypes
import functools
import struct

import mujoco

from upexdyn_mj.errors import UnsupportedMuJoCo

__all__ = ["time_offset"]

_SENTINELS = (1234.5678901234567, -9876.054321987654)
_LIMIT = 1 << 22  # 4 MB: far beyond any mjData struct (its solver statistics are about 200 kB)


@functools.cache
def _offset() -> int:
    model = mujoco.MjModel.from_xml_string("<mujoco/>")
    data = mujoco.MjData(model)
    found = []
    for sentinel in _SENTINELS:
        data.time = sentinel
        pattern = struct.pack("d", sentinel)
        found.append(_find(data._address, pattern))
    if found[0] != found[1] or found[0] < 0:
        raise UnsupportedMuJoCo(f"cannot locate mjData.time in MuJoCo {mujoco.__version__} (found {found})")
    return found[0]


def _find(address: int, pattern: bytes) -> int:
    """The first 8-aligned offset from ``address`` holding ``pattern``, read 8 bytes at a time so that
    nothing past it is read (a large struct ends where its mapped pages may end)."""
    for offset in range(0, _LIMIT, 8):
        if ctypes.string_at(address + offset, 8) == pattern:
            return offset
    return -1


def time_offset(data: mujoco.MjData) -> int:
    """Byte offset of ``time`` in ``data``'s struct, checked against ``data.time``."""
    offset = _offset()
    held = struct.unpack("d", ctypes.string_at(data._address + offset, 8))[0]
    if held != data.time and not (held != held and data.time != data.time):  # NaN equals NaN here
        raise UnsupportedMuJoCo(f"mjData.time is not at byte {offset} of this MjData ({held} != {data.time})")
    return offset
