# SPDX-License-Identifier: GPL-3.0-or-later
# ldcmesh mesh --report: the page is self-contained, its numbers are those of --json (and its
# topology those of 'ldcmesh check --json'); with --chromium, headless Chromium renders it to a
# non-blank PNG without console errors.
import html.parser
import json
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib

LDCMESH = os.environ["LDC_LDCMESH"]
DATA = os.environ["LDC_TEST_DATA_DIR"]
IMAGE = os.path.join(DATA, "cgal_quad_domain_cube", "quadDomainCube.inr")


class Keys(html.parser.HTMLParser):
    """data-key -> shown text (or data-value), and the data-check cells in order."""

    def __init__(self):
        super().__init__()
        self.values, self.checks, self.open = {}, [], []

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if "data-key" in a and "data-value" in a:
            self.values[a["data-key"]] = a["data-value"]
        elif "data-key" in a or "data-check" in a:
            self.open.append([tag, a.get("data-key"), a.get("data-check"), ""])

    def handle_endtag(self, tag):
        if self.open and self.open[-1][0] == tag:
            _, key, check, text = self.open.pop()
            if key:
                self.values[key] = text.strip()
            else:
                self.checks.append((check, text.strip()))

    def handle_data(self, data):
        if self.open:
            self.open[-1][3] += data


def flatten(x, prefix=""):
    if isinstance(x, dict):
        for k, v in x.items():
            yield from flatten(v, prefix + k + ".")
    elif isinstance(x, list) and not (x and isinstance(x[0], (int, float)) and prefix == "image_dimensions."):
        for i, v in enumerate(x):
            yield from flatten(v, prefix + str(i) + ".")
    else:
        yield prefix[:-1], x


def png_is_a_picture(path):
    with open(path, "rb") as f:
        data = f.read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    w, h = struct.unpack(">II", data[16:24])
    idat, pos = b"", 8
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        if kind == b"IDAT":
            idat += data[pos + 8:pos + 8 + n]
        pos += 12 + n
    raw = zlib.decompress(idat)
    distinct = len(set(raw[::7]))
    assert w >= 800 and h >= 1000 and distinct > 20, (w, h, distinct)


def main():
    chromium = "--chromium" in sys.argv
    with tempfile.TemporaryDirectory() as d:
        page = os.path.join(d, "report.html")
        run = subprocess.run([LDCMESH, "mesh", IMAGE, "-o", os.path.join(d, "m.mesh"), "--report", page, "--json"],
                             capture_output=True, text=True)
        assert run.returncode == 0, run.stderr
        assert run.stderr == "", "stderr not a terminal: no progress expected, got %r" % run.stderr
        stats = json.loads(run.stdout)
        with open(page, encoding="utf-8") as f:
            text = f.read()

        # Self-contained: no script, nothing loaded from elsewhere.
        assert "<script" not in text.lower()
        assert not re.search(r"(src|href)\s*=", text, re.I), "the page refers to another resource"
        assert "@import" not in text and "url(" not in text
        assert text.count("<svg") == 3 * 2 + 4, text.count("<svg")

        p = Keys()
        p.feed(text)
        flat = dict(flatten(stats))
        checked = 0
        for key, shown in p.values.items():
            if key == "valid":
                continue
            assert key in flat or key == "image_dimensions", "page key %s not in the JSON" % key
            want = flat[key] if key != "image_dimensions" else " x ".join(map(str, stats["image_dimensions"]))
            if isinstance(want, str):
                assert shown == want, (key, shown, want)
            else:
                assert abs(float(shown) - want) <= 1e-8 * max(1.0, abs(want)), (key, shown, want)
            checked += 1
        # Everything the issue asks for is on the page.
        for name in ("min_dihedral_deg", "max_dihedral_deg", "joe_liu", "edge_ratio"):
            for b in range(len(stats["quality"][name]["histogram"])):
                assert "quality.%s.histogram.%d" % (name, b) in p.values, (name, b)
            for k in ("min", "max", "mean"):
                assert "quality.%s.%s" % (name, k) in p.values
        for i, m in enumerate(stats["materials"]):
            for k in ("label", "tetrahedra", "mesh_volume", "voxel_volume"):
                assert "materials.%d.%s" % (i, k) in p.values
        for stage in stats["stage_seconds"]:
            assert "stage_seconds." + stage in p.values, stage
        for k in ("vertices", "tetrahedra", "interface_triangles"):
            assert k in p.values

        # Topology columns: those of the validator run by 'ldcmesh check'.
        check = json.loads(subprocess.run([LDCMESH, "check", os.path.join(d, "m.mesh"), IMAGE, "--json"],
                                          capture_output=True, text=True).stdout)
        assert p.values["valid"] == ("valid" if check["valid"] else "INVALID")
        comps = [c for k, c in p.checks if k == "components"]
        eulers = [c for k, c in p.checks if k == "euler"]
        assert comps == ["%d / %d" % (m["components"], m["reference_components"]) for m in check["materials"]], comps
        assert eulers == ["%d / %d" % (m["euler"], m["reference_euler"]) for m in check["materials"]], eulers
        print("report: %d numbers equal to --json, %d materials" % (checked, len(comps)))

        if chromium:
            browser = shutil.which("chromium") or shutil.which("chromium-browser")
            if not browser:
                print("skipped: chromium absent (scripts/install-deps installs it)")
                return
            png = os.path.join(d, "report.png")
            r = subprocess.run([browser, "--headless", "--no-sandbox", "--disable-gpu", "--screenshot=" + png,
                                "--window-size=1300,2400", "--enable-logging=stderr", "--v=0",
                                "file://" + page], capture_output=True, text=True, timeout=300)
            assert r.returncode == 0, r.stderr[-2000:]
            console = [l for l in r.stderr.splitlines() if "CONSOLE" in l]
            assert not console, console
            png_is_a_picture(png)
            keep = os.environ.get("LDC_REPORT_PNG")
            if keep:
                shutil.copy(png, keep)
            print("chromium rendered", png)


if __name__ == "__main__":
    main()
