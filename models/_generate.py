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
    """R–S–S–R (Hunt 1978). n 4, j 4, l 1, F 1+3+3+1 = 8, M = 6(4−4−1)+8 = 2; F_N 2 (the crank's
    motion and the coupler's spin), C_N = 6 − (8 − 2) = 0. idle 1: the coupler, jointed to
    crank and rocker (two links), turns about the line S1–S2 with everything else still;
    mobility 1."""
    joints = (JointSpec("R1", "revolute", "ground", "crank", (0, 0, 0), Z),
              JointSpec("S1", "spherical", "crank", "coupler", (1, 0, 0)),
              JointSpec("S2", "spherical", "coupler", "rocker", (4, 1.2, 2)),
              JointSpec("R2", "revolute", "rocker", "ground", (4, 0, 2), X))
    return MechanismSpec("rssr", ("ground", "crank", "coupler", "rocker"), joints,
                         (expect(6, 1, 8, 2, 2, 1, 0),))


def rssp():
    """R–S–S–P spatial slider-crank: crank R_z at O, crank pin S1 at A, coupler of length 3, S2 at
    the slider B, slider P along x on the offset line y = 0.4, z = 0.9.

    Spanning tree from the ground: R (ground–crank), P (slider–ground), S1 (crank–coupler);
    S2 (coupler–slider) is the spherical loop. The writer puts the tree S1 in the file as three
    revolutes (S1_rx, S1_ry, S1_rz) through the massless, geometry-free links ``S1__0`` and
    ``S1__1``; their axes meet at A and are independent, so ``urdf_ext`` folds them back into
    one spherical joint (``_fold.classify`` → ``spherical``): the file is one that it folds.

    Counts: n 4, j 4, l 1, F = 1 + 3 + 3 + 1 = 8, M = 6(4 − 4 − 1) + 8 = 2. The two S's span
    the five twists reciprocal to the force along AB; R adds the sixth (its axis does not meet
    AB) and so does P (x is not ⊥ AB), so m = 6, F_N = 2, C_N = 6 − 6 = 0. idle 1: the coupler
    (jointed to crank and slider) turns about AB with everything else still; mobility 1, the
    crank. No other group: the crank's R axis misses A, the slider's P allows no rotation.
    """
    a = np.array([0.5, math.sqrt(3) / 2, 0.0])
    offset = np.array([0.0, 0.4, 0.9])
    dy, dz = offset[1] - a[1], offset[2] - a[2]
    b = np.array([a[0] + math.sqrt(9.0 - dy**2 - dz**2), offset[1], offset[2]])
    assert abs(np.linalg.norm(b - a) - 3.0) < 1e-12
    joints = (JointSpec("R", "revolute", "ground", "crank", (0, 0, 0), Z),
              JointSpec("S1", "spherical", "crank", "coupler", t(a)),
              JointSpec("S2", "spherical", "coupler", "slider", t(b)),
              JointSpec("P", "prismatic", "slider", "ground", t(b), X))
    return MechanismSpec("rssp", ("ground", "crank", "coupler", "slider"), joints, (expect(6, 1, 8, 2, 2, 1, 0),))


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
    """Delta (Clavel) with 4S parallelograms: each forearm two rods, a spherical joint at each of
    the four corners (this is the issue's "Delta with 4S parallelograms"; no second file).

    Spanning tree from the ground: A_i (ground–arm_i), E_ia/E_ib (arm_i–rods) and B0a
    (rod0a–platform) are tree joints, the five other B's spherical loops.
    Counts: n = 2 + 3·3 = 11, j = 3 + 12 = 15, l = 5, F = 3 + 12·3 = 39,
    M = 6(11 − 15 − 1) + 39 = 9. Generic: the platform translates (3) and each of the six rods
    turns about its own axis E–B with everything else still (each rod is jointed to its arm and
    to the platform: idle), so F_N = 9 = M, m = 30 = 6l, C_N = 0; idle 6, mobility 3.
    """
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


def srs_legs():
    """A platform on six S–R–S legs, on the 6-UPS base and platform points.

    Leg i: thigh on a base S at b, shank on a platform S at p, joined at the knee
    K = (b + p)/2 + 0.3 n by a revolute about e = d × n (n = unit(z × d), d = unit(p − b)): the
    knee axis is normal to the leg's plane (b, K, p). Tree as the 6-SPS: base S's, knees and
    leg 0's platform S; platform S of legs 1–5 are loops.

    Counts: n = 14, j = 18, l = 5, F = 6·(3 + 1 + 3) = 42, M = 6(14 − 18 − 1) + 42 = 12. The knee
    only changes the distance |p − b|, so the platform keeps 6 freedoms; each leg's two links
    turn together, knee still, about the line b–p through its two S centres, jointed to the
    ground and the platform: one idle freedom per leg. F_N = 12, C_N = 30 − 30 = 0, idle 6,
    mobility 6.

    When is the S–S spin the only idle motion of an S–R–S leg, and when is it idle at all? It
    always exists: with the R still the leg is one rigid group jointed to two links, and a
    rotation about the line through both S centres is allowed by both. It is the only one
    unless the knee axis passes through an S centre (that link alone can then spin about the
    knee axis: a second idle freedom) or meets the line b–p (straight or folded leg, or a knee
    axis in the leg's plane: the knee then moves at first order with the platform still, a
    singular leg). Here the knee axis is at distance 0.3 from line b–p and misses both centres.
    """
    rot, tr = _gough_stewart_pose(None, None)
    links, joints = ["ground", "platform"], []
    for i, (b, p, d) in enumerate(_gough_stewart_points(rot, tr)):
        n = np.cross(Z, d)
        n /= np.linalg.norm(n)
        knee = (b + p) / 2 + 0.3 * n
        links += [f"thigh{i}", f"shank{i}"]
        joints += [JointSpec(f"SB{i}", "spherical", "ground", f"thigh{i}", t(b)),
                   JointSpec(f"R{i}", "revolute", f"thigh{i}", f"shank{i}", t(knee), t(np.cross(d, n))),
                   JointSpec(f"S{i}", "spherical", f"shank{i}", "platform", t(p))]
    return MechanismSpec("srs_legs", tuple(links), tuple(joints), (expect(6, 5, 42, 12, 12, 6, 0),))


def hooke_skew():
    """Hooke's coupling with a skewed cross: shafts on revolutes about a = x and b (30° from a in
    the xy plane) through O, joined by a universal loop whose axes u1 = z (fixed in yoke 1, ⊥ a)
    and u2 ⊥ b (fixed in yoke 2) make 75°, not 90°: u2 = cos 75° z + sin 75° (z × b).

    Spanning tree: both shaft revolutes; the universal is the loop (``<axis>`` u1, ``<axis2>``
    u2 in the loop frame). A spherical four-bar (every axis through O): n 3, j 3, l 1,
    F = 1 + 2 + 1 = 4, M = 6(3 − 3 − 1) + 4 = −2. The four rotation axes span R³, so m = 3,
    F_N = 1 (the shafts turn together), C_N = 6 − 3 = 3 (the three force components at O).
    idle 0: a yoke alone would need its shaft axis in the span of the cross axes (x ∉ span(z, u2),
    b ∉ span(z, u2)); the two yokes together are jointed to the ground only (an output).
    mobility 1.
    """
    a = np.array(X)
    b = np.array([math.cos(math.radians(30)), math.sin(math.radians(30)), 0.0])
    u1 = np.array(Z)
    u2 = math.cos(math.radians(75)) * u1 + math.sin(math.radians(75)) * np.cross(u1, b)
    joints = (JointSpec("Ra", "revolute", "ground", "yoke1", (0, 0, 0), t(a)),
              JointSpec("U", "universal", "yoke1", "yoke2", (0, 0, 0), t(u1), t(u2)),
              JointSpec("Rb", "revolute", "yoke2", "ground", (0, 0, 0), t(b)))
    return MechanismSpec("hooke_skew", ("ground", "yoke1", "yoke2"), joints, (expect(6, 1, 4, -2, 1, 0, 3),))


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


def kinematic_coupling_parallel_vees():
    """Three balls (radius 0.1, centres on the unit circle at 0/120/240°) each in a vee, all
    three vees parallel to x: six point contacts with normals (0, ±√½, √½) through the centres.

    n 2, j 6, l 5, F = 6·5 = 30, M = 6(2 − 6 − 1) + 30 = 0. Every normal is ⊥ x, so the body
    slides along x. Contact wrenches: per ball, the sum of its pair is (f_z = 1, m_x = c_y,
    m_y = −c_x) and the difference (f_y = 1, m_z = c_x); three non-collinear centres give rank 3
    for the first kind, but the second lives in the 2-D (f_y, m_z) space: rank 2. a = 5 of C = 6,
    C_N = 1 (a self-stress of the three vees' lateral forces); F_N = 30 − (30 − 1) = 1: the
    slide. idle 0 (one body jointed to the ground only), mobility 1.
    """
    centres = [np.array([math.cos(math.radians(a)), math.sin(math.radians(a)), 0]) for a in (0, 120, 240)]
    s = math.sqrt(0.5)
    joints = []
    for k, c in enumerate(centres):
        for side, sign in (("l", 1.0), ("r", -1.0)):
            n = np.array([0.0, sign * s, s])
            joints.append(JointSpec(f"vee{k}{side}", "point_contact", "ground", "platform", t(c - 0.1 * n), t(n)))
    return MechanismSpec("kinematic_coupling_parallel_vees", ("ground", "platform"), tuple(joints),
                         (expect(6, 5, 30, 0, 1, 0, 1),))


def shaft(kind: str, count: int):
    if kind == "spherical_sc":
        joints = (JointSpec("bearing0", "spherical", "ground", "shaft", (0, 0, 0)),
                  JointSpec("bearing1", "sphere_cylinder", "ground", "shaft", (1, 0, 0), X))
        return MechanismSpec("shaft_s_sc", ("ground", "shaft"), joints, (expect(6, 1, 7, 1, 1, 0, 0),))
    if kind == "spherical":
        # S bearings at x = 0, 1(, 2). The shaft's twist must be a rotation about every centre:
        # only the turn about x, so F_N = 1 (each S's rates follow uniquely). F = 3·count,
        # l = count − 1, m = F − 1, C_N = 6l − m: 2S → 6 − 5 = 1 (the axial force between the
        # balls), 3S → 12 − 8 = 4 (action side: C = 9, forces through points of the x axis span
        # 5). idle 0: the shaft is jointed to the ground only, its turn is mobility 1.
        joints = tuple(JointSpec(f"bearing{i}", "spherical", "ground", "shaft", (float(i), 0, 0))
                       for i in range(count))
        f = 3 * count
        return MechanismSpec(f"shaft_{count}s", ("ground", "shaft"), joints,
                             (expect(6, count - 1, f, 6 * (2 - count - 1) + f, 1, 0, 6 * (count - 1) - (f - 1)),))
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


def stool():
    """Three-legged stool (one rigid seat) on three frictionless point contacts, normal z, feet at
    radius 0.5 at 90/210/330°. n 2, j 3, l 2, F = 15, M = 6(2 − 3 − 1) + 15 = 3. Three normal
    constraints at non-collinear feet leave the seat x, y slides and the z spin: F_N = 3,
    m = 12 = 6l, C_N = 0. idle 0 (the seat is jointed to the ground only: its motion is
    output), mobility 3."""
    joints = tuple(JointSpec(f"foot{i}", "point_contact", "ground", "seat",
                             (0.5 * math.cos(math.radians(a)), 0.5 * math.sin(math.radians(a)), 0.0), Z)
                   for i, a in enumerate((90, 210, 330)))
    return MechanismSpec("stool_point_feet", ("ground", "seat"), joints, (expect(6, 2, 15, 3, 3, 0, 0),))


def human_shoulder():
    """A human arm whose hand holds a fixed handle; the upper arm sits between two coaxial
    revolutes, as in example-robot-data's ``human`` model (its shoulder's last revolute turns
    about the humerus, coaxial with the next revolute down the arm).

    Shoulder S at O (in the tree: three revolutes x, y, z through massless links, folded back
    into S; the last, z, is fixed in the upper arm and runs along the humerus O–E,
    E = (0, 0, −0.3)); humeral rotation R_z at E (upper arm–sleeve), coaxial with it; elbow
    flexion R_x at E (sleeve–forearm; the loop joint); the hand grips the ground at
    W = E + (0, 0.25, 0.1) by a spherical joint.

    Counts: n 4, j 4, l 1, F = 3 + 1 + 1 + 3 = 8, M = 6(4 − 4 − 1) + 8 = 2. S(O) and S(W) span
    the five twists reciprocal to the force along OW; the elbow axis (x through E) misses line
    OW, so m = 6, F_N = 2, C_N = 0. idle 1: the upper arm, jointed to the ground and the sleeve,
    turns about O–E (the shoulder's z and the humeral R) with everything else still. The other
    freedom is the whole arm turning about the line shoulder–hand O–W: that group is jointed
    to the ground only, so it is mobility (1). No other group: the sleeve's two axes differ,
    the forearm's elbow axis misses W, the sleeve + forearm's humeral axis misses W.
    """
    e = np.array([0.0, 0.0, -0.3])
    w = e + np.array([0.0, 0.25, 0.1])
    joints = (JointSpec("shoulder", "spherical", "ground", "upperarm", (0, 0, 0)),
              JointSpec("humeral", "revolute", "upperarm", "sleeve", t(e), Z),
              JointSpec("elbow", "revolute", "sleeve", "forearm", t(e), X),
              JointSpec("grip", "spherical", "forearm", "ground", t(w)))
    return MechanismSpec("human_shoulder", ("ground", "upperarm", "sleeve", "forearm"), joints,
                         (expect(6, 1, 8, 2, 2, 1, 0),))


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
    """Humanoid in double support: two 6R legs from a pelvis, both soles welded to the ground.

    n = 2 + 12 = 14, j = 12 + 2 = 14, l = 1, F = 12, M = 6(14 − 14 − 1) + 12 = 6; the pelvis keeps
    its 6 freedoms: F_N = 6, m = 6, C_N = 0.

    Idle: none. In this symmetric stance the two legs' pitch axes are coaxial in pairs (hip
    pitch on the line y through (0, 0, 0.9), knee on y through (0.04, 0, 0.5), ankle on y
    through (0, 0, 0.1)), so the pelvis with both hip yaw and roll links could turn about the
    hip-pitch line with everything else still. That motion exists only because the pose lines
    the axes up: a leg yawed or rolled separates the lines (rule (d)), so it is not an idle
    freedom, and it adds nothing to F_N here (the pelvis's 6 freedoms already include it):
    the pose is not singular, idle 0, mobility 6.
    """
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
    return MechanismSpec("humanoid_double_support", tuple(links), tuple(joints),
                         (expect(6, 1, 12, 6, 6, 0, 0),))


def four_bar_chain(n: int) -> MechanismSpec:
    """``n`` planar four-bars, each mounted on the crank of the previous (the first on the
    ground): the benchmark and big-model chain. Write it with the rocker pins ``B{k}`` as
    the loops (``chords=four_bar_chain_chords(n)``)."""
    links, joints = ["ground"], []
    base = "ground"
    for k in range(n):
        x = 5.0 * k
        o, a, b, d = ((x, 0.0, 0.0), (x + 0.75, 1.299038105676658, 0.0),
                      (x + 4.381675632008827, 2.9756215673251636, 0.0), (x + 4.0, 0.0, 0.0))
        crank, coupler, rocker = f"crank{k}", f"coupler{k}", f"rocker{k}"
        links += [crank, coupler, rocker]
        joints += [JointSpec(f"O{k}", "revolute", base, crank, o, Z),
                   JointSpec(f"A{k}", "revolute", crank, coupler, a, Z),
                   JointSpec(f"B{k}", "revolute", coupler, rocker, b, Z),
                   JointSpec(f"D{k}", "revolute", rocker, base, d, Z)]
        base = crank
    return MechanismSpec(f"four_bar_chain_{n}", tuple(links), tuple(joints))


def four_bar_chain_chords(n: int) -> tuple[str, ...]:
    """The loop joints of :func:`four_bar_chain`: every rocker pin."""
    return tuple(f"B{k}" for k in range(n))


def all_specs() -> list[MechanismSpec]:
    """Every reference mechanism."""
    return [
        four_bar(), slider_crank("rrrp"), slider_crank("rsrc"), rssr(), parallelogram(False), parallelogram(True),
        bennett(), five_bar(), watt(), rrr3(), delta(), gough_stewart(), tsai(False), tsai(True), kelvin(False),
        kelvin(True), shaft("revolute", 3), shaft("revolute", 2), shaft("spherical_sc", 2), shaft("cylindrical", 3),
        table(False), table(True), quadruped(), humanoid(), gough_stewart_sps(), rssp(), srs_legs(),
        shaft("spherical", 2), shaft("spherical", 3), stool(), kinematic_coupling_parallel_vees(), human_shoulder(),
        hooke_skew(),
    ]


def main() -> None:
    for spec in all_specs():
        (HERE / f"{spec.name}.urdf").write_text(to_urdfplus(spec))
        print(spec.name)


if __name__ == "__main__":
    main()
