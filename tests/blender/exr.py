# A small reader for the EXRs terrell writes (scanline, uncompressed or ZIP, half/float/uint
# channels), in the standard library only: Blender's Python has neither OpenEXR's module nor a
# way to see an EXR's header attributes, and its own loader renames multi-channel files' layers.
import struct
import zlib

_LINES_PER_CHUNK = {0: 1, 2: 1, 3: 16}  # NO_COMPRESSION, ZIPS_COMPRESSION, ZIP_COMPRESSION
_PIXEL = {0: ('I', 4), 1: ('e', 2), 2: ('f', 4)}  # UINT, HALF, FLOAT


def _cstr(data, pos):
    end = data.index(b"\0", pos)
    return data[pos:end].decode(), end + 1


def _value(kind, raw):
    if kind == "string":
        return raw.decode()
    if kind == "int":
        return struct.unpack("<i", raw)[0]
    if kind == "float":
        return struct.unpack("<f", raw)[0]
    if kind == "double":
        return struct.unpack("<d", raw)[0]
    if kind == "compression":
        return raw[0]
    if kind == "box2i":
        return struct.unpack("<4i", raw)
    if kind == "chlist":
        channels, pos = [], 0
        while raw[pos] != 0:
            name, pos = _cstr(raw, pos)
            pixel_type = struct.unpack_from("<i", raw, pos)[0]
            channels.append((name, pixel_type))
            pos += 16  # type, pLinear + 3 reserved, xSampling, ySampling
        return channels
    return raw


def read(path):
    """(attributes, width, height, {channel: [row-major values, top row first]})."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:4] != b"\x76\x2f\x31\x01":
        raise ValueError(f"{path}: not an OpenEXR file")
    if data[5] & 0x1a:  # tiled, deep, multi-part (long names are fine)
        raise ValueError(f"{path}: only single-part scanline EXRs are read here")
    attributes, pos = {}, 8
    while data[pos] != 0:
        name, pos = _cstr(data, pos)
        kind, pos = _cstr(data, pos)
        size = struct.unpack_from("<i", data, pos)[0]
        pos += 4
        attributes[name] = _value(kind, data[pos:pos + size])
        pos += size
    pos += 1
    x0, y0, x1, y1 = attributes["dataWindow"]
    width, height = x1 - x0 + 1, y1 - y0 + 1
    compression = attributes["compression"]
    if compression not in _LINES_PER_CHUNK:
        raise ValueError(f"{path}: compression {compression} is not read here")
    lines = _LINES_PER_CHUNK[compression]
    chunks = (height + lines - 1) // lines
    offsets = struct.unpack_from(f"<{chunks}Q", data, pos)
    channels = attributes["channels"]
    values = {name: [] for name, _ in channels}
    for offset in offsets:
        y, size = struct.unpack_from("<ii", data, offset)
        block = data[offset + 8:offset + 8 + size]
        rows = min(lines, y1 + 1 - y)
        expected = rows * width * sum(_PIXEL[t][1] for _, t in channels)
        if compression != 0 and size < expected:
            block = _unzip(block)
        pos = 0
        for _ in range(rows):
            for name, pixel_type in channels:
                fmt, n = _PIXEL[pixel_type]
                values[name].extend(struct.unpack_from(f"<{width}{fmt}", block, pos))
                pos += width * n
    return attributes, width, height, values


def _unzip(block):
    # OpenEXR's ZIP: zlib, then a byte-wise delta predictor, then the two halves interleaved.
    t = bytearray(zlib.decompress(block))
    for i in range(1, len(t)):
        t[i] = (t[i - 1] + t[i] - 128) & 0xFF
    half = (len(t) + 1) // 2
    out = bytearray(len(t))
    out[0::2] = t[:half]
    out[1::2] = t[half:]
    return bytes(out)
