"""NumPy ``.npz`` archives written and read without copies of the arrays.

``np.savez`` and ``np.load`` move each member through `zipfile` a few
megabytes at a time, each piece a fresh bytes object copied to or from the
array: for a 1e6-sphere network (1.4 GB) that is seconds of copies and page
faults. Here an uncompressed (stored) member is written from the array's own
memory, and read, being one contiguous run of the file, with one
``readinto`` into its array, its zip CRC-32 checked over the array's memory
so that damage still shows. Compressed members go through NumPy's own
writer and reader. The files are ordinary ``.npz`` archives: ``np.load``
reads them. O(size of the file).
"""

from __future__ import annotations

import math
import struct
import zipfile
import zlib

import numpy as np

_LOCAL_HEADER = struct.Struct("<4s22xHH")  # signature, ..., file name length, extra length
_LOCAL_SIGNATURE = b"PK\x03\x04"


def write_npz(file, arrays: dict, *, compress: bool = False) -> None:
    """Write `arrays` (name to array) as an ``.npz`` archive to `file` (binary, writable).

    With `compress`, the members are deflated (``np.savez_compressed``);
    otherwise stored, each written straight from its array.
    """
    if compress:
        np.savez_compressed(file, **arrays)
        return
    with zipfile.ZipFile(file, "w", zipfile.ZIP_STORED, allowZip64=True) as archive:
        for name, value in arrays.items():
            array = np.asarray(value, order="C")
            if array.dtype.hasobject:
                raise ValueError(f"array {name!r} holds Python objects, which are not written")
            with archive.open(f"{name}.npy", "w", force_zip64=True) as member:
                header = np.lib.format.header_data_from_array_1_0(array)
                np.lib.format.write_array_header_1_0(member, header)
                member.write(array.reshape(-1).view(np.uint8))


def read_npz(file) -> dict[str, np.ndarray]:
    """Every array of the ``.npz`` archive open in `file` (binary, seekable), by name.

    Raises
    ------
    ValueError, zipfile.BadZipFile, OSError, EOFError
        When the archive or a member is damaged (bad header, size or CRC-32),
        or a member holds Python objects (never unpickled).
    """
    arrays = {}
    with zipfile.ZipFile(file) as archive:
        for info in archive.infolist():
            name = info.filename.removesuffix(".npy")
            if info.compress_type == zipfile.ZIP_STORED:
                arrays[name] = _stored_member(file, info)
            else:
                with archive.open(info) as member:
                    arrays[name] = np.lib.format.read_array(member, allow_pickle=False)
    return arrays


def _stored_member(file, info: zipfile.ZipInfo) -> np.ndarray:
    file.seek(info.header_offset)
    signature, name_length, extra_length = _LOCAL_HEADER.unpack(file.read(_LOCAL_HEADER.size))
    if signature != _LOCAL_SIGNATURE:
        raise zipfile.BadZipFile(f"member {info.filename!r}: bad local header")
    start = info.header_offset + _LOCAL_HEADER.size + name_length + extra_length
    file.seek(start)
    version = np.lib.format.read_magic(file)
    if version == (1, 0):
        shape, fortran, dtype = np.lib.format.read_array_header_1_0(file)
    elif version == (2, 0):
        shape, fortran, dtype = np.lib.format.read_array_header_2_0(file)
    else:
        raise ValueError(f"member {info.filename!r}: .npy format version {version} not read")
    if dtype.hasobject:
        raise ValueError(f"member {info.filename!r} holds Python objects, which are not read")
    header_length = file.tell() - start
    count = math.prod(shape)  # exact: a damaged shape cannot wrap around
    if header_length + count * dtype.itemsize != info.file_size:
        raise ValueError(
            f"member {info.filename!r}: its array of shape {shape} does not fill its "
            f"{info.file_size} bytes"
        )
    file.seek(start)
    crc = zlib.crc32(file.read(header_length))
    data = np.empty(count * dtype.itemsize, dtype=np.uint8)
    if file.readinto(data) != len(data):
        raise EOFError(f"member {info.filename!r} is cut short")
    if zlib.crc32(data, crc) != info.CRC:
        raise ValueError(f"member {info.filename!r}: CRC-32 does not match (damaged data)")
    array = data.view(dtype)
    if fortran:
        return array.reshape(shape[::-1]).transpose()
    return array.reshape(shape)
