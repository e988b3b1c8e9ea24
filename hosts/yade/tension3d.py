# The 3D tension specimen of issue 34 (hosts/specimen3d) in YADE with CpmMat, damLaw=1.
#
#   yade -n -j1 -x hosts/yade/tension3d.py [SPECIMEN.txt [OUT.csv [MAX_STRAIN [STRAIN_RATE]]]]
#
# Defaults: hosts/specimen3d/specimen.txt, results/specimen3d/yade_cpm.csv, the max_strain and
# strain_rate_per_s of specimen.toml (the two last only to check the protocol's rate). The protocol (grips, speed, damping, time step, output) is specimen.toml's, the
# same for every host; README.md in hosts/specimen3d explains it.
#
# Each bond of the file becomes a cohesive CPM interaction (created at iteration 0, so stress-free
# at its own distance: CPM's refPD), and its CpmPhys gets the dembond bond's curve, per bond:
#   crossSection = A = pi Rbar^2, E = K_n L0 / A (L0 = refLength, the creation distance), so
#   CPM's normal stiffness E A / L0 = K_n; G = (K_s/K_n) E (shear stiffness K_s);
#   epsCrackOnset = u_e / L0 (peak force E eps0 A = S_n); epsFracture = delta / L0, the decay
#   length of Eq. (9) (delta = u_f - u_e, u_f of Eq. (14)); undamagedCohesion = sigma_s,
#   tanFrictionAngle = mu (CPM's Mohr-Coulomb shear, yieldSurfType 0: |sigma_T| <=
#   sigma_s (1 - omega) - sigma_N tan(phi)).
# No pair other than the bonds interacts at the start (interactionDetectionFactor 1, no pair of
# the file overlaps); contacts made later are CPM's non-cohesive ones.
import math
import sys
import time
from pathlib import Path

REPO = Path(sys.argv[0]).resolve().parent.parent.parent  # yade -x: argv[0] is this script
sys.path.insert(0, str(REPO / "hosts" / "specimen3d"))
from specimen import Specimen  # noqa: E402

SPEC = Path(sys.argv[1]) if len(sys.argv) > 1 else REPO / "hosts" / "specimen3d" / "specimen.txt"
OUT = Path(sys.argv[2]) if len(sys.argv) > 2 else REPO / "results" / "specimen3d" / "yade_cpm.csv"
sp = Specimen(SPEC)
if len(sys.argv) > 3:
    sp.max_strain = float(sys.argv[3])
if len(sys.argv) > 4:
    sp.speed = float(sys.argv[4]) * sp.gauge
if len(sys.argv) > 3:
    sp.steps = int(math.ceil(sp.max_strain * sp.gauge / (sp.speed * sp.dt)))
X_BREAK = math.log(1e6)  # dembond breaks a bond once its softened strength is 1e-6 S


def build():
    O.reset()
    O.dt = sp.dt
    mat = O.materials.append(CpmMat(damLaw=1, young=sp.cfg["material"]["bond_modulus_pa"],
                                    poisson=sp.ks / sp.kn, epsCrackOnset=1e-4, relDuctility=30,
                                    sigmaT=sp.sigma_s, frictionAngle=math.atan(sp.friction),
                                    density=sp.rho, neverDamage=False))
    for x, y, z, r in sp.p:
        O.bodies.append(sphere((x, y, z), r, material=mat))
    for k in sp.left + sp.right:
        s = O.bodies[k].state
        s.blockedDOFs = "xyzXYZ"
        s.vel = (0, 0, 0)  # the grips start after the first step (map_bonds)
        s.angVel = (0, 0, 0)
    global law2
    law2 = Law2_ScGeom_CpmPhys_Cpm(omegaThreshold=1.0, yieldSurfType=0)
    O.engines = [
        ForceResetter(),
        InsertionSortCollider([Bo1_Sphere_Aabb()], verletDist=0.1 * sp.r_mean),
        InteractionLoop([Ig2_Sphere_Sphere_ScGeom(interactionDetectionFactor=1.0)],
                        [Ip2_CpmMat_CpmMat_CpmPhys(cohesiveThresholdIter=10)], [law2]),
        PyRunner(iterPeriod=1, initRun=True, command="record()"),
        NewtonIntegrator(damping=sp.damping, gravity=(0, 0, 0)),
    ]
    O.trackEnergy = True
    for i, j in sp.b:
        utils.createInteraction(i, j)


def map_bonds():
    """Give every bond its dembond curve; CPM sets refLength in its first law call, so this runs
    after one step (at zero strain: refPD makes each bond stress-free at its creation distance)."""
    for i, j in sp.b:
        a, s_n, s_s, u_e, delta = sp.bond_curve(i, j)
        ph = O.interactions[i, j].phys
        l0 = ph.refLength
        ph.crossSection = a
        ph.E = sp.kn * l0 / a
        ph.G = sp.ks * l0 / a
        ph.kn, ph.ks = sp.kn, sp.ks
        ph.epsCrackOnset = u_e / l0
        ph.epsFracture = delta / l0
        ph.relDuctility = delta / u_e
        ph.undamagedCohesion = sp.sigma_s
        ph.tanFrictionAngle = sp.friction
        if not ph.isCohesive:
            raise RuntimeError("bond %d-%d is not cohesive" % (i, j))
    for ids, sign in ((sp.left, -1), (sp.right, 1)):
        for k in ids:
            O.bodies[k].state.vel = (sign * 0.5 * sp.speed, 0, 0)
    print(sp.summary())
    print("mapped %d bonds; CPM refLength %.4g..%.4g m" % (len(sp.b), min(
        I.phys.refLength for I in O.interactions), max(I.phys.refLength for I in O.interactions)))


def grip_force():
    """Tension force (N) between the grips (the mean of the two grips' pulls), and the sum of
    |F_x| over the grip particles (for the damping tally, see record)."""
    fl = [O.forces.f(k)[0] for k in sp.left]
    fr = [O.forces.f(k)[0] for k in sp.right]
    return 0.5 * (sum(fl) - sum(fr)), sum(abs(v) for v in fl) + sum(abs(v) for v in fr)


def bond_state():
    """Stored energy in dembond's convention (sum F_n^2/2k_n + F_s^2/2k_s, elastic unloading),
    bonds damaged (omega > 0), bonds past dembond's break point, cohesive interactions."""
    e, damaged, broken, coh = 0.0, 0, 0, 0
    for I in O.interactions:
        ph = I.phys
        e += 0.5 * ph.normalForce.squaredNorm() / ph.kn + 0.5 * ph.shearForce.squaredNorm() / ph.ks
        if not ph.isCohesive:
            continue
        coh += 1
        if ph.omega > 0:
            damaged += 1
            kappa = ph.kappaD * ph.refLength
            u_e, delta = ph.epsCrackOnset * ph.refLength, ph.epsFracture * ph.refLength
            if (kappa - u_e) / delta >= X_BREAK:
                broken += 1
    return e, damaged, broken, coh


ACC = dict(work=0.0, grip_damp=0.0, f_prev=None, peak=0.0, strain_peak=0.0, t0=None, rows=[], done=False)
COLS = ("step time_s strain stress_pa force_n work_j elastic_secant_j elastic_unload_j kinetic_j "
        "damping_j dissipated_secant_j dissipated_unload_j damaged broken_equiv cohesive").split()


def kinetic_free():
    e = 0.0
    for b in O.bodies:
        if b.state.blockedDOFs:
            continue
        s = b.state
        w, inertia = s.angVel, s.inertia
        e += 0.5 * s.mass * s.vel.squaredNorm() + 0.5 * sum(inertia[a] * w[a] ** 2 for a in range(3))
    return e


def record():
    k = O.iter - 1  # the grips move from iteration 1 on
    f, fabs = grip_force()
    if k < 0:
        return
    # YADE's "nonviscDamp" tally adds alpha |F_i| |v_i| dt for the driven grips too, where no
    # damping force acts (blocked DOFs): that part, alpha (v/2) dt sum |F_x|, is taken out
    ACC["grip_damp"] += sp.damping * 0.5 * sp.speed * O.dt * fabs
    if ACC["f_prev"] is not None:  # the grips moved sp.speed * dt apart since the last record
        ACC["work"] += 0.5 * (f + ACC["f_prev"]) * sp.speed * O.dt
    ACC["f_prev"] = f
    strain = k * sp.speed * O.dt / sp.gauge
    stress = f / sp.section
    if stress > ACC["peak"]:
        ACC["peak"], ACC["strain_peak"] = stress, strain
    past = strain > 1.5 * ACC["strain_peak"] and stress < sp.stop_fraction * ACC["peak"]
    if k % sp.output_every and k < sp.steps and not past:
        return
    e_unl, damaged, broken, coh = bond_state()
    e_sec = law2.elasticEnergy()
    ek = kinetic_free()
    ed = (O.energy["nonviscDamp"] if "nonviscDamp" in O.energy.keys() else 0.0) - ACC["grip_damp"]
    w = ACC["work"]
    ACC["rows"].append((k, k * O.dt, strain, stress, f, w, e_sec, e_unl, ek, ed,
                        w - e_sec - ek - ed, w - e_unl - ek - ed, damaged, broken, coh))
    if ACC["t0"] is None:
        ACC["t0"] = time.time()
    if k % (20 * sp.output_every) == 0 and k:
        el = time.time() - ACC["t0"]
        print("step %d/%d strain %.3e stress %.4g MPa (peak %.4g) damaged %d E_k/E_el %.2e "
              "elapsed %.0f s ETA %.0f s" % (k, sp.steps, strain, stress / 1e6, ACC["peak"] / 1e6,
                                             damaged, ek / max(e_sec, 1e-30), el, el * (sp.steps - k) / k))
        sys.stdout.flush()
    if past or k >= sp.steps:
        ACC["done"] = True
        O.pause()


def main():
    build()
    O.run(1, True)
    map_bonds()
    t0 = time.time()
    O.run(sp.steps + 1)
    O.wait()
    OUT.parent.mkdir(parents=True, exist_ok=True)
    with open(OUT, "w") as f:
        f.write(",".join(COLS) + "\n")
        for r in ACC["rows"]:
            f.write(",".join("%d" % v if isinstance(v, int) else "%.10g" % v for v in r) + "\n")
    last = ACC["rows"][-1]
    print("peak stress %.6g Pa at strain %.6g; final strain %.6g, W %.6g J, G_secant %.6g J, "
          "G_unload %.6g J, damping %.6g J, damaged %d, broken_equiv %d" % (
              ACC["peak"], ACC["strain_peak"], last[2], last[5], last[10], last[11], last[9],
              last[12], last[13]))
    print("wall %.0f s for %d steps; wrote %s" % (time.time() - t0, last[0], OUT))


main()
