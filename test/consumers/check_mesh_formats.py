#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Loads the Gmsh, Abaqus and XDMF files that `ldcmesh mesh` wrote with their real consumers
(Gmsh's own Python API, meshio, h5py, VTK's XDMF reader when installed) and compares what they
read with the medit file of the same mesh, parsed here independently.

usage: check_mesh_formats.py STEM   (reads STEM.mesh, STEM.msh, STEM_ascii.msh, STEM.inp, STEM.xdmf)
Exit 0 when everything agrees, 1 with one line per disagreement, 77 when a consumer is missing.
"""
import sys
from collections import Counter, defaultdict

OUTSIDE = 4294967295
FACE_NAMES = ["box_xmin", "box_xmax", "box_ymin", "box_ymax", "box_zmin", "box_zmax"]

try:
    import numpy as np
    import gmsh
    import meshio
    import h5py
except ImportError as e:  # the test is skipped, not passed, without the consumers
    print(f"skipped: {e}")
    sys.exit(77)

errors = []


def check(cond, what):
    if not cond:
        errors.append(what)
    return cond


def read_medit(path):
    """Points, tets (0-based), tet materials, triangles (0-based), triangle pairs."""
    lines = open(path).read().split("\n")
    pair_of_id = {}
    i = 0
    points = tets = tris = None
    mats, tri_ref = [], []
    while i < len(lines):
        line = lines[i].strip()
        if line.startswith("# pair "):
            _, _, pid, a, b = line.split()
            pair_of_id[int(pid)] = (int(a), int(b))
        elif line in ("Vertices", "Triangles", "Tetrahedra"):
            n = int(lines[i + 1])
            rows = np.array([lines[i + 2 + k].split() for k in range(n)], dtype=float).reshape(n, -1)
            if line == "Vertices":
                points = rows[:, :3]
            elif line == "Triangles":
                tris = rows[:, :3].astype(np.int64) - 1
                tri_ref = rows[:, 3].astype(np.int64)
            else:
                tets = rows[:, :4].astype(np.int64) - 1
                mats = rows[:, 4].astype(np.int64)
            i += 2 + n
            continue
        i += 1
    pairs = [pair_of_id[r] for r in tri_ref]
    return points, tets, mats, tris, pairs


def expected_groups(points, tets, mats, tris, pairs):
    """Group name -> (dimension, set of elements as sorted vertex tuples)."""
    lo, hi = points.min(axis=0), points.max(axis=0)
    groups = defaultdict(lambda: [0, set()])
    for t, m in zip(tets, mats):
        g = groups[f"material_{m}"]
        g[0] = 3
        g[1].add(tuple(sorted(t)))
    for t, (a, b) in zip(tris, pairs):
        if b != OUTSIDE:
            name = f"interface_{a}_{b}"
        else:
            name = "box"
            for d in range(3):
                x = points[t, d]
                if x[0] == x[1] == x[2]:
                    if x[0] == lo[d]:
                        name = FACE_NAMES[2 * d]
                    elif x[0] == hi[d]:
                        name = FACE_NAMES[2 * d + 1]
        g = groups[name]
        g[0] = 2
        g[1].add(tuple(sorted(t)))
    return {k: (v[0], v[1]) for k, v in groups.items()}


def check_gmsh(path, points, tets, groups):
    gmsh.initialize(["-noenv"], readConfigFiles=False)
    gmsh.option.setNumber("General.Terminal", 0)
    try:
        gmsh.open(path)
        tags, coords, _ = gmsh.model.mesh.getNodes()
        check(len(tags) == len(points), f"{path}: gmsh reads {len(tags)} nodes, the mesh has {len(points)}")
        xyz = np.empty_like(points)
        xyz[np.asarray(tags, dtype=np.int64) - 1] = np.asarray(coords).reshape(-1, 3)
        check(np.array_equal(xyz, points), f"{path}: node coordinates differ from the medit file")
        types, etags, enodes = gmsh.model.mesh.getElements(3)
        check(list(types) == [4], f"{path}: volume element types {list(types)}, expected [4] (tetrahedra)")
        if list(types) == [4]:
            order = np.argsort(etags[0])
            conn = np.asarray(enodes[0], dtype=np.int64).reshape(-1, 4)[order] - 1
            check(np.array_equal(np.sort(etags[0]), np.arange(1, len(tets) + 1)), f"{path}: tetrahedron tags are not 1..M")
            check(np.array_equal(conn, tets), f"{path}: tetrahedron connectivity differs from the medit file")
        phys = gmsh.model.getPhysicalGroups()
        check(len(phys) == len(groups), f"{path}: gmsh reads {len(phys)} physical groups, expected {len(groups)}")
        seen = set()
        for dim, tag in phys:
            name = gmsh.model.getPhysicalName(dim, tag)
            seen.add(name)
            if not check(name in groups, f"{path}: unexpected physical group '{name}'"):
                continue
            want_dim, want = groups[name]
            check(dim == want_dim, f"{path}: group {name} has dimension {dim}, expected {want_dim}")
            got = set()
            for ent in gmsh.model.getEntitiesForPhysicalGroup(dim, tag):
                _, _, en = gmsh.model.mesh.getElements(dim, ent)
                for block in en:
                    k = dim + 1
                    arr = np.asarray(block, dtype=np.int64).reshape(-1, k) - 1
                    got.update(tuple(sorted(r)) for r in arr)
            check(got == want, f"{path}: group {name} has {len(got)} elements, expected {len(want)} (or other ones)")
        check(seen == set(groups), f"{path}: groups missing: {sorted(set(groups) - seen)[:5]}")
    finally:
        gmsh.finalize()


def check_inp(path, points, tets, groups, mats):
    m = meshio.read(path, file_format="abaqus")
    check(len(m.points) == len(points), f"{path}: meshio reads {len(m.points)} nodes, expected {len(points)}")
    check(np.array_equal(m.points, points), f"{path}: node coordinates differ")
    tetra = [c.data for c in m.cells if c.type == "tetra"]
    check(len(tetra) == 1 and len(m.cells) == 1, f"{path}: meshio reads cell blocks {[c.type for c in m.cells]}")
    conn = tetra[0]
    check(np.array_equal(conn, tets), f"{path}: tetrahedra differ")
    materials = {k for k, v in groups.items() if v[0] == 3}
    for name in materials:
        check(name in m.cell_sets, f"{path}: no cell set {name}")
        if name in m.cell_sets:
            idx = np.concatenate(m.cell_sets[name])
            got = {tuple(sorted(conn[i])) for i in idx}
            check(len(idx) == len(groups[name][1]) and got == groups[name][1], f"{path}: cell set {name} differs")
    for name in FACE_NAMES:
        if name in groups:
            want = set(np.unique(np.array(list(groups[name][1])).ravel()))
            check(name in m.point_sets and set(m.point_sets[name]) == want, f"{path}: node set {name} differs")
    # Element-face surfaces: meshio ignores *SURFACE, so its data lines are read here, on meshio's
    # elements. The face must be the triangle, and the element of the pair's first material.
    faces = {"S1": (0, 1, 2), "S2": (0, 3, 1), "S3": (1, 3, 2), "S4": (2, 3, 0)}
    surfaces, name = {}, None
    for line in open(path):
        if line.startswith("*"):
            name = None
            if line.upper().startswith("*SURFACE"):
                params = dict(p.strip().split("=") for p in line.strip().split(",")[1:])
                name = params["NAME"]
                surfaces[name] = []
        elif name is not None and line.strip():
            e, s = [x.strip() for x in line.split(",")]
            surfaces[name].append((int(e) - 1, s))
    surface_groups = {k for k, v in groups.items() if v[0] == 2}
    check(set(surfaces) == surface_groups, f"{path}: surfaces {len(surfaces)}, expected {len(surface_groups)}")
    for name, rows in surfaces.items():
        if name not in groups:
            continue
        first = int(name.split("_")[1]) if name.startswith("interface_") else None
        got = set()
        for e, s in rows:
            got.add(tuple(sorted(conn[e][list(faces[s])])))
            if first is not None:
                check(mats[e] == first, f"{path}: surface {name} on element {e + 1} of material {mats[e]}")
        check(got == groups[name][1] and len(rows) == len(got), f"{path}: surface {name} has other faces than its triangles")
    # Outward normal of the face = the triangle's orientation in the medit file: from the first material.


def check_xdmf(path, points, tets, mats, tris, pairs):
    m = meshio.read(path)
    check(np.array_equal(m.points, points), f"{path}: meshio reads other points ({len(m.points)})")
    check(len(m.cells) == 1 and m.cells[0].type == "tetra" and np.array_equal(m.cells[0].data, tets),
          f"{path}: meshio reads other cells")
    check("material" in m.cell_data and np.array_equal(m.cell_data["material"][0], mats),
          f"{path}: cell data 'material' differs")
    with h5py.File(path[:-5] + ".h5", "r") as f:
        check(np.array_equal(f["interfaces/triangles"][()], tris), f"{path}: /interfaces/triangles differs")
        check(np.array_equal(f["interfaces/pairs"][()], np.array(pairs, dtype=np.uint32).reshape(-1, 2)),
              f"{path}: /interfaces/pairs differs")
    try:
        from vtkmodules.vtkIOXdmf2 import vtkXdmfReader
    except ImportError:
        print("vtkXdmfReader: not installed, not checked")
        return
    r = vtkXdmfReader()
    r.SetFileName(path)
    r.Update()
    out = r.GetOutputDataObject(0)
    grid = out.GetBlock(0) if out.IsA("vtkMultiBlockDataSet") else out
    check(grid.GetNumberOfPoints() == len(points), f"{path}: vtkXdmfReader reads {grid.GetNumberOfPoints()} points")
    check(grid.GetNumberOfCells() == len(tets), f"{path}: vtkXdmfReader reads {grid.GetNumberOfCells()} cells")
    print("vtkXdmfReader: checked")


def main():
    stem = sys.argv[1]
    points, tets, mats, tris, pairs = read_medit(stem + ".mesh")
    groups = expected_groups(points, tets, mats, tris, pairs)
    check(len(tets) > 0 and len(tris) > 0, "empty reference mesh")
    check_gmsh(stem + ".msh", points, tets, groups)
    check_gmsh(stem + "_ascii.msh", points, tets, groups)
    check_inp(stem + ".inp", points, tets, groups, mats)
    check_xdmf(stem + ".xdmf", points, tets, mats, tris, pairs)
    # meshio's own Gmsh reader too: it is what FEniCS users convert with.
    for msh in (stem + ".msh", stem + "_ascii.msh"):
        mm = meshio.read(msh)
        ntet = sum(len(c.data) for c in mm.cells if c.type == "tetra")
        ntri = sum(len(c.data) for c in mm.cells if c.type == "triangle")
        check(ntet == len(tets) and ntri == len(tris), f"{msh}: meshio reads {ntet} tets and {ntri} triangles")
    counts = Counter(v[0] for v in groups.values())
    if errors:
        for e in errors:
            print(e)
        return 1
    print(f"ok: {len(points)} nodes, {len(tets)} tetrahedra, {len(tris)} triangles, "
          f"{counts[3]} material groups, {counts[2]} surface groups, read back by gmsh, meshio and h5py")
    return 0


if __name__ == "__main__":
    sys.exit(main())
