"""Read a model exported by `dembond paper tension --export-packing FILE` (crates/engine/src/export.rs)
and write it as a LAMMPS data file for bond_style dembond (atom_style bpm/sphere, 2D)."""
import ctypes
import struct
from pathlib import Path

from common import LIBDIR

_LIB = None


def library():
    """libdembond, for its names table and state length (the ones the plugin uses)."""
    global _LIB
    if _LIB is None:
        _LIB = ctypes.CDLL(str(LIBDIR / "libdembond.so"))
        _LIB.dembond_law_kind_key.restype = ctypes.c_char_p
        _LIB.dembond_law_kind_key.argtypes = [ctypes.c_uint32]
        _LIB.dembond_state_len.restype = ctypes.c_size_t
    return _LIB


def f64(h):
    return struct.unpack(">d", bytes.fromhex(h))[0]


class Model:
    def __init__(self, path):
        lines = Path(path).read_text().split("\n")
        it = iter(lines)
        head = next(it).split()
        if head != ["dembond-model", "1"]:
            raise ValueError(f"{path}: not a dembond model export (version 1)")
        p = next(it).split()
        assert p[0] == "params"
        self.law, self.strength_unit = int(p[1]), int(p[2])
        self.kn, self.ks, self.tensile, self.shear, self.friction, self.gf = map(f64, p[3:9])
        t = next(it).split()
        assert t[0] == "tension"
        self.mid, self.velocity = f64(t[1]), f64(t[2])
        m = next(it).split()
        assert m[0] == "model"
        self.dt, self.damping = f64(m[1]), f64(m[2])
        n, nb = int(m[3]), int(m[4])
        self.p = []
        for _ in range(n):
            s = next(it).split()
            assert s[0] == "p"
            x, y, vx, vy, w, r, mass, inertia = map(f64, s[1:9])
            self.p.append(dict(x=x, y=y, vx=vx, vy=vy, w=w, r=r, m=mass, I=inertia, driven=int(s[9])))
        self.b = []
        state_len = library().dembond_state_len()
        for _ in range(nb):
            s = next(it).split()
            assert s[0] == "b"
            if len(s) - 3 != state_len:
                raise ValueError(f"{path}: a bond with {len(s) - 3} state values, the library's "
                                 f"state has {state_len} (exported by another ABI?)")
            self.b.append((int(s[1]), int(s[2]), [f64(h) for h in s[3:]]))

    def law_key(self):
        key = library().dembond_law_kind_key(self.law)
        if key is None:
            raise ValueError(f"law id {self.law} is not one of the library's laws")
        return key.decode()

    def bond_coeff(self, thickness=1.0):
        unit = "stress" if self.strength_unit == 1 else "force"
        return (f"{self.law_key()} kn {self.kn!r} ks {self.ks!r} tensile {self.tensile!r} "
                f"shear {self.shear!r} friction {self.friction!r} gf {self.gf!r} strength {unit} "
                f"thickness {thickness!r}")

    def initial_elastic_energy(self):
        return sum(0.5 * s[1] ** 2 / self.kn + 0.5 * s[2] ** 2 / self.ks for _, _, s in self.b)

    def write_data(self, path, mass_include):
        """Atom types: 1 free, 2 left grip, 3 right grip. Masses go to `mass_include` as set
        commands (read_data would recompute them from a density, not to the bit)."""
        xs = [q["x"] for q in self.p]
        ys = [q["y"] for q in self.p]
        rmax = max(q["r"] for q in self.p)
        margin = 0.02 * (max(xs) - min(xs)) + 10 * rmax
        out = ["dembond tension specimen exported by the bundled driver", "",
               f"{len(self.p)} atoms", f"{len(self.b)} bonds", "3 atom types", "1 bond types", "",
               f"{min(xs) - margin!r} {max(xs) + margin!r} xlo xhi",
               f"{min(ys) - margin!r} {max(ys) + margin!r} ylo yhi",
               "-0.5 0.5 zlo zhi", "", "Atoms # bpm/sphere", ""]
        for k, q in enumerate(self.p):
            typ = 1 if not q["driven"] else (2 if q["x"] < self.mid else 3)
            out.append(f"{k + 1} 1 {typ} {2.0 * q['r']!r} 1.0 {q['x']!r} {q['y']!r} 0.0")
        out += ["", "Velocities", ""]
        for k, q in enumerate(self.p):
            out.append(f"{k + 1} {q['vx']!r} {q['vy']!r} 0.0 0.0 0.0 {q['w']!r}")
        out += ["", "Bonds", ""]
        for k, (i, j, _) in enumerate(self.b):
            out.append(f"{k + 1} 1 {i + 1} {j + 1}")
        Path(path).write_text("\n".join(out) + "\n")
        Path(mass_include).write_text("".join(f"set atom {k + 1} mass {q['m']!r}\n" for k, q in enumerate(self.p)))
        return max(q["r"] for q in self.p)
