"""A tiny PNG reader for the GUI tests, using only the standard library.

Supports what the app writes: 8-bit RGB (colour type 2) and RGBA (colour
type 6), non-interlaced, with any of the five row filters. Anything else
raises PngError, so a test fails with a clear reason instead of reading
garbage.

    img = read_png("shot.png")          # Image(width, height, channels, rows)
    w, h, channels, rows = img          # it is also a plain tuple
    r, g, b = pixel(img, 10, 20)
    f = fraction_matching(img, 0, 0, w, h, lambda r, g, b: b > r + 40)
"""

import collections
import struct
import zlib

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"

# rows: one bytes/bytearray per row, top to bottom, width*channels bytes each.
Image = collections.namedtuple("Image", "width height channels rows")


class PngError(ValueError):
    pass


def _chunks(data):
    """Yields (type, payload) for each chunk, checking lengths and CRCs."""
    pos = len(PNG_SIGNATURE)
    while pos < len(data):
        if pos + 8 > len(data):
            raise PngError("truncated chunk header at byte %d" % pos)
        length, ctype = struct.unpack(">I4s", data[pos:pos + 8])
        end = pos + 8 + length
        if end + 4 > len(data):
            raise PngError("truncated %r chunk" % ctype)
        payload = data[pos + 8:end]
        (crc,) = struct.unpack(">I", data[end:end + 4])
        if zlib.crc32(ctype + payload) & 0xFFFFFFFF != crc:
            raise PngError("bad CRC in %r chunk" % ctype)
        yield ctype, payload
        if ctype == b"IEND":
            return
        pos = end + 4
    raise PngError("no IEND chunk")


def _paeth(a, b, c):
    p = a + b - c
    pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
    if pa <= pb and pa <= pc:
        return a
    return b if pb <= pc else c


def _unfilter_row(ftype, line, prev, bpp):
    """Undoes one row's filter in place. line: bytearray; prev: previous
    unfiltered row (all zeros for the first row)."""
    n = len(line)
    if ftype == 0:  # None
        return
    if ftype == 1:  # Sub: add the byte one pixel to the left
        for i in range(bpp, n):
            line[i] = (line[i] + line[i - bpp]) & 0xFF
    elif ftype == 2:  # Up: add the byte above
        for i in range(n):
            line[i] = (line[i] + prev[i]) & 0xFF
    elif ftype == 3:  # Average of left and above
        for i in range(bpp):
            line[i] = (line[i] + (prev[i] >> 1)) & 0xFF
        for i in range(bpp, n):
            line[i] = (line[i] + ((line[i - bpp] + prev[i]) >> 1)) & 0xFF
    elif ftype == 4:  # Paeth predictor of left, above, upper-left
        for i in range(bpp):
            line[i] = (line[i] + prev[i]) & 0xFF  # paeth(0, b, 0) == b
        for i in range(bpp, n):
            line[i] = (line[i] + _paeth(line[i - bpp], prev[i], prev[i - bpp])) & 0xFF
    else:
        raise PngError("unknown filter type %d" % ftype)


def read_png(path):
    """Reads an 8-bit RGB/RGBA non-interlaced PNG.
    Returns Image(width, height, channels, rows)."""
    with open(path, "rb") as f:
        data = f.read()
    if not data.startswith(PNG_SIGNATURE):
        raise PngError("%s: not a PNG file (bad signature)" % path)

    header = None
    idat = []
    for ctype, payload in _chunks(data):
        if ctype == b"IHDR":
            if len(payload) != 13:
                raise PngError("%s: bad IHDR length %d" % (path, len(payload)))
            header = struct.unpack(">IIBBBBB", payload)
        elif ctype == b"IDAT":
            idat.append(payload)
    if header is None:
        raise PngError("%s: no IHDR chunk" % path)
    width, height, depth, ctype, compression, filt, interlace = header
    if depth != 8 or ctype not in (2, 6):
        raise PngError("%s: unsupported format (bit depth %d, colour type %d); "
                       "only 8-bit RGB/RGBA" % (path, depth, ctype))
    if compression != 0 or filt != 0 or interlace != 0:
        raise PngError("%s: unsupported compression/filter/interlace %d/%d/%d"
                       % (path, compression, filt, interlace))

    channels = 3 if ctype == 2 else 4
    stride = width * channels
    try:
        raw = zlib.decompress(b"".join(idat))
    except zlib.error as e:
        raise PngError("%s: bad image data: %s" % (path, e))
    if len(raw) < height * (stride + 1):
        raise PngError("%s: image data too short (%d bytes for %dx%d)"
                       % (path, len(raw), width, height))

    rows = []
    prev = bytearray(stride)
    for y in range(height):
        start = y * (stride + 1)
        line = bytearray(raw[start + 1:start + 1 + stride])
        _unfilter_row(raw[start], line, prev, channels)
        rows.append(line)
        prev = line
    return Image(width, height, channels, rows)


def pixel(img, x, y):
    """(r, g, b) of the pixel at column x, row y (0, 0 = top-left)."""
    row = img.rows[y]
    i = x * img.channels
    return row[i], row[i + 1], row[i + 2]


def _clip_region(img, x0, y0, x1, y1):
    x0, x1 = max(0, int(x0)), min(img.width, int(x1))
    y0, y1 = max(0, int(y0)), min(img.height, int(y1))
    return x0, y0, x1, y1


def fraction_matching(img, x0, y0, x1, y1, predicate):
    """Fraction of the pixels in [x0, x1) x [y0, y1) (clipped to the image)
    for which predicate(r, g, b) is true. 0.0 for an empty region."""
    x0, y0, x1, y1 = _clip_region(img, x0, y0, x1, y1)
    if x1 <= x0 or y1 <= y0:
        return 0.0
    c = img.channels
    hits = 0
    for y in range(y0, y1):
        row = img.rows[y]
        r, g, b = row[x0 * c:x1 * c:c], row[x0 * c + 1:x1 * c:c], row[x0 * c + 2:x1 * c:c]
        hits += sum(1 for p in zip(r, g, b) if predicate(*p))
    return hits / float((x1 - x0) * (y1 - y0))


def fraction_differing(a, b, tolerance=24, region=None):
    """Fraction of pixels whose RGB differs by more than tolerance (sum of
    absolute channel differences) between two images of the same size,
    over region (x0, y0, x1, y1), clipped, or the whole image."""
    if (a.width, a.height) != (b.width, b.height):
        raise PngError("image sizes differ: %dx%d vs %dx%d"
                       % (a.width, a.height, b.width, b.height))
    x0, y0, x1, y1 = _clip_region(a, *(region or (0, 0, a.width, a.height)))
    if x1 <= x0 or y1 <= y0:
        return 0.0
    ca, cb = a.channels, b.channels
    differing = 0
    for y in range(y0, y1):
        ra, rb = a.rows[y], b.rows[y]
        if ca == cb and ra[x0 * ca:x1 * ca] == rb[x0 * cb:x1 * cb]:
            continue  # fast path for identical rows
        for x in range(x0, x1):
            i, j = x * ca, x * cb
            d = abs(ra[i] - rb[j]) + abs(ra[i + 1] - rb[j + 1]) + abs(ra[i + 2] - rb[j + 2])
            if d > tolerance:
                differing += 1
    return differing / float((x1 - x0) * (y1 - y0))


def distinct_colours(img, limit=1000):
    """Number of distinct RGB colours in the image, counted up to limit."""
    seen = set()
    c = img.channels
    for row in img.rows:
        for p in zip(row[0::c], row[1::c], row[2::c]):
            seen.add(p)
        if len(seen) >= limit:
            return len(seen)
    return len(seen)


def is_fluid_blue(r, g, b):
    """Water-coloured pixel (water is ~rgb(38,115,242), background ~rgb(20,22,28))."""
    return b > r + 40 and b > 100


if __name__ == "__main__":
    import sys
    for name in sys.argv[1:]:
        im = read_png(name)
        print("%s: %dx%d, %d channels, pixel(0,0)=%r" % (name, im.width, im.height,
                                                         im.channels, pixel(im, 0, 0)))
