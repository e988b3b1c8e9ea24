"""A hexagonal layer of touching disks (nx x ny, radius R) as a LAMMPS data file (atom_style
bpm/sphere, 2D) with a bond at every contact: 100 x 100 gives 10,000 disks and 29,601 bonds.
Atom types: 1 free, 2 left grip, 3 right grip (the first / last `grip` columns)."""
import math
import sys
from pathlib import Path


def layer(nx=100, ny=100, radius=1e-3, grip=2):
    d = 2.0 * radius
    h = d * math.sqrt(3.0) / 2.0
    atoms, index = [], {}
    for j in range(ny):
        for i in range(nx):
            x = i * d + (0.5 * d if j % 2 else 0.0)
            y = j * h
            typ = 2 if i < grip else (3 if i >= nx - grip else 1)
            index[(i, j)] = len(atoms) + 1
            atoms.append((x, y, typ))
    bonds = []
    for j in range(ny):
        for i in range(nx):
            a = index[(i, j)]
            if i + 1 < nx:
                bonds.append((a, index[(i + 1, j)]))
            if j + 1 < ny:
                # the row above is shifted by +d/2 on odd rows
                for di in ((0, 1) if j % 2 else (-1, 0)):
                    if 0 <= i + di < nx:
                        bonds.append((a, index[(i + di, j + 1)]))
    return atoms, bonds


def write(path, nx=100, ny=100, radius=1e-3, density=2400.0):
    atoms, bonds = layer(nx, ny, radius)
    xs = [a[0] for a in atoms]
    ys = [a[1] for a in atoms]
    m = 20 * radius
    out = ["hexagonal layer", "", f"{len(atoms)} atoms", f"{len(bonds)} bonds", "3 atom types",
           "1 bond types", "", f"{min(xs) - m!r} {max(xs) + m!r} xlo xhi",
           f"{min(ys) - m!r} {max(ys) + m!r} ylo yhi", "-0.5 0.5 zlo zhi", "", "Atoms # bpm/sphere", ""]
    # 2D: mass = density * pi r^2 (per metre of thickness), set through the density column
    for k, (x, y, typ) in enumerate(atoms):
        out.append(f"{k + 1} 1 {typ} {2 * radius!r} {density!r} {x!r} {y!r} 0.0")
    out += ["", "Bonds", ""]
    out += [f"{k + 1} 1 {a} {b}" for k, (a, b) in enumerate(bonds)]
    Path(path).write_text("\n".join(out) + "\n")
    return len(atoms), len(bonds)


if __name__ == "__main__":
    print(write(sys.argv[1] if len(sys.argv) > 1 else "hex_layer.data"))
