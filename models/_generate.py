"""Generate the bundled reference mechanisms of ``models/`` as URDF+ files.

Every mechanism of the reference table (``shared/reference/mechanisms.md``) is built here
from its published geometry, assembled exactly (closure solved in closed form or by a
one-dimensional root search, independent of mechscrew), and written with its expected
results as ``<mechscrew:expect>`` elements. Run ``python models/_generate.py`` to rewrite
the files.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from scipy.optimize import brentq

from urdf_ext.writer import JointSpec, MechanismSpec, to_urdfplus

HERE = Path(__file__).parent
Z = (0.0, 0.0, 1.0)
X = (1.0, 0.0, 0.0)


def expect(order: int, loops: int, freedom: int, gruebler: int, net: int, idle: int, redundant: int,
           generic: tuple[int, int] | None = None) -> dict[str, str]:
    """Declared results; ``mobility`` is F_N − idle."""
    out = {"lambda": str(order), "loops": str(loops), "gross_freedom": str(freedom),
           "gruebler_mobility": str(gruebler), "net_freedom": str(net), "idle": str(idle),
           "mobility": str(net - idle), "redundant_constraints": str(redundant),
           "singular": "true" if generic else "false"}
    if generic:
        out["generic_net_freedom"], out["generic_redundant_constraints"] = str(generic[0]), str(generic[1])
    return out


def t(v) -> tuple[float, float, float]:
    a = np.asarray(v, dtype=float)
    return (float(a[0]), float(a[1]), float(a[2]) if a.size > 2 else 0.0)


def circle_intersection(c1, r1, c2, r2, upper=True):
    c1, c2 = np.asarray(c1, float), np.asarray(c2, float)
    d = np.linalg.norm(c2 - c1)
    a = (r1**2 - r2**2 + d**2) / (2 * d)
    h = math.sqrt(r1**2 - a**2)
    base = c1 + a * (c2 - c1) / d
    perp = np.array([-(c2 - c1)[1], (c2 - c1)[0]]) / d
    return base + (h if upper else -h) * perp


def planar_chain(name, points, links, pairs, expectations):
    joints = tuple(JointSpec(j, "revolute", a, b, t(points[j]), Z) for j, (a, b) in pairs.items())
    return MechanismSpec(name, links, joints, tuple(expectations))


def four_bar():
    o, a, d = np.array([0, 0.0]), 1.5 * np.array([0.5, math.sqrt(3) / 2]), np.array([4.0, 0])
    b = circle_intersection(a, 4.0, d, 3.0)
    pts = {"O": o, "A": a, "B": b, "D": d}
    return planar_chain("four_bar", pts, ("ground", "crank", "coupler", "rocker"),
                        {"O": ("ground", "crank"), "A": ("crank", "coupler"), "B": ("coupler", "rocker"),
                         "D": ("rocker", "ground")},
                        [expect(6, 1, 4, -2, 1, 0, 3), expect(3, 1, 4, 1, 1, 0, 0)])


def parallelogram(flat: bool):
    if flat:
        pts = {"O": (0, 0), "A": (1, 0), "B": (4, 0), "D": (3, 0)}
        exp = [expect(6, 1, 4, -2, 2, 0, 4, (1, 3)), expect(3, 1, 4, 1, 2, 0, 1, (1, 0))]
    else:
        a = (0.5, math.sqrt(3) / 2)
        pts = {"O": (0, 0), "A": a, "B": (3.5, a[1]), "D": (3, 0)}
        exp = [expect(6, 1, 4, -2, 1, 0, 3), expect(3, 1, 4, 1, 1, 0, 0)]
    pts = {k: np.array(v, float) for k, v in pts.items()}
    return planar_chain("parallelogram_flat" if flat else "parallelogram", pts,
                        ("ground", "crank", "coupler", "rocker"),
                        {"O": ("ground", "crank"), "A": ("crank", "coupler"), "B": ("coupler", "rocker"),
                         "D": ("rocker", "ground")}, exp)


def slider_crank(kind: str):
    a = np.array([0.5, math.sqrt(3) / 2, 0])
    b = np.array([0.5 + math.sqrt(9 - 0.75), 0, 0])
    links = ("ground", "crank", "rod", "slider")
    if kind == "rrrp":
        joints = (JointSpec("O", "revolute", "ground", "crank", (0, 0, 0), Z),
                  JointSpec("A", "revolute", "crank", "rod", t(a), Z),
                  JointSpec("B", "revolute", "rod", "slider", t(b), Z),
                  JointSpec("P", "prismatic", "slider", "ground", t(b), X))
        exp = [expect(6, 1, 4, -2, 1, 0, 3), expect(3, 1, 4, 1, 1, 0, 0)]
    else:
        joints = (JointSpec("O", "revolute", "ground", "crank", (0, 0, 0), Z),
                  JointSpec("A", "spherical", "crank", "rod", t(a)),
                  JointSpec("B", "revolute", "rod", "slider", t(b), Z),
                  JointSpec("P", "cylindrical", "slider", "ground", t(b), X))
        exp = [expect(6, 1, 7, 1, 1, 0, 0)]
    return MechanismSpec(f"slider_crank_{kind}", links, joints, tuple(exp))


def rssr():
    joints = (JointSpec("R1", "revolute", "ground", "crank", (0, 0, 0), Z),
              JointSpec("S1", "spherical", "crank", "coupler", (1, 0, 0)),
              JointSpec("S2", "spherical", "coupler", "rocker", (4, 1.2, 2)),
              JointSpec("R2", "revolute", "rocker", "ground", (4, 0, 2), X))
    return MechanismSpec("rssr", ("ground", "crank", "coupler", "rocker"), joints,
                         (expect(6, 1, 8, 2, 2, 1, 0),))


def _dh(theta, a, alpha):
    ct, st, ca, sa = math.cos(theta), math.sin(theta), math.cos(alpha), math.sin(alpha)
    return np.array([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0, sa, ca, 0], [0, 0, 0, 1]])


def bennett():
    a = (1.0, math.sqrt(3), 1.0, math.sqrt(3))
    alpha = tuple(math.radians(x) for x in (30, 60, 30, 60))
    theta1 = 1.0

    def chain(theta2):
        thetas = (theta1, theta2, -theta1, -theta2)
        frames = [np.eye(4)]
        for th, ai, al in zip(thetas, a, alpha, strict=True):
            frames.append(frames[-1] @ _dh(th, ai, al))
        return frames

    def gap(theta2):  # signed closure error of the last joint's origin along a fixed direction
        end = chain(theta2)[-1]
        return end[1, 3] if abs(end[1, 3]) > 0 else 0.0

    theta2 = brentq(lambda x: chain(x)[-1][0, 1], -3.6, -3.4)
    frames = chain(theta2)
    assert np.allclose(frames[-1], np.eye(4), atol=1e-9), frames[-1]
    del gap
    links = ("ground", "l1", "l2", "l3")
    pairs = [("ground", "l1"), ("l1", "l2"), ("l2", "l3"), ("l3", "ground")]
    joints = tuple(JointSpec(f"R{i + 1}", "revolute", p, c, t(frames[i][:3, 3]), t(frames[i][:3, 2]))
                   for i, (p, c) in enumerate(pairs))
    return MechanismSpec("bennett", links, joints, (expect(6, 1, 4, -2, 1, 0, 3),))


def five_bar():
    pts = {"O1": (0, 0), "C1": (0.3, 1.2), "P": (1.1, 2.2), "C2": (2.4, 1.0), "O2": (2, 0)}
    return planar_chain("five_bar", {k: np.array(v, float) for k, v in pts.items()},
                        ("ground", "l1", "l2", "l3", "l4"),
                        {"O1": ("ground", "l1"), "C1": ("l1", "l2"), "P": ("l2", "l3"), "C2": ("l3", "l4"),
                         "O2": ("l4", "ground")},
                        [expect(6, 1, 5, -1, 2, 0, 3), expect(3, 1, 5, 2, 2, 0, 0)])


def watt():
    pts = {"A0": (0, 0), "A": (1, 1), "B": (3, 1.5), "B0": (4, 0), "C": (2, 3), "D": (5, 2), "E": (4, 3.5)}
    pairs = {"A0": ("ground", "l1"), "A": ("l1", "l2"), "B": ("l2", "l3"), "B0": ("l3", "ground"),
             "C": ("l2", "l4"), "E": ("l4", "l5"), "D": ("l5", "l3")}
    return planar_chain("watt_six_bar", {k: np.array(v, float) for k, v in pts.items()},
                        ("ground", "l1", "l2", "l3", "l4", "l5"), pairs,
                        [expect(6, 2, 7, -5, 1, 0, 6), expect(3, 2, 7, 1, 1, 0, 0)])


def rrr3():
    links, joints = ["ground", "platform"], []
    for i, phi in enumerate((90, 210, 330)):
        f = math.radians(phi)
        a = 2 * np.array([math.cos(f), math.sin(f), 0])
        g = f + math.radians(10)
        b = np.array([0.1, 0.2, 0]) + 0.5 * np.array([math.cos(g), math.sin(g), 0])
        u = (b - a) / np.linalg.norm(b - a)
        e = (a + b) / 2 + 0.6 * np.cross(Z, u)
        links += [f"proximal{i}", f"distal{i}"]
        joints += [JointSpec(f"A{i}", "revolute", "ground", f"proximal{i}", t(a), Z),
                   JointSpec(f"E{i}", "revolute", f"proximal{i}", f"distal{i}", t(e), Z),
                   JointSpec(f"B{i}", "revolute", f"distal{i}", "platform", t(b), Z)]
    return MechanismSpec("rrr3_planar", tuple(links), tuple(joints),
                         (expect(6, 2, 9, -3, 3, 0, 6), expect(3, 2, 9, 3, 3, 0, 0)))


def delta():
    links, joints = ["ground", "platform"], []
    centre = np.array([0.15, -0.1, -1.8])
    for i, phi in enumerate((0, 120, 240)):
        f = math.radians(phi)
        e = np.array([math.cos(f), math.sin(f), 0])
        u = np.array([-math.sin(f), math.cos(f), 0])
        a = e.copy()
        b = centre + 0.3 * e

        def arm_end(theta, a=a, e=e):
            return a + math.cos(theta) * e + math.sin(theta) * np.array([0, 0, 1.0])

        grid = np.linspace(-math.pi / 2, math.pi / 2, 721)
        values = [np.linalg.norm(arm_end(g) - b) - 2.2 for g in grid]
        k = next(k for k in range(len(grid) - 1) if values[k] * values[k + 1] <= 0)
        theta = brentq(lambda g, b=b: np.linalg.norm(arm_end(g) - b) - 2.2, grid[k], grid[k + 1], xtol=1e-15)
        end = arm_end(theta)
        links += [f"arm{i}", f"rod{i}a", f"rod{i}b"]
        joints.append(JointSpec(f"A{i}", "revolute", "ground", f"arm{i}", t(a), t(u)))
        for side, s in (("a", 1.0), ("b", -1.0)):
            joints.append(JointSpec(f"E{i}{side}", "spherical", f"arm{i}", f"rod{i}{side}", t(end + s * 0.15 * u)))
            joints.append(JointSpec(f"B{i}{side}", "spherical", f"rod{i}{side}", "platform", t(b + s * 0.15 * u)))
    return MechanismSpec("delta", tuple(links), tuple(joints), (expect(6, 5, 39, 9, 9, 6, 0),))


def _rot(axis, angle):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * k @ k


def _gough_stewart_points(rot, tr):
    """Base point b, platform point p and leg direction d of the six legs (the reference table's geometry)."""
    for beta, pi_ in zip((10, 110, 130, 230, 250, 350), (50, 70, 170, 190, 290, 310), strict=True):
        b = np.array([math.cos(math.radians(beta)), math.sin(math.radians(beta)), 0])
        p = tr + rot @ (0.6 * np.array([math.cos(math.radians(pi_)), math.sin(math.radians(pi_)), 0]))
        yield b, p, (p - b) / np.linalg.norm(p - b)


def _gough_stewart_pose(rot, tr):
    rot = _rot(Z, math.radians(5)) @ _rot(X, math.radians(3)) if rot is None else np.asarray(rot, dtype=float)
    tr = np.array([0.05, -0.03, 1.2]) if tr is None else np.asarray(tr, dtype=float)
    return rot, tr


def gough_stewart_sps(rot=None, tr=None):
    """6-SPS Gough–Stewart platform: the 6-UPS geometry with spherical joints in place of the universals.

    Each leg is two bodies, a cylinder (``lower{i}``) on a base S at b and a piston (``upper{i}``)
    on a platform S at p, joined by a prismatic pair along d. Spanning tree as the 6-UPS: every
    base S, every P and leg 0's platform S are tree joints (the S's written as three revolutes
    through massless links, folded back into S); the platform S of legs 1–5 are spherical loops.

    Counts: n = 2 + 6·2 = 14 links, j = 6·3 = 18 joints, l = j − n + 1 = 5, F = 6·(3 + 1 + 3) = 42,
    Grübler M = 6(14 − 18 − 1) + 42 = 12. Each leg imposes only the distance |p − b| = its
    length, which the prismatic absorbs, so the platform has 6 freedoms; and each leg's two
    bodies turn together about the leg axis b–p (the P still, both S's turning about a line
    through their centres) with everything else still: one idle freedom per leg, jointed to
    the ground and the platform (two links). F_N = 6 + 6 = 12 = M, so m = F − F_N = 30 = 6l
    and C_N = 0. idle 6, mobility 6. No single body can spin alone (a cylinder's only
    rotation relative to its piston is none), and no larger group is jointed to two links
    except through rotations that would have to pass through three non-collinear S centres.
    """
    reference = rot is None and tr is None
    rot, tr = _gough_stewart_pose(rot, tr)
    links, joints = ["ground", "platform"], []
    for i, (b, p, d) in enumerate(_gough_stewart_points(rot, tr)):
        links += [f"lower{i}", f"upper{i}"]
        joints += [JointSpec(f"SB{i}", "spherical", "ground", f"lower{i}", t(b)),
                   JointSpec(f"P{i}", "prismatic", f"lower{i}", f"upper{i}", t((b + p) / 2), t(d)),
                   JointSpec(f"S{i}", "spherical", f"upper{i}", "platform", t(p))]
    return MechanismSpec("gough_stewart_6sps", tuple(links), tuple(joints),
                         (expect(6, 5, 42, 12, 12, 6, 0),) if reference else ())


def gough_stewart(rot=None, tr=None):
    """6-UPS at the reference pose, or with the platform at another pose (rot, tr): no expectation then."""
    reference = rot is None and tr is None
    rot, tr = _gough_stewart_pose(rot, tr)
    links, joints = ["ground", "platform"], []
    for i, (b, p, d) in enumerate(_gough_stewart_points(rot, tr)):
        a1 = np.cross(Z, d)
        a1 /= np.linalg.norm(a1)
        a2 = np.cross(d, a1)
        links += [f"lower{i}", f"upper{i}"]
        joints += [JointSpec(f"U{i}", "universal", "ground", f"lower{i}", t(b), t(a1), t(a2)),
                   JointSpec(f"P{i}", "prismatic", f"lower{i}", f"upper{i}", t((b + p) / 2), t(d)),
                   JointSpec(f"S{i}", "spherical", f"upper{i}", "platform", t(p))]
    return MechanismSpec("gough_stewart_6ups", tuple(links), tuple(joints),
                         (expect(6, 5, 36, 6, 6, 0, 0),) if reference else ())


def tsai(singular: bool, centre=None, name=None):
    c = np.asarray(centre, dtype=float) if centre is not None else (
        np.zeros(3) if singular else np.array([0.1, 0.05, 1.0]))
    links, joints = ["ground", "platform"], []
    for i, phi in enumerate((0, 120, 240)):
        f = math.radians(phi)
        radial = np.array([math.cos(f), math.sin(f), 0])
        a, b = radial, c + 0.5 * radial
        s1 = np.array([-math.sin(f), math.cos(f), 0])
        d = (b - a) / np.linalg.norm(b - a)
        s2 = np.cross(d, s1)
        s2 /= np.linalg.norm(s2)
        links += [f"lower{i}", f"upper{i}"]
        joints += [JointSpec(f"UA{i}", "universal", "ground", f"lower{i}", t(a), t(s1), t(s2)),
                   JointSpec(f"P{i}", "prismatic", f"lower{i}", f"upper{i}", t((a + b) / 2), t(d)),
                   JointSpec(f"UB{i}", "universal", f"upper{i}", "platform", t(b), t(s2), t(s1))]
    exp = expect(6, 2, 15, 3, 4, 0, 1, (3, 0)) if singular else expect(6, 2, 15, 3, 3, 0, 0)
    default = "tsai_3upu_base_plane" if singular else "tsai_3upu"
    return MechanismSpec(name or default, tuple(links), tuple(joints), (exp,) if centre is None else ())


def kelvin(lumped: bool):
    centres = [np.array([math.cos(math.radians(a)), math.sin(math.radians(a)), 0]) for a in (0, 120, 240)]
    g = (centres[0] - centres[1]) / np.linalg.norm(centres[0] - centres[1])
    joints = []
    if lumped:
        joints = [JointSpec("trihedral", "spherical", "ground", "platform", t(centres[0])),
                  JointSpec("vee", "sphere_cylinder", "ground", "platform", t(centres[1]), t(g)),
                  JointSpec("flat", "point_contact", "ground", "platform", t(centres[2] - 0.1 * np.array(Z)), Z)]
        exp = expect(6, 2, 12, 0, 0, 0, 0)
    else:
        s = math.sqrt(0.5)
        normals = [(0, np.array([-s * math.cos(math.radians(p)), -s * math.sin(math.radians(p)), s]))
                   for p in (0, 120, 240)]
        side = np.cross(Z, g)
        normals += [(1, s * side + s * np.array(Z)), (1, -s * side + s * np.array(Z)), (2, np.array(Z, float))]
        for k, (ball, n) in enumerate(normals):
            joints.append(JointSpec(f"contact{k}", "point_contact", "ground", "platform",
                                    t(centres[ball] - 0.1 * n), t(n)))
        exp = expect(6, 5, 30, 0, 0, 0, 0)
    return MechanismSpec("kelvin_lumped" if lumped else "kelvin_six_contacts", ("ground", "platform"),
                         tuple(joints), (exp,))


def shaft(kind: str, count: int):
    if kind == "spherical_sc":
        joints = (JointSpec("bearing0", "spherical", "ground", "shaft", (0, 0, 0)),
                  JointSpec("bearing1", "sphere_cylinder", "ground", "shaft", (1, 0, 0), X))
        return MechanismSpec("shaft_s_sc", ("ground", "shaft"), joints, (expect(6, 1, 7, 1, 1, 0, 0),))
    joints = tuple(JointSpec(f"bearing{i}", kind, "ground", "shaft", (float(i), 0, 0), X) for i in range(count))
    f = count * (1 if kind == "revolute" else 2)
    m = 6 * (2 - count - 1) + f
    net = 1 if kind == "revolute" else 2
    redundant = 6 * (count - 1) - (f - net)
    tag = "r" if kind == "revolute" else "c"
    return MechanismSpec(f"shaft_{count}{tag}", ("ground", "shaft"), joints,
                         (expect(6, count - 1, f, m, net, 0, redundant),))


def table(friction: bool):
    feet = [(sx, sy) for sx in (1, -1) for sy in (0.6, -0.6)]
    kind = "spherical" if friction else "point_contact"
    joints = tuple(JointSpec(f"foot{i}", kind, "ground", "top", (float(x), float(y), 0.0), Z)
                   for i, (x, y) in enumerate(feet))
    exp = expect(6, 3, 12, -6, 0, 0, 6) if friction else expect(6, 3, 20, 2, 3, 0, 1)
    return MechanismSpec("table_friction_feet" if friction else "table_point_feet", ("ground", "top"), joints, (exp,))


def quadruped():
    links, joints = ["ground", "trunk"], []
    for sx in (1, -1):
        for sy in (1, -1):
            leg = f"{'F' if sx > 0 else 'H'}{'L' if sy > 0 else 'R'}"
            links += [f"{leg}_hip", f"{leg}_thigh", f"{leg}_shank"]
            joints += [
                JointSpec(f"{leg}_HAA", "revolute", "trunk", f"{leg}_hip", (0.4 * sx, 0.2 * sy, 0.5), X),
                JointSpec(f"{leg}_HFE", "revolute", f"{leg}_hip", f"{leg}_thigh", (0.4 * sx, 0.25 * sy, 0.5),
                          (0, 1, 0)),
                JointSpec(f"{leg}_KFE", "revolute", f"{leg}_thigh", f"{leg}_shank",
                          (0.4 * sx + 0.08, 0.25 * sy, 0.25), (0, 1, 0)),
                JointSpec(f"{leg}_foot", "spherical", f"{leg}_shank", "ground", (0.4 * sx - 0.02, 0.25 * sy, 0.0)),
            ]
    return MechanismSpec("quadruped_point_feet", tuple(links), tuple(joints), (expect(6, 3, 24, 6, 6, 0, 0),))


def humanoid():
    links, joints = ["ground", "pelvis"], []
    for sy, side in ((1, "L"), (-1, "R")):
        names = [f"{side}_hip_yaw_link", f"{side}_hip_roll_link", f"{side}_thigh", f"{side}_shank",
                 f"{side}_ankle_link", f"{side}_foot"]
        links += names
        hip, knee, ankle = (0, 0.1 * sy, 0.9), (0.04, 0.1 * sy, 0.5), (0, 0.1 * sy, 0.1)
        chain = ["pelvis", *names]
        specs = [(f"{side}_hip_yaw", hip, Z), (f"{side}_hip_roll", hip, X), (f"{side}_hip_pitch", hip, (0, 1, 0)),
                 (f"{side}_knee", knee, (0, 1, 0)), (f"{side}_ankle_pitch", ankle, (0, 1, 0)),
                 (f"{side}_ankle_roll", ankle, X)]
        for k, (name, pos, axis) in enumerate(specs):
            joints.append(JointSpec(name, "revolute", chain[k], chain[k + 1], t(pos), t(axis)))
        joints.append(JointSpec(f"{side}_sole", "fixed", f"{side}_foot", "ground", (0, 0.1 * sy, 0.0)))
    return MechanismSpec("humanoid_double_support", tuple(links), tuple(joints), (expect(6, 1, 12, 6, 6, 0, 0),))


def all_specs() -> list[MechanismSpec]:
    """Every reference mechanism."""
    return [
        four_bar(), slider_crank("rrrp"), slider_crank("rsrc"), rssr(), parallelogram(False), parallelogram(True),
        bennett(), five_bar(), watt(), rrr3(), delta(), gough_stewart(), tsai(False), tsai(True), kelvin(False),
        kelvin(True), shaft("revolute", 3), shaft("revolute", 2), shaft("spherical_sc", 2), shaft("cylindrical", 3),
        table(False), table(True), quadruped(), humanoid(), gough_stewart_sps(),
    ]


def main() -> None:
    for spec in all_specs():
        (HERE / f"{spec.name}.urdf").write_text(to_urdfplus(spec))
        print(spec.name)


if __name__ == "__main__":
    main()
