# The 3D tension specimen of issue 34: a bonded random dense packing of spheres in a prism,
# generated once by YADE's own packing tool and exported as plain text.
#
#   yade -n -j1 -x hosts/specimen3d/generate.py [OUT.txt [SCALE]]
#
# OUT.txt defaults to hosts/specimen3d/specimen.txt; SCALE (default 1) multiplies the prism's three
# sides, not the radii (SCALE 0.5: a specimen of about 900 spheres to try the protocol on).
#
# Steps (all parameters from specimen.toml):
# 1. YADE's own tools: a seeded loose cloud (SpherePack.makeCloud, radii uniform with the
#    ratio r_max / r_min) in a box of six walls, compacted isotropically by radius growth
#    (TriaxialStressController, internalCompaction) with frictionless spheres to [compaction]
#    stress_pa; then the packing (positions, radii, box) is scaled so that the nominal radii are
#    [r_min, r_max]. One thread and a seed: the same command gives the same packing.
# 2. Every radius is scaled by one factor so that no pair overlaps any more (the compaction leaves
#    overlaps of about 1e-3 R): then every bond starts stress-free in all three codes (dembond: a
#    bond with a gap starts at zero force; CPM: stress-free at its creation distance anyway).
# 3. Bonds: every pair whose gap d - (r_i + r_j) is at most bond_gap_factor * r_min.
# The file's columns are described in its header and in README.md.
import math
import sys
import time
import tomllib
from pathlib import Path

from yade import pack

HERE = Path(sys.argv[0]).resolve().parent  # yade -x sets argv[0] to the script (__file__ is yade)
CFG = tomllib.loads((HERE / "specimen.toml").read_text())
OUT = Path(sys.argv[1]) if len(sys.argv) > 1 else HERE / "specimen.txt"
SCALE = float(sys.argv[2]) if len(sys.argv) > 2 else 1.0
for _side in ("length_m", "width_m", "height_m"):
    CFG["geometry"][_side] *= SCALE
CFG["compaction"]["spheres"] = round(CFG["compaction"]["spheres"] * SCALE ** 3)


def compact(g):
    """The dense packing, as a list of (x, y, z, r) in the box [0, L] x [0, W] x [0, H] (the box
    scaled by the same factor as the radii, see the header)."""
    r_mean = 0.5 * (g["r_min_m"] + g["r_max_m"])
    fuzz = (g["r_max_m"] - g["r_min_m"]) / (2 * r_mean)
    c = CFG["compaction"]
    lo, hi = Vector3(0, 0, 0), Vector3(g["length_m"], g["width_m"], g["height_m"])
    O.reset()
    mat = O.materials.append(FrictMat(young=c["young_pa"], poisson=0.5, frictionAngle=0.0,
                                      density=CFG["material"]["density_kg_per_m3"]))
    O.bodies.append(aabbWalls([lo, hi], thickness=0, material=mat))  # ids 0-5: x-, x+, y-, y+, z-, z+
    cloud = pack.SpherePack()
    n = cloud.makeCloud(lo, hi, -1, fuzz, c["spheres"], False, c["cloud_porosity"], seed=g["seed"])
    ids = cloud.toSimulation(material=mat)
    r0 = [O.bodies[k].shape.radius for k in ids]
    r0_mean = sum(r0) / len(r0)
    triax = TriaxialStressController(internalCompaction=True, stressMask=7, goal1=-c["stress_pa"],
                                     goal2=-c["stress_pa"], goal3=-c["stress_pa"], thickness=0)
    O.engines = [
        ForceResetter(),
        InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Box_Aabb()]),
        InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Box_Sphere_ScGeom()],
                        [Ip2_FrictMat_FrictMat_FrictPhys()], [Law2_ScGeom_FrictPhys_CundallStrack()]),
        GlobalStiffnessTimeStepper(timestepSafetyCoefficient=0.8),
        triax,
        NewtonIntegrator(damping=0.4),
    ]
    t0 = time.time()
    while True:
        O.run(2000, True)
        unb, ms = unbalancedForce(), triax.meanStress
        print("compaction: iter %d, mean stress %.4g Pa, unbalanced force %.3g, %.0f s"
              % (O.iter, ms, unb, time.time() - t0))
        sys.stdout.flush()
        if unb < c["unbalanced"] and abs(ms + c["stress_pa"]) < c["stress_tolerance"] * c["stress_pa"]:
            break
    # radius growth multiplies every radius by one factor: scale the packing (box included)
    # back so that the mean radius is (r_min + r_max) / 2
    grow = O.bodies[ids[0]].shape.radius / r0[0]
    s = r_mean / (r0_mean * grow)
    for side in ("length_m", "width_m", "height_m"):
        g[side] *= s
    print("%d spheres compacted in %.0f s; radii grown by %.6f; packing scaled by %.6f"
          % (n, time.time() - t0, grow, s))
    return [tuple(s * v for v in O.bodies[k].state.pos) + (s * O.bodies[k].shape.radius,)
            for k in ids]


def neighbours(p, reach):
    """All pairs i < j whose centres are closer than r_i + r_j + reach (cell list)."""
    rmax = max(s[3] for s in p)
    h = 2 * rmax + reach
    cells = {}
    for i, (x, y, z, r) in enumerate(p):
        cells.setdefault((int(x // h), int(y // h), int(z // h)), []).append(i)
    pairs = []
    for (cx, cy, cz), members in cells.items():
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for dz in (-1, 0, 1):
                    for j in cells.get((cx + dx, cy + dy, cz + dz), ()):
                        for i in members:
                            if i >= j:
                                continue
                            a, b = p[i], p[j]
                            d = math.dist(a[:3], b[:3])
                            if d < a[3] + b[3] + reach:
                                pairs.append((i, j, d - a[3] - b[3]))
    return pairs


def main():
    g = CFG["geometry"]
    p = compact(g)
    # step 2: the smallest common radius factor that leaves no overlap
    pairs = neighbours(p, 0.0)
    factor = min([1.0] + [(gap + a_r_b) / a_r_b for (i, j, gap) in pairs
                          for a_r_b in [p[i][3] + p[j][3]]])
    factor *= 1 - 1e-9  # strictly apart after rounding to the file's 17 digits
    max_overlap = max([0.0] + [-gap / (p[i][3] + p[j][3]) for i, j, gap in pairs])
    p = [(x, y, z, r * factor) for x, y, z, r in p]
    reach = g["bond_gap_factor"] * g["r_min_m"]
    bonds = sorted((i, j) for i, j, gap in neighbours(p, reach) if gap <= reach)
    v_solid = sum(4.0 / 3.0 * math.pi * s[3] ** 3 for s in p)
    lo = [min(s[k] - s[3] for s in p) for k in range(3)]
    hi = [max(s[k] + s[3] for s in p) for k in range(3)]
    v_box = g["length_m"] * g["width_m"] * g["height_m"]
    with open(OUT, "w") as f:
        f.write("# dembond 3D tension specimen (hosts/specimen3d/generate.py, specimen.toml, seed %d)\n" % g["seed"])
        f.write("# SI units (m). Loading axis x. Nominal prism [0,%r] x [0,%r] x [0,%r]\n"
                % (g["length_m"], g["width_m"], g["height_m"]))
        f.write("# radius factor %.12f applied after compaction (largest overlap was %.3e of r_i + r_j)\n"
                % (factor, max_overlap))
        f.write("# bonds: pairs with gap d - r_i - r_j <= %r m; ids 0-based\n" % reach)
        f.write("box %r %r %r\n" % (g["length_m"], g["width_m"], g["height_m"]))
        f.write("particles %d\n" % len(p))
        f.write("# id x y z r\n")
        for k, (x, y, z, r) in enumerate(p):
            f.write("%d %.17g %.17g %.17g %.17g\n" % (k, x, y, z, r))
        f.write("bonds %d\n" % len(bonds))
        f.write("# i j\n")
        for i, j in bonds:
            f.write("%d %d\n" % (i, j))
    print("spheres %d, bonds %d, coordination %.3f" % (len(p), len(bonds), 2 * len(bonds) / len(p)))
    print("radius factor %.9f (largest overlap %.3e of r_i + r_j)" % (factor, max_overlap))
    print("porosity of the nominal prism %.4f; extent %s .. %s" % (1 - v_solid / v_box, lo, hi))
    print("wrote %s" % OUT)


main()
