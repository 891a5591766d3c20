#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Writes the seed corpus test/fuzz/corpus/<target>/: tiny valid files (a few hundred bytes), the
variants each reader has (voxel types, byte orders, encodings, compression, 2D/3D), so that the
fuzzer starts past the header checks. Deterministic; rerun after changing it and commit the output.
    /usr/bin/python3 test/fuzz/make_corpus.py
"""
import os
import shutil
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "corpus")

NX, NY, NZ = 4, 3, 2


def labels(n, maxlab):
    """A small labelled pattern: three materials in slabs, one voxel of the largest label."""
    v = [(i * 7 // n) % 3 for i in range(n)]
    v[n // 2] = maxlab
    return v


def pack(values, code, endian="<"):
    return struct.pack(endian + str(len(values)) + code, *values)


def gzip_bytes(data):
    c = zlib.compressobj(6, zlib.DEFLATED, 16 + 15)
    return c.compress(data) + c.flush()


def put(target, name, data):
    d = os.path.join(OUT, target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


# --- INR (as IO::write_inr writes it; also 'signed fixed' and big-endian 'sun')
def inr(dims, ptype, bits, cpu, values_bytes, vdim=1):
    h = "#INRIMAGE-4#{\nXDIM=%d\nYDIM=%d\nZDIM=%d\nVDIM=%d\n" % (dims[0], dims[1], dims[2], vdim)
    h += "VX=0.5\nVY=1\nVZ=2\nTX=1\nTY=-2\nTZ=0.25\n"
    h += "TYPE=%s\nPIXSIZE=%d bits\nSCALE=2**0\nCPU=%s\n" % (ptype, bits, cpu)
    end = "##}\n"
    total = (len(h) + len(end) + 255) // 256 * 256
    return (h + "\n" * (total - len(h) - len(end)) + end).encode() + values_bytes


n = NX * NY * NZ
put("inr", "u8.inr", inr((NX, NY, NZ), "unsigned fixed", 8, "decm", pack(labels(n, 200), "B")))
put("inr", "u16_be.inr", inr((NX, NY, NZ), "unsigned fixed", 16, "sun", pack(labels(n, 60000), "H", ">")))
put("inr", "u32.inr", inr((NX, NY, NZ), "unsigned fixed", 32, "decm", pack(labels(n, 70000), "I")))
put("inr", "s16.inr", inr((NX, NY, NZ), "signed fixed", 16, "decm", pack(labels(n, 300), "h")))


# --- Analyze 7.5: the driver splits the input into .hdr (348 bytes) and .img (the rest)
def analyze_header(dims, datatype, bitpix, spacing, endian="<"):
    h = bytearray(348)
    struct.pack_into(endian + "i", h, 0, 348)
    h[38] = ord("r")
    struct.pack_into(endian + "8h", h, 40, 4, dims[0], dims[1], dims[2], 1, 0, 0, 0)
    struct.pack_into(endian + "h", h, 70, datatype)
    struct.pack_into(endian + "h", h, 72, bitpix)
    struct.pack_into(endian + "8f", h, 76, 0, spacing[0], spacing[1], spacing[2], 0, 0, 0, 0)
    return bytes(h)


put("analyze", "u8.hdrimg", analyze_header((NX, NY, NZ), 2, 8, (0.5, 1.25, 2)) + pack(labels(n, 9), "B"))
put("analyze", "s16_be.hdrimg", analyze_header((NX, NY, NZ), 4, 16, (1, 1, 1), ">") + pack(labels(n, 1000), "h", ">"))
put("analyze", "s32.hdrimg", analyze_header((NX, NY, NZ), 8, 32, (1, 1, 1)) + pack(labels(n, 100000), "i"))


# --- NIfTI-1 single file (.nii) and NIfTI-2
def nifti1(dims, datatype, bitpix, data, qform=False):
    h = bytearray(348)
    struct.pack_into("<i", h, 0, 348)
    nd = len(dims)
    struct.pack_into("<8h", h, 40, nd, *(list(dims) + [1] * (7 - nd)))
    struct.pack_into("<h", h, 70, datatype)
    struct.pack_into("<h", h, 72, bitpix)
    struct.pack_into("<8f", h, 76, 1, 0.5, 1, 2, 1, 1, 1, 1)
    struct.pack_into("<f", h, 108, 352.0)  # vox_offset
    struct.pack_into("<f", h, 112, 1.0)    # scl_slope
    if qform:
        struct.pack_into("<hh", h, 252, 1, 0)  # qform_code, sform_code
        struct.pack_into("<6f", h, 256, 0, 0, 0, 10, -5, 2.5)  # quatern b c d, qoffset x y z
    h[344:348] = b"n+1\0"
    return bytes(h) + b"\0" * 4 + data


def nifti2(dims, datatype, bitpix, data):
    h = bytearray(540)
    struct.pack_into("<i", h, 0, 540)
    h[4:12] = b"n+2\0\r\n\x1a\n"
    struct.pack_into("<hh", h, 12, datatype, bitpix)
    nd = len(dims)
    struct.pack_into("<8q", h, 16, nd, *(list(dims) + [1] * (7 - nd)))
    struct.pack_into("<8d", h, 104, 1, 1, 1, 1, 1, 1, 1, 1)
    struct.pack_into("<q", h, 168, 544)  # vox_offset
    struct.pack_into("<d", h, 176, 1.0)  # scl_slope
    return bytes(h) + b"\0" * 4 + data


put("nifti", "u8.nii", nifti1((NX, NY, NZ), 2, 8, pack(labels(n, 7), "B")))
put("nifti", "u16_qform.nii", nifti1((NX, NY, NZ), 512, 16, pack(labels(n, 40000), "H"), qform=True))
put("nifti", "s16.nii", nifti1((NX, NY, NZ), 4, 16, pack(labels(n, 12), "h")))
put("nifti", "u32_2d.nii", nifti1((NX, NY), 768, 32, pack(labels(NX * NY, 100000), "I")))
put("nifti", "u8.nii2", nifti2((NX, NY, NZ), 2, 8, pack(labels(n, 3), "B")))


# --- NRRD: raw, gzip, ascii, hex encodings; big endian; 2D
def nrrd(type_, sizes, encoding, data, endian="little", extra=""):
    dim = len(sizes)
    h = "NRRD0004\n# seed\ntype: %s\ndimension: %d\nspace dimension: %d\n" % (type_, dim, dim)
    h += "sizes: %s\n" % " ".join(map(str, sizes))
    if dim == 3:
        h += "space directions: (0.5,0,0) (0,1,0) (0,0,2)\nspace origin: (1,-2,0.25)\nkinds: domain domain domain\n"
    else:
        h += "space directions: (0.5,0) (0,1)\nspace origin: (1,-2)\nkinds: domain domain\n"
    h += extra
    if type_ not in ("uint8", "uchar", "int8"):
        h += "endian: %s\n" % endian
    h += "encoding: %s\n\n" % encoding
    return h.encode() + data


put("nrrd", "u8_raw.nrrd", nrrd("uint8", (NX, NY, NZ), "raw", pack(labels(n, 250), "B")))
put("nrrd", "u16_gzip.nrrd", nrrd("uint16", (NX, NY, NZ), "gzip", gzip_bytes(pack(labels(n, 5000), "H"))))
put("nrrd", "u32_be.nrrd", nrrd("uint32", (NX, NY, NZ), "raw", pack(labels(n, 1 << 20), "I", ">"), "big"))
put("nrrd", "s16_ascii.nrrd", nrrd("short", (NX, NY, NZ), "ascii", (" ".join(map(str, labels(n, 77))) + "\n").encode()))
put("nrrd", "u8_hex_2d.nrrd", nrrd("uint8", (NX, NY), "hex", (pack(labels(NX * NY, 15), "B").hex() + "\n").encode()))


# --- TIFF: multi-page stacks (page k = slice k), strips or tiles, none / deflate compression
def tiff(pages, w, h, bits, compression=1, sample_format=1, big_endian=False, tile=None):
    e = ">" if big_endian else "<"
    code = {8: "B", 16: "H", 32: "I"}[bits]
    out = bytearray((b"MM" if big_endian else b"II") + struct.pack(e + "HI", 42, 8))
    offsets_to_patch = 4  # where the previous "next IFD" offset lives
    for page in pages:
        raw = pack(page, code, e)
        if tile:
            # one tile covers the page (tile sizes must be multiples of 16)
            tw, th = tile
            rows = [page[r * w:(r + 1) * w] + [0] * (tw - w) for r in range(h)] + [[0] * tw] * (th - h)
            raw = pack([x for r in rows for x in r], code, e)
        data = zlib.compress(raw) if compression == 8 else raw
        data_off = len(out)
        out += data
        if len(out) % 2:
            out += b"\0"
        entries = [(256, 3, 1, w), (257, 3, 1, h), (258, 3, 1, bits), (259, 3, 1, compression), (262, 3, 1, 1)]
        if tile:
            entries += [(322, 3, 1, tile[0]), (323, 3, 1, tile[1]), (324, 4, 1, data_off), (325, 4, 1, len(data))]
        else:
            entries += [(273, 4, 1, data_off), (277, 3, 1, 1), (278, 3, 1, h), (279, 4, 1, len(data))]
        entries += [(339, 3, 1, sample_format)]
        entries.sort()
        ifd_off = len(out)
        struct.pack_into(e + "I", out, offsets_to_patch, ifd_off)
        out += struct.pack(e + "H", len(entries))
        for tag, typ, count, value in entries:
            if typ == 3:
                out += struct.pack(e + "HHIHH", tag, typ, count, value, 0)
            else:
                out += struct.pack(e + "HHII", tag, typ, count, value)
        offsets_to_patch = len(out)
        out += struct.pack(e + "I", 0)
    return bytes(out)


pages8 = [labels(NX * NY, 200)[k:] + labels(NX * NY, 200)[:k] for k in range(NZ)]
put("tiff", "u8_strips.tif", tiff(pages8, NX, NY, 8))
put("tiff", "u16_be.tif", tiff([labels(NX * NY, 3000)] * NZ, NX, NY, 16, big_endian=True))
put("tiff", "u16_deflate.tif", tiff([labels(NX * NY, 600)] * 3, NX, NY, 16, compression=8))
put("tiff", "u32_tiled.tif", tiff([labels(NX * NY, 100000)] * NZ, NX, NY, 32, compression=8, tile=(16, 16)))
put("tiff", "s16_1page.tif", tiff([labels(NX * NY, 9)], NX, NY, 16, sample_format=2))


# --- MetaImage .mha with LOCAL data: types, byte order, compression, 2D
def mha(fields, data):
    return ("ObjectType = Image\n" + fields + "ElementDataFile = LOCAL\n").encode() + data


g3 = "NDims = 3\nDimSize = %d %d %d\nElementSpacing = 0.5 1 2\nOffset = 1 -2 0.25\n" % (NX, NY, NZ)
put("metaimage", "u8.mha", mha(g3 + "ElementType = MET_UCHAR\n", pack(labels(n, 9), "B")))
put("metaimage", "u16_msb.mha", mha(g3 + "BinaryDataByteOrderMSB = True\nElementType = MET_USHORT\n", pack(labels(n, 999), "H", ">")))
put("metaimage", "s32_zlib.mha", mha(g3 + "CompressedData = True\nElementType = MET_INT\n", zlib.compress(pack(labels(n, 123456), "i"))))
put("metaimage", "u8_2d.mha", mha("NDims = 2\nDimSize = %d %d\nElementType = MET_UCHAR\n" % (NX, NY), pack(labels(NX * NY, 4), "B")))

# --- raw: the driver reads 4x3x2 uint16 little endian
put("raw", "u16_4x3x2.raw", pack(labels(n, 65000), "H"))


# --- medit .mesh: one cube of 6 tetrahedra in two materials, with and without the pair map
def medit(pair_map):
    pts = [(x, y, z) for z in (0, 4) for y in (0, 4) for x in (0, 4)]
    tets = [(1, 2, 4, 8), (1, 4, 3, 8), (1, 3, 7, 8), (1, 7, 5, 8), (1, 5, 6, 8), (1, 6, 2, 8)]
    mats = [1, 1, 1, 2, 2, 2]
    tris = [(1, 2, 4, 1), (1, 3, 7, 2), (1, 8, 3, 3)]
    s = "MeshVersionFormatted 1\nDimension 3\n"
    s += "Vertices\n%d\n" % len(pts) + "".join("%g %g %g 0\n" % p for p in pts)
    if pair_map:
        s += "# pair 1 1 outside\n# pair 2 2 outside\n# pair 3 1 2\n"
    s += "Triangles\n%d\n" % len(tris) + "".join("%d %d %d %d\n" % t for t in tris)
    s += "Tetrahedra\n%d\n" % len(tets) + "".join("%d %d %d %d %d\n" % (t + (m,)) for t, m in zip(tets, mats))
    s += "Edges\n1\n1 2 0\nEnd\n"
    return s.encode()


put("medit", "cube_pairs.mesh", medit(True))
put("medit", "cube_nopairs.mesh", medit(False))

if __name__ == "__main__":
    total = sum(os.path.getsize(os.path.join(r, f)) for r, _, fs in os.walk(OUT) for f in fs)
    print("wrote %s (%d bytes)" % (OUT, total))
