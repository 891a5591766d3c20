# SPDX-License-Identifier: GPL-3.0-or-later
# The Python module against the C++ package and the CLI: axis order, geometry, dtypes, errors,
# statistics equal to 'ldcmesh mesh --json', the validator, meshio, the GIL.
import json
import os
import subprocess
import tempfile
import threading
import time
import unittest

import numpy as np

import labeled_dual_contouring as ldc

DATA = os.environ.get("LDC_TEST_DATA_DIR", os.path.join(os.path.dirname(__file__), "..", "data"))
LDCMESH = os.environ.get("LDC_LDCMESH")


def signed_volumes(points, tets):
    a, b, c, d = (points[tets[:, i]] for i in range(4))
    return np.einsum("ij,ij->i", b - a, np.cross(c - a, d - a)) / 6.0


def asymmetric_image():
    """nx=6, ny=7, nz=8 (all different); label 1 a block at x<2, y<3, z<4; label 2 a slab at z>=6."""
    labels = np.zeros((8, 7, 6), dtype=np.uint8)  # [z, y, x]
    labels[:4, :3, :2] = 1
    labels[6:, :, :] = 2
    return labels


class AxisOrder(unittest.TestCase):
    spacing = (1.0, 2.0, 3.0)
    origin = (10.0, 20.0, 30.0)

    def setUp(self):
        self.labels = asymmetric_image()
        # Uniform: the volume check below wants each material within 3% of its voxels, which a
        # 24-voxel block keeps on the uniform mesh; the adaptive default rounds its corners by 10%.
        self.m = ldc.mesh(self.labels, self.spacing, self.origin, mesh_background=True, adaptive=False)

    def test_box_is_x_y_z(self):
        # The mesh fills the voxel box: half a voxel beyond the outer voxel centres, per axis.
        lo = self.m.points.min(axis=0)
        hi = self.m.points.max(axis=0)
        n = (6, 7, 8)
        for d in range(3):
            self.assertAlmostEqual(lo[d], self.origin[d] - 0.5 * self.spacing[d], places=9)
            self.assertAlmostEqual(hi[d], self.origin[d] + (n[d] - 0.5) * self.spacing[d], places=9)

    def test_materials_where_the_voxels_are(self):
        P, T, M = self.m.points, self.m.tetrahedra, self.m.tetrahedron_materials
        vol = signed_volumes(P, T)
        self.assertTrue((vol > 0).all())
        centroids = P[T].mean(axis=1)
        # Label 1: voxel centres x in {10, 11}, y in {20, 22, 24}, z in {30..39}: box x < 11.5, y < 25, z < 40.5.
        c1 = centroids[M == 1]
        self.assertGreater(len(c1), 0)
        self.assertTrue((c1[:, 0] < 11.5).all() and (c1[:, 1] < 25.0).all() and (c1[:, 2] < 40.5).all())
        # Label 2: z >= 6 voxels, i.e. z > 30 + 5.5 * 3.
        c2 = centroids[M == 2]
        self.assertTrue((c2[:, 2] > 46.5).all())
        # Volumes: the box exactly; each material close to its voxels (the QEF rounds block corners).
        vv = 1.0 * 2.0 * 3.0
        self.assertAlmostEqual(vol.sum(), self.labels.size * vv, places=6)
        for label in (0, 1, 2):
            self.assertAlmostEqual(vol[M == label].sum() / ((self.labels == label).sum() * vv), 1.0, delta=0.03)

    def test_statistics_and_check(self):
        st = self.m.statistics
        self.assertEqual(st["image_dimensions"], [6, 7, 8])
        self.assertEqual(st["tetrahedra"], len(self.m.tetrahedra))
        self.assertEqual(st["vertices"], len(self.m.points))
        self.assertEqual([x["label"] for x in st["materials"]], [0, 1, 2])
        r = ldc.check(self.m, self.labels)
        self.assertTrue(r["valid"], r["failures"])
        self.assertEqual(r["tetrahedra"], len(self.m.tetrahedra))
        self.assertEqual(self.m.spacing, self.spacing)
        self.assertEqual(self.m.origin, self.origin)

    def test_transposed_labels_are_another_image(self):
        # labels.T is (x, y, z)-shaped: meshing it must give the mirrored box, not the same mesh.
        m = ldc.mesh(self.labels.T, mesh_background=True)
        self.assertEqual(m.statistics["image_dimensions"], [8, 7, 6])
        self.assertTrue(ldc.check(m, self.labels.T)["valid"])
        with self.assertRaisesRegex(ValueError, r"labels of shape \(6, 7, 8\) but the mesh was made from \(8, 7, 6\)"):
            ldc.check(self.m, self.labels.T)


class Dtypes(unittest.TestCase):
    def test_same_mesh_for_every_integer_type(self):
        labels = asymmetric_image()
        ref = ldc.mesh(labels)
        for dt in (np.uint16, np.uint32, np.int32, np.int64, np.uint64):
            m = ldc.mesh(labels.astype(dt))
            self.assertTrue(np.array_equal(m.tetrahedra, ref.tetrahedra), dt)
            self.assertTrue(np.array_equal(m.points, ref.points), dt)
        # A non-contiguous view is the image it shows.
        big = np.zeros((8, 7, 12), dtype=np.uint8)
        big[:, :, ::2] = labels
        self.assertTrue(np.array_equal(ldc.mesh(big[:, :, ::2]).tetrahedra, ref.tetrahedra))

    def test_refused_inputs(self):
        labels = asymmetric_image()
        with self.assertRaisesRegex(TypeError, r"^labels must be an integer array \(got float64\)$"):
            ldc.mesh(labels.astype(float))
        with self.assertRaisesRegex(ValueError, r"^labels must not be negative \(found -3\)$"):
            ldc.mesh(labels.astype(np.int16) - 3)
        with self.assertRaisesRegex(ValueError, r"^labels must be a 3D array \(got 2D\)$"):
            ldc.mesh(labels[0])
        with self.assertRaisesRegex(ValueError, r"^spacing needs 3 values"):
            ldc.mesh(labels, (1, 1))
        with self.assertRaisesRegex(ValueError, r"^nothing to mesh \(only background\)$"):
            ldc.mesh(np.zeros((3, 3, 3), np.uint8))
        reserved = labels.astype(np.uint32)
        reserved[0, 0, 0] = 0xFFFFFFFF
        with self.assertRaisesRegex(ValueError, "reserved label 4294967295"):
            ldc.mesh(reserved)
        huge = labels.astype(np.uint64)
        huge[0, 0, 0] = 2 ** 63
        with self.assertRaisesRegex(ValueError, r"^label 9223372036854775808 does not fit"):
            ldc.mesh(huge)
        with self.assertRaises(TypeError):
            ldc.mesh(labels, cell_sise=2)  # a misspelt option is not silently ignored


@unittest.skipUnless(LDCMESH, "LDC_LDCMESH not set")
class SameAsCli(unittest.TestCase):
    path = os.path.join(DATA, "cgal_quad_domain_cube", "quadDomainCube.inr")

    def test_read_label_image(self):
        img = ldc.read_label_image(os.path.join(DATA, "neper_polycrystals", "n100_grains.nrrd"))
        labels, spacing, origin = img  # a named tuple
        self.assertEqual(labels.shape, (75, 65, 54))  # the file is 54 x 65 x 75, x fastest
        self.assertEqual(labels.dtype, np.uint8)
        self.assertEqual(len(spacing), 3)
        info = json.loads(subprocess.run([LDCMESH, "info", os.path.join(DATA, "neper_polycrystals", "n100_grains.nrrd"),
                                          "--json"], check=True, capture_output=True, text=True).stdout)
        self.assertEqual(info["dimensions"], [54, 65, 75])
        np.testing.assert_allclose(spacing, info["spacing"], rtol=1e-12)
        np.testing.assert_allclose(origin, info["origin"], rtol=1e-12)
        labels_found, counts = np.unique(labels, return_counts=True)
        self.assertEqual([(x["label"], x["voxels"]) for x in info["labels"]],
                         list(zip(labels_found.tolist(), counts.tolist())))
        self.assertEqual(len(labels_found), 100)

    def test_statistics_equal_cli_json(self):
        img = ldc.read_label_image(self.path)
        m = ldc.mesh(*img, cell_size=2)
        with tempfile.TemporaryDirectory() as d:
            out = subprocess.run([LDCMESH, "mesh", self.path, "-o", os.path.join(d, "m.mesh"), "--cell-size", "2",
                                  "--json"], check=True, capture_output=True, text=True).stdout
        cli = json.loads(out)
        for key in ("vertices", "tetrahedra", "interface_triangles", "boundary_triangles", "image_dimensions",
                    "split_cells", "pieces", "minimizers_reset"):
            self.assertEqual(m.statistics[key], cli[key], key)
        self.assertEqual(m.statistics["quality"], cli["quality"])
        self.assertEqual(m.statistics["materials"], cli["materials"])
        self.assertTrue(ldc.check(m, img.labels)["valid"])

    def test_read_error_is_the_cli_line(self):
        missing = "/nonexistent/dir/labels.nrrd"
        with self.assertRaises(ldc.ReadError) as e:
            ldc.read_label_image(missing)
        self.assertIsInstance(e.exception, OSError)
        with tempfile.TemporaryDirectory() as d:
            cli = subprocess.run([LDCMESH, "mesh", missing, "-o", os.path.join(d, "m.mesh")], capture_output=True,
                                 text=True)
            bad = os.path.join(d, "bad.nrrd")
            with open(bad, "w") as f:
                f.write("NRRD0004\ntype: float\ndimension: 9\n\n")
            cli_bad = subprocess.run([LDCMESH, "mesh", bad, "-o", os.path.join(d, "m.mesh")], capture_output=True,
                                     text=True)
            with self.assertRaises(ldc.ReadError) as e_bad:
                ldc.read_label_image(bad)
        self.assertNotEqual(cli.returncode, 0)
        self.assertEqual("ldcmesh mesh: " + str(e.exception) + "\n", cli.stderr)
        self.assertEqual("ldcmesh mesh: " + str(e_bad.exception) + "\n", cli_bad.stderr)
        self.assertNotIn("\n", str(e_bad.exception))


class Check(unittest.TestCase):
    def test_a_flipped_tetrahedron_is_caught(self):
        labels = asymmetric_image()
        m = ldc.mesh(labels)
        self.assertTrue(ldc.check(m, labels)["valid"])
        t = m.tetrahedra.copy()
        t[5, [0, 1]] = t[5, [1, 0]]
        m.tetrahedra = t
        r = ldc.check(m, labels)
        self.assertFalse(r["valid"])
        self.assertGreaterEqual(r["failure_counts"]["orientation"], 1)

    def test_components_and_euler_against_reference(self):
        labels = np.zeros((6, 6, 6), np.uint8)
        labels[1:5, 1:5, 1:5] = 1
        labels[2:4, 2:4, 2:4] = 2  # a ball inside a shell: label 1 has a cavity, euler 2 + 1 ... per reference
        r = ldc.check(ldc.mesh(labels), labels)
        self.assertTrue(r["valid"])
        mats = {x["label"]: x for x in r["materials"]}
        self.assertEqual(mats[2]["components"], 1)
        self.assertEqual(mats[2]["euler"], 1)  # a ball
        self.assertEqual(mats[1]["euler"], 2)  # a solid with one cavity: 1 - 0 + 1
        for x in r["materials"]:
            self.assertEqual(x["components"], x["reference_components"])
            self.assertEqual(x["euler"], x["reference_euler"])


class AdaptiveAndImprove(unittest.TestCase):
    def test_adaptive_is_coarser_with_the_same_topology(self):
        # Large blocks around a thin plate and a shell with a cavity: coarsening is frequent.
        labels = np.ones((24, 24, 24), np.uint8)
        labels[4:20, 4:20, 4:20] = 2
        labels[8:16, 8:16, 8:16] = 3  # cavity of 2
        labels[:, 11, :] = 4          # a plate one voxel thick through everything
        u = ldc.mesh(labels, adaptive=False)
        a = ldc.mesh(labels)  # adaptive by default
        self.assertLess(len(a.tetrahedra), len(u.tetrahedra) // 2)
        ru, ra = ldc.check(u, labels), ldc.check(a, labels)
        self.assertTrue(ru["valid"])
        self.assertTrue(ra["valid"])
        topo = lambda r: sorted((x["label"], x["components"], x["euler"]) for x in r["materials"])
        self.assertEqual(topo(ra), topo(ru))
        with self.assertRaises(ValueError):
            ldc.mesh(labels, adaptive=False, max_cell_size=4)  # max_cell_size is for the adaptive octree
        # The shell (label 2, 3392 voxels) loses 1.65% of its volume at its coarse corners; by
        # default it is meshed again with its interface cells at the finest level, to within 1%.
        off = lambda m, l: next(abs(x["mesh_volume"] / x["voxel_volume"] - 1)
                                for x in m.statistics["materials"] if x["label"] == l)
        n = ldc.mesh(labels, volume_tolerance=0)
        self.assertGreater(off(n, 2), 0.01)
        self.assertEqual(n.statistics["volume_refined_labels"], [])
        self.assertLess(off(a, 2), 0.01)
        self.assertEqual(a.statistics["volume_refined_labels"], [2])
        self.assertEqual(a.statistics["volume_passes"], 1)
        self.assertLess(len(n.tetrahedra), len(a.tetrahedra))
        self.assertEqual(topo(ldc.check(n, labels)), topo(ru))
        with self.assertRaisesRegex(ValueError, r"volume_tolerance must be in \[0, 1\)"):
            ldc.mesh(labels, volume_tolerance=-0.5)

    def test_improve_raises_the_worst_angle(self):
        labels = asymmetric_image()
        m0 = ldc.mesh(labels)
        m1 = ldc.mesh(labels, improve=True)
        self.assertTrue(ldc.check(m1, labels)["valid"])
        worst = lambda m: m.statistics["quality"]["min_dihedral_deg"]["min"]
        self.assertGreater(worst(m1), worst(m0))


class Mesh2D(unittest.TestCase):
    def test_asymmetric_2d(self):
        labels = np.zeros((5, 9), np.uint16)  # [y, x]: nx = 9, ny = 5
        labels[:2, :3] = 1
        labels[3:, 4:] = 7
        m = ldc.mesh_2d(labels, (0.5, 2.0), (1.0, -1.0), mesh_background=True)
        np.testing.assert_allclose(m.points.min(axis=0), [1.0 - 0.25, -1.0 - 1.0])
        np.testing.assert_allclose(m.points.max(axis=0), [1.0 + 8.5 * 0.5, -1.0 + 4.5 * 2.0])
        self.assertEqual(set(np.unique(m.triangle_materials)), {0, 1, 7})
        P, T = m.points, m.triangles
        e1, e2 = P[T[:, 1]] - P[T[:, 0]], P[T[:, 2]] - P[T[:, 0]]
        area = 0.5 * (e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0])
        self.assertTrue((area > 0).all())
        self.assertAlmostEqual(area.sum(), 9 * 5 * 0.5 * 2.0, places=9)
        self.assertAlmostEqual(area[m.triangle_materials == 1].sum(), 6 * 0.5 * 2.0, delta=0.01)
        self.assertEqual(m.statistics["triangles"], len(T))
        r = ldc.check(m, labels)
        self.assertTrue(r["valid"], r["errors"])
        # A single-slice 3D array (what read_label_image gives for a 2D file) is accepted too.
        self.assertTrue(np.array_equal(ldc.mesh_2d(labels[None], (0.5, 2.0), (1.0, -1.0),
                                                   mesh_background=True).triangles, T))
        t = m.triangles.copy()
        t[0, [0, 1]] = t[0, [1, 0]]
        m.triangles = t
        self.assertFalse(ldc.check(m, labels)["valid"])

    def test_2d_tolerance(self):
        # A disc: a looser tolerance coarsens its interface more, and every mesh is valid. (Even at
        # 1e-4 some 2x2 leaves merge: two crossing lines meet exactly, a zero residual.)
        y, x = np.mgrid[0:64, 0:64]
        labels = (1 + ((x - 31.3) ** 2 + (y - 30.8) ** 2 < 20.0 ** 2)).astype(np.uint8)
        triangles = []
        for tol in (1e-4, 0.5, 1e9):
            m = ldc.mesh_2d(labels, max_cell_size=16, tolerance=tol)
            r = ldc.check(m, labels)
            self.assertTrue(r["valid"], r["errors"])
            self.assertGreater(m.statistics["coarse_interface_leaves"], 0)
            triangles.append(len(m.triangles))
        self.assertGreater(triangles[0], 2 * triangles[1])
        self.assertGreater(triangles[1], triangles[2])
        self.assertEqual(len(ldc.mesh_2d(labels, max_cell_size=16).triangles), triangles[1])
        with self.assertRaises(ValueError):
            ldc.mesh_2d(labels, max_cell_size=16, tolerance=0)

    def test_2d_improve(self):
        # The coarse disc has thin triangles; improve=True raises its smallest angle, keeps the
        # triangle count and the interface segments, and stays valid.
        y, x = np.mgrid[0:64, 0:64]
        labels = (1 + ((x - 31.3) ** 2 + (y - 30.8) ** 2 < 20.0 ** 2)).astype(np.uint8)
        a = ldc.mesh_2d(labels, max_cell_size=16)
        b = ldc.mesh_2d(labels, max_cell_size=16, improve=True)
        r = ldc.check(b, labels)
        self.assertTrue(r["valid"], r["errors"])
        self.assertGreater(b.statistics["min_angle_deg"]["worst"], a.statistics["min_angle_deg"]["worst"] + 5)
        self.assertEqual(len(b.triangles), len(a.triangles))
        self.assertTrue(np.array_equal(b.interface_segments, a.interface_segments))


class Meshio(unittest.TestCase):
    def test_to_meshio_round_trip(self):
        try:
            import meshio
        except ImportError:
            self.skipTest("skipped: meshio absent")
        labels = asymmetric_image()
        m = ldc.mesh(labels, (1, 2, 3))
        mm = m.to_meshio()
        self.assertEqual(len(mm.cells), 1)
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "m.vtu")
            mm.write(path)
            back = meshio.read(path)
        self.assertEqual(back.cells_dict["tetra"].shape, m.tetrahedra.shape)
        self.assertTrue(np.array_equal(back.cells_dict["tetra"], m.tetrahedra))
        self.assertTrue(np.array_equal(back.cell_data["material"][0], m.tetrahedron_materials))
        np.testing.assert_allclose(back.points, m.points)
        full = m.to_meshio(interfaces=True)
        self.assertEqual([c.type for c in full.cells], ["tetra", "triangle"])
        self.assertTrue(np.array_equal(full.cell_data["material"][1], m.triangle_materials[:, 0]))
        self.assertTrue(np.array_equal(full.cell_data["material_b"][1], m.triangle_materials[:, 1]))


class Gil(unittest.TestCase):
    def test_other_threads_run_while_meshing(self):
        rng = np.random.default_rng(1)
        labels = rng.integers(1, 5, size=(40, 40, 40)).astype(np.uint8)  # many split cells: slow enough
        result = {}

        def work():
            t = time.perf_counter()
            result["mesh"] = ldc.mesh(labels, parallel=False)
            result["seconds"] = time.perf_counter() - t

        ticks = []
        worker = threading.Thread(target=work)
        worker.start()
        while worker.is_alive():
            ticks.append(time.perf_counter())
            time.sleep(0.001)
        worker.join()
        self.assertIn("mesh", result)
        gaps = np.diff(ticks)
        # With the GIL held for the whole call, this thread would stall for all of it.
        self.assertGreater(result["seconds"], 0.2)
        self.assertLess(gaps.max(), 0.5 * result["seconds"], (gaps.max(), result["seconds"]))
        self.assertGreater(len(ticks), 20)


if __name__ == "__main__":
    unittest.main()
