#!/usr/bin/env python3
"""Independent cross-checks of dembond against YADE's own laws (issue 5), pure tension.

  python3 hosts/yade/compare.py [--json OUT.json] [--yade yade]

1. CpmMat (Law2_ScGeom_CpmPhys_Cpm) with damLaw=1 against dembond's exponential softening bond
   and with damLaw=0 against the linear softening bond, on a 2D disk bond (paper section 3.1) and
   a 3D sphere bond of unequal radii.
2. CohFrictMat with fragile=True (Law2_ScGeom6D_CohFrictPhys_CohesionMoment) against the contact
   bond, on the same two geometries.

YADE moves the spheres (hosts/yade/pull.py); our library is then driven through its C ABI
(ctypes, hosts/yade/dembond_ctypes.py) with exactly the normal increments YADE's law saw.
Every check prints PASS/FAIL; the exit status is the number of failures (capped at 100).
"""

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import dembond_ctypes as D  # noqa: E402

TOL_FORCE = 1e-6    # relative, the bound
TOL_ENERGY = 1e-6   # relative to the bond's fracture work A*g_f

RESULTS = {"checks": [], "cases": {}}


def check(name, ok, detail):
    RESULTS["checks"].append({"name": name, "ok": bool(ok), "detail": detail})
    print("%s  %s: %s" % ("PASS" if ok else "FAIL", name, detail))


# ------------------------------------------------------------------------------------------
# Our bonds and the mapping to YADE's parameters.

def paper_2d(law):
    """Section 3.1 of the paper: R = 5 mm disks, t = 1 m, K_n = 33 GN/m, S = 35 kN, g_f = 25 N/m."""
    return dict(law=law, kn=33e9, ks=16.5e9, tensile=35e3, shear=35e3, friction=0.5,
                fracture_energy=25.0, r1=5e-3, r2=5e-3, area_kind=D.AREA_DISK2D, thickness=1.0,
                unit=D.UNIT_FORCE, dim=2)


def sphere_3d(law):
    """A 3D bond of unequal spheres (R1 = 1 mm, R2 = 1.5 mm), area pi*Rbar^2, strengths as stresses."""
    return dict(law=law, kn=2e7, ks=1e7, tensile=5e6, shear=5e6, friction=0.5,
                fracture_energy=50.0, r1=1.0e-3, r2=1.5e-3, area_kind=D.AREA_SPHERE,
                thickness=1.0, unit=D.UNIT_STRESS, dim=3)


def make_bond(b):
    return D.Bond(b["law"], b["kn"], b["ks"], b["tensile"], b["shear"], b["friction"],
                  b["fracture_energy"], b["r1"], b["r2"], area_kind=b["area_kind"],
                  thickness=b["thickness"], unit=b["unit"], dim=b["dim"])


def bond_constants(bond, law):
    """K, S, A*g_f read through the ABI; u_e and the regularized u_f of the law's curve
    (exponential: Eq. (14) u_f = S/(2K) + A g_f/S; linear: u_f = 2 A g_f/S), then confirmed
    through the ABI on probe bonds (one update to a chosen kappa gives the softened strength)."""
    K, S, W = bond.stiffness_normal(), bond.strength_normal(), bond.fracture_work()
    u_e = S / K
    if law == D.LAW_EXPONENTIAL_SOFTENING:
        u_f = S / (2 * K) + W / S
        probe = bond.clone()
        f = -probe.update(-(u_f)).force_normal            # kappa = u_f = u_e + delta: S/e
        probe_err = abs(f / (S * math.exp(-1.0)) - 1.0)
    elif law == D.LAW_LINEAR_SOFTENING:
        u_f = 2 * W / S
        probe = bond.clone()
        f = -probe.update(-0.5 * (u_e + u_f)).force_normal  # mid-way down the branch: S/2
        probe_err = abs(f / (0.5 * S) - 1.0)
        probe2 = bond.clone()
        r = probe2.update(-u_f * (1 + 1e-9))
        probe_err = max(probe_err, 0.0 if r.broken == 1 else 1.0)
    else:
        u_f, probe_err = u_e, 0.0
    return dict(K=K, S=S, W=W, u_e=u_e, u_f=u_f, probe_err=probe_err)


def cpm_params(b, c, law):
    """Mapping: young = K L0/(pi Rmin^2), epsCrackOnset = S/(K L0), relDuctility per law."""
    L0 = b["r1"] + b["r2"]
    area = math.pi * min(b["r1"], b["r2"]) ** 2
    eps0 = c["S"] / (c["K"] * L0)
    if law == D.LAW_EXPONENTIAL_SOFTENING:
        rel = (c["u_f"] - c["u_e"]) / c["u_e"]   # epsFracture*L0 = u_f - u_e, the decay length
        dam = 1
    else:
        rel = c["u_f"] * c["K"] / c["S"]         # epsFracture*L0 = u_f, where the force is zero
        dam = 0
    return dict(damLaw=dam, young=c["K"] * L0 / area, poisson=b["ks"] / b["kn"],
                epsCrackOnset=eps0, relDuctility=rel, sigmaT=1e3 * c["S"] / area,
                frictionAngle=math.atan(b["friction"]))


def cohfrict_params(b, c):
    """Mapping: kn = 2 E R1 R2/(R1 + R2) (= young*R for equal radii), adhesion = normalCohesion*Rmin^2."""
    r1, r2 = b["r1"], b["r2"]
    rmin2 = min(r1, r2) ** 2
    return dict(young=c["K"] * (r1 + r2) / (2 * r1 * r2), poisson=b["ks"] / b["kn"],
                frictionAngle=math.atan(b["friction"]), normalCohesion=c["S"] / rmin2,
                shearCohesion=1e3 * c["S"] / rmin2)


# ------------------------------------------------------------------------------------------
# Paths: [steps, du] segments of gap opening per step (negative: closing).

def softening_path(c, law):
    """Elastic loading with an elastic excursion, softening to kappa_1, an unloading/reloading
    excursion from kappa_1 (down to half-way to the plastic displacement, so our bond stays in
    tension), then monotonic softening to failure. Returns the path and the excursion indices."""
    u_e, u_f, K, S = c["u_e"], c["u_f"], c["K"], c["S"]
    path = [[30, 0.6 * u_e / 30], [10, -0.3 * u_e / 10], [10, 0.3 * u_e / 10], [20, 0.4 * u_e / 20]]
    if law == D.LAW_EXPONENTIAL_SOFTENING:
        delta = u_f - u_e
        kappa1 = u_e + delta
        f1 = S * math.exp(-1.0)
        end, n_soft = u_e + 20.0 * delta, 19000
        path.append([2000, delta / 2000])
    else:
        kappa1 = u_e + 0.4 * (u_f - u_e)
        f1 = S * 0.6
        end, n_soft = u_f * 1.02, 1200
        path.append([1000, (kappa1 - u_e) / 1000])
    first = sum(n for n, _ in path) + 1      # record index of the first unloading step
    h = 0.5 * f1 / K                           # half-way from kappa_1 to u_p(kappa_1) on our line
    path += [[200, -h / 200], [200, h / 200]]
    last = sum(n for n, _ in path)           # record index back at kappa_1
    path.append([n_soft, (end - kappa1) / n_soft])
    return path, (first, last)


def deep_path(c):
    """Softening to kappa_1 = u_e + delta, unloading to kappa_1/2 (below our plastic displacement
    u_p = D kappa_1, so our crack is open at zero force), reloading to kappa_1 and on to 2 kappa_1."""
    u_e, u_f = c["u_e"], c["u_f"]
    delta = u_f - u_e
    k1 = u_e + delta
    path = [[50, u_e / 50], [2000, delta / 2000]]
    first = sum(n for n, _ in path) + 1
    path += [[1000, -0.5 * k1 / 1000], [1000, 0.5 * k1 / 1000]]
    last = sum(n for n, _ in path)
    path.append([2000, k1 / 2000])
    return path, (first, last)


def deep_case(name, b, c, rec, excursion):
    """CPM: secant down to kappa_1/2 and back, then the curve again. Ours: elastic down to its
    plastic displacement u_p = D kappa_1, zero while the crack is open, and back on its curve at
    kappa_1 with nothing dissipated on the way (it keeps its plastic approach; this case found the
    bug that it did not). All asserted."""
    u, fy = rec["u"], rec["f"]
    n = len(u)
    ours = drive_ours(make_bond(b), u)
    fo = ours["f"]
    K, S, W = c["K"], c["S"], c["W"]
    first, last = excursion
    k1 = first - 1
    kap, f1 = u[k1], fy[k1]
    worst = max(abs(fy[k] - f1 * u[k] / kap) / S for k in range(first, last + 1))
    check(name + " CPM secant to kappa_1/2 and back", worst <= 1e-9, "max dev/S = %.2e" % worst)
    delta = c["u_f"] - c["u_e"]
    curve = [S * math.exp(-(u[k] - c["u_e"]) / delta) for k in range(last, n)]
    dev = max(abs(fy[k] - curve[k - last]) / curve[k - last] for k in range(last, n))
    check(name + " CPM back on the softening curve after kappa_1", dev <= 1e-6, "max rel dev %.2e" % dev)
    kz = next(k for k in range(first, last) if fo[k] == 0.0)
    # Where ours meets its softened strength again on reloading, and what it carries at kappa_1.
    wy = trapezoid_work(u, fy)
    g_cpm_last = wy[last] - rec["elastic"][last]
    info = dict(u_zero_over_kappa1=u[kz] / kap, up_over_kappa1=ours["D"][k1],
                f_ours_at_kappa1_after=fo[last] / S, f_cpm_at_kappa1_after=fy[last] / S,
                g_ours_before=ours["G"][k1] / W, g_ours_after=ours["G"][last] / W,
                g_cpm_before=(wy[k1] - rec["elastic"][k1]) / W, g_cpm_after=g_cpm_last / W,
                f_ours_end=fo[-1] / S, f_cpm_end=fy[-1] / S)
    check(name + " ours unloads to zero at its plastic displacement",
          abs(info["u_zero_over_kappa1"] - info["up_over_kappa1"]) <= 2e-3,
          "F = 0 first at u/kappa_1 = %.4f, u_p/kappa_1 = %.4f (one step is %.1e of kappa_1)"
          % (info["u_zero_over_kappa1"], info["up_over_kappa1"], (u[first] - u[first + 1]) / kap))
    check(name + " ours back on its curve at kappa_1 after the excursion",
          abs(fo[last] - f1) <= 1e-9 * S,
          "F/S = %.10f after, %.10f before (CPM %.4f)" % (fo[last] / S, f1 / S, fy[last] / S))
    dg = info["g_ours_after"] - info["g_ours_before"]
    check(name + " ours dissipates nothing on the excursion", abs(dg) <= 1e-9,
          "dG/(A g_f) = %.2e (G/A g_f %.4f -> %.4f; CPM %.4f -> %.4f)"
          % (dg, info["g_ours_before"], info["g_ours_after"], info["g_cpm_before"],
             info["g_cpm_after"]))
    RESULTS["cases"][name] = dict(steps=n, **info)


def brittle_path(c):
    u_e = c["u_e"]
    du = u_e / 100.5   # the strength is met inside the step from record 100 to 101
    return [[40, du], [10, -du], [10, du], [100, du]]


# ------------------------------------------------------------------------------------------

def drive_ours(bond, u):
    """Feed our bond the normal increments of YADE's path (compression positive)."""
    out = dict(f=[0.0], D=[0.0], G=[0.0], E=[0.0], broken=[0])
    for k in range(1, len(u)):
        r = bond.update(-(u[k] - u[k - 1]))
        out["f"].append(-r.force_normal)      # tension positive
        out["D"].append(r.damage)
        out["G"].append(r.dissipated_normal)
        out["E"].append(r.elastic_energy)
        out["broken"].append(r.broken)
    return out


def trapezoid_work(u, f):
    w = [0.0]
    for k in range(1, len(u)):
        w.append(w[-1] + 0.5 * (f[k] + f[k - 1]) * (u[k] - u[k - 1]))
    return w


def softening_case(name, b, c, rec, law, excursion):
    u = rec["u"]
    n = len(u)
    fy, om = rec["f"], rec["omega"]
    bond = make_bond(b)
    ours = drive_ours(bond, u)
    fo = ours["f"]
    K, S, W = c["K"], c["S"], c["W"]
    first, last = excursion
    intact = [k for k in range(n) if not ours["broken"][k] and rec["cohesive"][k]]
    mono = [k for k in intact if not (first <= k < last)]

    # Forces on the monotonic path (the elastic excursion before the peak included: no damage yet).
    rel = max(abs(fy[k] - fo[k]) / abs(fo[k]) for k in mono if fo[k] != 0.0)
    absS = max(abs(fy[k] - fo[k]) / S for k in mono)
    check(name + " force, monotonic loading", rel <= TOL_FORCE and absS <= TOL_FORCE,
          "max |F_yade - F_ours|/|F_ours| = %.2e, /S = %.2e over %d steps" % (rel, absS, len(mono)))
    dmax = max(abs(om[k] - ours["D"][k]) for k in mono)
    check(name + " damage omega = D_f", dmax <= 1e-9, "max |omega - D_f| = %.2e" % dmax)

    # Energies. YADE: W by the trapezoidal rule on YADE's forces, stored energy from
    # Law2_ScGeom_CpmPhys_Cpm.elasticEnergy() (secant: F u/2), G_cpm = W - stored.
    # Ours: the library's closed-form dissipated_normal G(kappa) (elastic unloading: stored F^2/2K).
    wy = trapezoid_work(u, fy)
    gy = [wy[k] - rec["elastic"][k] for k in range(n)]
    # Convert CPM's dissipated energy to our convention (stored F^2/2K instead of F u/2): the
    # models differ there by F u_p/2 = F D kappa/2 while softening.
    gy_conv = [gy[k] + rec["elastic"][k] - 0.5 * fy[k] ** 2 / K for k in range(n)]
    eg = max(abs(gy_conv[k] - ours["G"][k]) / W for k in mono)
    check(name + " dissipated energy, monotonic (our convention)", eg <= TOL_ENERGY,
          "max |G_cpm + (F u/2 - F^2/2K) - G_ours|/(A g_f) = %.2e" % eg)
    esec = max(abs(rec["elastic"][k] - 0.5 * fy[k] * u[k]) / W for k in intact)
    check(name + " CPM stored energy is secant F u/2", esec <= 1e-9, "max dev/(A g_f) = %.2e" % esec)
    k1 = first - 1
    gap = ours["G"][k1] - gy[k1]
    pred = 0.5 * fy[k1] * ours["D"][k1] * u[k1]
    check(name + " G_ours - G_cpm at kappa_1 = F D kappa/2", abs(gap - pred) / W <= TOL_ENERGY,
          "G_ours = %.9g J, G_cpm = %.9g J, gap %.6g J, predicted %.6g J" % (ours["G"][k1], gy[k1], gap, pred))

    # The unloading/reloading excursion: CPM secant to the origin, ours elastic (slope K) towards u_p.
    kap = u[k1]
    f1 = fo[k1]
    worst_y = max(abs(fy[k] - fy[k1] * u[k] / kap) / S for k in range(first, last))
    worst_o = max(abs(fo[k] - (f1 - K * (kap - u[k]))) / S for k in range(first, last))
    kb = (first + last) // 2
    check(name + " CPM unloads secant: F = F_1 u/kappa_1", worst_y <= 1e-9, "max dev/S = %.2e" % worst_y)
    check(name + " ours unloads elastically: F = F_1 - K (kappa_1 - u)", worst_o <= 1e-9,
          "max dev/S = %.2e" % worst_o)
    diff = fy[kb] - fo[kb]
    pred = (kap - u[kb]) * K * ours["D"][k1]
    check(name + " force gap at the bottom of the excursion = (kappa_1 - u) K D", abs(diff - pred) <= 1e-9 * S,
          "u/kappa_1 = %.4f: F_cpm = %.6g N, F_ours = %.6g N, gap %.6g N, predicted %.6g N"
          % (u[kb] / kap, fy[kb], fo[kb], diff, pred))
    dg_y = abs(gy[last] - gy[k1]) / W
    dg_o = abs(ours["G"][last] - ours["G"][k1]) / W
    check(name + " no dissipation over the excursion (both)", dg_y <= TOL_ENERGY and dg_o <= 1e-12,
          "|dG_cpm|/(A g_f) = %.2e, |dG_ours|/(A g_f) = %.2e" % (dg_y, dg_o))
    after = [k for k in mono if k >= last]
    rel_after = max(abs(fy[k] - fo[k]) / abs(fo[k]) for k in after if fo[k] != 0.0)
    check(name + " forces agree again after reloading past kappa_1", rel_after <= TOL_FORCE,
          "max rel %.2e over %d steps" % (rel_after, len(after)))

    # End of the pull.
    kend = n - 1
    kb_ours = next((k for k in range(n) if ours["broken"][k]), None)
    g_ours_end = ours["G"][kend]
    g_cpm_end = gy[kend]
    if law == D.LAW_EXPONENTIAL_SOFTENING:
        # Ours breaks once S_sof <= 1e-6 S (x = (kappa - u_e)/delta = ln 1e6) and counts the elastic
        # energy left as fracture energy, so its total is the work along the curve up to there,
        # A g_f - S delta e^{-x_b}. CPM (omegaThreshold = 1) never breaks: at the end of the path
        # (x_e = 20) it has done A g_f - S delta e^{-x_e} of work and still stores F u/2 (secant).
        delta = c["u_f"] - c["u_e"]
        ok_break = kb_ours is not None
        xb = (u[kb_ours] - c["u_e"]) / delta if ok_break else float("nan")
        xe = (u[kend] - c["u_e"]) / delta
        tail_f = max(abs(fy[k]) for k in range(kb_ours, n)) / S if ok_break else 1.0
        check(name + " ours breaks at S_sof = 1e-6 S, CPM's tail below 1e-6 S there",
              ok_break and abs(xb - math.log(1e6)) < 2e-3 and tail_f <= 1e-6,
              "x_break = %.5f (ln 1e6 = %.5f), max F_cpm/S after = %.2e" % (xb, math.log(1e6), tail_f))
        pred_ours = W - S * delta * math.exp(-xb)
        pred_cpm = W - S * delta * math.exp(-xe) - 0.5 * S * math.exp(-xe) * u[kend]
    else:
        kb_cpm = next((k for k in range(n) if not rec["cohesive"][k]), None)
        check(name + " both break at u_f (CPM: omega > 1 erases the contact)",
              kb_ours is not None and kb_ours == kb_cpm and u[kb_ours - 1] <= c["u_f"] < u[kb_ours],
              "first broken record: ours %s, CPM %s; u_f = %.6e m" % (kb_ours, kb_cpm, c["u_f"]))
        pred_ours = pred_cpm = W
    check(name + " total dissipated energy, ours = A g_f less the tail it leaves",
          abs(g_ours_end - pred_ours) <= 1e-9 * W,
          "ours %.10g J, predicted %.10g J, A g_f = %.10g J (ours/A g_f - 1 = %.2e)"
          % (g_ours_end, pred_ours, W, g_ours_end / W - 1))
    check(name + " total dissipated energy, CPM = A g_f less its tail and stored energy",
          abs(g_cpm_end - pred_cpm) <= TOL_ENERGY * W,
          "CPM %.10g J, predicted %.10g J (rel %.2e)" % (g_cpm_end, pred_cpm, (g_cpm_end - pred_cpm) / W))
    rel_end = (g_cpm_end - g_ours_end) / W
    check(name + " total dissipated energy, CPM vs ours", abs(rel_end) <= TOL_ENERGY,
          "(G_cpm - G_ours)/(A g_f) = %.2e" % rel_end)
    RESULTS["cases"][name] = dict(
        steps=n, force_rel_max=rel, force_over_S_max=absS, damage_abs_max=dmax, energy_rel_max=eg,
        excursion=dict(u_over_kappa=u[kb] / kap, f_cpm=fy[kb], f_ours=fo[kb]),
        g_ours_kappa1=ours["G"][k1], g_cpm_kappa1=gy[k1], fracture_work=W,
        g_ours_end=g_ours_end, g_cpm_end=g_cpm_end, energy_end_rel=rel_end,
        fy_tail_note=None, **c)


def brittle_case(name, b, c, rec):
    u = rec["u"]
    n = len(u)
    fy = rec["f"]
    bond = make_bond(b)
    ours = drive_ours(bond, u)
    fo = ours["f"]
    K, S = c["K"], c["S"]
    kb_y = next(k for k in range(n) if not rec["cohesive"][k])
    kb_o = next(k for k in range(n) if ours["broken"][k])
    intact = range(kb_o)
    rel = max(abs(fy[k] - fo[k]) / abs(fo[k]) for k in intact if fo[k] != 0.0)
    check(name + " force before failure", rel <= TOL_FORCE, "max rel %.2e over %d steps" % (rel, len(intact)))
    check(name + " failure at the same step", kb_y == kb_o,
          "first broken record: YADE %d, ours %d" % (kb_y, kb_o))
    peak_y, peak_o = max(fy), max(fo)
    check(name + " peak force", abs(peak_y / peak_o - 1) <= TOL_FORCE and peak_o <= S,
          "YADE %.9g N, ours %.9g N, S = %.9g N (peak/S = %.6f: the last step below the strength)"
          % (peak_y, peak_o, S, peak_o / S))
    after = max(abs(fy[k]) + abs(fo[k]) for k in range(kb_o, n))
    check(name + " no tension after failure (both)", after == 0.0, "max |F| after = %.3g N" % after)
    u_fail = S / K
    g_ours = ours["G"][-1]
    g_y = rec["elastic"][kb_y - 1]   # the elastic energy YADE's bond held when it was deleted
    check(name + " fracture energy: ours S^2/2K exactly; YADE drops 0.5 F_last^2/kn",
          abs(g_ours / (0.5 * S * S / K) - 1) <= 1e-12,
          "ours %.9g J = S^2/2K %.9g J; YADE's last stored %.9g J (rel %.2e: step resolution, "
          "failure displacement u_e = %.6e m within (%.6e, %.6e])"
          % (g_ours, 0.5 * S * S / K, g_y, g_y / g_ours - 1, u_fail, u[kb_y - 1], u[kb_y]))
    RESULTS["cases"][name] = dict(steps=n, force_rel_max=rel, break_record=kb_o, peak_yade=peak_y,
                                  peak_ours=peak_o, S=S, K=K, u_fail=u_fail,
                                  u_last_intact=u[kb_y - 1], u_first_broken=u[kb_y],
                                  g_ours=g_ours, g_yade_last_stored=g_y)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--json", help="write the measured figures here")
    ap.add_argument("--yade", default=os.environ.get("YADE", "yade"))
    args = ap.parse_args()

    cases, meta = [], []
    for geo_name, geo in (("2d", paper_2d), ("3d", sphere_3d)):
        for law, lname in ((D.LAW_EXPONENTIAL_SOFTENING, "exponential"), (D.LAW_LINEAR_SOFTENING, "linear")):
            b = geo(law)
            c = bond_constants(make_bond(b), law)
            name = "cpm_%s_%s" % (lname, geo_name)
            check(name + " u_f confirmed through the ABI", c["probe_err"] <= 1e-9,
                  "K = %.6g N/m, S = %.6g N, A g_f = %.6g J, u_e = %.6e m, u_f = %.6e m (probe rel err %.1e)"
                  % (c["K"], c["S"], c["W"], c["u_e"], c["u_f"], c["probe_err"]))
            path, exc = softening_path(c, law)
            p = cpm_params(b, c, law)
            cases.append(dict(name=name, material="cpm", r1=b["r1"], r2=b["r2"], params=p, path=path))
            meta.append(("soft", name, b, c, law, exc, p))
        if geo_name == "2d":
            law = D.LAW_EXPONENTIAL_SOFTENING
            b = geo(law)
            c = bond_constants(make_bond(b), law)
            path, exc = deep_path(c)
            p = cpm_params(b, c, law)
            name = "cpm_exponential_2d_deep_unloading"
            cases.append(dict(name=name, material="cpm", r1=b["r1"], r2=b["r2"], params=p, path=path))
            meta.append(("deep", name, b, c, law, exc, p))
        b = geo(D.LAW_CONTACT_BOND)
        c = bond_constants(make_bond(b), D.LAW_CONTACT_BOND)
        name = "cohfrict_%s" % geo_name
        p = cohfrict_params(b, c)
        cases.append(dict(name=name, material="cohfrict", r1=b["r1"], r2=b["r2"], params=p,
                          path=brittle_path(c)))
        meta.append(("brittle", name, b, c, None, None, p))

    with tempfile.TemporaryDirectory() as tmp:
        spec, out = os.path.join(tmp, "spec.json"), os.path.join(tmp, "out.json")
        with open(spec, "w") as f:
            json.dump(cases, f)
        try:
            run = subprocess.run([args.yade, "-n", "-j1", "-x", os.path.join(HERE, "pull.py"), spec, out],
                                 capture_output=True, text=True, timeout=300)
        except FileNotFoundError:
            check("yade found", False, "%r is not on PATH: run hosts/yade/install.sh" % args.yade)
            return finish(args)
        if run.returncode != 0 or not os.path.exists(out):
            check("yade ran", False, "exit %d: %s" % (run.returncode, (run.stdout + run.stderr)[-2000:]))
            return finish(args)
        with open(out) as f:
            recs = {r["name"]: r for r in json.load(f)}

    for kind, name, b, c, law, exc, p in meta:
        rec = recs[name]
        RESULTS["cases"].setdefault(name, {})
        if kind == "soft":
            ph = rec["phys"]
            ok = (abs(ph["kn"] / c["K"] - 1) < 1e-12 and abs(ph["E"] * ph["epsCrackOnset"] * ph["crossSection"] / c["S"] - 1) < 1e-12
                  and ph["damLaw"] == p["damLaw"] and ph["isCohesive"])
            check(name + " mapping: CPM kn = K, peak E eps0 A = S", ok,
                  "kn = %.12g (K %.12g), E eps0 A = %.12g (S %.12g), refLength %.6g m, young %.6g Pa, "
                  "epsCrackOnset %.6g, relDuctility %.6g"
                  % (ph["kn"], c["K"], ph["E"] * ph["epsCrackOnset"] * ph["crossSection"], c["S"],
                     ph["refLength"], p["young"], p["epsCrackOnset"], p["relDuctility"]))
            softening_case(name, b, c, rec, law, exc)
        elif kind == "deep":
            deep_case(name, b, c, rec, exc)
        else:
            ph = rec["phys"]
            ok = abs(ph["kn"] / c["K"] - 1) < 1e-12 and abs(ph["normalAdhesion"] / c["S"] - 1) < 1e-12 and ph["fragile"]
            check(name + " mapping: kn = K, normalAdhesion = S, fragile", ok,
                  "kn = %.12g (K %.12g), normalAdhesion = %.12g (S %.12g), young %.6g Pa, normalCohesion %.6g Pa"
                  % (ph["kn"], c["K"], ph["normalAdhesion"], c["S"], p["young"], p["normalCohesion"]))
            brittle_case(name, b, c, rec)
        RESULTS["cases"][name]["yade_params"] = p
    return finish(args)


def finish(args):
    failed = sum(not c["ok"] for c in RESULTS["checks"])
    passed = len(RESULTS["checks"]) - failed
    if args.json:
        with open(args.json, "w") as f:
            json.dump(RESULTS, f, indent=1)
    print("compare.py: %d passed, %d failed" % (passed, failed))
    return min(failed, 100)


if __name__ == "__main__":
    sys.exit(main())
