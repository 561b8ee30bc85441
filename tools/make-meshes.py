#!/usr/bin/env python3
"""Makes the triangle meshes shipped in scenes/meshes/ as Wavefront OBJ files.

    tools/make-meshes.py [OUT_DIR]      (default: scenes/meshes under the repository root,
                                         found from this script's own path)

Writes box.obj, lifebuoy.obj, lighthouse.obj and boat_hull.obj. Metres, z up, each mesh centred
at the origin in x and y. A file holds one leading `#` line (the command that made it, what the
mesh is, its sizes), then `v x y z` lines ('%.6f') and `f a b c` lines (1-based indices), and
nothing else; the output is the same bytes on every run.

Every mesh is checked before anything is written, on the coordinates as they are written
(rounded to 6 decimals): every vertex used and no two alike (shared vertices are welded: seams
and poles reuse vertices), no triangle of zero area, every directed edge used exactly once and
its reverse exactly once (so the surface is closed, each undirected edge shared by exactly two
triangles, and consistently oriented: counter-clockwise seen from outside), and a positive
enclosed volume. A failed check exits 1 naming the mesh and the first bad edge (or triangle,
or vertex), and no file is written.

One line per file is printed: vertex and triangle counts, the enclosed volume (signed, from the
divergence theorem: the sum over triangles of a . (b x c) / 6) and the surface area. For the box,
the torus and the lighthouse the analytic volume is printed beside it, and for the two solids of
revolution also the volume of the polygonal solid itself: every quad of these meshes is a planar
trapezoid between two rings of N vertices, so the mesh is exactly the revolved profile with
regular N-gon cross-sections, whose volume is the analytic one times N sin(2 pi / N) / (2 pi)
(and, for the torus, the 16-gon tube profile times its own such factor).
"""
import argparse
import math
import os
import sys

FMT = "%.6f"
COMMAND = "tools/make-meshes.py"
DEGENERATE_AREA = 1e-10  # m^2; the smallest real triangle here is about 1e-4 m^2


def clean(x):
    """x as it will be written: rounded to 6 decimals, -0.0 made 0.0."""
    return round(x, 6) + 0.0


class Mesh:
    def __init__(self, name):
        self.name = name
        self.what = ""
        self.verts = []
        self.tris = []

    def vert(self, x, y, z):
        self.verts.append((clean(x), clean(y), clean(z)))
        return len(self.verts) - 1

    def tri(self, a, b, c):
        self.tris.append((a, b, c))

    def quad(self, a, b, c, d):
        """A quad a b c d, counter-clockwise from outside. A corner repeated next to itself (a
        pole, a pointed end) is dropped: the quad becomes one triangle."""
        corners = []
        for v in (a, b, c, d):
            if not corners or corners[-1] != v:
                corners.append(v)
        if len(corners) > 1 and corners[0] == corners[-1]:
            corners.pop()
        if len(corners) == 4:
            self.tri(corners[0], corners[1], corners[2])
            self.tri(corners[0], corners[2], corners[3])
        elif len(corners) == 3:
            self.tri(*corners)


# ---- geometry ----

def sub(p, q):
    return (p[0] - q[0], p[1] - q[1], p[2] - q[2])


def cross(p, q):
    return (p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2], p[0] * q[1] - p[1] * q[0])


def dot(p, q):
    return p[0] * q[0] + p[1] * q[1] + p[2] * q[2]


def tri_area(mesh, t):
    a, b, c = (mesh.verts[i] for i in t)
    n = cross(sub(b, a), sub(c, a))
    return 0.5 * math.sqrt(dot(n, n))


def volume(mesh):
    return sum(dot(mesh.verts[a], cross(mesh.verts[b], mesh.verts[c])) for a, b, c in mesh.tris) / 6.0


def area(mesh):
    return sum(tri_area(mesh, t) for t in mesh.tris)


def bbox(mesh):
    lo = tuple(min(v[i] for v in mesh.verts) for i in range(3))
    hi = tuple(max(v[i] for v in mesh.verts) for i in range(3))
    return lo, hi


def polygon_factor(n):
    """Area of the regular n-gon inscribed in a circle, over the circle's area."""
    return n * math.sin(2.0 * math.pi / n) / (2.0 * math.pi)


# ---- the check ----

def check(mesh):
    """None if the mesh is closed, oriented, welded and non-degenerate with positive volume;
    else a message naming the first offence (1-based vertex numbers, as in the file)."""
    nv = len(mesh.verts)
    if not mesh.tris:
        return "no triangles"
    used = [False] * nv
    for k, t in enumerate(mesh.tris):
        if len(set(t)) != 3 or min(t) < 0 or max(t) >= nv:
            return "triangle %d has bad corners %s" % (k + 1, " ".join(str(i + 1) for i in t))
        for i in t:
            used[i] = True
    if not all(used):
        return "vertex %d is used by no triangle" % (used.index(False) + 1)
    seen = {}
    for i, v in enumerate(mesh.verts):
        key = tuple(FMT % c for c in v)
        if key in seen:
            return "vertices %d and %d are the same point (%s), not welded" % (
                seen[key] + 1, i + 1, " ".join(key))
        seen[key] = i
    for k, t in enumerate(mesh.tris):
        if tri_area(mesh, t) <= DEGENERATE_AREA:
            return "triangle %d (vertices %d %d %d, first edge %d-%d) is degenerate (area %.3g m^2)" % (
                k + 1, t[0] + 1, t[1] + 1, t[2] + 1, t[0] + 1, t[1] + 1, tri_area(mesh, t))
    count = {}
    for a, b, c in mesh.tris:
        for e in ((a, b), (b, c), (c, a)):
            count[e] = count.get(e, 0) + 1
    for a, b, c in mesh.tris:
        for p, q in ((a, b), (b, c), (c, a)):
            here, back = count[(p, q)], count.get((q, p), 0)
            if here != 1:
                return "edge %d-%d is used %d times in the same direction (not consistently " \
                       "oriented, or more than two triangles on an edge)" % (p + 1, q + 1, here)
            if back != 1:
                return "edge %d-%d is used %d times in the opposite direction (%s)" % (
                    p + 1, q + 1, back, "open: a boundary edge" if back == 0 else "not manifold")
    vol = volume(mesh)
    if not vol > 0.0:
        return "enclosed volume %.6f m^3 is not positive (normals point inward)" % vol
    return None


# ---- the meshes ----

def make_box():
    m = Mesh("box.obj")
    m.what = "unit cube [-0.5,0.5]^2 x [0,1] m"
    v = [m.vert(x, y, z) for z in (0.0, 1.0) for y in (-0.5, 0.5) for x in (-0.5, 0.5)]
    # v[i]: x = bit 0, y = bit 1, z = bit 2 (0 = low, 1 = high)
    for a, b, c, d in ((0, 2, 3, 1),   # bottom, z = 0, normal -z
                       (4, 5, 7, 6),   # top, z = 1, normal +z
                       (0, 1, 5, 4),   # y = -0.5, normal -y
                       (2, 6, 7, 3),   # y = +0.5, normal +y
                       (0, 4, 6, 2),   # x = -0.5, normal -x
                       (1, 3, 7, 5)):  # x = +0.5, normal +x
        m.quad(v[a], v[b], v[c], v[d])
    return m, 1.0, None


def revolve(mesh, profile, n, closed=False):
    """Revolves a profile of (r, z) points around the z axis with n segments. A point with
    r = 0 is a pole (one vertex); the others are rings of n vertices at angles 2 pi j / n.
    The profile runs so that, turning counter-clockwise about +z, the surface faces outward:
    up the outer wall, inward across a top, outward across a bottom. closed: the profile is a
    loop (its last point joins its first)."""
    rings = []
    for r, z in profile:
        if r == 0.0:
            rings.append([mesh.vert(0.0, 0.0, z)] * n)
        else:
            rings.append([mesh.vert(r * math.cos(2.0 * math.pi * j / n),
                                    r * math.sin(2.0 * math.pi * j / n), z) for j in range(n)])
    pairs = len(rings) if closed else len(rings) - 1
    for i in range(pairs):
        lo, hi = rings[i], rings[(i + 1) % len(rings)]
        for j in range(n):
            k = (j + 1) % n
            mesh.quad(lo[j], lo[k], hi[k], hi[j])


def make_lifebuoy():
    R, r, n_ring, n_tube = 0.25, 0.07, 48, 16
    m = Mesh("lifebuoy.obj")
    m.what = "torus, axis z, major radius %g m, tube radius %g m, %d x %d segments" % (
        R, r, n_ring, n_tube)
    tube = [(R + r * math.cos(2.0 * math.pi * k / n_tube), r * math.sin(2.0 * math.pi * k / n_tube))
            for k in range(n_tube)]
    revolve(m, tube, n_ring, closed=True)
    analytic = 2.0 * math.pi ** 2 * R * r * r
    return m, analytic, analytic * polygon_factor(n_ring) * polygon_factor(n_tube)


def frustum(r0, r1, h):
    return math.pi * h * (r0 * r0 + r0 * r1 + r1 * r1) / 3.0


def make_lighthouse():
    n = 32
    m = Mesh("lighthouse.obj")
    m.what = ("tower: frustum r 0.30-0.22 m z 0-1.6, gallery r 0.30 z 1.6-1.66, lantern r 0.16 "
              "z 1.66-1.9, cone roof r 0.19 z 1.9-2.05, %d segments" % n)
    profile = [(0.0, 0.0),                  # bottom cap centre
               (0.30, 0.0), (0.22, 1.6),    # tower (frustum)
               (0.30, 1.6), (0.30, 1.66),   # gallery: underside annulus, rim
               (0.16, 1.66), (0.16, 1.9),   # gallery top annulus, lantern wall
               (0.19, 1.9),                 # roof eave (downward annulus)
               (0.0, 2.05)]                 # roof apex
    revolve(m, profile, n)
    analytic = (frustum(0.30, 0.22, 1.6) + frustum(0.30, 0.30, 0.06) + frustum(0.16, 0.16, 0.24)
                + frustum(0.19, 0.0, 0.15))
    return m, analytic, analytic * polygon_factor(n)


HULL_LENGTH, HULL_HALF_WIDTH, HULL_DEPTH = 1.2, 0.225, 0.25
HULL_STATIONS, HULL_POINTS = 24, 13  # 13 points: one on the keel (y = 0), 6 either side
BOW_SHARE = 0.3  # the blunt bow's half-width as a share of the beam's: thicker than 2r of the shipped scenes


def hull_station(t):
    """At t = 0 (transom, x = -0.6) .. 1 (bow, x = +0.6): half-width, keel height, V-ness."""
    if t <= 0.35:
        f = 1.0 - 0.2 * ((0.35 - t) / 0.35) ** 2       # transom 0.8 of full width
    elif t < 0.55:
        f = 1.0
    else:
        f = max(BOW_SHARE, 1.0 - ((t - 0.55) / 0.45) ** 2)  # a blunt bow
    if t < 0.2:
        keel = 0.03 * ((0.2 - t) / 0.2) ** 2             # slight rise to the transom
    elif t <= 0.6:
        keel = 0.0
    else:
        keel = 0.10 * ((t - 0.6) / 0.4) ** 2             # rocker toward the bow
    v_ness = 0.15 + 0.35 * t                             # round U aft, a little V forward
    return HULL_HALF_WIDTH * f, keel, v_ness


def hull_point(x, half_width, keel, v_ness, k):
    """Point k (0: port deck edge, y > 0; 12: starboard deck edge) of a section: a blend of a
    half-ellipse (U) and a V, below the deck z = HULL_DEPTH."""
    phi = math.pi / 2.0 - math.pi * k / (HULL_POINTS - 1)
    s, c = math.sin(phi), max(0.0, math.cos(phi))
    depth = HULL_DEPTH - keel
    z = HULL_DEPTH - depth * ((1.0 - v_ness) * c + v_ness * (1.0 - abs(s)))
    return x, half_width * s, z


def make_boat_hull():
    m = Mesh("boat_hull.obj")
    m.what = ("boat hull, %d stations x %d points, blunt bow at +x (%g of the beam), flat transom at -x, "
              "flat deck at z = %g" % (HULL_STATIONS, HULL_POINTS, BOW_SHARE, HULL_DEPTH))
    last = HULL_POINTS - 1
    stations = []
    for i in range(HULL_STATIONS):
        t = i / (HULL_STATIONS - 1)
        x = -HULL_LENGTH / 2.0 + HULL_LENGTH * t
        hw, keel, v_ness = hull_station(t)
        stations.append([m.vert(*hull_point(x, hw, keel, v_ness, k)) for k in range(HULL_POINTS)])
    for i in range(HULL_STATIONS - 1):
        a, b = stations[i], stations[i + 1]
        for k in range(last):                    # the hull skin, port to starboard
            m.quad(a[k], b[k], b[k + 1], a[k + 1])
        m.quad(a[0], a[last], b[last], b[0])     # the deck
    # the transom and the blunt bow: each a fan around a centre vertex (the sections are convex,
    # so these are star-shaped); the bow's faces +x, so its fan runs the other way
    for t, forward in ((0.0, False), (1.0, True)):
        section = stations[-1] if forward else stations[0]
        _, keel, _ = hull_station(t)
        x = HULL_LENGTH / 2.0 if forward else -HULL_LENGTH / 2.0
        centre = m.vert(x, 0.0, (keel + HULL_DEPTH) / 2.0)
        ring = [(section[k], section[(k + 1) % HULL_POINTS]) for k in range(HULL_POINTS)]
        for p, q in ring:
            if forward:
                m.tri(centre, q, p)
            else:
                m.tri(centre, p, q)
    return m, None, None


# ---- output ----

def obj_text(mesh):
    lo, hi = bbox(mesh)
    lines = ["# made by %s: %s; %d vertices, %d triangles; bounds x %s..%s y %s..%s z %s..%s m" % (
        COMMAND, mesh.what, len(mesh.verts), len(mesh.tris),
        FMT % lo[0], FMT % hi[0], FMT % lo[1], FMT % hi[1], FMT % lo[2], FMT % hi[2])]
    lines += ["v %s %s %s" % tuple(FMT % c for c in v) for v in mesh.verts]
    lines += ["f %d %d %d" % (a + 1, b + 1, c + 1) for a, b, c in mesh.tris]
    return "\n".join(lines) + "\n"


def report(mesh, analytic, polygonal):
    line = "%-15s %5d vertices %5d triangles  volume %s m^3" % (
        mesh.name, len(mesh.verts), len(mesh.tris), FMT % volume(mesh))
    if analytic is not None:
        line += " (analytic %s" % (FMT % analytic)
        if polygonal is not None:
            line += ", polygonal %s" % (FMT % polygonal)
        line += ", ratio %.4f)" % (volume(mesh) / analytic)
    return line + "  area %s m^2" % (FMT % area(mesh))


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap = argparse.ArgumentParser(description="Writes the OBJ meshes of scenes/meshes/.")
    ap.add_argument("out_dir", nargs="?", default=os.path.join(root, "scenes", "meshes"),
                    help="output folder (default: scenes/meshes under the repository root)")
    args = ap.parse_args()
    built = [make_box(), make_lifebuoy(), make_lighthouse(), make_boat_hull()]
    for mesh, _, _ in built:
        bad = check(mesh)
        if bad:
            print("make-meshes.py: %s: %s" % (mesh.name, bad), file=sys.stderr)
            return 1
    os.makedirs(args.out_dir, exist_ok=True)
    for mesh, analytic, polygonal in built:
        with open(os.path.join(args.out_dir, mesh.name), "w", newline="\n") as f:
            f.write(obj_text(mesh))
        print(report(mesh, analytic, polygonal))
    return 0


if __name__ == "__main__":
    sys.exit(main())
