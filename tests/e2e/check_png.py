"""Decodes an 8-bit RGB PNG with the standard library only (no PIL): signature, IHDR, every chunk's CRC, the
zlib stream and the row filters (PNG spec, ISO/IEC 15948, sec. 9), then checks the width and that the picture
has colour. Usage: check_png.py FILE WIDTH. Prints 'W x H, N colours' and exits 0, or a reason and exits 1."""
import struct
import sys
import zlib


def paeth(a, b, c):
    p = a + b - c
    pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
    if pa <= pb and pa <= pc:
        return a
    return b if pb <= pc else c


def main(path, want_width):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        return "no PNG signature"
    pos, chunks = 8, []
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + length]
        (crc,) = struct.unpack(">I", data[pos + 8 + length:pos + 12 + length])
        if zlib.crc32(kind + body) != crc:
            return "bad CRC in chunk %r" % kind
        chunks.append((kind, body))
        pos += 12 + length
    if chunks[0][0] != b"IHDR" or chunks[-1][0] != b"IEND":
        return "chunks do not start with IHDR and end with IEND"
    w, h, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", chunks[0][1])
    if (depth, colour, interlace) != (8, 2, 0):
        return "not 8-bit RGB without interlace: depth %d colour type %d interlace %d" % (depth, colour, interlace)
    if w != want_width:
        return "width %d, expected %d" % (w, want_width)
    raw = zlib.decompress(b"".join(b for k, b in chunks if k == b"IDAT"))
    stride = 3 * w
    if len(raw) != h * (stride + 1):
        return "image data is %d bytes, expected %d" % (len(raw), h * (stride + 1))
    prev, colours = bytearray(stride), set()
    for j in range(h):
        f, line = raw[j * (stride + 1)], bytearray(raw[j * (stride + 1) + 1:(j + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - 3] if i >= 3 else 0
            b, c = prev[i], (prev[i - 3] if i >= 3 else 0)
            pred = [0, a, b, (a + b) // 2, paeth(a, b, c)][f] if f <= 4 else None
            if pred is None:
                return "row %d: unknown filter %d" % (j, f)
            line[i] = (line[i] + pred) & 0xFF
        colours.update(bytes(line[i:i + 3]) for i in range(0, stride, 3))
        prev = line
    if len(colours) < 10:
        return "only %d colours: no colour map drawn" % len(colours)
    print("%d x %d, %d colours" % (w, h, len(colours)))
    return None


if __name__ == "__main__":
    reason = main(sys.argv[1], int(sys.argv[2]))
    if reason:
        print(reason)
        sys.exit(1)
