"""NumPy ``.npz`` archives written and read without copies of the arrays.

``np.savez`` and ``np.load`` move each member through `zipfile` a few
megabytes at a time, each piece a fresh bytes object copied to or from the
array: for a 1e6-sphere network (1.4 GB) that is seconds of copies and page
faults. Here a member is written from the array's own memory, and read into
its array: an uncompressed (stored) member, being one contiguous run of the
file, straight from the file with its zip CRC-32 checked over the array's
memory, so that damage still shows; a deflated one through `zipfile`'s
stream, which checks its CRC. Both go in pieces of `CHUNK` bytes, after each
of which `progress(n, total)` is told the bytes moved and Ctrl-C gets through.
The files are ordinary ``.npz`` archives (a stored one byte for byte what
``np.savez`` writes): ``np.load`` reads them. O(size of the file).
"""

from __future__ import annotations

import math
import struct
import zipfile
import zlib

import numpy as np

#: Bytes moved between two calls of `progress` (and chances for Ctrl-C).
CHUNK = 1 << 26

_LOCAL_HEADER = struct.Struct("<4s22xHH")  # signature, ..., file name length, extra length
_LOCAL_SIGNATURE = b"PK\x03\x04"


def write_npz(file, arrays: dict, *, compress: bool = False, progress=None) -> None:
    """Write `arrays` (name to array of a plain dtype) as an ``.npz`` archive to `file`
    (binary, writable); members deflated with `compress`, else stored.
    `progress(n, total)`, if given, is called as each n of the total bytes of array
    data are written."""
    kind = zipfile.ZIP_DEFLATED if compress else zipfile.ZIP_STORED
    arrays = {name: np.asarray(value, order="C") for name, value in arrays.items()}
    total = sum(a.nbytes for a in arrays.values())
    with zipfile.ZipFile(file, "w", kind, allowZip64=True) as archive:
        for name, array in arrays.items():
            if array.dtype.hasobject:
                raise ValueError(f"array {name!r} holds Python objects, which are not written")
            with archive.open(f"{name}.npy", "w", force_zip64=True) as member:
                header = np.lib.format.header_data_from_array_1_0(array)
                np.lib.format.write_array_header_1_0(member, header)
                data = array.reshape(-1).view(np.uint8)
                for k in range(0, len(data), CHUNK):
                    member.write(data[k : k + CHUNK])
                    if progress is not None:
                        progress(min(CHUNK, len(data) - k), total)


def read_npz(file, *, progress=None) -> dict[str, np.ndarray]:
    """Every array of the ``.npz`` archive open in `file` (binary, seekable), by name.
    `progress(n, total)`, if given, is called as each n of the total bytes of
    members are read.

    Raises
    ------
    ValueError, zipfile.BadZipFile, OSError, EOFError
        When the archive or a member is damaged (bad header, size or CRC-32),
        or a member holds Python objects (never unpickled).
    """
    arrays = {}
    with zipfile.ZipFile(file) as archive:
        total = sum(info.file_size for info in archive.infolist())
        tell = None if progress is None else (lambda n: progress(n, total))
        for info in archive.infolist():
            name = info.filename.removesuffix(".npy")
            if info.compress_type == zipfile.ZIP_STORED:
                arrays[name] = _stored_member(file, info, tell)
            else:
                with archive.open(info) as member:
                    arrays[name] = _read_member(member, info, tell, crc=None)
                    member.read()  # at the end of its stream: zipfile checks the CRC-32
    return arrays


def _stored_member(file, info: zipfile.ZipInfo, progress) -> np.ndarray:
    file.seek(info.header_offset)
    signature, name_length, extra_length = _LOCAL_HEADER.unpack(file.read(_LOCAL_HEADER.size))
    if signature != _LOCAL_SIGNATURE:
        raise zipfile.BadZipFile(f"member {info.filename!r}: bad local header")
    file.seek(info.header_offset + _LOCAL_HEADER.size + name_length + extra_length)
    return _read_member(file, info, progress, crc=0)


def _read_member(stream, info: zipfile.ZipInfo, progress, crc) -> np.ndarray:
    """The array of the .npy data at the position of `stream`; the CRC-32 of the
    member checked here when `crc` is given (its start value), else by the stream."""
    start = stream.tell()
    version = np.lib.format.read_magic(stream)
    if version == (1, 0):
        shape, fortran, dtype = np.lib.format.read_array_header_1_0(stream)
    elif version == (2, 0):
        shape, fortran, dtype = np.lib.format.read_array_header_2_0(stream)
    else:
        raise ValueError(f"member {info.filename!r}: .npy format version {version} not read")
    if dtype.hasobject:
        raise ValueError(f"member {info.filename!r} holds Python objects, which are not read")
    header_length = stream.tell() - start
    count = math.prod(shape)  # exact: a damaged shape cannot wrap around
    if header_length + count * dtype.itemsize != info.file_size:
        raise ValueError(
            f"member {info.filename!r}: its array of shape {shape} does not fill its "
            f"{info.file_size} bytes"
        )
    if crc is not None:
        stream.seek(start)
        crc = zlib.crc32(stream.read(header_length), crc)
    if progress is not None:
        progress(header_length)
    data = np.empty(count * dtype.itemsize, dtype=np.uint8)
    for k in range(0, len(data), CHUNK):
        piece = data[k : k + CHUNK]
        if stream.readinto(piece) != len(piece):
            raise EOFError(f"member {info.filename!r} is cut short")
        if crc is not None:
            crc = zlib.crc32(piece, crc)
        if progress is not None:
            progress(len(piece))
    if crc is not None and crc != info.CRC:
        raise ValueError(f"member {info.filename!r}: CRC-32 does not match (damaged data)")
    array = data.view(dtype)
    if fortran:
        return array.reshape(shape[::-1]).transpose()
    return array.reshape(shape)
