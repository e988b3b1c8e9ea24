"""The 3D tension specimen and its loading protocol, shared by every host (no numpy needed).

  Specimen(path_txt, path_toml): particles, bonds, and every derived figure of the protocol
  (README.md): K_n, K_s, per-bond area and strengths, grips, gauge length, time step, grip speed.
"""
import math
import tomllib
from pathlib import Path

HERE = Path(__file__).resolve().parent


def read_specimen(path):
    """Particles [(x, y, z, r)], bonds [(i, j)] (0-based) and the nominal prism (L, W, H) of a
    specimen file."""
    parts, bonds, section, box = [], [], None, None
    for line in Path(path).read_text().splitlines():
        s = line.split()
        if not s or s[0].startswith("#"):
            continue
        if s[0] == "box":
            box = tuple(float(v) for v in s[1:4])
            continue
        if s[0] in ("particles", "bonds"):
            section, count = s[0], int(s[1])
            continue
        if section == "particles":
            parts.append(tuple(float(v) for v in s[1:5]))
        elif section == "bonds":
            bonds.append((int(s[0]), int(s[1])))
    return parts, bonds, box


class Specimen:
    def __init__(self, path_txt=HERE / "specimen.txt", path_toml=HERE / "specimen.toml"):
        self.cfg = tomllib.loads(Path(path_toml).read_text())
        self.p, self.b, box = read_specimen(path_txt)
        g, m, ld = self.cfg["geometry"], self.cfg["material"], self.cfg["loading"]
        self.length, self.width, self.height = box
        self.rho = m["density_kg_per_m3"]
        # one K_n for every bond (as the paper's constant K_n): E_c * pi Rbar^2 / (2 Rbar)
        self.r_mean = sum(q[3] for q in self.p) / len(self.p)
        self.kn = m["bond_modulus_pa"] * math.pi * self.r_mean / 2.0
        self.ks = m["ks_over_kn"] * self.kn
        self.sigma_t, self.sigma_s = m["tensile_strength_pa"], m["shear_strength_pa"]
        self.friction, self.gf = m["friction"], m["fracture_energy_n_per_m"]
        r_max = max(q[3] for q in self.p)
        self.grip_depth = ld["grip_depth_over_rmax"] * g["r_max_m"]
        self.left = [k for k, q in enumerate(self.p) if q[0] < self.grip_depth]
        self.right = [k for k, q in enumerate(self.p) if q[0] > self.length - self.grip_depth]
        self.gauge = self.length - 2 * self.grip_depth   # between the inner edges of the grips
        self.section = self.width * self.height           # nominal cross-section, stress = F / this
        self.speed = ld["strain_rate_per_s"] * self.gauge  # relative speed of the grips
        self.damping = ld["damping"]
        self.dt = ld["timestep_safety"] * self.critical_timestep()
        self.max_strain = ld["max_strain"]
        self.stop_fraction = ld["stop_stress_fraction"]
        self.output_every = ld["output_every"]
        self.steps = int(math.ceil(self.max_strain * self.gauge / (self.speed * self.dt)))
        self.r_max = r_max

    def mass(self, k):
        return self.rho * 4.0 / 3.0 * math.pi * self.p[k][3] ** 3

    def bond_area(self, i, j):
        """Our sphere bond's area pi * Rbar^2, Rbar the pair's mean radius (area_kind sphere)."""
        rb = 0.5 * (self.p[i][3] + self.p[j][3])
        return math.pi * rb * rb

    def bond_curve(self, i, j):
        """(A, S_n, S_s, u_e, delta) of bond i-j: the exponential law's curve, Eq. (9) and (14):
        u_e = S/K, u_f = S/(2K) + A g_f / S, decay length delta = u_f - u_e."""
        a = self.bond_area(i, j)
        s_n, s_s = self.sigma_t * a, self.sigma_s * a
        u_e = s_n / self.kn
        u_f = s_n / (2 * self.kn) + a * self.gf / s_n
        return a, s_n, s_s, u_e, u_f - u_e

    def critical_timestep(self):
        """min over particles of min(sqrt(m / sum(K_n + K_s)), sqrt(I / sum(K_s r^2))), I = 2/5 m r^2
        (the bundled driver's estimate, crates/engine/src/model/mod.rs)."""
        kt = [0.0] * len(self.p)
        for i, j in self.b:
            kt[i] += self.kn + self.ks
            kt[j] += self.kn + self.ks
        best = math.inf
        for k, q in enumerate(self.p):
            if kt[k] == 0:
                continue
            m = self.mass(k)
            ks_r2 = kt[k] / (self.kn + self.ks) * self.ks * q[3] ** 2
            best = min(best, math.sqrt(m / kt[k]), math.sqrt(0.4 * m * q[3] ** 2 / ks_r2))
        return best

    def summary(self):
        return ("%d spheres, %d bonds, r_mean %.4g m, K_n %.5g N/m, K_s %.5g N/m, grips %d + %d, "
                "gauge %.4g m, section %.4g m2, grip speed %.4g m/s, dt %.4g s, %d steps to strain %g"
                % (len(self.p), len(self.b), self.r_mean, self.kn, self.ks, len(self.left),
                   len(self.right), self.gauge, self.section, self.speed, self.dt, self.steps,
                   self.max_strain))
