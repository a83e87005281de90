"""A PNG file's structure checked without a decoder library (tests of the figures and galleries)."""
import struct
import zlib

SIGNATURE = b"\x89PNG\r\n\x1a\n"


def png_chunks(path):
    """(width, height, chunk names) of a whole PNG: its signature, every chunk's CRC, IHDR first and
    IEND last at the end of the file; else a string saying what is wrong."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != SIGNATURE:
        return "no PNG signature"
    pos, names, size = 8, [], None
    while pos + 12 <= len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        name = data[pos + 4:pos + 8]
        end = pos + 12 + length
        if end > len(data):
            return f"chunk {name!r} at byte {pos} runs past the end ({len(data)} bytes): truncated"
        body = data[pos + 8:pos + 8 + length]
        (crc,) = struct.unpack(">I", data[end - 4:end])
        if zlib.crc32(name + body) != crc:
            return f"bad CRC in chunk {name!r} at byte {pos}"
        if name == b"IHDR":
            size = struct.unpack(">II", body[:8])
        names.append(name.decode("ascii", "replace"))
        pos = end
        if name == b"IEND":
            break
    if not names or names[0] != "IHDR" or names[-1] != "IEND" or pos != len(data):
        return (f"chunks {names[:3]}...{names[-2:]} end at byte {pos} of {len(data)}: "
                "no IEND at the end")
    return size[0], size[1], names
