#!/usr/bin/env python3
"""How examples/robots/panda/panda.urdf and meshes/ were made (at dev time;
the run time needs neither xacro nor ROS).

    python3 -m venv /tmp/xv && /tmp/xv/bin/pip install xacro pyyaml
    git --git-dir=FRANKA_DESCRIPTION.git archive HEAD | tar -x -C SRC   # or a checkout
    .venv/bin/python examples/robots/panda/make_panda_urdf.py SRC --xacro /tmp/xv/bin/xacro

SRC is a copy of https://github.com/frankaemika/franka_description (Apache-2.0).
The script
  1. points `$(find franka_description)` at SRC in a scratch copy (xacro's
     `find` needs a ROS package index otherwise) and expands
     robots/fer/fer.urdf.xacro with its defaults (hand:=true,
     ee_id:=franka_hand): the "fer" (Panda) arm, its hand and two fingers;
  2. copies the collision STL meshes of the arm and the hand to meshes/, and
     converts the finger's visual DAE (the finger has box collisions only) to
     meshes/finger.stl with trimesh (MuJoCo 2.2 reads STL, not DAE);
  3. rewrites every <mesh filename> to meshes/NAME.stl (the visuals of the
     arm and hand use their collision meshes), drops the expansion's comments
     that name scratch paths, and adds MuJoCo's URDF extension element
     <mujoco> (ignored by urdfdom): keep the visuals, do not fuse fixed links,
     take the inertials from the URDF, a 2 ms Euler timestep;
  4. makes link4's inertia one MuJoCo 2.2 accepts (balance(): its principal
     moments break A + B >= C by 0.0011 kg m^2 in franka_description).
Nothing else is changed: links, joints, origins, limits, the other inertials
and dynamics are franka_description's.
"""
from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
MUJOCO = """  <mujoco>
    <compiler discardvisual="false" fusestatic="false" inertiafromgeom="false"/>
    <option timestep="0.002" gravity="0 0 -9.81" integrator="Euler"/>
  </mujoco>
"""


def balance(m):
    """An <inertia> whose principal moments break the triangle inequality
    A + B >= C, which MuJoCo 2.2 refuses (E157; franka_description's link4
    does, by 0.0011 kg m^2), made to keep it: the least isotropic inertia
    (the same amount added to ixx, iyy, izz, 1e-5 kg m^2 beyond the bound)."""
    import numpy as np
    v = dict(re.findall(r'(i[xyz]{2})="([^"]+)"', m.group(1)))
    f = {k: float(x) for k, x in v.items()}
    inertia = np.array([[f["ixx"], f["ixy"], f["ixz"]], [f["ixy"], f["iyy"], f["iyz"]], [f["ixz"], f["iyz"], f["izz"]]])
    a, b, c = sorted(np.linalg.eigvalsh(inertia))
    if a + b >= c:
        return m.group(0)
    d = round(c - a - b + 1e-5, 8)
    for k in ("ixx", "iyy", "izz"):
        v[k] = f"{f[k] + d:.11g}"
    print(f"inertia {m.group(1)}: {d:g} added to the diagonal (A + B >= C)", file=sys.stderr)
    return "<inertia " + " ".join(f'{k}="{v[k]}"' for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")) + "/>"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("src", help="a copy of franka_description")
    ap.add_argument("--xacro", default="xacro", help="the xacro command (PyPI package 'xacro')")
    ap.add_argument("--commit", default="", help="franka_description's commit, written into the URDF's header")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        src = os.path.join(tmp, "franka_description")
        shutil.copytree(a.src, src, ignore=shutil.ignore_patterns(".git"))
        for d, _, files in os.walk(src):
            for f in files:
                if f.endswith(".xacro"):
                    p = os.path.join(d, f)
                    text = open(p, encoding="utf-8").read()
                    open(p, "w", encoding="utf-8").write(text.replace("$(find franka_description)", src))
        urdf = subprocess.run([a.xacro, os.path.join(src, "robots", "fer", "fer.urdf.xacro"), "hand:=true",
                               "ee_id:=franka_hand"], check=True, capture_output=True, text=True).stdout
    meshes = os.path.join(HERE, "meshes")
    os.makedirs(meshes, exist_ok=True)
    arm = os.path.join(a.src, "meshes", "robot_arms", "fer", "collision")
    for i in range(8):
        shutil.copyfile(os.path.join(arm, f"link{i}.stl"), os.path.join(meshes, f"link{i}.stl"))
    ee = os.path.join(a.src, "meshes", "robot_ee", "franka_hand_white")
    shutil.copyfile(os.path.join(ee, "collision", "hand.stl"), os.path.join(meshes, "hand.stl"))
    import trimesh
    trimesh.load(os.path.join(ee, "visual", "finger.dae"), force="mesh").export(os.path.join(meshes, "finger.stl"))

    def mesh(m):
        base = os.path.splitext(os.path.basename(m.group(1)))[0]
        return f'<mesh filename="meshes/{base}.stl"/>'
    urdf = re.sub(r'<mesh filename="([^"]+)"\s*/>', mesh, urdf)
    urdf = re.sub(r"[ \t]*<!--.*?-->\n", "", urdf, flags=re.S)
    urdf = re.sub(r"<inertia ([^>]*)/>", balance, urdf)
    header = ("<!--\n  The Franka Emika Panda (\"fer\") arm with its hand and fingers, expanded from\n"
              "  franka_description (Apache-2.0, see LICENSE and NOTICE here)"
              f"{' at commit ' + a.commit if a.commit else ''} by make_panda_urdf.py\n"
              "  (README.md says what was changed). Regenerate it rather than edit it.\n-->\n")
    urdf = urdf.replace('<robot name="fer">\n', header + '<robot name="fer">\n' + MUJOCO, 1)
    open(os.path.join(HERE, "panda.urdf"), "w", encoding="utf-8").write(urdf)
    print("wrote", os.path.join(HERE, "panda.urdf"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
