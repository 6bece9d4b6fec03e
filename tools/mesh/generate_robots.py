#!/usr/bin/env python3
"""Writes the shipped robot descriptions in scenarios/robots/ and the STL collision meshes of the
mesh variant of the arm (standard library only; rerun after changing a dimension):

    python3 tools/mesh/generate_robots.py

Outputs (committed):
  scenarios/robots/arm6.urdf                 6-DOF industrial-style arm, primitive collision shapes
  scenarios/robots/arm6_meshes.urdf          the same arm, binary STL meshes via package://
  scenarios/robots/arm6_description/         package 'reflexplan_arm6_description' (name != folder)
  scenarios/robots/base.urdf                 holonomic base: prismatic x, y + continuous yaw
  scenarios/robots/drone.urdf                free flyer: prismatic x, y, z + continuous yaw
  scenarios/robots/mobile_manipulator.urdf   the base carrying the arm
"""
import math
import os
import struct

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
OUT = os.path.join(ROOT, "scenarios", "robots")

# ---------------------------------------------------------------- arm geometry (metres, radians)
# name, parent, joint, axis, origin xyz in parent, lower, upper, velocity, shape
ARM = [
    # (joint, child link, axis, origin, lower, upper, velocity)
    ("shoulder_pan", "shoulder_link", "0 0 1", (0, 0, 0.10), -2.967, 2.967, 2.6),
    ("shoulder_lift", "upper_arm_link", "0 1 0", (0, 0, 0.16), -1.745, 2.269, 2.6),
    ("elbow", "forearm_link", "0 1 0", (0, 0, 0.42), -2.618, 2.618, 3.1),
    ("wrist_roll", "wrist_1_link", "0 0 1", (0, 0, 0.36), -3.316, 3.316, 5.2),
    ("wrist_bend", "wrist_2_link", "0 1 0", (0, 0, 0.06), -2.094, 2.094, 5.2),
    ("flange_roll", "flange_link", "0 0 1", (0, 0, 0.05), -6.283, 6.283, 7.0),
]
# collision shapes per link: (kind, dims, origin xyz)
ARM_SHAPES = {
    "base_link": ("cylinder", (0.09, 0.10), (0, 0, 0.05)),
    "shoulder_link": ("cylinder", (0.07, 0.16), (0, 0, 0.08)),
    "upper_arm_link": ("box", (0.08, 0.08, 0.42), (0, 0, 0.21)),
    "forearm_link": ("box", (0.07, 0.07, 0.36), (0, 0, 0.18)),
    "wrist_1_link": ("cylinder", (0.04, 0.06), (0, 0, 0.03)),
    "wrist_2_link": ("cylinder", (0.035, 0.05), (0, 0, 0.025)),
    "flange_link": ("cylinder", (0.03, 0.04), (0, 0, 0.02)),
    "tool_link": ("box", (0.04, 0.04, 0.10), (0, 0, 0.05)),
}
TOOL_OFFSET = 0.04  # flange -> tool frame


def fmt(v):
    return " ".join(f"{x:g}" for x in v)


def shape_xml(kind, dims, mesh_uri=None):
    if mesh_uri:
        return f'<mesh filename="{mesh_uri}"/>'
    if kind == "box":
        return f'<box size="{fmt(dims)}"/>'
    if kind == "cylinder":
        return f'<cylinder radius="{dims[0]:g}" length="{dims[1]:g}"/>'
    return f'<sphere radius="{dims[0]:g}"/>'


def link_xml(name, prefix="", mesh_package=None):
    if name not in ARM_SHAPES:
        return f'  <link name="{prefix}{name}"/>\n'
    kind, dims, origin = ARM_SHAPES[name]
    uri = f"package://{mesh_package}/meshes/{name}.stl" if mesh_package else None
    # Meshes are written in the link frame already (origin baked in).
    o = (0, 0, 0) if uri else origin
    return (f'  <link name="{prefix}{name}">\n'
            f'    <collision>\n      <origin xyz="{fmt(o)}" rpy="0 0 0"/>\n'
            f'      <geometry>{shape_xml(kind, dims, uri)}</geometry>\n    </collision>\n'
            f'  </link>\n')


def arm_xml(prefix="", mesh_package=None, root=None, mount=(0, 0, 0)):
    s = ""
    names = ["base_link"] + [c for _, c, *_ in ARM] + ["tool_link"]
    for n in names:
        s += link_xml(n, prefix, mesh_package)
    if root:
        s += (f'  <joint name="{prefix}arm_mount" type="fixed">\n    <parent link="{root}"/>\n'
              f'    <child link="{prefix}base_link"/>\n    <origin xyz="{fmt(mount)}" rpy="0 0 0"/>\n  </joint>\n')
    parent = "base_link"
    for joint, child, axis, origin, lo, hi, vel in ARM:
        s += (f'  <joint name="{prefix}{joint}" type="revolute">\n'
              f'    <parent link="{prefix}{parent}"/>\n    <child link="{prefix}{child}"/>\n'
              f'    <origin xyz="{fmt(origin)}" rpy="0 0 0"/>\n    <axis xyz="{axis}"/>\n'
              f'    <limit lower="{lo}" upper="{hi}" velocity="{vel}" effort="100"/>\n  </joint>\n')
        parent = child
    s += (f'  <joint name="{prefix}tool_mount" type="fixed">\n    <parent link="{prefix}flange_link"/>\n'
          f'    <child link="{prefix}tool_link"/>\n    <origin xyz="0 0 {TOOL_OFFSET}" rpy="0 0 0"/>\n  </joint>\n')
    return s


def base_xml(with_geometry_link="base_link"):
    return f'''  <link name="world"/>
  <link name="base_x_link"/>
  <link name="base_y_link"/>
  <link name="{with_geometry_link}">
    <collision>
      <origin xyz="0 0 0.2" rpy="0 0 0"/>
      <geometry><box size="0.6 0.5 0.4"/></geometry>
    </collision>
  </link>
  <joint name="base_x" type="prismatic">
    <parent link="world"/><child link="base_x_link"/>
    <axis xyz="1 0 0"/><limit lower="-50" upper="50" velocity="1.0" effort="1000"/>
  </joint>
  <joint name="base_y" type="prismatic">
    <parent link="base_x_link"/><child link="base_y_link"/>
    <axis xyz="0 1 0"/><limit lower="-50" upper="50" velocity="1.0" effort="1000"/>
  </joint>
  <joint name="base_yaw" type="continuous">
    <parent link="base_y_link"/><child link="{with_geometry_link}"/>
    <axis xyz="0 0 1"/><limit velocity="1.5" effort="1000"/>
  </joint>
'''


HEADER = '<?xml version="1.0"?>\n<!-- Generated by tools/mesh/generate_robots.py; SI units. -->\n'

ARM_LIMITS = {  # acceleration rad/s^2, jerk rad/s^3
    "shoulder_pan": (6.0, 60.0), "shoulder_lift": (6.0, 60.0), "elbow": (8.0, 80.0),
    "wrist_roll": (12.0, 120.0), "wrist_bend": (12.0, 120.0), "flange_roll": (16.0, 160.0),
}


def sidecar(robot, entries, comment):
    s = f"# Acceleration and jerk limits for {robot} (URDF has none). SI units:\n"
    s += "# rad/s^2, rad/s^3 for revolute/continuous joints; m/s^2, m/s^3 for prismatic joints.\n"
    s += f"# {comment}\nrobot: {robot}\njoints:\n"
    for name, (a, j) in entries.items():
        s += f"  {name}: {{acceleration: {a:g}, jerk: {j:g}}}\n"
    return s


# ---------------------------------------------------------------- STL writing
def box_triangles(size, centre):
    hx, hy, hz = (s / 2 for s in size)
    cx, cy, cz = centre
    v = [(cx + sx * hx, cy + sy * hy, cz + sz * hz) for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
    # vertex index = 4*ix + 2*iy + iz
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    tris = []
    for a, b, c, d in quads:
        tris += [(v[a], v[b], v[c]), (v[a], v[c], v[d])]
    return tris


def cylinder_triangles(radius, length, centre, segments=48):
    # circumscribed polygon, so the mesh contains the true cylinder
    r = radius / math.cos(math.pi / segments)
    cx, cy, cz = centre
    z0, z1 = cz - length / 2, cz + length / 2
    ring = [(cx + r * math.cos(2 * math.pi * i / segments), cy + r * math.sin(2 * math.pi * i / segments))
            for i in range(segments)]
    tris = []
    for i in range(segments):
        (x0, y0), (x1, y1) = ring[i], ring[(i + 1) % segments]
        tris += [((x0, y0, z0), (x1, y1, z0), (x1, y1, z1)), ((x0, y0, z0), (x1, y1, z1), (x0, y0, z1))]
        tris += [((cx, cy, z1), (x0, y0, z1), (x1, y1, z1)), ((cx, cy, z0), (x1, y1, z0), (x0, y0, z0))]
    return tris


def normal(t):
    (ax, ay, az), (bx, by, bz), (cx, cy, cz) = t
    ux, uy, uz = bx - ax, by - ay, bz - az
    vx, vy, vz = cx - ax, cy - ay, cz - az
    n = (uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx)
    m = math.sqrt(sum(c * c for c in n)) or 1.0
    return tuple(c / m for c in n)


def write_binary_stl(path, tris):
    with open(path, "wb") as f:
        f.write(b"reflexplan generated mesh".ljust(80, b" "))
        f.write(struct.pack("<I", len(tris)))
        for t in tris:
            f.write(struct.pack("<3f", *normal(t)))
            for p in t:
                f.write(struct.pack("<3f", *p))
            f.write(b"\0\0")


def write_ascii_stl(path, tris, name="mesh"):
    with open(path, "w") as f:
        f.write(f"solid {name}\n")
        for t in tris:
            f.write("  facet normal {:g} {:g} {:g}\n    outer loop\n".format(*normal(t)))
            for p in t:
                f.write("      vertex {:g} {:g} {:g}\n".format(*p))
            f.write("    endloop\n  endfacet\n")
        f.write(f"endsolid {name}\n")


def shape_triangles(kind, dims, origin):
    return box_triangles(dims, origin) if kind == "box" else cylinder_triangles(dims[0], dims[1], origin)


def main():
    os.makedirs(OUT, exist_ok=True)
    w = lambda name, text: open(os.path.join(OUT, name), "w").write(text)
    w("arm6.urdf", HEADER + '<robot name="arm6">\n' + arm_xml() + "</robot>\n")
    w("arm6.limits.yaml", sidecar("arm6", ARM_LIMITS, "Values typical of a 5 kg-payload industrial arm."))
    pkg = "reflexplan_arm6_description"
    w("arm6_meshes.urdf", HEADER + "<!-- Collision meshes resolve through package://" + pkg +
      " (folder arm6_description/). -->\n" + '<robot name="arm6_meshes">\n' + arm_xml(mesh_package=pkg) + "</robot>\n")
    w("arm6_meshes.limits.yaml", sidecar("arm6_meshes", ARM_LIMITS, "Same arm as arm6.urdf."))
    mesh_dir = os.path.join(OUT, "arm6_description", "meshes")
    os.makedirs(mesh_dir, exist_ok=True)
    with open(os.path.join(OUT, "arm6_description", "package.xml"), "w") as f:
        f.write('<?xml version="1.0"?>\n<package format="3">\n  <name>' + pkg + '</name>\n'
                '  <version>0.1.0</version>\n  <description>STL collision meshes of the arm6 robot '
                '(generated by tools/mesh/generate_robots.py).</description>\n'
                '  <maintainer email="dev@reflexplan.invalid">reflexplan</maintainer>\n'
                '  <license>MIT</license>\n</package>\n')
    for name, (kind, dims, origin) in ARM_SHAPES.items():
        write_binary_stl(os.path.join(mesh_dir, name + ".stl"), shape_triangles(kind, dims, origin))

    w("base.urdf", HEADER + '<robot name="holonomic_base">\n' + base_xml() + "</robot>\n")
    w("base.limits.yaml", sidecar("holonomic_base", {"base_x": (1.0, 5.0), "base_y": (1.0, 5.0), "base_yaw": (2.0, 10.0)},
                                  "Indoor omnidirectional base."))
    drone = HEADER + '''<robot name="drone">
  <link name="world"/>
  <link name="drone_x_link"/>
  <link name="drone_y_link"/>
  <link name="drone_z_link"/>
  <link name="body">
    <collision>
      <geometry><cylinder radius="0.25" length="0.12"/></geometry>
    </collision>
  </link>
  <joint name="drone_x" type="prismatic">
    <parent link="world"/><child link="drone_x_link"/>
    <axis xyz="1 0 0"/><limit lower="-50" upper="50" velocity="3.0" effort="100"/>
  </joint>
  <joint name="drone_y" type="prismatic">
    <parent link="drone_x_link"/><child link="drone_y_link"/>
    <axis xyz="0 1 0"/><limit lower="-50" upper="50" velocity="3.0" effort="100"/>
  </joint>
  <joint name="drone_z" type="prismatic">
    <parent link="drone_y_link"/><child link="drone_z_link"/>
    <axis xyz="0 0 1"/><limit lower="0" upper="10" velocity="2.0" effort="100"/>
  </joint>
  <joint name="drone_yaw" type="continuous">
    <parent link="drone_z_link"/><child link="body"/>
    <axis xyz="0 0 1"/><limit velocity="2.0" effort="100"/>
  </joint>
</robot>
'''
    w("drone.urdf", drone)
    w("drone.limits.yaml", sidecar("drone", {"drone_x": (2.0, 10.0), "drone_y": (2.0, 10.0), "drone_z": (1.5, 8.0),
                                             "drone_yaw": (3.0, 15.0)}, "Small quadrotor, 0.5 m across."))
    mm = HEADER + '<robot name="mobile_manipulator">\n' + base_xml() + arm_xml(prefix="arm_", root="base_link", mount=(0.15, 0, 0.4)) + "</robot>\n"
    w("mobile_manipulator.urdf", mm)
    entries = {"base_x": (1.0, 5.0), "base_y": (1.0, 5.0), "base_yaw": (2.0, 10.0)}
    entries.update({"arm_" + k: v for k, v in ARM_LIMITS.items()})
    w("mobile_manipulator.limits.yaml", sidecar("mobile_manipulator", entries, "The base carrying arm6."))

    # Real-world-style test package: upper-case .STL (ASCII), different package name and folder.
    test_pkg = os.path.join(ROOT, "tests", "collision", "data", "ros_ws", "src", "acme_gripper_bot")
    os.makedirs(os.path.join(test_pkg, "meshes", "collision"), exist_ok=True)
    write_ascii_stl(os.path.join(test_pkg, "meshes", "collision", "FINGER.STL"),
                    box_triangles((0.02, 0.02, 0.08), (0, 0, 0.04)), "finger")
    write_binary_stl(os.path.join(test_pkg, "meshes", "collision", "chassis.stl"),
                     box_triangles((0.5, 0.4, 0.2), (0, 0, 0)))


if __name__ == "__main__":
    main()
