# Throughput of YADE's own bonded laws on the side-by-side scene of issue 5:
# 10,000 spheres in one hexagonal layer (100 rows of 100, touching, radius R), one cohesive bond
# per touching pair (29,601), pulled in tension for 2,000 steps (the leftmost column fixed, the
# rightmost moving at constant velocity along x; every other sphere integrated, in-plane).
#
#   yade -n -jN -x hosts/yade/bench/tension_layer.py [cpm|cohfrict] [STEPS] [NX] [NY]
#
# Prints one line: law, threads, spheres, bonds, steps, seconds, particle-steps/s.
import math
import sys
import time

law = sys.argv[1] if len(sys.argv) > 1 else "cpm"
steps = int(sys.argv[2]) if len(sys.argv) > 2 else 2000
nx = int(sys.argv[3]) if len(sys.argv) > 3 else 100
ny = int(sys.argv[4]) if len(sys.argv) > 4 else 100

R = 0.5e-3
# The paper's 2D material (section 3.2 style figures) mapped as in hosts/yade/README.md; the
# values only set the time step and when bonds soften, not the cost per step.
K, S = 1.0e8, 20.0          # N/m, N per bond
L0 = 2 * R
area = math.pi * R * R
if law == "cpm":
    mat = O.materials.append(CpmMat(damLaw=1, young=K * L0 / area, poisson=0.5,
                                    epsCrackOnset=S / (K * L0), relDuctility=10.0,
                                    sigmaT=10 * S / area, frictionAngle=math.atan(0.5), density=2650))
    ig2 = Ig2_Sphere_Sphere_ScGeom(interactionDetectionFactor=1.2)
    ip2 = Ip2_CpmMat_CpmMat_CpmPhys()
    law2 = Law2_ScGeom_CpmPhys_Cpm(omegaThreshold=0.999)
elif law == "cohfrict":
    mat = O.materials.append(CohFrictMat(young=K / R, poisson=0.5, frictionAngle=math.atan(0.5),
                                         isCohesive=True, fragile=True, normalCohesion=S / (R * R),
                                         shearCohesion=S / (R * R), momentRotationLaw=False,
                                         density=2650))
    ig2 = Ig2_Sphere_Sphere_ScGeom6D(interactionDetectionFactor=1.2)
    ip2 = Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(setCohesionNow=True, setCohesionOnNewContacts=False)
    law2 = Law2_ScGeom6D_CohFrictPhys_CohesionMoment()
else:
    raise SystemExit("law must be cpm or cohfrict")

dy = math.sqrt(3.0) * R
for j in range(ny):
    for i in range(nx):
        O.bodies.append(sphere((2 * R * i + (R if j % 2 else 0.0), dy * j, 0.0), R, material=mat))
xmin = min(b.state.pos[0] for b in O.bodies)
xmax = max(b.state.pos[0] for b in O.bodies)
O.dt = 0.5 * PWaveTimeStep()
# Grip velocity: the nominal strain reaches twice the crack-onset strain S/(K L0) at the end of the
# run, so the bonds load up to and past their peak while the run is timed.
end_strain = 2.0 * S / (K * L0)
v = end_strain * (xmax - xmin) / ((steps + 20) * O.dt)
for b in O.bodies:
    b.state.blockedDOFs = "zXY"   # in-plane motion, rotation about z only
    if b.state.pos[0] < xmin + 0.5 * R:
        b.state.blockedDOFs = "xyzXYZ"
        b.state.vel = (0, 0, 0)
    elif b.state.pos[0] > xmax - 0.5 * R:
        b.state.blockedDOFs = "xyzXYZ"
        b.state.vel = (v, 0, 0)

O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb(aabbEnlargeFactor=1.2)], verletDist=0.1 * R),
    InteractionLoop([ig2], [ip2], [law2]),
    NewtonIntegrator(damping=0.7),
]
O.run(20, True)   # bonds are made in the first steps (CPM: before iteration 10)
bonds = sum(1 for i in O.interactions if i.isReal)
t0 = time.time()
O.run(steps, True)
t = time.time() - t0
if law == "cpm":
    damaged = sum(1 for i in O.interactions if i.isReal and i.phys.omega > 0)
else:
    damaged = bonds - sum(1 for i in O.interactions if i.isReal and not i.phys.cohesionBroken)
threads = O.numThreads if hasattr(O, "numThreads") else -1
print("RESULT law=%s threads=%d spheres=%d bonds=%d steps=%d seconds=%.3f particle_steps_per_s=%.4g "
      "damaged_or_broken_at_end=%d" % (law, threads, len(O.bodies), bonds, steps, t,
                                        len(O.bodies) * steps / t, damaged))
