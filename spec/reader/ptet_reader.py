#!/usr/bin/python3
"""Clean-room reader of the ptet archive format, written from spec/FORMAT.md alone.

Section numbers in the comments ("4.5", "5") are those of spec/FORMAT.md.

Command line:
    ptet_reader.py ARCHIVE LEVEL OUT.dump [--route replay|cut|auto]
    ptet_reader.py ARCHIVE --read LEVEL:ROUTE:OUT.dump [--read ...]
LEVEL is 0..K (the archive's order) or "finest" (the input's order). OUT.dump: b"PTETDUMP", then
int64 vertices, tets, W, Wc, then the vertex rows (float64, W each), the corners (int64, 4 a
tet) and the cell rows (float64, Wc each), all little-endian; then, for an archive with tagged
triangles (formats 6.2, 5.3 and later), int64 n and n times int64 corners a, b, c and tag.

Library use:
    a = Archive(path)
    rows, tets, cells = a.level(k, route="auto")
    rows, tets, cells = a.finest_input_order(route="auto")
    triangles = a.level_triangles(k, tets)    # [((a, b, c), tag)], or None without them
    write_dump(out_path, rows, tets, cells, triangles)
"""

import collections
import itertools
import math
import struct
import sys
import zlib

import numpy as np

try:
    import h5py
except ImportError:  # pragma: no cover
    h5py = None

MASK64 = (1 << 64) - 1

# Counts of the coding paths taken (for checking which parts of the spec the tests exercise)
STATS = collections.Counter()


class PtetError(Exception):
    """Damage or an unsupported feature; the message names where it was found."""


# ---------------------------------------------------------------------------
# Small helpers (conventions, 4.2)
# ---------------------------------------------------------------------------

def to_signed64(x):
    x &= MASK64
    return x - (1 << 64) if x >> 63 else x


def unzigzag(z):
    # 4.2: unzigzag(z) = (z >> 1) ^ -(z & 1)
    return (z >> 1) ^ -(z & 1)


def bits_needed(x):
    # 4.5: bits(x) = the number of bits needed for values below x (0 for x <= 1)
    return (x - 1).bit_length() if x > 1 else 0


def read_varint(buf, pos, where):
    # Conventions: unsigned LEB128, at most 10 bytes, the value fits 64 bits
    value = 0
    shift = 0
    for i in range(10):
        if pos >= len(buf):
            raise PtetError(f"{where}: truncated varint")
        b = buf[pos]
        pos += 1
        value |= (b & 0x7F) << shift
        if not b & 0x80:
            if value > MASK64:
                raise PtetError(f"{where}: varint exceeds 64 bits")
            return value, pos
        shift += 7
    raise PtetError(f"{where}: varint longer than 10 bytes")


PERMS = list(itertools.permutations(range(4)))  # 4.5: P_0..P_23, lexicographic


# ---------------------------------------------------------------------------
# 4.2 Range decoder (LZMA's binary adaptive coder)
# ---------------------------------------------------------------------------

class RangeDecoder:
    def __init__(self, data, where):
        self.data = data
        self.where = where
        self.pos = 0
        self.overrun = False
        self.range = 0xFFFFFFFF
        # An empty section (length 0) is accepted as long as nothing is decoded from it: the
        # spec does not say whether a section without symbols is empty or a 5-byte flush.
        self.empty = len(data) == 0
        if 0 < len(data) < 5:
            # Too short for the 5 initial bytes: the decoder would read past the end
            self.overrun = True
        head = bytes(data[:5]).ljust(5, b"\0")
        # The encoder's first byte is always 0. The spec says code = the first 5 bytes; ptet
        # keeps a 32-bit code, i.e. ignores the first byte (found by experiment: a non-zero first
        # byte decodes exactly as 0 there, and `ptet verify` accepts it). Do the same.
        self.code = int.from_bytes(head[1:], "big")
        self.pos = 5

    def _next_byte(self):
        if self.empty:
            raise PtetError(f"{self.where}: empty, but a symbol is needed")
        if self.pos < len(self.data):
            b = self.data[self.pos]
        else:
            b = 0
            self.overrun = True  # bytes past the end read as 0 and make it invalid
        self.pos += 1
        return b

    def bit(self, probs, i):
        if self.empty:
            raise PtetError(f"{self.where}: empty, but a symbol is needed")
        p = probs[i]
        bound = (self.range >> 11) * p
        if self.code < bound:
            self.range = bound
            probs[i] = p + ((2048 - p) >> 5)
            b = 0
        else:
            self.code -= bound
            self.range -= bound
            probs[i] = p - (p >> 5)
            b = 1
        while self.range < 0x1000000:
            self.range = (self.range << 8) & 0xFFFFFFFF
            self.code = ((self.code << 8) | self._next_byte()) & 0xFFFFFFFF
        return b

    def direct(self, n):
        # direct(n): n equiprobable bits, most significant first
        if self.empty and n:
            raise PtetError(f"{self.where}: empty, but a symbol is needed")
        v = 0
        for _ in range(n):
            self.range >>= 1
            if self.code >= self.range:
                self.code -= self.range
                b = 1
            else:
                b = 0
            v = (v << 1) | b
            while self.range < 0x1000000:
                self.range = (self.range << 8) & 0xFFFFFFFF
                self.code = ((self.code << 8) | self._next_byte()) & 0xFFFFFFFF
        return v

    def check_overrun(self):
        if self.overrun:
            raise PtetError(f"{self.where}: range coder read past the end of its bytes")

    def finish(self):
        # a section's length equals the bytes its decoder reads
        if self.empty:
            return
        self.check_overrun()
        if self.pos != len(self.data):
            raise PtetError(f"{self.where}: range coder consumed {self.pos} of {len(self.data)} bytes")


def bittree(rc, probs, nbits):
    # 4.2 BitTree<n>: node = 1, node = 2 node + bit; symbol = node - 2^n
    node = 1
    for _ in range(nbits):
        node = (node << 1) | rc.bit(probs, node)
    return node - (1 << nbits)


def new_bittree(nbits):
    return [1024] * (1 << nbits)


class UIntModel:
    """4.2 UInt: a BitTree<7> of the bit length, 65 BitTree<2> of the top bits below the leading one."""

    __slots__ = ("length", "top")

    def __init__(self):
        self.length = new_bittree(7)
        self.top = [None] * 65

    def decode(self, rc, raw=None):
        n = bittree(rc, self.length, 7)
        if n > 64:
            raise PtetError(f"{rc.where}: UInt bit length {n} > 64")
        if n <= 1:
            return n  # n = 0 means 0, n = 1 means 1
        below = n - 1
        tree = self.top[n]
        if tree is None:
            tree = self.top[n] = new_bittree(2)
        if below >= 2:
            node = (1 << 1) | rc.bit(tree, 1)
            node = (node << 1) | rc.bit(tree, node)
            top = node - 4
            r = below - 2
        else:
            top = rc.bit(tree, 1)  # the one bit through probability 1 of that tree
            r = 0
        rest = 0
        if r:
            # stream 5 two-part sections: raw(r) from the bit stream; else direct bits
            rest = raw.raw(r) if raw is not None else rc.direct(r)
            STATS["uint raw bits" if raw is not None else "uint direct bits"] += 1
        return (1 << below) | (top << r) | rest


# ---------------------------------------------------------------------------
# 4.11 Bit streams and prefix codes
# ---------------------------------------------------------------------------

class BitReader:
    def __init__(self, data, where):
        self.data = data
        self.where = where
        self.pos = 0  # in bits
        self.overrun = False

    def bit(self):
        i = self.pos
        self.pos += 1
        byte = i >> 3
        if byte >= len(self.data):
            self.overrun = True  # bits past the end read as 0 and make it invalid
            return 0
        return (self.data[byte] >> (i & 7)) & 1

    def peek(self, n):
        """The next n bits (stream bit i as bit i), bits past the end as 0; does not advance."""
        i = self.pos
        chunk = self.data[i >> 3:(i + n + 7) >> 3]
        return (int.from_bytes(chunk, "little") >> (i & 7)) & ((1 << n) - 1)

    def skip(self, n):
        self.pos += n
        if (self.pos + 7) >> 3 > len(self.data):
            self.overrun = True

    def raw(self, n):
        # raw(n): n bits, least significant first
        i = self.pos
        end = i + n
        self.pos = end
        if (end + 7) >> 3 > len(self.data):
            self.overrun = True  # bits past the end read as 0
            chunk = bytes(self.data[i >> 3:]) + bytes(((end + 7) >> 3) - max(len(self.data), i >> 3))
        else:
            chunk = self.data[i >> 3:(end + 7) >> 3]
        return (int.from_bytes(chunk, "little") >> (i & 7)) & ((1 << n) - 1)

    def check_overrun(self):
        if self.overrun:
            raise PtetError(f"{self.where}: bit stream read past its end")

    def finish(self):
        # consumed exactly: every byte read, the bits after the last one zero
        self.check_overrun()
        nbytes = (self.pos + 7) >> 3
        if nbytes != len(self.data):
            raise PtetError(f"{self.where}: bit stream used {nbytes} of {len(self.data)} bytes")
        if self.pos & 7:
            pad = self.data[-1] >> (self.pos & 7)
            if pad:
                raise PtetError(f"{self.where}: non-zero padding bits")


class PrefixCode:
    """4.11: canonical prefix code from 4-bit code lengths (deflate's construction)."""

    def __init__(self, br, nsym, where):
        self.where = where
        lengths = [br.raw(4) for _ in range(nsym)]
        if any(l > 10 for l in lengths):
            raise PtetError(f"{where}: code length above 10")
        space = sum(1 << (10 - l) for l in lengths if l)
        if space > 1 << 10:
            raise PtetError(f"{where}: over-subscribed code")
        # RFC 1951 3.2.2
        bl_count = [0] * 11
        for l in lengths:
            if l:
                bl_count[l] += 1
        next_code = [0] * 12
        code = 0
        for bits in range(1, 11):
            code = (code + bl_count[bits - 1]) << 1 if bits > 1 else 0
            next_code[bits] = code
        # A lookup table over the next 10 stream bits. A code is stored most significant bit
        # first in stream order, so code c of length l shows as its l bits reversed.
        self.lookup = [None] * 1024
        for sym, l in enumerate(lengths):
            if l:
                c = next_code[l]
                next_code[l] += 1
                rev = int(format(c, f"0{l}b")[::-1], 2)
                for high in range(1 << (10 - l)):
                    self.lookup[rev | (high << l)] = (sym, l)

    def decode(self, br):
        hit = self.lookup[br.peek(10)]
        if hit is None:
            raise PtetError(f"{self.where}: bits that begin no code")
        br.skip(hit[1])
        return hit[0]


# ---------------------------------------------------------------------------
# 4.2 Ranks among free ids (Fenwick tree)
# ---------------------------------------------------------------------------

class FreeIds:
    @classmethod
    def without(cls, n, used, where):
        """[0, n) less the ids of `used` (4.2 ranks: the ids no vertex or tet has yet)."""
        free = cls(n, where)
        for x in used:
            free.take(x)
        return free

    def __init__(self, n, where):
        self.n = n
        self.where = where
        self.tree = [0] * (n + 1)
        # all free: tree[i] = lowbit(i)
        for i in range(1, n + 1):
            self.tree[i] = i & (-i)
        self.free = bytearray(b"\1") * n
        self.count = n
        self.top = 1 << max(0, n.bit_length() - 1) if n else 0

    def take(self, x):
        if not (0 <= x < self.n) or not self.free[x]:
            raise PtetError(f"{self.where}: input id {x} out of range or not free")
        self.free[x] = 0
        self.count -= 1
        i = x + 1
        while i <= self.n:
            self.tree[i] -= 1
            i += i & (-i)

    def rank(self, x):
        # free ids below x
        s = 0
        i = x
        while i > 0:
            s += self.tree[i]
            i -= i & (-i)
        return s

    def select(self, r):
        if not (0 <= r < self.count):
            raise PtetError(f"{self.where}: rank {r} outside [0, {self.count})")
        pos = 0
        step = self.top
        while step:
            nxt = pos + step
            if nxt <= self.n and self.tree[nxt] <= r:
                pos = nxt
                r -= self.tree[nxt]
            step >>= 1
        return pos  # 0-based id with exactly r free ids below it


# ---------------------------------------------------------------------------
# 3.2 Value columns: keys <-> float64
# ---------------------------------------------------------------------------

class Columns:
    def __init__(self, coding, origin, step, where):
        self.coding = [int(c) for c in coding]
        self.origin = [float(o) for o in origin]
        self.step = [float(s) for s in step]
        for c in self.coding:
            if c not in (0, 1):
                raise PtetError(f"{where}: unknown column coding {c}")
        self.w = len(self.coding)

    def keys_of(self, values):
        """values: float64 array (n x w) -> list of lists of int keys."""
        values = np.ascontiguousarray(values, dtype=np.float64)
        values = values.reshape(values.shape[0] if values.ndim else 0, self.w)
        out = np.empty(values.shape, dtype=object)
        for c in range(self.w):
            col = values[:, c]
            if self.coding[c] == 0:
                out[:, c] = col.view(np.int64).astype(object)
            else:
                y = (col - self.origin[c]) / self.step[c]
                out[:, c] = [llround(v) for v in y]
        return [list(map(int, r)) for r in out]

    def values_of(self, keys):
        """keys: list of lists (n x w) -> float64 array."""
        n = len(keys)
        out = np.empty((n, self.w), dtype=np.float64)
        if n == 0:
            return out
        k = np.array([[to_signed64(x) for x in r] for r in keys], dtype=np.int64).reshape(n, self.w)
        for c in range(self.w):
            if self.coding[c] == 0:
                out[:, c] = k[:, c].view(np.float64)
            else:
                # value = origin + key * step, float64 arithmetic
                out[:, c] = self.origin[c] + k[:, c].astype(np.float64) * self.step[c]
        return out

    def value_of(self, c, key):
        if self.coding[c] == 0:
            return struct.unpack("<d", struct.pack("<q", to_signed64(key)))[0]
        return self.origin[c] + float(to_signed64(key)) * self.step[c]


def llround(y):
    # C's llround: nearest integer, halves away from zero
    if not math.isfinite(y):
        raise PtetError("quantized column holds a non-finite value")
    if y < 0:
        return -llround(-y)
    f = math.floor(y)
    return int(f) + (1 if y - f >= 0.5 else 0)


# ---------------------------------------------------------------------------
# Exact orientation (4.5 Corner order)
# ---------------------------------------------------------------------------

def orient_class(p):
    """p: 4 points (x, y, z) as floats. 1 + sign(det[p1-p0, p2-p0, p3-p0]), 1 if not finite."""
    flat = [c for q in p for c in q]
    if not all(math.isfinite(c) for c in flat):
        return 1
    ratios = [c.as_integer_ratio() for c in flat]  # denominators are powers of two
    den = max(d for _, d in ratios)
    ints = [n * (den // d) for n, d in ratios]
    x0, y0, z0 = ints[0:3]
    a = [ints[3] - x0, ints[4] - y0, ints[5] - z0]
    b = [ints[6] - x0, ints[7] - y0, ints[8] - z0]
    c = [ints[9] - x0, ints[10] - y0, ints[11] - z0]
    det = (a[0] * (b[1] * c[2] - b[2] * c[1])
           - a[1] * (b[0] * c[2] - b[2] * c[0])
           + a[2] * (b[0] * c[1] - b[1] * c[0]))
    return 1 + (det > 0) - (det < 0)


# ---------------------------------------------------------------------------
# Residual streams of sections 1 and 3 (4.4, 4.6)
# ---------------------------------------------------------------------------

def open_two_part(data, where):
    """4.1 two-part section: varint R, R bytes of range coder, then the raw bit stream."""
    rlen, pos = read_varint(data, 0, where)
    if pos + rlen > len(data):
        raise PtetError(f"{where}: range-coded part longer than the section")
    return (RangeDecoder(data[pos:pos + rlen], where + " (range-coded part)"),
            BitReader(data[pos + rlen:], where + " (raw bits)"))


class ResidualStream:
    """Yields, per row, the differences d (key = predicted + d, wrapping) for each column.

    nmodels: number of UInt models; a row is coded through models [base, base + w).
    """

    def __init__(self, stream, data, nrows, w, nmodels, where):
        self.stream = stream
        self.where = where
        self.w = w
        self.rc = None
        self.br = None
        self.matrix = None
        self.row = 0
        self.nrows = nrows
        if nrows == 0 or w == 0:
            if len(data):
                raise PtetError(f"{where}: should be empty")
            return
        if len(data) == 0:
            raise PtetError(f"{where}: empty but {nrows} rows of {w} values expected")
        if stream == 1:
            # 4.4 stream 1: zlib of R x W x 8 bytes, column by column, 8 byte planes MSB first
            d = zlib.decompressobj()
            try:
                raw = d.decompress(bytes(data))
            except zlib.error as e:
                raise PtetError(f"{where}: bad zlib stream ({e})")
            if not d.eof or d.unused_data or len(raw) != nrows * w * 8:
                raise PtetError(f"{where}: zlib stream does not inflate to exactly {nrows * w * 8} bytes")
            planes = np.frombuffer(raw, dtype=np.uint8).reshape(w, 8, nrows).astype(object)
            z = np.zeros((w, nrows), dtype=object)
            for p in range(8):
                z = z * 256 + planes[:, p, :]
            self.matrix = [[unzigzag(int(z[c, r])) for c in range(w)] for r in range(nrows)]
            return
        if stream == 5:
            self.rc, self.br = open_two_part(data, where)
        else:
            self.rc = RangeDecoder(data, where)
        self.models = [UIntModel() for _ in range(nmodels)]
        if stream >= 3:
            self.shifts = [self.rc.direct(6) for _ in range(nmodels)]  # 4.4: s_m as direct(6)
            STATS["nonzero shift"] += sum(1 for x in self.shifts if x)
        else:
            self.shifts = [0] * nmodels

    def next_row(self, base):
        """Differences for one row coded through models [base, base + w)."""
        if self.row >= self.nrows:
            raise PtetError(f"{self.where}: more rows than announced")
        self.row += 1
        if self.matrix is not None:
            return self.matrix[self.row - 1]
        out = []
        for c in range(self.w):
            m = base + c
            z = self.models[m].decode(self.rc, self.br)
            out.append((unzigzag(z) << self.shifts[m]) & MASK64)
        return out

    def finish(self):
        if self.rc is not None:
            self.rc.finish()
        if self.br is not None:
            self.br.finish()

    def check_overrun(self):
        if self.rc is not None:
            self.rc.check_overrun()
        if self.br is not None:
            self.br.check_overrun()


class UIntSection:
    """A section of UInt values only (sections 4 and 5), single or two-part."""

    def __init__(self, stream, data, nmodels, where):
        self.br = None
        self.where = where
        if stream == 5 and len(data):  # two-part (4.1), unless empty
            self.rc, self.br = open_two_part(data, where)
        else:
            self.rc = RangeDecoder(data, where)
        self.models = [UIntModel() for _ in range(nmodels)]

    def uint(self, m):
        return self.models[m].decode(self.rc, self.br)

    def finish(self):
        self.rc.finish()
        if self.br is not None:
            self.br.finish()


# ---------------------------------------------------------------------------
# The archive
# ---------------------------------------------------------------------------

def _attr_int(g, name):
    if name not in g.attrs:
        raise PtetError(f"{g.name}: attribute @{name} missing")
    return int(np.asarray(g.attrs[name]).reshape(-1)[0])


def _attr_str(g, name):
    if name not in g.attrs:
        raise PtetError(f"{g.name}: attribute @{name} missing")
    v = g.attrs[name]
    if isinstance(v, np.ndarray):
        v = v.reshape(-1)[0]
    if isinstance(v, bytes):
        v = v.decode("ascii", "replace")
    return str(v).rstrip("\0")


class Chunk:
    """One vsplit chunk, parsed (4.1) after its CRC check (4)."""

    def __init__(self, arch, c):
        self.c = c
        where = self.where = f"/ptet/vsplits chunk {c}"
        off, size, crc, first_split, splits, first_tet, tets = arch.chunk_rows[c]
        data = arch.vs_bytes[off:off + size]
        if zlib.crc32(data) != crc:  # 4: checked before decoding
            raise PtetError(f"{where}: CRC-32 mismatch")
        if data[:4] != b"PTVS":
            raise PtetError(f"{where}: bad magic")
        if len(data) < 6:
            raise PtetError(f"{where}: truncated header")
        major, minor = data[4], data[5]
        if major != arch.stream_major:
            raise PtetError(f"{where}: stream major {major} in a format {arch.major}.{arch.minor} archive")
        self.major, self.minor = major, minor
        pos = 6
        vals = []
        for _ in range(4):
            v, pos = read_varint(data, pos, where)
            vals.append(v)
        if vals != [first_split, splits, first_tet, tets]:
            raise PtetError(f"{where}: header counts {vals} differ from the chunk table")
        self.first_split, self.splits, self.first_tet, self.tets = vals
        nsec = 7 if major >= 4 else 5
        self.sections = []
        for s in range(nsec):
            ln, pos = read_varint(data, pos, where)
            if pos + ln > len(data):
                raise PtetError(f"{where}: section {s} runs past the chunk")
            self.sections.append(data[pos:pos + ln])
            pos += ln
        if minor == 0:
            if pos != len(data):
                raise PtetError(f"{where}: trailing bytes after the last section")
        else:
            while pos < len(data):  # 2: newer minor, well-formed extra sections, skipped
                ln, pos = read_varint(data, pos, where)
                if pos + ln > len(data):
                    raise PtetError(f"{where}: extra section runs past the chunk")
                pos += ln
        if arch.major == 6 and (len(self.sections[4]) or len(self.sections[5])):
            raise PtetError(f"{where}: format 6.0 chunk with a non-empty section 4 or 5")


class Archive:
    def __init__(self, path):
        if h5py is None:
            raise PtetError("h5py is not available")
        try:
            self.f = h5py.File(path, "r")
        except OSError as e:
            raise PtetError(f"cannot open as HDF5 ({e})")
        try:
            self._read_container()
        except (KeyError, OSError, ValueError, TypeError) as e:
            raise PtetError(f"damaged HDF5 container ({e})")
        self._chunks = {}
        self._heads_done = 0      # chunks whose section 0 is decoded
        self._ivert_done = 0      # chunks whose input vertex ids are decoded

    # -- 3 HDF5 layout ---------------------------------------------------
    def _ds(self, name, dtype=None):
        if name not in self.f:
            raise PtetError(f"{name}: dataset missing")
        try:
            a = self.f[name][()]
        except OSError as e:  # e.g. Fletcher32 mismatch (8)
            raise PtetError(f"{name}: cannot read ({e})")
        return np.asarray(a) if dtype is None else np.asarray(a, dtype=dtype)

    def _read_container(self):
        if "ptet" not in self.f:
            raise PtetError("/ptet: group missing (not a ptet archive)")
        g = self.f["ptet"]
        if "format_version" not in g.attrs:
            raise PtetError("/ptet@format_version missing")
        fv = np.asarray(g.attrs["format_version"]).reshape(-1)
        self.major, self.minor = int(fv[0]), int(fv[1])
        if self.major not in (1, 2, 3, 4, 5, 6):  # 2: refuse an unknown major
            raise PtetError(f"/ptet@format_version: unknown format major {self.major} (this reader knows 1 to 6)")
        self.stream_major = 5 if self.major == 6 else self.major
        N = self.N = _attr_int(g, "input_vertices")
        T = self.T = _attr_int(g, "input_tets")
        B = self.B = _attr_int(g, "base_vertices")
        T0 = self.T0 = _attr_int(g, "base_tets")
        K = self.K = _attr_int(g, "splits")
        S = self.S = _attr_int(g, "splits_per_chunk")
        self.placement = _attr_str(g, "placement")
        self.quantize_bits = _attr_int(g, "quantize_bits")
        self.preview_level = _attr_int(g, "preview_level")
        # 3.1 counts
        if not (0 <= B <= N <= 2_000_000_000 and 0 <= T0 <= T <= 2_000_000_000 and K == N - B
                and S >= 1 and 0 <= self.preview_level <= K):
            raise PtetError("/ptet: inconsistent counts (section 3.1)")
        if self.placement not in ("endpoint", "midpoint", "fitted", "quadric"):
            raise PtetError(f"/ptet@placement: unknown placement {self.placement!r}")
        self.midpoint = self.placement != "endpoint"
        # fields
        self.point_fields = self._fields("point_fields")
        self.cell_fields = self._fields("cell_fields")
        self.W = 3 + sum(c for _, c in self.point_fields)
        self.Wc = sum(c for _, c in self.cell_fields)
        # 3.2 columns
        cg = "/ptet/columns/"
        self.vcols = Columns(self._ds(cg + "vertex_coding"), self._ds(cg + "vertex_origin"),
                             self._ds(cg + "vertex_step"), cg + "vertex_coding")
        self.ccols = Columns(self._ds(cg + "cell_coding"), self._ds(cg + "cell_origin"),
                             self._ds(cg + "cell_step"), cg + "cell_coding")
        if self.vcols.w != self.W or self.ccols.w != self.Wc:
            raise PtetError("/ptet/columns: column counts differ from the fields")
        if (1 in self.vcols.coding or 1 in self.ccols.coding) and not (1 <= self.quantize_bits <= 52):
            raise PtetError("/ptet/columns: quantized column without quantize_bits in 1..52")
        # 3.3 base mesh
        pts = self._ds("/ptet/base/points", np.float64).reshape(B, 3)
        cols = [pts]
        for i, (_, comp) in enumerate(self.point_fields):
            cols.append(self._ds(f"/ptet/base/point_field_{i}", np.float64).reshape(B, comp))
        self.base_rows = np.hstack(cols) if cols else np.zeros((B, 0))
        bt = self._ds("/ptet/base/tets")
        if bt.size != 4 * T0:
            raise PtetError("/ptet/base/tets: wrong size")
        self.base_tets = [list(map(int, r)) for r in bt.astype(np.int64).reshape(T0, 4)]
        for r in self.base_tets:
            for x in r:
                if not 0 <= x < B:
                    raise PtetError("/ptet/base/tets: corner out of range")
        ccols = []
        for i, (_, comp) in enumerate(self.cell_fields):
            ccols.append(self._ds(f"/ptet/base/cell_field_{i}", np.float64).reshape(T0, comp))
        self.base_cells = np.hstack(ccols) if ccols else np.zeros((T0, 0))
        self.base_input_vertex = [int(x) for x in np.cumsum(self._ds("/ptet/base/input_vertex_delta", np.int64))]
        self.base_input_tet = [int(x) for x in np.cumsum(self._ds("/ptet/base/input_tet_delta", np.int64))]
        if len(self.base_input_vertex) != B or len(self.base_input_tet) != T0:
            raise PtetError("/ptet/base: input id deltas of the wrong length")
        if any(not 0 <= x < N for x in self.base_input_vertex):
            raise PtetError("/ptet/base/input_vertex_delta: input id out of range")
        if any(not 0 <= x < T for x in self.base_input_tet):
            raise PtetError("/ptet/base/input_tet_delta: input id out of range")
        # 4 chunk table
        self.vs_bytes = self._ds("/ptet/vsplits/bytes", np.uint8).tobytes()
        rows = self._ds("/ptet/vsplits/chunks", np.int64).reshape(-1, 7)
        C = (K + S - 1) // S
        if rows.shape[0] != C:
            raise PtetError(f"/ptet/vsplits/chunks: {rows.shape[0]} rows, expected {C}")
        self.chunk_rows = [tuple(int(x) for x in r) for r in rows]
        off, split, tet = 0, 0, T0
        for c, (o, size, crc, fs, ns, ft, nt) in enumerate(self.chunk_rows):
            if (o != off or size < 0 or fs != c * S or fs != split or ns != min(S, K - c * S)
                    or ft != tet or nt < 0 or crc < 0):
                raise PtetError(f"/ptet/vsplits/chunks: row {c} does not tile the stream")
            off, split, tet = o + size, fs + ns, ft + nt
        if off != len(self.vs_bytes) or split != K or tet != T:
            raise PtetError("/ptet/vsplits/chunks: rows do not end at the end of bytes, split K and tet T")
        # tet count at each chunk boundary (for checkpoint checks)
        self.tets_at_chunk = [r[5] for r in self.chunk_rows] + [T]
        # 4.10 checkpoints
        cp = "/ptet/checkpoints/"
        self.cp_levels = [int(x) for x in self._ds(cp + "levels", np.int64).reshape(-1)]
        self.cp_crc = [int(x) for x in self._ds(cp + "crc32", np.int64).reshape(-1)]
        if len(self.cp_crc) != len(self.cp_levels):
            raise PtetError("/ptet/checkpoints/crc32: length differs from levels")
        prev = 0
        for L in self.cp_levels:
            if not (prev < L < K) or L % S:
                raise PtetError("/ptet/checkpoints/levels: not increasing chunk boundaries in (0, K)")
            prev = L
        # 4.12 finest level stored: all four or none
        names = ("finest", "input_tets", "input_vertices", "finest_crc32")
        present = [cp + n in self.f for n in names]
        self.has_finest = all(present)
        if self.has_finest and K == 0:
            raise PtetError("/ptet/checkpoints/finest: stored with K = 0")
        self.finest_missing = [cp + n for n, p in zip(names, present) if not p]
        self._tables = {}
        self._cp_cache = {}
        self.warnings = []
        self._triangles = None  # 3.4, read on first use

    # -- 3.4 tagged triangles: as stored (input ids), and their images at a level
    def input_triangles(self):
        """(corners [(a, b, c)] in input ids, tags), or None without /ptet/triangles."""
        if "triangles" not in self.f["ptet"]:
            return None
        if self._triangles is None:
            g = self.f["ptet/triangles"]
            n = _attr_int(g, "count")
            if not 0 <= n <= 2_000_000_000:
                raise PtetError(f"/ptet/triangles@count: {n} out of range")
            corners = self._ds("/ptet/triangles/corners", np.int32)
            tags = self._ds("/ptet/triangles/tags", np.int32)
            if corners.shape != (n, 3) or tags.shape != (n,):
                raise PtetError("/ptet/triangles: corners or tags of the wrong shape")
            crc = zlib.crc32(corners.astype("<i4").tobytes() + tags.astype("<i4").tobytes())
            if crc != _attr_int(g, "crc32"):
                raise PtetError("/ptet/triangles: CRC-32 does not match")
            tris = [tuple(int(x) for x in r) for r in corners]
            for t in tris:
                if any(not 0 <= x < self.N for x in t) or len(set(t)) != 3:
                    raise PtetError("/ptet/triangles/corners: a corner out of range or repeated")
            self._triangles = (tris, [int(x) for x in tags])
        return self._triangles

    def stored_corners(self, name, L):
        """{input id: vertex at level L} of every corner of the triangles, from the group `name`
        of /ptet/triangles (formats 6.3, 5.4: checkpoint_<i>, finest), or None without it."""
        name = "/ptet/triangles/" + name
        if "triangles" not in self.f["ptet"] or name not in self.f:
            return None
        order, seen = [], set()  # the distinct corners as they first appear
        for t in self.input_triangles()[0]:
            for x in t:
                if x not in seen:
                    seen.add(x)
                    order.append(x)
        if _attr_int(self.f[name], "count") != len(order):
            raise PtetError(f"{name}@count: not the number of distinct corners")
        vertices = self._ds(name + "/vertices", np.int32)
        if vertices.shape != (len(order),):
            raise PtetError(f"{name}/vertices: of the wrong shape")
        if zlib.crc32(vertices.astype("<i4").tobytes()) != _attr_int(self.f[name], "crc32"):
            raise PtetError(f"{name}: CRC-32 does not match")
        if any(not 0 <= int(v) < self.B + L for v in vertices):
            raise PtetError(f"{name}/vertices: a vertex not of level {L}")
        return dict(zip(order, (int(v) for v in vertices)))

    def level_triangles(self, k, tets):
        """Level k's tagged triangles, its tets given (3.4): [(corners, tag)], or None.
        From the input vertex ids; in formats 6.3 and 5.4 every checkpoint at or above k
        and the finest level's stored corners must give the same from their own."""
        stored = self.input_triangles()
        if stored is None:
            return None
        C = len(self.chunk_rows)
        self.ensure_heads(C)
        self.ensure_input_vertex(C)
        archive_id = {iv: a for a, iv in enumerate(self.input_vertex)}
        if len(archive_id) != self.N:
            raise PtetError("input vertex ids: not a permutation")
        faces = set()
        for t in tets:
            t = [int(x) for x in t]
            for skip in range(4):
                faces.add(tuple(sorted(t[:skip] + t[skip + 1:])))
        n = self.B + k

        def down(a, stop):
            while a >= stop:
                a = self.parent[a - self.B]
            return a

        def level(vertex_of):
            kept, out = set(), []
            for corners, tag in zip(*stored):
                image = tuple(down(vertex_of(x), n) for x in corners)
                key = tuple(sorted(image))
                if len(set(image)) < 3 or key not in faces or key in kept:
                    continue
                kept.add(key)
                out.append((image, tag))
            return out

        out = level(lambda x: archive_id[x])
        groups = [(f"checkpoint_{i}", L) for i, L in enumerate(self.cp_levels)] + [("finest", self.K)]
        for name, L in groups:
            if L < k:
                continue
            at = self.stored_corners(name, L)
            if at is None:
                continue
            STATS["stored corners"] += 1
            if any(at[x] != down(archive_id[x], self.B + L) for x in at):
                raise PtetError(f"/ptet/triangles/{name}: not the corners' vertices at level {L}")
            if level(lambda x: at[x]) != out:
                raise PtetError(f"/ptet/triangles/{name}: gives level {k} other triangles")
        return out

    def _fields(self, group):
        out = []
        g = self.f["ptet/" + group]
        i = 0
        while str(i) in g:
            sub = g[str(i)]
            comp = _attr_int(sub, "components")
            if not 1 <= comp <= 9:
                raise PtetError(f"{sub.name}@components: {comp} outside 1..9")
            out.append((_attr_str(sub, "name"), comp))
            i += 1
        return out

    # -- chunks ----------------------------------------------------------
    def chunk(self, c):
        ch = self._chunks.get(c)
        if ch is None:
            ch = self._chunks[c] = Chunk(self, c)
        return ch

    # -- 4.3 heads: parents and counts, cached for all chunks decoded so far
    def ensure_heads(self, nchunks):
        if self._heads_done == 0:
            self.parent = []
            self.created = []
            if self.stream_major <= 3:
                self._init_input_vertex()
        while self._heads_done < nchunks:
            self._decode_heads(self._heads_done)
            self._heads_done += 1

    def _init_input_vertex(self):
        self.input_vertex = list(self.base_input_vertex)
        if self.stream_major >= 2:
            self.free_vertex = FreeIds.without(self.N, self.input_vertex, "input vertex ids")
        else:
            self.free_vertex = None

    def _new_input_vertex(self, u, z, where):
        # streams 2-5: select(rank(input_vertex[u]) + unzigzag(z)); stream 1: plain difference
        if self.free_vertex is not None:
            x = self.free_vertex.select(self.free_vertex.rank(self.input_vertex[u]) + unzigzag(z))
            self.free_vertex.take(x)
        else:
            x = self.input_vertex[u] + unzigzag(z)
            if not 0 <= x < self.N:
                raise PtetError(f"{where}: input vertex id {x} out of range")
        self.input_vertex.append(x)

    def _decode_heads(self, c):
        ch = self.chunk(c)
        where = ch.where + " section 0"
        rc = RangeDecoder(ch.sections[0], where)
        B = self.B
        total = 0
        m_created = UIntModel()

        def split_of(k, u):
            # split k's parent u, then its count of re-created tets
            nonlocal total
            m = m_created.decode(rc)
            if m > 1 << 20:
                raise PtetError(f"{where}: split {k} re-creates more than 2^20 tets")
            self.parent.append(u)
            self.created.append(m)
            total += m

        if self.stream_major <= 3:
            m_parent, m_iv = UIntModel(), UIntModel()
            for k in range(ch.first_split, ch.first_split + ch.splits):
                n = B + k
                back = m_parent.decode(rc)
                if back > n - 1:
                    raise PtetError(f"{where}: parent out of range at split {k}")
                u = n - 1 - back
                split_of(k, u)
                self._new_input_vertex(u, m_iv.decode(rc), where)
        else:
            m_batch, m_gap = UIntModel(), UIntModel()
            k = ch.first_split
            end = ch.first_split + ch.splits
            while k < end:
                size = m_batch.decode(rc) + 1
                if k + size > end:
                    raise PtetError(f"{where}: batch reaches past the chunk at split {k}")
                ng = B + k
                uprev = -1
                for _ in range(size):
                    u = uprev + 1 + m_gap.decode(rc)
                    if u >= ng:
                        raise PtetError(f"{where}: parent out of range at split {k}")
                    uprev = u
                    split_of(k, u)
                    k += 1
        rc.finish()
        if total != ch.tets:
            raise PtetError(f"{where}: re-created tets {total} differ from the chunk's {ch.tets}")

    # -- 4.8 input vertex ids of streams 4 and 5 (section 5, or the table in 6.0)
    def ensure_input_vertex(self, nchunks):
        self.ensure_heads(nchunks)
        if self.stream_major <= 3:
            return  # decoded with the heads
        if self.major == 6:
            if self.K == 0:
                self.input_vertex = list(self.base_input_vertex)  # no splits, no table (4.12)
            elif self._ivert_done == 0:
                self.input_vertex = self.table("vertices")
                self._ivert_done = nchunks
            return
        if self._ivert_done == 0:
            self._init_input_vertex()
        while self._ivert_done < nchunks:
            c = self._ivert_done
            ch = self.chunk(c)
            where = ch.where + " section 5"
            sec = UIntSection(self.stream_major, ch.sections[5], 1, where)
            for k in range(ch.first_split, ch.first_split + ch.splits):
                self._new_input_vertex(self.parent[k], sec.uint(0), where)
            sec.finish()
            self._ivert_done += 1

    # -- tet counts T_0..T_k from the heads
    def tet_counts(self, k):
        self.ensure_heads((k + self.S - 1) // self.S)
        Tk = [self.T0]
        for j in range(k):
            Tk.append(Tk[-1] + self.created[j])
        return Tk

    # -- 4.12 input id tables
    def _finest_crcs(self):
        if not self.has_finest:
            raise PtetError(f"{self.finest_missing[0]}: missing (the finest level is not stored"
                            + (", which a format 6.0 archive needs for the input order)" if self.major == 6 else ")"))
        cp = "/ptet/checkpoints/"
        crcs = [int(x) for x in self._ds(cp + "finest_crc32", np.int64).reshape(-1)]
        if len(crcs) != 3:
            raise PtetError(f"{cp}finest_crc32: not 3 values")
        return crcs

    def table(self, which):
        """which = "tets" or "vertices": the input id table (4.12), checked, cached."""
        if which not in self._tables:
            name = "/ptet/checkpoints/input_" + which
            crc = self._finest_crcs()[1 if which == "tets" else 2]
            data = self._ds(name, np.uint8).tobytes()
            if zlib.crc32(data) != crc:
                raise PtetError(f"{name}: CRC-32 mismatch")
            if which == "tets":
                vals = self._read_table(data, b"PTIT", self.T, name)
                if vals[:self.T0] != self.base_input_tet:
                    raise PtetError(f"{name}: first T0 entries differ from /ptet/base")
            else:
                vals = self._read_table(data, b"PTIV", self.N, name)
                if vals[:self.B] != self.base_input_vertex:
                    raise PtetError(f"{name}: first B entries differ from /ptet/base")
            self._tables[which] = vals
        return self._tables[which]

    def tables(self):
        return self.table("tets"), self.table("vertices")

    def can_replay(self):
        """A replay needs the input vertex ids (corner order, 4.5): format 6.0 takes them from the
        vertex table (4.12), others from the stream. Returns None or the reason it cannot."""
        if self.major != 6:
            return None
        try:
            self.table("vertices")
        except PtetError as e:
            return str(e)
        return None

    @staticmethod
    def _read_table(data, magic, n_expected, where):
        if data[:4] != magic or len(data) < 6:
            raise PtetError(f"{where}: bad magic")
        if data[4] != 1:
            raise PtetError(f"{where}: unknown table major {data[4]}")
        n, pos = read_varint(data, 6, where)
        if n != n_expected:
            raise PtetError(f"{where}: {n} entries, expected {n_expected}")
        b = bits_needed(n)
        body = data[pos:]
        if len(body) != (n * b + 7) // 8:
            raise PtetError(f"{where}: wrong byte length")
        # raw(b) values, least significant bit first (4.11)
        big = int.from_bytes(body, "little")
        mask = (1 << b) - 1
        vals = [(big >> (i * b)) & mask for i in range(n)]
        if n * b < len(body) * 8 and big >> (n * b):
            raise PtetError(f"{where}: non-zero padding bits")
        seen = bytearray(n)
        for v in vals:
            if v >= n or seen[v]:
                raise PtetError(f"{where}: not a permutation")
            seen[v] = 1
        return vals

    # -- 4.10 checkpoints --------------------------------------------------
    def checkpoint_bytes(self, L):
        cp = "/ptet/checkpoints/"
        if L == self.K and self.has_finest:
            name = cp + "finest"
            crc = self._finest_crcs()[0]
        else:
            i = self.cp_levels.index(L)
            name = cp + f"tets_{i}"
            crc = self.cp_crc[i]
        data = self._ds(name, np.uint8).tobytes()
        if zlib.crc32(data) != crc:
            raise PtetError(f"{name}: CRC-32 mismatch")
        return name, data

    def decode_checkpoint(self, L, k):
        """The first T_k tets of the checkpoint of level L, corners at level k (k <= L).

        k == L decodes the whole checkpoint with exact-consumption checks; k < L is a cut (5).
        """
        if k == L:
            if L not in self._cp_cache:
                self._cp_cache[L] = self._decode_checkpoint(L, L)
            return [r[:] for r in self._cp_cache[L]]
        return self._decode_checkpoint(L, k)

    def checkpoint_ok(self, L):
        """None if the checkpoint of level L decodes, else the damage found."""
        try:
            self.decode_checkpoint(L, L)
        except PtetError as e:
            return str(e)
        return None

    def _decode_checkpoint(self, L, k):
        name, data = self.checkpoint_bytes(L)
        B, S = self.B, self.S
        self.ensure_heads((L + S - 1) // S)
        T_L = self.tets_at_chunk[L // S] if L < self.K else self.T
        if data[:4] != b"PTCP" or len(data) < 6:
            raise PtetError(f"{name}: bad magic")
        major, minor = data[4], data[5]
        if major not in (1, 2, 3):
            raise PtetError(f"{name}: unknown checkpoint major {major}")
        tl, pos = read_varint(data, 6, name)
        nv, pos = read_varint(data, pos, name)
        if tl != T_L or nv != B + L:
            raise PtetError(f"{name}: counts ({tl}, {nv}) differ from ({T_L}, {B + L})")
        Tcounts = self.tet_counts(k)
        want = Tcounts[k]
        full = (k == L)
        # origins: origin 0 / 1 of each tet (4.10)
        split_of = []  # split j that re-created tet T0 + i
        for j in range(L):
            split_of.extend([j] * self.created[j])
        parent = self.parent
        children = [[] for _ in range(B + L)]
        for j in range(L):
            children[parent[j]].append(B + j)
        limit = B + k  # corners shown at level k: last vertex visited below B + k

        def origin(t, c, o, where):
            if t < self.T0:
                if o != 0:
                    raise PtetError(f"{where}: origin 1 of a base tet")
                return self.base_tets[t][c]
            j = split_of[t - self.T0]
            return parent[j] if o == 0 else B + j

        def lift(x):
            while x >= limit:
                x = parent[x - B]
            return x

        def repeat(t, s, lowest, what):
            # s < 8: corner s % 4 of tet t - 1 - s // 4, which must be at least `lowest`
            src = t - 1 - s // 4
            if src < lowest:
                raise PtetError(f"{name}: {what} (tet {t})")
            return out[src][s % 4]

        def vertex_id(x, t):
            if x >= B + L:
                raise PtetError(f"{name}: vertex id out of range (tet {t})")
            return lift(x)

        def down(x, t, read_index):
            # one step of a walk down the split forest: the child index only if there is a choice
            ch = children[x]
            i = read_index() if len(ch) > 1 else 0
            if i >= len(ch):
                raise PtetError(f"{name}: child index out of range (tet {t})")
            return ch[i]

        out = []
        nbits = bits_needed(B + L)
        if major in (1, 2):
            rc = RangeDecoder(data[pos:], name)
            corner = [new_bittree(4) for _ in range(4)]
            deeper = [1024] * 4
            child = UIntModel()
            for t in range(want):
                row = []
                for c in range(4):
                    s = bittree(rc, corner[c], 4)
                    STATS[f"cp{major} symbol {'repeat' if s < 8 else 'id' if s == 8 else 'origin'}"] += 1
                    if s < 8:
                        x = repeat(t, s, 0, "repeat of a tet that does not exist")
                    elif s == 8:
                        x = vertex_id(rc.direct(nbits), t)
                    elif major == 2 and s in (9, 10):
                        x = origin(t, c, s - 9, name)
                        d = 0
                        while children[x]:
                            if not rc.bit(deeper, min(d, 3)):
                                break
                            x = down(x, t, lambda: child.decode(rc))
                            d += 1
                        x = lift(x)
                    else:
                        raise PtetError(f"{name}: bad corner symbol {s} (tet {t})")
                    row.append(x)
                out.append(row)
            rc.check_overrun()
            if full and minor == 0:
                rc.finish()
            return out
        # checkpoint 3
        T_A, pos = read_varint(data, pos, name)
        G, pos = read_varint(data, pos, name)
        if T_A > T_L or G == 0:
            raise PtetError(f"{name}: bad T_A or G")
        n, pos = read_varint(data, pos, name)
        if pos + n > len(data):
            raise PtetError(f"{name}: code tables run past the end")
        tb = BitReader(data[pos:pos + n], name + " code tables")
        pos += n
        codes = [PrefixCode(tb, 17, f"{name} corner code {i}") for i in range(8)]
        depth_code = PrefixCode(tb, 32, f"{name} depth code")
        child_code = PrefixCode(tb, 32, f"{name} child code")
        if minor == 0:
            tb.finish()
        else:
            tb.check_overrun()
        nblocks = (T_L + G - 1) // G
        lens = []
        for _ in range(nblocks):
            ln, pos = read_varint(data, pos, name)
            lens.append(ln)
        if pos + sum(lens) > len(data) or (minor == 0 and pos + sum(lens) != len(data)):
            raise PtetError(f"{name}: block lengths do not match the dataset")
        starts = []
        for ln in lens:
            starts.append(pos)
            pos += ln

        def value(br, code):
            v = code.decode(br)
            if v == 31:
                STATS["cp3 value escape"] += 1
            return v if v < 31 else br.raw(32)

        for b in range((want + G - 1) // G):
            br = BitReader(data[starts[b]:starts[b] + lens[b]], f"{name} block {b}")
            t0 = b * G
            t_end = min((b + 1) * G, T_L)
            stop = min(t_end, want)
            for t in range(t0, stop):
                row = []
                for c in range(4):
                    code = codes[c] if t < T_A else codes[4 + c]
                    s = code.decode(br)
                    STATS[f"cp3 symbol {'repeat' if s < 8 else 'id' if s == 8 else 'origin%d d%d' % ((s - 9) // 4, (s - 9) % 4)}"] += 1
                    if s < 8:
                        x = repeat(t, s, t0, "repeat outside the block")
                    elif s == 8:
                        x = vertex_id(br.raw(nbits), t)
                    else:  # 9 <= s <= 16
                        o, d = (s - 9) // 4, (s - 9) % 4
                        x = origin(t, c, o, name)
                        if d == 3:
                            d = 3 + value(br, depth_code)
                        for _ in range(d):
                            if not children[x]:
                                raise PtetError(f"{name}: path below a leaf (tet {t})")
                            x = down(x, t, lambda: value(br, child_code))
                        x = lift(x)
                    row.append(x)
                out.append(row)
            br.check_overrun()
            if stop == t_end and minor == 0:
                br.finish()
            else:
                STATS["cp3 partial block"] += 1
        return out

    # -- 5 reading a level -------------------------------------------------
    def _checkpoints(self):
        """All checkpoint levels usable (the finest at K when stored)."""
        levels = list(self.cp_levels)
        if self.has_finest:
            levels.append(self.K)
        return levels

    def level(self, k, route="auto"):
        """Level k in the archive's order: (rows float64 (B+k) x W, tets int64 T_k x 4, cells)."""
        return self.levels([k], route)[k]

    def warn(self, msg):
        if msg not in self.warnings:
            self.warnings.append(msg)

    def start_of(self, k, route):
        """How a route reads level k: ("replay", L) from the checkpoint of level L (0: the base)
        or ("cut", L) from the checkpoint of level L > k (or L = k = K, the finest whole)."""
        cps = self._checkpoints()
        if route == "replay":
            return ("replay", 0)  # always from the base
        if route == "auto":
            # 5 step 1: the greatest checkpoint at or below k; a damaged one is skipped for the
            # next below it (as the reference reader falls back); a format 6.0 archive whose
            # vertex table is damaged cannot replay (4.12) and cuts from a checkpoint above.
            why_not_replay = self.can_replay()
            for L in sorted([x for x in cps if x <= k], reverse=True) + [0]:
                if L > 0:
                    bad = self.checkpoint_ok(L)
                    if bad:
                        self.warn(f"{bad}; not used")
                        continue
                if L < k and why_not_replay:
                    break
                return ("replay", L)
            for L in sorted(x for x in cps if x > k):
                bad = self.checkpoint_ok(L)
                if bad:
                    self.warn(f"{bad}; not used")
                    continue
                self.warn(f"{why_not_replay}; level {k} cut from the checkpoint of level {L}")
                return ("cut", L)
            raise PtetError(why_not_replay or f"level {k}: no intact route")
        if route == "cut":
            if k == self.K and self.has_finest:
                return ("cut", self.K)  # level K is the finest checkpoint whole
            above = [x for x in cps if x > k]
            if not above:
                raise PtetError(f"no checkpoint above level {k} to cut from")
            return ("cut", min(above))  # the nearest checkpoint above
        raise PtetError(f"unknown route {route!r}")

    def levels(self, ks, route="auto"):
        """Several levels at once: {k: (rows, tets, cells)}. Levels sharing a start are decoded
        in one pass, with a snapshot at each of them (the same result as one pass per level)."""
        for k in ks:
            if not 0 <= k <= self.K:
                raise PtetError(f"level {k} outside 0..{self.K}")
        groups = {}
        for k in ks:
            groups.setdefault(self.start_of(k, route), []).append(k)
        out = {}
        for (how, L), group in sorted(groups.items()):
            if how == "cut":
                # 5: a cut; the checkpoint's first T_k tets, corners lifted to level k
                rep = Replayer(self, 0, max(group), topology_from=None, snapshots=group)
                rep.run()
                for k in group:
                    vkeys, _, ckeys = rep.snaps[k]
                    out[k] = self._result(vkeys, self.decode_checkpoint(L, k), ckeys)
            else:
                rep = Replayer(self, L, max(group), topology_from=L, snapshots=group)
                rep.run()
                for k in group:
                    out[k] = self._result(*rep.snaps[k])
        return out

    def _values(self, k):
        """Vertex rows at level k and cell rows of tets [0, T_k) (sections 0, 1, 3)."""
        rep = Replayer(self, 0, k, topology_from=None)
        rep.run()
        return rep.vkeys, rep.ckeys

    def _replay(self, L, k, input_order=False):
        rep = Replayer(self, L, k, topology_from=L, input_order=input_order)
        rep.run()
        return rep

    def _result(self, vkeys, tets, ckeys):
        rows = self.vcols.values_of(vkeys)
        cells = self.ccols.values_of(ckeys)
        t = np.array(tets, dtype=np.int64).reshape(-1, 4)
        return rows, t, cells

    def finest_input_order(self, route="auto"):
        """The finest level in the input's own order (5, last paragraph)."""
        K = self.K
        use_finest = False
        if route == "cut":
            use_finest = True  # errors if the finest level is not stored or damaged
        elif route == "auto" and self.has_finest:
            # with the finest level stored: its checkpoint and the tables; if any is damaged,
            # the replay from the base (format 6.0: which takes the tables; 4.12, 5)
            bad = self.checkpoint_ok(K)
            if not bad:
                try:
                    self.tables()
                except PtetError as e:
                    bad = str(e)
            if bad:
                self.warn(f"{bad}; the finest level is replayed instead")
            use_finest = not bad
        if use_finest:
            if not self.has_finest:
                raise PtetError("no finest checkpoint to cut the finest level from")
            tets = self.decode_checkpoint(K, K)
            vkeys, ckeys = self._values(K)
            it, iv = self.tables()
        else:
            rep = self._replay(0, K, input_order=True)
            self.ensure_input_vertex(len(self.chunk_rows))
            vkeys, tets, ckeys = rep.vkeys, rep.tets, rep.ckeys
            it = rep.input_tet
            iv = self.input_vertex
            if self.has_finest and self.major != 6:
                # 4.12: the tables must equal what the stream gives (when they are intact)
                try:
                    tit, tiv = self.tables()
                except PtetError:
                    tit = tiv = None
                if tit is not None and (tit != it or tiv != iv):
                    raise PtetError("/ptet/checkpoints: input id tables differ from the stream")
        if self.stream_major == 1:
            for name, arr, n in (("vertex", iv, self.N), ("tet", it, self.T)):
                if sorted(arr) != list(range(n)):
                    raise PtetError(f"input {name} ids are not a permutation")
        rows = self.vcols.values_of(vkeys)
        cells = self.ccols.values_of(ckeys)
        out_rows = np.empty_like(rows)
        out_rows[np.array(iv, dtype=np.int64)] = rows
        ivarr = np.array(iv, dtype=np.int64)
        t = np.array(tets, dtype=np.int64).reshape(-1, 4)
        out_tets = np.empty_like(t)
        itarr = np.array(it, dtype=np.int64)
        out_tets[itarr] = ivarr[t] if t.size else t
        out_cells = np.empty_like(cells)
        out_cells[itarr] = cells
        return out_rows, out_tets, out_cells

    def input_ids(self):
        """(input_tet, input_vertex) of every tet and vertex of level K (archive order): from the
        tables (4.12) when stored, else from a replay from the base (4.7, 4.8)."""
        if self.has_finest:
            return self.tables()
        rep = self._replay(0, self.K, input_order=True)
        self.ensure_input_vertex(len(self.chunk_rows))
        return rep.input_tet, self.input_vertex

    def close(self):
        self.f.close()


class Replayer:
    """Applies splits 0..k-1 from /base (section 5).

    Values (sections 1, 3) for every split; topology (sections 2, 6, and 4 with input_order) from
    split `topology_from` on, starting from the checkpoint of that level (or /base for 0).
    topology_from=None: values only.
    """

    def __init__(self, arch, L, k, topology_from, input_order=False, snapshots=()):
        self.a = arch
        self.tets = None
        self.want = set(snapshots)
        self.snaps = {}
        self.k = k
        self.L = L
        self.topo = topology_from is not None
        self.input_order = input_order
        a = arch
        self.vkeys = a.vcols.keys_of(a.base_rows)       # rows at the current level
        self.ckeys = a.ccols.keys_of(a.base_cells)
        self.nchunks = (k + a.S - 1) // a.S
        a.ensure_heads(max(self.nchunks, (L + a.S - 1) // a.S))
        if self.topo:
            if k > L:
                a.ensure_input_vertex(self.nchunks)  # corner order needs input vertex ids (4.5)
            if L == 0:
                self.tets = [list(r) for r in a.base_tets]
            else:
                self.tets = [list(r) for r in a.decode_checkpoint(L, L)]
            if input_order:
                if L != 0:
                    raise PtetError("the input order needs a replay from the base")
                if a.major == 6 and a.K > 0:
                    self.input_tet = list(a.table("tets"))
                else:
                    self.input_tet = list(a.base_input_tet)
                    if a.stream_major >= 2:
                        self.free_tet = FreeIds.without(a.T, self.input_tet, "input tet ids")
                    else:
                        self.free_tet = None
            self.inc = [[] for _ in range(a.N)]
            for t, r in enumerate(self.tets):
                for x in r:
                    self.inc[x].append(t)
            self.coords = [self._xyz(x) for x in range(len(self.vkeys))]
        if self.topo and any(j < L for j in self.want):
            raise ValueError("a replay from a checkpoint has no levels below it")

    def _xyz(self, x):
        cols = self.a.vcols
        r = self.vkeys[x]
        return (cols.value_of(0, r[0]), cols.value_of(1, r[1]), cols.value_of(2, r[2]))

    def run(self):
        a = self.a
        k = self.k
        for c in range(self.nchunks):
            ch = a.chunk(c)
            first = ch.first_split
            last = min(first + ch.splits, k)
            whole = last == first + ch.splits
            stream = ch.major
            W, Wc = a.W, a.Wc
            vals = ResidualStream(stream, ch.sections[1], ch.splits * (2 if a.midpoint else 1), W,
                                  2 * W if a.midpoint else W, ch.where + " section 1")
            cells = ResidualStream(stream, ch.sections[3], ch.tets, Wc, Wc, ch.where + " section 3")
            topo = self.topo and first >= self.L
            if topo:
                self._start_topology(ch)
            for j in range(first, last):
                if j in self.want:
                    self._snapshot(j)
                u = a.parent[j]
                m = a.created[j]
                # 4.4: v's row at level j+1 from u's row at level j; midpoint: then u's new row
                ur = self.vkeys[u]
                d = vals.next_row(0)
                self.vkeys.append([to_signed64(p + q) for p, q in zip(ur, d)])
                if a.midpoint:
                    d = vals.next_row(W)
                    self.vkeys[u] = [to_signed64(p + q) for p, q in zip(ur, d)]
                # 4.6: each cell key predicted from the tet before it
                for _ in range(m):
                    prev = self.ckeys[-1] if self.ckeys else [0] * Wc
                    d = cells.next_row(0)
                    self.ckeys.append([to_signed64(p + q) for p, q in zip(prev, d)])
                if self.topo:
                    self.coords.append(self._xyz(a.B + j))
                    if a.midpoint:
                        self.coords[u] = self._xyz(u)
                if topo:
                    self._split(j, u, m)
            if whole:
                vals.finish()
                cells.finish()
                if topo:
                    self._finish_topology()
            else:  # decoded up to split k only (5 step 3): no exact-length checks
                vals.check_overrun()
                cells.check_overrun()
                if topo:
                    self.rc2.check_overrun()
                    self.rc6.check_overrun()
        if not self.topo:
            self.tets = None
        if k in self.want:
            self._snapshot(k)

    def _snapshot(self, j):
        """The state at level j: rows are replaced, not changed in place; tets are."""
        tets = np.array(self.tets, dtype=np.int64).reshape(-1, 4) if self.tets is not None else None
        self.snaps[j] = (self.vkeys[:], tets, self.ckeys[:])

    # -- 4.5 topology ------------------------------------------------------
    def _start_topology(self, ch):
        stream = ch.major
        self.ch = ch
        self.rc2 = RangeDecoder(ch.sections[2], ch.where + " section 2")
        self.rc6 = RangeDecoder(ch.sections[6], ch.where + " section 6") if stream >= 4 else self.rc2
        self.moved_p = [1024] * 10
        self.cand_p = [1024] * 3
        self.extra_p = [1024]
        self.digit = [new_bittree(4) for _ in range(8)]
        self.long_digit = UIntModel()
        self.corner_order = [new_bittree(5) for _ in range(3)]
        self.sec4 = None
        if self.input_order and self.a.major != 6:
            # models first_tet (0), next_tet (1)
            self.sec4 = UIntSection(stream, ch.sections[4], 2, ch.where + " section 4")

    def _finish_topology(self):
        self.rc2.finish()
        if self.rc6 is not self.rc2:
            self.rc6.finish()
        if self.sec4 is not None:
            self.sec4.finish()

    def _split(self, j, u, m):
        a = self.a
        B = a.B
        n = B + j
        v = n
        where = self.ch.where + f" split {j}"
        rc2, rc6 = self.rc2, self.rc6
        tets = self.tets
        # 4.5 Star: u's incident list; link triangles sorted by vertex id (archive numbering)
        star = self.inc[u]
        d = len(star)
        if d >= 1 << 21:
            raise PtetError(f"{where}: star of 2^21 tets or more")
        links = []
        edges = {}
        for i, t in enumerate(star):
            l = sorted(x for x in tets[t] if x != u)
            if len(l) != 3:
                raise PtetError(f"{where}: star tet {t} holds u more than once")
            es = ((l[0], l[1]), (l[0], l[2]), (l[1], l[2]))
            links.append(es)
            for e in es:
                edges.setdefault(e, []).append(i)
        edge_list = sorted(edges)
        link_vertices = sorted({x for es in links for e in es for x in e})
        # 4.5 BFS order: from star index 0, neighbours edge by edge, then the smallest unvisited
        order = []
        seen = bytearray(d)
        for start in range(d):
            if seen[start]:
                continue
            seen[start] = 1
            queue = [start]
            qi = 0
            while qi < len(queue):
                i = queue[qi]
                qi += 1
                order.append(i)
                for e in links[i]:
                    for nb in edges[e]:
                        if not seen[nb]:
                            seen[nb] = 1
                            queue.append(nb)
        # 4.5 Moved tets: context from already decoded neighbours, once per shared link edge
        moved = [None] * d
        for pos_, i in enumerate(order):
            if pos_ == 0:
                ctx = 9
            else:
                M = S = 0
                for e in links[i]:
                    for nb in edges[e]:
                        if nb != i and moved[nb] is not None:
                            if moved[nb]:
                                M += 1
                            else:
                                S += 1
                ctx = 3 * min(M, 2) + min(S, 2)
            moved[i] = rc2.bit(self.moved_p, ctx)
        # 4.5 Re-created tets: one bit for every candidate edge (also after m ones)
        canon = []
        for e in edge_list:
            ts = edges[e]
            mv = [moved[i] for i in ts]
            if 0 in mv and 1 in mv:
                cls = 0
            elif len(ts) == 1:
                cls = 1 if mv[0] else 2
            else:
                continue
            if rc2.bit(self.cand_p, cls):
                canon.append(e)
                if len(canon) > m:
                    raise PtetError(f"{where}: more candidate tets than re-created ones")
        # 4.5 extras: a then b, each a link vertex index or a vertex id
        Lc = len(link_vertices)
        for _ in range(m - len(canon)):
            ab = []
            for _ in range(2):
                STATS["extra ref"] += 1
                if rc2.bit(self.extra_p, 0):
                    STATS["extra ref in link"] += 1
                    idx = rc2.direct(bits_needed(Lc))
                    if idx >= Lc:
                        raise PtetError(f"{where}: link vertex index out of range")
                    ab.append(link_vertices[idx])
                else:
                    x = rc2.direct(bits_needed(n))
                    if x >= n:
                        raise PtetError(f"{where}: extra vertex id out of range")
                    ab.append(x)
            if not (ab[0] < ab[1]) or u in ab:
                raise PtetError(f"{where}: bad extra tet vertices {ab}")
            canon.append(tuple(ab))
        # 4.5 Order: Lehmer digits over the canonical list (section 6 in streams 4 and 5, 4.9)
        true = []
        lst = list(canon)
        for i in range(m):
            r = m - i
            dg = bittree(rc6, self.digit[min(r - 1, 7)], 4) if r <= 16 else self.long_digit.decode(rc6)
            STATS["lehmer r>16" if r > 16 else "lehmer r<=16"] += 1
            if dg >= r:
                raise PtetError(f"{where}: Lehmer digit out of range")
            true.append(lst.pop(dg))
        # 4.5 Corner order: canonical corners by input vertex id, permutation through the
        # model of the exact orientation class at level j + 1
        iv = a.input_vertex
        new_tets = []
        for (ea, eb) in true:
            cs = sorted((u, v, ea, eb), key=lambda x: (iv[x], x))
            o = orient_class([self.coords[x] for x in cs])
            STATS[f"orientation class {o}"] += 1
            s = bittree(rc6, self.corner_order[o], 5)
            if s >= 24:
                raise PtetError(f"{where}: corner order symbol {s} >= 24")
            P = PERMS[s]
            new_tets.append([cs[P[0]], cs[P[1]], cs[P[2]], cs[P[3]]])
        # 4.7 input order, after the topology and before the update
        if self.input_order:
            self._input_order(j, true, edges, star, where)
        # 4.5 Update: moved tets take v in place of u; re-created tets appended in true order
        stay = []
        mv_list = []
        for i, t in enumerate(star):
            if moved[i]:
                r = tets[t]
                r[r.index(u)] = v
                mv_list.append(t)
            else:
                stay.append(t)
        self.inc[u] = stay
        self.inc[v] = mv_list
        base_id = len(tets)
        for i, r in enumerate(new_tets):
            t = base_id + i
            tets.append(r)
            for x in r:
                self.inc[x].append(t)

    def _input_order(self, j, true, edges, star, where):
        a = self.a
        if a.major == 6:
            return  # the table gives input_tet (4.7)
        it = self.input_tet
        Tk = len(self.tets)
        for i, e in enumerate(true):
            if i == 0:
                if e in edges:
                    p = it[star[edges[e][0]]]
                    STATS["input order ref: edge"] += 1
                elif Tk > 0:
                    STATS["input order ref: T_k - 1"] += 1
                    p = it[Tk - 1]
                else:
                    p = 0
                z = self.sec4.uint(0)
            else:
                p = it[-1]
                z = self.sec4.uint(1)
            if self.free_tet is not None:
                x = self.free_tet.select(self.free_tet.rank(p) + unzigzag(z))
                self.free_tet.take(x)
            else:
                x = p + unzigzag(z)
                if not 0 <= x < a.T:
                    raise PtetError(f"{where}: input tet id out of range")
            it.append(x)


# ---------------------------------------------------------------------------
# Output
# ---------------------------------------------------------------------------

def write_dump(path, rows, tets, cells, triangles=None):
    rows = np.ascontiguousarray(rows, dtype="<f8")
    tets = np.ascontiguousarray(tets, dtype="<i8").reshape(-1, 4)
    cells = np.ascontiguousarray(cells, dtype="<f8")
    with open(path, "wb") as f:
        f.write(b"PTETDUMP")
        f.write(struct.pack("<qqqq", rows.shape[0], tets.shape[0], rows.shape[1], cells.shape[1]))
        f.write(rows.tobytes())
        f.write(tets.tobytes())
        f.write(cells.tobytes())
        if triangles is not None:
            f.write(struct.pack("<q", len(triangles)))
            for corners, tag in triangles:
                f.write(struct.pack("<qqqq", *corners, tag))


def read_level(path, level, route="auto", warnings=None):
    return read_levels(path, [(level, route)], warnings)[0]


def read_levels(path, readings, warnings=None):
    """Each (level, route) of `readings` from one opening of the archive: (rows, tets, cells,
    tagged triangles or None)."""
    a = Archive(path)
    try:
        out = []
        for level, route in readings:
            out.append(a.finest_input_order(route) if level == "finest" else a.level(int(level), route))
        # The triangles once every level is read: they need the heads and input vertex ids of
        # every chunk (3.4), which the levels' own decoding then did not see ahead of time.
        stored = a.input_triangles()
        for i, (level, _) in enumerate(readings):
            if stored is None:
                triangles = None
            elif level == "finest":
                triangles = list(zip(*stored))
            else:
                triangles = a.level_triangles(int(level), out[i][1])
            out[i] = tuple(out[i]) + (triangles,)
        return out
    finally:
        if warnings is not None:
            warnings.extend(a.warnings)
        a.close()


def parse_reading(text):
    """LEVEL:ROUTE:OUT of --read."""
    level, route, out = text.split(":", 2)
    if level != "finest":
        int(level)
    if route not in ("replay", "cut", "auto"):
        raise ValueError(route)
    return level, route, out


def main(argv):
    import argparse
    ap = argparse.ArgumentParser(description="Clean-room ptet archive reader (spec/FORMAT.md).")
    ap.add_argument("archive")
    ap.add_argument("level", nargs="?", help="0..K (archive order) or 'finest' (input order)")
    ap.add_argument("out", nargs="?")
    ap.add_argument("--route", choices=("replay", "cut", "auto"), default="auto")
    ap.add_argument("--read", action="append", default=[], metavar="LEVEL:ROUTE:OUT",
                    help="another reading of the same archive (repeatable): one process, one opening")
    args = ap.parse_args(argv)
    readings = []
    try:
        if args.level is not None:
            if args.out is None:
                ap.error("LEVEL needs OUT")
            readings.append(parse_reading(f"{args.level}:{args.route}:{args.out}"))
        readings += [parse_reading(r) for r in args.read]
    except ValueError:
        print(f"ptet_reader: bad level or route in {argv!r}", file=sys.stderr)
        return 1
    if not readings:
        ap.error("nothing to read: give LEVEL OUT or --read")
    warnings = []
    try:
        results = read_levels(args.archive, [(level, route) for level, route, _ in readings], warnings)
        for (_, _, out), (rows, tets, cells, triangles) in zip(readings, results):
            write_dump(out, rows, tets, cells, triangles)
    except PtetError as e:
        print(f"ptet_reader: {args.archive}: {e}", file=sys.stderr)  # one line, exit 1
        return 1
    for w in warnings:  # damage the read went around (a checkpoint or table not used)
        print(f"ptet_reader: {args.archive}: warning: {w}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
