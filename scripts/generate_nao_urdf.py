#!/usr/bin/python3
"""Writes odori's own NAO H25 URDF (primitive geometry, no meshes) and its coupling limits.

Kinematic, limit and inertial numbers come from the NAO facts file (itself traced to the
ros-naoqi NaoH25V50 URDF and Aldebaran's documentation); the shapes are our own primitives.
Run from the repository root:

    /usr/bin/python3 scripts/generate_nao_urdf.py ../shared/robot/nao/nao_facts.json

The outputs are committed, so building odori never needs the facts file.
"""

import json
import math
import sys
from pathlib import Path
from xml.sax.saxutils import quoteattr

OUT_DIR = Path("data/robots/nao")

# Fixed frames worth keeping: sole frames for balance, FSR corners for the support polygon,
# cameras and the top of the head for rendering. Sensor frames that only matter on the real
# robot (sonars, touch pads, optical frames) are left out.
KEPT_FRAMES = {
    "LLeg_effector_fixedjoint", "RLeg_effector_fixedjoint", "gaze_joint",
    "CameraTop_sensor_fixedjoint", "CameraBottom_sensor_fixedjoint",
    "Head/Touch/Middle_sensor_fixedjoint",
    "LFoot/FSR/FrontLeft_sensor_fixedjoint", "LFoot/FSR/FrontRight_sensor_fixedjoint",
    "LFoot/FSR/RearLeft_sensor_fixedjoint", "LFoot/FSR/RearRight_sensor_fixedjoint",
    "RFoot/FSR/FrontLeft_sensor_fixedjoint", "RFoot/FSR/FrontRight_sensor_fixedjoint",
    "RFoot/FSR/RearLeft_sensor_fixedjoint", "RFoot/FSR/RearRight_sensor_fixedjoint",
}

HALF_PI = math.pi / 2


def side_of(link):
    """'left', 'right' or 'body': the renderer tells the sides apart by this material."""
    if link.startswith(("L", "l_")) and link not in ("LInfraRed_frame",):
        return "left"
    if link.startswith(("R", "r_")):
        return "right"
    return "body"


def shapes_for(link):
    """Primitive (visual, collision) shapes per link, in the link frame.

    Each entry: (kind, params, xyz, rpy). Cylinders in URDF run along their local z axis.
    Sizes follow the NAO facts file's primitive hints (Webots collision primitives, B-Human
    arm and hand radii, B-Human sole outline for the feet).
    """
    s = 1.0 if side_of(link) != "right" else -1.0
    along_x = (0.0, HALF_PI, 0.0)
    table = {
        "torso": [("box", (0.085, 0.125, 0.185), (-0.008, 0.0, 0.0225), (0, 0, 0))],
        "Neck": [("cylinder", (0.018, 0.03), (0.0, 0.0, -0.012), (0, 0, 0))],
        "Head": [("sphere", (0.057,), (-0.002, 0.0, 0.053), (0, 0, 0))],
        "LShoulder": [("sphere", (0.024,), (0.0, 0.0, 0.0), (0, 0, 0))],
        "LBicep": [("cylinder", (0.025, 0.105), (0.0525, 0.0075 * s, 0.0), along_x)],
        "LElbow": [("sphere", (0.022,), (0.0, 0.0, 0.0), (0, 0, 0))],
        "LForeArm": [("cylinder", (0.022, 0.056), (0.028, 0.0, 0.0), along_x)],
        "l_wrist": [("box", (0.07, 0.035, 0.045), (0.035, 0.0, -0.006), (0, 0, 0))],
        "LPelvis": [("sphere", (0.018,), (0.0, 0.0, 0.0), (0, 0, 0))],
        "LHip": [("sphere", (0.028,), (0.0, 0.0, 0.0), (0, 0, 0))],
        "LThigh": [("cylinder", (0.034, 0.1), (0.002, 0.0, -0.05), (0, 0, 0))],
        "LTibia": [("cylinder", (0.03, 0.1029), (0.004, 0.0, -0.05145), (0, 0, 0))],
        "LAnklePitch": [("sphere", (0.02,), (0.0, 0.0, 0.0), (0, 0, 0))],
        # Sole box 160 x 88 x 15 mm, bottom face at the sole frame (z = -0.04511).
        "l_ankle": [("box", (0.160, 0.088, 0.015), (0.030, 0.0056 * s, -0.03761), (0, 0, 0))],
    }
    key = link
    if side_of(link) == "right":
        key = "L" + link[1:] if link.startswith("R") else "l_" + link[2:]
    return table.get(key, [])


def fmt(values):
    return " ".join(f"{v:.9g}" for v in values)


def geometry_xml(kind, params):
    if kind == "box":
        return f'<box size="{fmt(params)}"/>'
    if kind == "cylinder":
        return f'<cylinder radius="{params[0]:.9g}" length="{params[1]:.9g}"/>'
    return f'<sphere radius="{params[0]:.9g}"/>'


def link_xml(link, inertial):
    lines = [f"  <link name={quoteattr(link)}>"]
    if inertial:
        c = inertial["com"]
        i = inertial["inertia_about_com"]
        lines += [
            "    <inertial>",
            f'      <origin xyz="{fmt(c)}" rpy="0 0 0"/>',
            f'      <mass value="{inertial["mass"]:.9g}"/>',
            f'      <inertia ixx="{i["ixx"]:.9g}" ixy="{i["ixy"]:.9g}" ixz="{i["ixz"]:.9g}" '
            f'iyy="{i["iyy"]:.9g}" iyz="{i["iyz"]:.9g}" izz="{i["izz"]:.9g}"/>',
            "    </inertial>",
        ]
    for kind, params, xyz, rpy in shapes_for(link):
        for tag in ("visual", "collision"):
            lines += [
                f"    <{tag}>",
                f'      <origin xyz="{fmt(xyz)}" rpy="{fmt(rpy)}"/>',
                f"      <geometry>{geometry_xml(kind, params)}</geometry>",
            ]
            if tag == "visual":
                lines.append(f'      <material name="{side_of(link)}"/>')
            lines.append(f"    </{tag}>")
    lines.append("  </link>")
    return "\n".join(lines)


def main():
    facts = json.loads(Path(sys.argv[1]).read_text())
    links = {l["name"]: l for l in facts["links"]}
    out = [
        '<?xml version="1.0"?>',
        "<!-- odori's NAO H25 (V5) model. Generated by scripts/generate_nao_urdf.py from the NAO",
        "     facts file: joint origins, axes, limits, velocities, efforts and inertials are those",
        "     of the NaoH25V50 model (ros-naoqi/nao_robot, BSD-3-Clause). Geometry is odori's own",
        "     primitives. Differences from that model, on purpose:",
        "     - the 14 finger joints and links (2e-6 kg each, mimicking LHand/RHand) are dropped;",
        "     - RHand origin z is -0.01231 like LHand (HandOffsetZ 12.31 mm; -0.01213 is a typo);",
        "     - torso is the root link (base_link was a fixed alias of it).",
        "     LHand/RHand are opening fractions 0..1, not angles. -->",
        '<robot name="NaoH25V50">',
        '  <material name="body"><color rgba="0.86 0.86 0.84 1"/></material>',
        '  <material name="left"><color rgba="0.90 0.45 0.15 1"/></material>',
        '  <material name="right"><color rgba="0.15 0.45 0.90 1"/></material>',
    ]
    for name in links:
        out.append(link_xml(name, links[name]))

    for j in facts["joints"]:
        origin = list(j["origin_xyz"])
        if j["name"] == "RHand":
            origin[2] = -0.01231
        out += [
            f'  <joint name={quoteattr(j["name"])} type="revolute">',
            f'    <parent link={quoteattr(j["parent"])}/>',
            f'    <child link={quoteattr(j["child"])}/>',
            f'    <origin xyz="{fmt(origin)}" rpy="{fmt(j["origin_rpy"])}"/>',
            f'    <axis xyz="{fmt(j["axis"])}"/>',
            f'    <limit lower="{j["lower"]:.9g}" upper="{j["upper"]:.9g}" '
            f'effort="{j["effort"]:.9g}" velocity="{j["velocity"]:.9g}"/>',
        ]
        if j["mimic"]:
            m = j["mimic"]
            out.append(f'    <mimic joint={quoteattr(m["joint"])} multiplier="{float(m["multiplier"]):g}" '
                       f'offset="{float(m["offset"]):g}"/>')
        out.append("  </joint>")

    for f in facts["fixed_frames"]:
        if f["name"] not in KEPT_FRAMES:
            continue
        out += [
            f'  <link name={quoteattr(f["child"])}/>',
            f'  <joint name={quoteattr(f["child"] + "_fixed")} type="fixed">',
            f'    <parent link={quoteattr(f["parent"])}/>',
            f'    <child link={quoteattr(f["child"])}/>',
            f'    <origin xyz="{fmt(f["origin_xyz"])}" rpy="{fmt(f["origin_rpy"])}"/>',
            "  </joint>",
        ]
    out.append("</robot>")
    OUT_DIR.mkdir(parents=True, exist_ok=True)
    (OUT_DIR / "nao.urdf").write_text("\n".join(out) + "\n")

    # Joint-dependent (anti-collision) limits: the driven joint's range as a piecewise-linear
    # function of the driver joint, radians.
    ac = facts["anti_collision"]
    couplings = {
        "format": "odori-coupling-limits",
        "version": 1,
        "robot": "NaoH25V50",
        "note": "Driven joint range interpolated linearly in the driver's value; held at the ends.",
        "couplings": [
            {"driver": "HeadYaw", "driven": "HeadPitch", "source": ac["head"]["source"],
             "rows": [[r[3], r[4], r[5]] for r in ac["head"]["rows"]]},
            {"driver": "LAnklePitch", "driven": "LAnkleRoll", "source": ac["left_ankle"]["source"],
             "rows": ac["left_ankle"]["rows"]},
            {"driver": "RAnklePitch", "driven": "RAnkleRoll", "source": ac["left_ankle"]["source"],
             "rows": ac["right_ankle"]["rows"]},
        ],
    }
    (OUT_DIR / "coupling_limits.json").write_text(json.dumps(couplings, indent=2) + "\n")


if __name__ == "__main__":
    main()
