# SPDX-License-Identifier: GPL-3.0-or-later
# ldcmesh's progress display (on a terminal only), --version and COMMAND --help.
import json
import os
import re
import shutil
import subprocess
import tempfile

LDCMESH = os.environ["LDC_LDCMESH"]
DATA = os.environ["LDC_TEST_DATA_DIR"]
SOURCE = os.environ["LDC_SOURCE_DIR"]
IMAGE = os.path.join(DATA, "cgal_quad_domain_cube", "quadDomainCube.inr")


def header_define(path, name):
    with open(path) as f:
        m = re.search(r"#define\s+%s\s+(\S+)" % name, f.read())
    assert m, (path, name)
    return m.group(1)


def check_version():
    r = subprocess.run([LDCMESH, "--version"], capture_output=True, text=True, check=True)
    lines = r.stdout.splitlines()
    assert r.stderr == ""
    assert lines[0] == "ldcmesh (Labeled_dual_contouring) " + os.environ["LDC_PROJECT_VERSION"], lines[0]
    # The versions of the headers this machine has, read independently of the program.
    assert lines[1] == "CGAL " + header_define("/usr/include/CGAL/version.h", "CGAL_VERSION"), lines[1]
    macros = "/usr/include/eigen3/Eigen/src/Core/util/Macros.h"
    eigen = ".".join(header_define(macros, n) for n in ("EIGEN_WORLD_VERSION", "EIGEN_MAJOR_VERSION",
                                                         "EIGEN_MINOR_VERSION"))
    assert lines[2] == "Eigen " + eigen, lines[2]
    tbb_h = "/usr/include/oneapi/tbb/version.h"
    if os.path.exists(tbb_h):
        tbb = header_define(tbb_h, "TBB_VERSION_MAJOR") + "." + header_define(tbb_h, "TBB_VERSION_MINOR")
        assert re.fullmatch(r"TBB %s \(run time %s[.\d]*\)" % (re.escape(tbb), re.escape(tbb)), lines[3]), lines[3]
    else:
        assert lines[3].startswith("TBB none"), lines[3]
    assert len(lines) == 4


def check_help():
    for command, source in (("mesh", "cmd_mesh.h"), ("mesh2d", "cmd_mesh_2.h"), ("check", "cmd_check.h"),
                            ("info", "cmd_info.h")):
        r = subprocess.run([LDCMESH, command, "--help"], capture_output=True, text=True, check=True)
        text = r.stdout
        options = text.split("options:\n", 1)[1]
        options = options.split("\nJSON keys:", 1)[0]
        # Option blocks: a line "  -x ..." and its continuation lines.
        blocks, names = [], set()
        for line in options.splitlines():
            if re.match(r"  -", line):
                blocks.append(line)
            elif blocks:
                blocks[-1] += " " + line.strip()
        assert blocks, command
        for b in blocks:
            head = re.match(r"\s*((?:-[-\w]+(?:, )?)+)", b).group(1)
            names.update(n.strip() for n in head.split(","))
            if "--help" in head:
                continue
            assert re.search(r"default|required", b), "ldcmesh %s --help: no default for %s" % (command, head)
        # Every option the command's parser accepts is listed.
        with open(os.path.join(SOURCE, "src", source)) as f:
            accepted = set(re.findall(r'(?:arg|a) == "(-[-\w]*)"', f.read()))
        missing = accepted - names - {"--help", "-h"}
        assert not missing, "ldcmesh %s --help does not list %s" % (command, sorted(missing))


def check_no_progress_in_pipes(d):
    env = dict(os.environ, LDCMESH_PROGRESS_AFTER="0")  # every stage would show at once on a terminal
    mesh = os.path.join(d, "m.mesh")
    # --adaptive (the default) keeps it quick; --cell-size 2 would print its (wanted) warning about lost grains.
    for args in (["mesh", IMAGE, "-o", mesh, "--adaptive"], ["check", mesh, IMAGE]):
        r = subprocess.run([LDCMESH] + args, capture_output=True, text=True, env=env)
        assert r.returncode == 0, r.stderr
        assert r.stderr == "", "progress in a pipe: %r" % r.stderr[:300]
        assert "\r" not in r.stdout


def check_progress_on_a_terminal(d):
    script = shutil.which("script")
    if not script:
        print("skipped: 'script' absent, no pty test")
        return
    mesh = os.path.join(d, "t.mesh")
    env = dict(os.environ, LDCMESH_PROGRESS_AFTER="0")
    # script(1) runs the command on a pseudo-terminal; stdout goes to a file so that only stderr
    # (the progress) reaches the terminal.
    out = os.path.join(d, "stdout.txt")
    cmd = "%s mesh %s -o %s --cell-size 2 --json --report %s > %s" % (LDCMESH, IMAGE, mesh, os.path.join(d, "t.html"), out)
    r = subprocess.run([script, "-qfec", cmd, "/dev/null"], capture_output=True, env=env, timeout=300)
    assert r.returncode == 0, r.stdout[-500:]
    tty = r.stdout.decode("utf-8", "replace")
    for stage in ("read", "write"):
        assert re.search(r"\rldcmesh mesh: %s\s" % stage, tty), "no progress line for %s in %r" % (stage, tty[:600])
    # Known fractions end with their percentage, unknown ones with the time spent; reading the
    # image reports the fraction read (Read_options::progress).
    assert re.search(r"ldcmesh mesh: write\s+100%  done in \d+ s", tty), tty[:600]
    assert re.search(r"ldcmesh mesh: read\s+100%  done in \d+ s", tty), tty[:600]
    assert re.search(r"ldcmesh mesh: report\s+100%  done in \d+ s", tty), tty[:900]
    with open(out) as f:
        stats = json.load(f)  # stdout kept clean of progress
    # The library reports each of its stages (octree, vertex ids, minimizers, extraction, repair,
    # statistics, and the validation before writing) with a fraction, hence a time left, once it
    # has run LDCMESH_PROGRESS_AFTER seconds (passed on as parameters::progress_delay): here, at once.
    assert "statistics" in stats["stage_seconds"] and "repair" in stats["stage_seconds"]
    assert stats["validation"]["valid"] is True
    library = [s for s in stats["stage_seconds"] if s not in ("read", "write")] + ["validate"]
    for stage in library:
        assert re.search(r"ldcmesh mesh: %s\s+100%%  done in \d+ s" % stage.replace("_", " "), tty), (stage, tty[:900])

    # check, improve and mesh2d: reading the mesh (fraction of the file), validating, improving,
    # meshing in 2D, writing.
    for args, prefix, stages in ((["check", mesh, IMAGE, "--cell-size", "2"], "ldcmesh check",
                                  ("read mesh", "validate", "read image")),
                                 (["info", IMAGE], "ldcmesh info", ("read",)),
                                 (["improve", mesh, "-o", os.path.join(d, "ti.mesh")], "ldcmesh improve",
                                  ("read mesh", "improvement", "write")),
                                 (["mesh2d", os.path.join(SOURCE, "examples", "data", "grains_2d.nrrd"), "-o",
                                   os.path.join(d, "t2.vtu"), "--validate"], "ldcmesh mesh2d",
                                  ("mesh", "validate", "write"))):
        cmd = " ".join([LDCMESH] + args) + " > " + out
        r = subprocess.run([script, "-qfec", cmd, "/dev/null"], capture_output=True, env=env, timeout=300)
        assert r.returncode == 0, r.stdout[-500:]
        tty = r.stdout.decode("utf-8", "replace")
        for stage in stages:
            assert re.search(r"\r%s: %s\s+100%%  done in \d+ s" % (prefix, stage), tty), (prefix, stage, tty[:900])
    # Without a terminal the same commands print nothing on stderr (check_no_progress_in_pipes).


def main():
    check_version()
    check_help()
    with tempfile.TemporaryDirectory() as d:
        check_no_progress_in_pipes(d)
        check_progress_on_a_terminal(d)
    print("ok")


if __name__ == "__main__":
    main()
