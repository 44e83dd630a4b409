#!/usr/bin/env python3
"""Writes every asset under models/: URDF files and OBJ meshes of the Playground scene.

Run from anywhere: `python3 models/generate.py`. The output is committed; rerun after editing the
numbers below. Frames: world x to the robot's right, y away from the robot (towards the desk), z up,
metres, floor at z = 0. Every non-static link carries at most one collision element: links that
need several boxes are composed of fixed-joint sub-links, so that every pair of colliding bodies
has at most one contact manifold (see physics/README.md, "exact restore").
"""
import math
import os

ROOT = os.path.dirname(os.path.abspath(__file__))

# ----------------------------------------------------------------------------------------------
# Dimensions (metres). Changing these changes the golden hashes in tests/golden/.
DESK_TOP_Z = 0.60
DESK_X = (-0.50, 0.50)
DESK_Y = (-0.20, 0.30)
DESK_THICK = 0.03
CAB_Y = (0.10, 0.30)          # cabinet (lower, behind the sliding door) and shelf (on top of it)
CAB_TOP_Z = 0.78              # underside of the shelf board
SHELF_Z = 0.80                # top of the shelf board
SHELF_WALL_TOP_Z = 0.92
DOOR_TRAVEL = 0.49
DRAWER_TRAVEL = 0.18
BUTTON_TRAVEL = 0.012
BUTTON_X = {"red": 0.18, "green": 0.28, "blue": 0.38}
BUTTON_Y = 0.20
BLOCK_SIZE = (0.10, 0.05, 0.05)
BLOCK_MASS = 0.15


def f(v):
    return " ".join("%.6g" % x for x in v)


def box_inertia(m, s):
    x, y, z = s
    return (m * (y * y + z * z) / 12, m * (x * x + z * z) / 12, m * (x * x + y * y) / 12)


def cyl_inertia(m, r, h):
    a = m * (3 * r * r + h * h) / 12
    return (a, a, m * r * r / 2)


def inertial(m, com, diag):
    return ('    <inertial><origin xyz="%s" rpy="0 0 0"/><mass value="%.6g"/>'
            '<inertia ixx="%.6g" ixy="0" ixz="0" iyy="%.6g" iyz="0" izz="%.6g"/></inertial>\n'
            % (f(com), m, diag[0], diag[1], diag[2]))


def geom_xml(g):
    kind = g[0]
    if kind == "box":
        return '<box size="%s"/>' % f(g[1])
    if kind == "cylinder":
        return '<cylinder radius="%.6g" length="%.6g"/>' % (g[1], g[2])
    if kind == "sphere":
        return '<sphere radius="%.6g"/>' % g[1]
    if kind == "mesh":
        return '<mesh filename="%s"/>' % g[1]
    raise ValueError(kind)


def visual(g, xyz, material, rpy=(0, 0, 0)):
    return ('    <visual><origin xyz="%s" rpy="%s"/><geometry>%s</geometry>'
            '<material name="%s"/></visual>\n' % (f(xyz), f(rpy), geom_xml(g), material))


def collision(g, xyz, rpy=(0, 0, 0)):
    return ('    <collision><origin xyz="%s" rpy="%s"/><geometry>%s</geometry></collision>\n'
            % (f(xyz), f(rpy), geom_xml(g)))


def link(name, body=""):
    return '  <link name="%s">\n%s  </link>\n' % (name, body)


def joint(name, kind, parent, child, xyz, axis=None, limit=None, rpy=(0, 0, 0)):
    s = '  <joint name="%s" type="%s">\n    <parent link="%s"/><child link="%s"/>\n' % (
        name, kind, parent, child)
    s += '    <origin xyz="%s" rpy="%s"/>\n' % (f(xyz), f(rpy))
    if axis is not None:
        s += '    <axis xyz="%s"/>\n' % f(axis)
    if limit is not None:
        s += '    <limit lower="%.6g" upper="%.6g" effort="%.6g" velocity="%.6g"/>\n' % limit
    return s + "  </joint>\n"


def materials(mats):
    return "".join('  <material name="%s"><color rgba="%s"/></material>\n' % (n, f(c))
                   for n, c in mats.items())


def box_from_bounds(xr, yr, zr):
    size = (xr[1] - xr[0], yr[1] - yr[0], zr[1] - zr[0])
    center = ((xr[0] + xr[1]) / 2, (yr[0] + yr[1]) / 2, (zr[0] + zr[1]) / 2)
    return size, center


def write(path, text):
    full = os.path.join(ROOT, path)
    os.makedirs(os.path.dirname(full), exist_ok=True)
    with open(full, "w") as fh:
        fh.write(text)


# ----------------------------------------------------------------------------------------------
# Meshes (OBJ)
def obj_cylinder(r, h, n=24, z0=None):
    """Closed cylinder along z, centred at the origin unless z0 is given (then base at z0)."""
    lo = -h / 2 if z0 is None else z0
    hi = lo + h
    v, fc = [], []
    for i in range(n):
        a = 2 * math.pi * i / n
        v.append((r * math.cos(a), r * math.sin(a), lo))
        v.append((r * math.cos(a), r * math.sin(a), hi))
    v.append((0, 0, lo))
    v.append((0, 0, hi))
    cb, ct = 2 * n + 1, 2 * n + 2
    for i in range(n):
        j = (i + 1) % n
        a0, a1, b0, b1 = 2 * i + 1, 2 * i + 2, 2 * j + 1, 2 * j + 2
        fc += [(a0, b0, b1), (a0, b1, a1), (cb, b0, a0), (ct, a1, b1)]
    return v, fc


def obj_capsule(r, h, n=24, rings=6):
    """Capsule along z centred at the origin: cylinder of length h with hemispherical ends."""
    v, fc = [], []
    profile = []
    for k in range(rings + 1):
        t = math.pi / 2 * (1 - k / rings)
        profile.append((r * math.cos(t), -h / 2 - r * math.sin(t)))
    for k in range(rings + 1):
        t = math.pi / 2 * k / rings
        profile.append((r * math.cos(t), h / 2 + r * math.sin(t)))
    m = len(profile)
    for rad, z in profile:
        for i in range(n):
            a = 2 * math.pi * i / n
            v.append((rad * math.cos(a), rad * math.sin(a), z))
    for k in range(m - 1):
        for i in range(n):
            j = (i + 1) % n
            a0, a1 = k * n + i + 1, k * n + j + 1
            b0, b1 = (k + 1) * n + i + 1, (k + 1) * n + j + 1
            fc += [(a0, a1, b1), (a0, b1, b0)]
    return v, fc


def obj_prism(r, h, n=8):
    """Regular n-gon prism along z from 0 to h (a convex hull used as a collision mesh)."""
    return obj_cylinder(r, h, n=n, z0=0.0)


def obj_bin(w, h, t):
    """Open square bin: bottom plate and four walls, outer width w, height h, wall thickness t."""
    v, fc = [], []

    def add_box(xr, yr, zr):
        base = len(v)
        for x in xr:
            for y in yr:
                for z in zr:
                    v.append((x, y, z))
        idx = lambda i, j, k: base + i * 4 + j * 2 + k + 1
        quads = [((0, 0, 0), (0, 1, 0), (0, 1, 1), (0, 0, 1)), ((1, 0, 0), (1, 0, 1), (1, 1, 1), (1, 1, 0)),
                 ((0, 0, 0), (0, 0, 1), (1, 0, 1), (1, 0, 0)), ((0, 1, 0), (1, 1, 0), (1, 1, 1), (0, 1, 1)),
                 ((0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)), ((0, 0, 1), (0, 1, 1), (1, 1, 1), (1, 0, 1))]
        for q in quads:
            a, b, c, d = [idx(*p) for p in q]
            fc.extend([(a, b, c), (a, c, d)])

    hw = w / 2
    add_box((-hw, hw), (-hw, hw), (0, t))
    add_box((-hw, -hw + t), (-hw, hw), (0, h))
    add_box((hw - t, hw), (-hw, hw), (0, h))
    add_box((-hw + t, hw - t), (-hw, -hw + t), (0, h))
    add_box((-hw + t, hw - t), (hw - t, hw), (0, h))
    return v, fc


def write_obj(path, mesh, comment):
    v, fc = mesh
    lines = ["# %s (written by models/generate.py)" % comment]
    lines += ["v %.6f %.6f %.6f" % p for p in v]
    lines += ["f %d %d %d" % t for t in fc]
    write(path, "\n".join(lines) + "\n")


# ----------------------------------------------------------------------------------------------
def robot_urdf():
    """7-joint arm (spherical shoulder, elbow, spherical wrist) with a parallel 2-finger gripper.

    Robot frame: +x forward (the scene rotates it to face the desk), z up; the mount plate is at
    z = 0 and the pedestal reaches down to the floor 0.60 below."""
    mats = {"robot_white": (0.90, 0.90, 0.92, 1), "robot_grey": (0.45, 0.47, 0.50, 1),
            "robot_dark": (0.15, 0.15, 0.17, 1), "pad": (0.25, 0.22, 0.20, 1)}
    L_SHOULDER, L_UPPER, L_FORE, L_FLANGE = 0.30, 0.44, 0.42, 0.08
    s = '<?xml version="1.0"?>\n<robot name="playground_arm">\n' + materials(mats)
    ped = (0.16, 0.16, DESK_TOP_Z)
    s += link("base_link",
              inertial(20.0, (0, 0, -DESK_TOP_Z / 2), box_inertia(20.0, ped))
              + visual(("box", ped), (0, 0, -DESK_TOP_Z / 2), "robot_grey")
              + visual(("mesh", "meshes/mount.obj"), (0, 0, 0), "robot_dark")
              + collision(("box", ped), (0, 0, -DESK_TOP_Z / 2)))
    lim_big = 2.9
    chain = [
        # name, parent, origin z, axis, limits, mass, (collision kind, dims, centre z), visual mesh
        ("link1", "base_link", 0.0, (0, 0, 1), (-lim_big, lim_big, 150, 2.5), 3.0,
         ("cylinder", (0.06, 0.26), 0.15), "meshes/link1.obj"),
        ("link2", "link1", L_SHOULDER, (0, 1, 0), (-1.8, 1.8, 150, 2.5), 2.0,
         ("sphere", (0.065,), 0.0), "meshes/joint_sphere.obj"),
        ("link3", "link2", 0.0, (0, 0, 1), (-lim_big, lim_big, 150, 2.5), 2.5,
         ("cylinder", (0.05, 0.32), 0.23), "meshes/upper_arm.obj"),
        ("link4", "link3", L_UPPER, (0, 1, 0), (0.0, 2.9, 150, 2.5), 2.0,
         ("cylinder", (0.045, 0.32), 0.22), "meshes/forearm.obj"),
        ("link5", "link4", L_FORE, (0, 0, 1), (-lim_big, lim_big, 50, 3.0), 0.8,
         ("sphere", (0.05,), 0.0), "meshes/wrist_sphere.obj"),
        ("link6", "link5", 0.0, (0, 1, 0), (-2.6, 2.6, 50, 3.0), 0.5, None, None),
        ("link7", "link6", 0.0, (0, 0, 1), (-3.05, 3.05, 50, 3.0), 0.5,
         ("mesh", "meshes/flange_hull.obj", 0.0), "meshes/flange.obj"),
    ]
    for i, (name, parent, oz, axis, lim, m, col, vis) in enumerate(chain):
        body = ""
        if col is None:
            body += inertial(m, (0, 0, 0), (1e-3, 1e-3, 1e-3))
        elif col[0] == "cylinder":
            r, h = col[1]
            body += inertial(m, (0, 0, col[2]), cyl_inertia(m, r, h))
            body += collision(("cylinder", r, h), (0, 0, col[2]))
        elif col[0] == "sphere":
            r = col[1][0]
            body += inertial(m, (0, 0, 0), (0.4 * m * r * r,) * 3)
            body += collision(("sphere", r), (0, 0, 0))
        else:
            body += inertial(m, (0, 0, 0.04), cyl_inertia(m, 0.04, 0.08))
            body += collision(("mesh", col[1]), (0, 0, 0))
        if vis:
            body += visual(("mesh", vis), (0, 0, 0), "robot_white" if i % 2 == 0 else "robot_grey")
        s += link(name, body)
        s += joint("joint%d" % (i + 1), "revolute", parent, name, (0, 0, oz), axis, lim)
    palm = (0.04, 0.12, 0.05)
    s += link("hand", inertial(0.6, (0, 0, 0.025), box_inertia(0.6, palm))
              + visual(("box", palm), (0, 0, 0.025), "robot_grey")
              + collision(("box", palm), (0, 0, 0.025)))
    s += joint("hand_joint", "fixed", "link7", "hand", (0, 0, L_FLANGE))
    finger = (0.018, 0.016, 0.07)
    for side, sign in (("left", 1), ("right", -1)):
        name = "finger_" + side
        c = (0, sign * finger[1] / 2, finger[2] / 2)
        s += link(name, inertial(0.05, c, box_inertia(0.05, finger))
                  + visual(("box", finger), c, "pad") + collision(("box", finger), c))
        s += joint(name + "_joint", "prismatic", "hand", name, (0, 0, palm[2]), (0, sign, 0),
                   (0.0, 0.045, 40, 0.3))
    s += "</robot>\n"
    write("robot/robot.urdf", s)
    write_obj("robot/meshes/mount.obj", obj_cylinder(0.085, 0.02, z0=-0.02), "robot mount plate")
    write_obj("robot/meshes/link1.obj", obj_cylinder(0.06, 0.26, z0=0.02), "shoulder column")
    write_obj("robot/meshes/joint_sphere.obj", obj_capsule(0.065, 0.0), "shoulder joint")
    up = obj_capsule(0.05, 0.30)
    write_obj("robot/meshes/upper_arm.obj", ([(x, y, z + 0.23) for x, y, z in up[0]], up[1]), "upper arm")
    fo = obj_capsule(0.045, 0.30)
    write_obj("robot/meshes/forearm.obj", ([(x, y, z + 0.22) for x, y, z in fo[0]], fo[1]), "forearm")
    write_obj("robot/meshes/wrist_sphere.obj", obj_capsule(0.05, 0.0), "wrist")
    write_obj("robot/meshes/flange.obj", obj_cylinder(0.04, 0.08, n=32, z0=0.0), "flange")
    write_obj("robot/meshes/flange_hull.obj", obj_prism(0.042, 0.08, n=8), "flange collision hull")


def desk_urdf():
    mats = {"wood": (0.72, 0.56, 0.40, 1), "cabinet": (0.58, 0.44, 0.32, 1),
            "door": (0.55, 0.70, 0.80, 1), "drawer": (0.80, 0.70, 0.55, 1),
            "metal": (0.30, 0.30, 0.33, 1), "button_red": (0.85, 0.10, 0.10, 1),
            "button_green": (0.10, 0.75, 0.15, 1), "button_blue": (0.12, 0.25, 0.90, 1),
            "lamp_red": (0.35, 0.08, 0.08, 1), "lamp_green": (0.08, 0.30, 0.10, 1),
            "lamp_blue": (0.08, 0.12, 0.35, 1), "housing": (0.20, 0.20, 0.22, 1)}
    s = '<?xml version="1.0"?>\n<robot name="playground_desk">\n' + materials(mats)
    statics = []  # (name, bounds, material): static boxes fixed to the desk frame
    statics.append(("top", (DESK_X, DESK_Y, (DESK_TOP_Z - DESK_THICK, DESK_TOP_Z)), "wood"))
    for i, (lx, ly) in enumerate([(-0.47, -0.17), (0.47, -0.17), (-0.47, 0.27), (0.47, 0.27)]):
        statics.append(("leg%d" % i, ((lx - 0.025, lx + 0.025), (ly - 0.025, ly + 0.025),
                                       (0.0, DESK_TOP_Z - DESK_THICK)), "wood"))
    # drawer housing under the top (right side)
    hz = (0.42, DESK_TOP_Z - DESK_THICK)
    statics += [("housing_left", ((0.075, 0.09), (-0.20, 0.16), (0.43, hz[1])), "wood"),
                ("housing_right", ((0.43, 0.445), (-0.20, 0.16), (0.43, hz[1])), "wood"),
                ("housing_bottom", ((0.075, 0.445), (-0.20, 0.175), (0.42, 0.43)), "wood"),
                ("housing_back", ((0.075, 0.445), (0.16, 0.175), (0.43, hz[1])), "wood")]
    # cabinet below the shelf and the shelf itself
    cz = (DESK_TOP_Z, CAB_TOP_Z)
    statics += [("cabinet_back", (DESK_X, (0.28, 0.30), cz), "cabinet"),
                ("cabinet_left", ((-0.50, -0.48), (0.10, 0.28), cz), "cabinet"),
                ("cabinet_right", ((0.48, 0.50), (0.10, 0.28), cz), "cabinet"),
                ("cabinet_divider", ((-0.01, 0.01), (0.10, 0.28), cz), "cabinet"),
                ("shelf_board", (DESK_X, CAB_Y, (CAB_TOP_Z, SHELF_Z)), "wood"),
                ("shelf_back", (DESK_X, (0.28, 0.30), (SHELF_Z, SHELF_WALL_TOP_Z)), "cabinet"),
                ("shelf_left", ((-0.50, -0.48), (0.10, 0.28), (SHELF_Z, SHELF_WALL_TOP_Z)), "cabinet"),
                ("shelf_right", ((0.48, 0.50), (0.10, 0.28), (SHELF_Z, SHELF_WALL_TOP_Z)), "cabinet")]
    root = inertial(30.0, (0, 0, 0.3), (1, 1, 1))
    # The root link carries the first static box; the others hang off it on fixed joints.
    size, c = box_from_bounds(*statics[0][1])
    root += visual(("box", size), c, statics[0][2]) + collision(("box", size), c)
    s += link("desk", root)
    for name, bounds, mat in statics[1:]:
        size, c = box_from_bounds(*bounds)
        s += link(name, inertial(1.0, c, box_inertia(1.0, size))
                  + visual(("box", size), c, mat) + collision(("box", size), c))
        s += joint(name + "_fix", "fixed", "desk", name, (0, 0, 0))

    # sliding door: closed covers the left compartment, opens towards +x
    door_c = (-0.245, 0.0825, (DESK_TOP_Z + 0.005 + CAB_TOP_Z - 0.005) / 2)
    door_size = (0.46, 0.015, CAB_TOP_Z - DESK_TOP_Z - 0.01)
    s += link("door", inertial(2.0, (0, 0, 0), box_inertia(2.0, door_size))
              + visual(("box", door_size), (0, 0, 0), "door") + collision(("box", door_size), (0, 0, 0)))
    s += joint("door_joint", "prismatic", "desk", "door", door_c, (1, 0, 0), (0.0, DOOR_TRAVEL, 50, 1.0))
    knob_size, knob_c = box_from_bounds((-0.01, 0.01), (0.045, 0.075), (0.66, 0.79))
    knob_c = (knob_c[0] - 0.0, knob_c[1] - door_c[1], knob_c[2] - door_c[2])
    s += link("door_knob", inertial(0.1, knob_c, box_inertia(0.1, knob_size))
              + visual(("box", knob_size), knob_c, "metal") + collision(("box", knob_size), knob_c))
    s += joint("door_knob_fix", "fixed", "door", "door_knob", (0, 0, 0))

    # drawer: frame at the centre of its bottom when closed; opens towards -y (the robot)
    d0 = (0.26, -0.02, 0.435)
    parts = {  # bounds relative to the drawer frame
        "drawer": ((-0.165, 0.165), (-0.17, 0.17), (0.0, 0.01)),
        "drawer_left": ((-0.165, -0.155), (-0.17, 0.17), (0.01, 0.125)),
        "drawer_right": ((0.155, 0.165), (-0.17, 0.17), (0.01, 0.125)),
        "drawer_back": ((-0.155, 0.155), (0.16, 0.17), (0.01, 0.125)),
        "drawer_front": ((-0.165, 0.165), (-0.185, -0.17), (0.0, 0.125)),
        "drawer_handle": ((-0.06, 0.06), (-0.255, -0.235), (0.055, 0.075)),
        "drawer_post_left": ((-0.06, -0.045), (-0.235, -0.185), (0.055, 0.075)),
        "drawer_post_right": ((0.045, 0.06), (-0.235, -0.185), (0.055, 0.075)),
    }
    for name, bounds in parts.items():
        size, c = box_from_bounds(*bounds)
        m = 1.5 if name == "drawer" else 0.2
        mat = "metal" if ("handle" in name or "post" in name) else "drawer"
        s += link(name, inertial(m, c, box_inertia(m, size))
                  + visual(("box", size), c, mat) + collision(("box", size), c))
        if name == "drawer":
            s += joint("drawer_joint", "prismatic", "desk", "drawer", d0, (0, -1, 0),
                       (0.0, DRAWER_TRAVEL, 50, 1.0))
        else:
            s += joint(name + "_fix", "fixed", "drawer", name, (0, 0, 0))

    # buttons on the shelf (pressed downwards) and their lamps on the shelf's back wall
    cap = (0.045, 0.045, 0.02)
    for color, bx in BUTTON_X.items():
        hname = "button_%s_housing" % color
        hs, hc = box_from_bounds((bx - 0.03, bx + 0.03), (BUTTON_Y - 0.03, BUTTON_Y + 0.03), (SHELF_Z, SHELF_Z + 0.008))
        s += link(hname, inertial(0.1, hc, box_inertia(0.1, hs)) + visual(("box", hs), hc, "housing"))
        s += joint(hname + "_fix", "fixed", "desk", hname, (0, 0, 0))
        name = "button_" + color
        s += link(name, inertial(0.1, (0, 0, cap[2] / 2), box_inertia(0.1, cap))
                  + visual(("mesh", "meshes/button_cap.obj"), (0, 0, 0), "button_" + color)
                  + collision(("box", cap), (0, 0, cap[2] / 2)))
        s += joint(name + "_joint", "prismatic", "desk", name, (bx, BUTTON_Y, SHELF_Z + BUTTON_TRAVEL + 0.001), (0, 0, -1),
                   (0.0, BUTTON_TRAVEL, 20, 0.5))
        lname = "lamp_" + color
        ls, lc = box_from_bounds((bx - 0.02, bx + 0.02), (0.27, 0.28), (0.855, 0.895))
        s += link(lname, inertial(0.05, lc, box_inertia(0.05, ls)) + visual(("box", ls), lc, lname))
        s += joint(lname + "_fix", "fixed", "desk", lname, (0, 0, 0))
    s += "</robot>\n"
    write("desk/desk.urdf", s)
    write_obj("desk/meshes/button_cap.obj", obj_cylinder(0.0225, cap[2], n=32, z0=0.0), "button cap")


def block_urdf():
    mats = {"block": (1.0, 0.55, 0.05, 1)}
    s = '<?xml version="1.0"?>\n<robot name="playground_block">\n' + materials(mats)
    s += link("block", inertial(BLOCK_MASS, (0, 0, 0), box_inertia(BLOCK_MASS, BLOCK_SIZE))
              + visual(("box", BLOCK_SIZE), (0, 0, 0), "block") + collision(("box", BLOCK_SIZE), (0, 0, 0)))
    s += "</robot>\n"
    write("block/block.urdf", s)


def bin_urdf():
    w, h, t = 0.24, 0.25, 0.01
    mats = {"bin": (0.25, 0.27, 0.30, 1)}
    s = '<?xml version="1.0"?>\n<robot name="playground_bin">\n' + materials(mats)
    hw = w / 2
    boxes = [("bin", ((-hw, hw), (-hw, hw), (0, t))),
             ("bin_wall_left", ((-hw, -hw + t), (-hw, hw), (t, h))),
             ("bin_wall_right", ((hw - t, hw), (-hw, hw), (t, h))),
             ("bin_wall_front", ((-hw + t, hw - t), (-hw, -hw + t), (t, h))),
             ("bin_wall_back", ((-hw + t, hw - t), (hw - t, hw), (t, h)))]
    for i, (name, bounds) in enumerate(boxes):
        size, c = box_from_bounds(*bounds)
        body = inertial(0.5, c, box_inertia(0.5, size)) + collision(("box", size), c)
        if i == 0:
            body += visual(("mesh", "meshes/bin.obj"), (0, 0, 0), "bin")
        s += link(name, body)
        if i:
            s += joint(name + "_fix", "fixed", "bin", name, (0, 0, 0))
    s += "</robot>\n"
    write("bin/bin.urdf", s)
    write_obj("bin/meshes/bin.obj", obj_bin(w, h, t), "trash bin")


def floor_urdf():
    mats = {"floor": (0.55, 0.57, 0.60, 1)}
    s = '<?xml version="1.0"?>\n<robot name="playground_floor">\n' + materials(mats)
    size, c = (20.0, 20.0, 0.05), (0, 0, -0.025)
    s += link("floor", inertial(1.0, c, (1, 1, 1)) + visual(("box", size), c, "floor")
              + collision(("box", size), c))
    s += "</robot>\n"
    write("floor/floor.urdf", s)


if __name__ == "__main__":
    robot_urdf()
    desk_urdf()
    block_urdf()
    bin_urdf()
    floor_urdf()
    print("wrote assets under", ROOT)
