# SPDX-License-Identifier: GPL-3.0-or-later
# Runs README.md's Python example verbatim (the first ```python block), from the source root, so
# that the example cannot drift from the module.
import os
import re
import sys

root = os.environ.get("LDC_SOURCE_DIR", os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
with open(os.path.join(root, "README.md"), encoding="utf-8") as f:
    blocks = re.findall(r"^```python\n(.*?)^```", f.read(), re.S | re.M)
assert blocks, "README.md has no ```python block"
code = blocks[0]
lines = [l for l in code.splitlines() if l.strip()]
assert len(lines) == 5, "the README example is %d lines, not five" % len(lines)
os.chdir(root)
namespace = {}
exec(compile(code, "README.md (python example)", "exec"), namespace)
mesh = namespace["mesh"]
# The example ran on a real image and made a real mesh.
assert len(mesh.tetrahedra) > 1000 and mesh.statistics["tetrahedra"] == len(mesh.tetrahedra)
print("README example ran:", mesh, file=sys.stderr)
