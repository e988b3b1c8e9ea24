# Two-sphere pulls in YADE on a prescribed displacement path.
#
#   yade -n -j1 -x hosts/yade/pull.py SPEC.json OUT.json
#
# SPEC.json holds a list of cases; each case gives the material ("cpm" or "cohfrict"), its YADE
# parameters, the two radii and the path as a list of [steps, du] segments (du: opening of the gap
# per step, m). Sphere 0 is fixed at the origin, sphere 1 starts touching it on +x and moves with
# the prescribed velocity du/dt (all DOFs blocked, so mass, density and damping play no part).
#
# Engine order: forces are computed from the positions of iteration k, a PyRunner records them, then
# NewtonIntegrator moves sphere 1 by du_k. Record k therefore pairs the displacement u_k with the
# force at u_k. Recorded per step: u from the contact law's own strain (CPM: epsN*refLength;
# CohFrict: -penetrationDepth), u from the positions, the tension force on the bond from the force
# container (tension positive), and the law's internal variables.
import json
import sys

spec_path, out_path = sys.argv[1], sys.argv[2]
with open(spec_path) as f:
    cases = json.load(f)


def run_case(case):
    O.reset()
    O.dt = 1.0  # velocities are du per step
    r1, r2 = case["r1"], case["r2"]
    kind = case["material"]
    p = case["params"]
    if kind == "cpm":
        mat = O.materials.append(CpmMat(damLaw=p["damLaw"], young=p["young"], poisson=p["poisson"],
                                        epsCrackOnset=p["epsCrackOnset"], relDuctility=p["relDuctility"],
                                        sigmaT=p["sigmaT"], frictionAngle=p["frictionAngle"],
                                        density=4800, neverDamage=False))
        ig2 = Ig2_Sphere_Sphere_ScGeom(interactionDetectionFactor=1.2)
        ip2 = Ip2_CpmMat_CpmMat_CpmPhys()
        law2 = Law2_ScGeom_CpmPhys_Cpm(omegaThreshold=1.0)
    elif kind == "cohfrict":
        mat = O.materials.append(CohFrictMat(young=p["young"], poisson=p["poisson"],
                                             frictionAngle=p["frictionAngle"], isCohesive=True,
                                             fragile=True, normalCohesion=p["normalCohesion"],
                                             shearCohesion=p["shearCohesion"], momentRotationLaw=False,
                                             density=4800))
        ig2 = Ig2_Sphere_Sphere_ScGeom6D(interactionDetectionFactor=1.2)
        ip2 = Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(setCohesionNow=True, setCohesionOnNewContacts=False)
        law2 = Law2_ScGeom6D_CohFrictPhys_CohesionMoment()
    else:
        raise ValueError(kind)
    x1 = r1 + r2  # touching: zero penetration depth, reference length r1 + r2
    O.bodies.append(sphere((0, 0, 0), r1, material=mat, fixed=True))
    O.bodies.append(sphere((x1, 0, 0), r2, material=mat, fixed=True))
    for b in O.bodies:
        b.state.blockedDOFs = "xyzXYZ"
        b.state.vel = (0, 0, 0)
        b.state.angVel = (0, 0, 0)

    du = []
    for n, d in case["path"]:
        du += [float(d)] * int(n)
    rec = {k: [] for k in ("u", "u_pos", "f", "omega", "kappa", "exists", "cohesive", "elastic", "fn_phys")}

    def record():
        k = len(rec["f"])
        i = O.interactions[0, 1] if O.interactions.has(0, 1) else None
        real = i is not None and i.isReal
        pos = O.bodies[1].state.pos[0] - O.bodies[0].state.pos[0]
        rec["u_pos"].append(pos - x1)
        rec["f"].append(-O.forces.f(1)[0])  # the bond pulls sphere 1 back: tension positive
        rec["exists"].append(1 if real else 0)
        if not real:
            rec["cohesive"].append(0)
        elif kind == "cpm":
            rec["cohesive"].append(1 if i.phys.isCohesive else 0)
        else:
            rec["cohesive"].append(1 if (not i.phys.cohesionBroken and i.phys.normalAdhesion > 0) else 0)
        if real and kind == "cpm":
            ph = i.phys
            rec["u"].append(ph.epsN * ph.refLength)
            rec["omega"].append(ph.omega)
            rec["kappa"].append(ph.kappaD * ph.refLength)
            rec["fn_phys"].append(ph.Fn)
            rec["elastic"].append(law2.elasticEnergy())
        elif real:
            ph = i.phys
            rec["u"].append(-i.geom.penetrationDepth)
            rec["omega"].append(0.0)
            rec["kappa"].append(0.0)
            rec["fn_phys"].append(-ph.normalForce.dot(i.geom.normal))
            rec["elastic"].append(0.5 * ph.normalForce.squaredNorm() / ph.kn)
        else:
            rec["u"].append(pos - x1)
            for key in ("omega", "kappa", "fn_phys", "elastic"):
                rec[key].append(float("nan"))
        if k == 0 and real and kind == "cpm":
            ph = i.phys
            rec["phys"] = dict(kn=ph.kn, E=ph.E, crossSection=ph.crossSection,
                               refLength=ph.refLength, epsCrackOnset=ph.epsCrackOnset,
                               epsFracture=ph.epsFracture, damLaw=ph.damLaw,
                               isCohesive=bool(ph.isCohesive))
        elif k == 0 and real:
            ph = i.phys
            rec["phys"] = dict(kn=ph.kn, normalAdhesion=ph.normalAdhesion, fragile=bool(ph.fragile),
                               cohesionBroken=bool(ph.cohesionBroken))
        if k < len(du):
            O.bodies[1].state.vel = (du[k], 0, 0)
        else:
            O.bodies[1].state.vel = (0, 0, 0)

    globals()["_record"] = record
    O.engines = [
        ForceResetter(),
        InsertionSortCollider([Bo1_Sphere_Aabb(aabbEnlargeFactor=1.2)]),
        InteractionLoop([ig2], [ip2], [law2]),
        PyRunner(iterPeriod=1, initRun=True, command="_record()"),
        NewtonIntegrator(damping=0.0),
    ]
    O.run(len(du) + 1, True)
    rec["name"] = case["name"]
    if "phys" not in rec:
        raise RuntimeError("%s: no interaction at the first step" % case["name"])
    return rec


results = [run_case(c) for c in cases]
with open(out_path, "w") as f:
    json.dump(results, f)
print("pull.py: %d cases, %s" % (len(results), ", ".join("%s %d steps" % (r["name"], len(r["u"])) for r in results)))
