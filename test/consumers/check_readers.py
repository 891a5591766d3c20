#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Writes DREAM3D (h5py), FreeSurfer MGZ (Python's gzip and struct) and Neper tesr files the way
other programs write them, then checks that `ldcmesh info --json` reports their dimensions,
spacing, origin and label histogram as numpy computes them.

usage: check_readers.py LDCMESH WORKDIR
Exit 0 when all agree, 1 with one line per disagreement, 77 when h5py or numpy is missing.
"""
import gzip
import json
import os
import struct
import subprocess
import sys

try:
    import numpy as np
    import h5py
except ImportError as e:
    print(f"skipped: {e}")
    sys.exit(77)

ldcmesh, work = sys.argv[1], sys.argv[2]
os.makedirs(work, exist_ok=True)
errors = []
rng = np.random.default_rng(11)
# Blocky grains, x fastest in memory as (z, y, x): 9 x 7 x 5 voxels.
zyx = (5, 7, 9)
ids = (np.indices(zyx)[0] // 2 * 9 + np.indices(zyx)[1] // 3 * 3 + np.indices(zyx)[2] // 4 + 1).astype(np.int32)
ids[rng.random(zyx) < 0.05] = 0
ids[2, 3, 4] = 1035  # a label above 255


def info(path, *args):
    r = subprocess.run([ldcmesh, "info", path, "--json", *args], capture_output=True, text=True)
    if r.returncode != 0:
        errors.append(f"{path}: ldcmesh info failed: {r.stderr.strip()}")
        return None
    return json.loads(r.stdout)


def expect(path, labels, spacing, origin, *args):
    j = info(path, *args)
    if j is None:
        return
    z, y, x = labels.shape
    if j["dimensions"] != [x, y, z]:
        errors.append(f"{path}: dimensions {j['dimensions']}, expected {[x, y, z]}")
    if not np.allclose(j["spacing"], spacing) or not np.allclose(j["origin"], origin):
        errors.append(f"{path}: spacing {j['spacing']} origin {j['origin']}, expected {spacing} {origin}")
    values, counts = np.unique(labels, return_counts=True)
    got = {e["label"]: e["voxels"] for e in j["labels"]}
    want = {int(v): int(c) for v, c in zip(values, counts)}
    if got != want:
        errors.append(f"{path}: histogram differs from numpy's ({len(got)} labels, expected {len(want)})")


# DREAM3D 6 layout, as DataContainerWriter writes it (DIMENSIONS/SPACING/ORIGIN in x, y, z order;
# origin = the image corner), once with h5py's variable-length string attributes and compression.
for name, vlen, compress in (("grains.dream3d", False, None), ("grains_gzip.dream3d", True, "gzip")):
    path = os.path.join(work, name)
    with h5py.File(path, "w") as f:
        f.attrs["FileVersion"] = np.string_("7.0")
        g = f.create_group("DataContainers/ImageDataContainer/_SIMPL_GEOMETRY")
        g.attrs["GeometryTypeName"] = "ImageGeometry" if vlen else np.string_("ImageGeometry")
        g["DIMENSIONS"] = np.array([9, 7, 5], dtype=np.uint64)
        g["SPACING"] = np.array([0.25, 0.5, 2.0], dtype=np.float32)
        g["ORIGIN"] = np.array([10, -4, 1], dtype=np.float32)
        cells = f.create_group("DataContainers/ImageDataContainer/CellData")
        cells.create_dataset("FeatureIds", data=ids[..., None], compression=compress)
        cells.create_dataset("Phases", data=(ids[..., None] % 2 + 1).astype(np.int32))
    expect(path, ids, [0.25, 0.5, 2], [10.125, -3.75, 2])
    expect(path, ids % 2 + 1, [0.25, 0.5, 2], [10.125, -3.75, 2], "--array", "DataContainers/ImageDataContainer/CellData/Phases")

# FreeSurfer MGZ: big-endian 284-byte header, int32 voxels, identity directions, centre c_ras.
header = struct.pack(">7ih3f9f3f", 1, 9, 7, 5, 1, 1, 0, 1, 1.0, 1.0, 1.5, 1, 0, 0, 0, 1, 0, 0, 0, 1, 2.0, 3.0, 4.0)
path = os.path.join(work, "aparc+aseg.mgz")
with gzip.open(path, "wb") as f:
    f.write(header.ljust(284, b"\0") + ids.astype(">i4").tobytes())
expect(path, ids, [1, 1, 1.5], [2 - 4.5, 3 - 3.5, 4 - 1.5 * 2.5])

# Neper tesr 2.2, binary16 data (little endian) and ascii.
for encoding in ("binary16", "ascii"):
    path = os.path.join(work, f"grains_{encoding}.tesr")
    with open(path, "wb") as f:
        f.write(b"***tesr\n **format\n   2.2\n **general\n   3\n   9 7 5\n   0.1 0.1 0.2\n  *origin\n   1 2 3\n")
        f.write(b" **cell\n   2\n  *id\n   1 2\n **data\n   " + encoding.encode() + b"\n")
        if encoding == "ascii":
            f.write(" ".join(str(v) for v in ids.ravel()).encode() + b"\n")
        else:
            f.write(ids.astype("<u2").tobytes() + b"\n")
        f.write(b"***end\n")
    expect(path, ids, [0.1, 0.1, 0.2], [1.05, 2.05, 3.1])

if errors:
    print("\n".join(errors))
    sys.exit(1)
print("ok: DREAM3D (h5py, plain and gzip), MGZ and Neper tesr (binary16, ascii) read with numpy's histogram")
