"""Minimal ctypes binding of libdembond (include/dembond.h), for the YADE cross-checks.

Only what the comparisons need: create a bond, update it in 2D or 3D, query it, and read the
per-bond constants (S_n, A*g_f) that `dembond_bond_create` wrote into the caller-owned state block
(layout: src/state.rs). The library is found in ${CARGO_TARGET_DIR:-<repo>/target}/release and
built with `cargo build --release` if it is missing.
"""

import ctypes as C
import os
import subprocess

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.abspath(os.path.join(HERE, "..", ".."))

LAW_CONTACT_BOND = 1
LAW_LINEAR_SOFTENING = 2
LAW_EXPONENTIAL_SOFTENING = 3
UNIT_FORCE = 0
UNIT_STRESS = 1
AREA_DISK2D = 0
AREA_SPHERE = 1

# Slots of the state block (src/state.rs, BondState): the header names 1, 2, 6, 7, 11, 12, 13.
SLOT_FORCE_NORMAL = 1
SLOT_APPROACH = 5
SLOT_DAMAGE = 6
SLOT_BROKEN = 7
SLOT_STRENGTH_NORMAL = 8
SLOT_STRENGTH_SHEAR = 9
SLOT_FRACTURE_WORK = 10
SLOT_DISSIPATED_NORMAL = 11


class LawParams(C.Structure):
    _fields_ = [
        ("law", C.c_uint32),
        ("strength_unit", C.c_uint32),
        ("kn", C.c_double),
        ("ks", C.c_double),
        ("tensile_strength", C.c_double),
        ("shear_strength", C.c_double),
        ("friction", C.c_double),
        ("fracture_energy", C.c_double),
        ("newton_tolerance", C.c_double),
        ("newton_max_iterations", C.c_uint32),
        # ABI 1: `reserved` (zero); ABI 2: `inversion` (0 = the paper's Newton-Raphson). Same layout.
        ("inversion", C.c_uint32),
    ]


class Geometry(C.Structure):
    _fields_ = [
        ("radius_1", C.c_double),
        ("radius_2", C.c_double),
        ("area_kind", C.c_uint32),
        ("reserved", C.c_uint32),
        ("thickness", C.c_double),
        ("area", C.c_double),
        ("overlap", C.c_double),
    ]


class Response(C.Structure):
    _fields_ = [
        ("force_normal", C.c_double),
        ("force_shear", C.c_double * 3),
        ("damage", C.c_double),
        ("elastic_energy", C.c_double),
        ("dissipated_normal", C.c_double),
        ("dissipated_shear", C.c_double),
        ("friction_work", C.c_double),
        ("stiffness_normal", C.c_double),
        ("stiffness_shear", C.c_double),
        ("broken", C.c_uint32),
        ("newton_iterations", C.c_uint32),
        ("newton_fallback", C.c_uint32),
        ("reserved", C.c_uint32),
    ]


def release_dir():
    return os.path.join(os.environ.get("CARGO_TARGET_DIR") or os.path.join(REPO, "target"), "release")


def library_path(build=True):
    path = os.path.join(release_dir(), "libdembond.so")
    if build and not os.path.exists(path):
        subprocess.run(["cargo", "build", "--release", "--lib"], cwd=REPO, check=True)
    return path


# ABI versions whose struct layouts are the ones declared here (2 renamed a reserved field).
KNOWN_ABI = (1, 2)


def header_abi_version():
    with open(os.path.join(REPO, "include", "dembond.h")) as f:
        for line in f:
            if line.startswith("#define DEMBOND_ABI_VERSION"):
                return int(line.split()[2])
    return None


_LIB = None


def lib():
    global _LIB
    if _LIB is None:
        L = C.CDLL(library_path())
        L.dembond_abi_version.restype = C.c_uint32
        L.dembond_state_len.restype = C.c_size_t
        L.dembond_status_message.restype = C.c_char_p
        L.dembond_status_message.argtypes = [C.c_int32]
        L.dembond_last_error_message.restype = C.c_size_t
        L.dembond_last_error_message.argtypes = [C.c_char_p, C.c_size_t]
        L.dembond_bond_create.restype = C.c_int32
        L.dembond_bond_create.argtypes = [C.POINTER(LawParams), C.POINTER(Geometry), C.POINTER(C.c_double)]
        L.dembond_bond_update_2d.restype = C.c_int32
        L.dembond_bond_update_2d.argtypes = [
            C.POINTER(LawParams), C.POINTER(C.c_double), C.c_double, C.c_double, C.POINTER(Response)]
        L.dembond_bond_update_3d.restype = C.c_int32
        L.dembond_bond_update_3d.argtypes = [
            C.POINTER(LawParams), C.POINTER(C.c_double), C.c_double, C.POINTER(C.c_double),
            C.POINTER(Response)]
        L.dembond_bond_query.restype = C.c_int32
        L.dembond_bond_query.argtypes = [C.POINTER(LawParams), C.POINTER(C.c_double), C.POINTER(Response)]
        version = L.dembond_abi_version()
        header = header_abi_version()
        if version not in KNOWN_ABI or version != header or L.dembond_state_len() != 16:
            raise RuntimeError("dembond ABI mismatch: library %d, include/dembond.h %s, this binding "
                               "knows %s; state length %d" % (version, header, KNOWN_ABI,
                                                               L.dembond_state_len()))
        _LIB = L
    return _LIB


def _check(status, what):
    if status != 0:
        buf = C.create_string_buffer(1024)
        lib().dembond_last_error_message(buf, 1024)
        raise RuntimeError("%s: %s (%s)" % (what, lib().dembond_status_message(status).decode(),
                                            buf.value.decode()))


class Bond:
    """One bond: parameters, geometry and its caller-owned state block."""

    def __init__(self, law, kn, ks, tensile, shear, friction, fracture_energy, r1, r2,
                 area_kind=AREA_DISK2D, thickness=1.0, unit=UNIT_FORCE, dim=2):
        self.params = LawParams(law=law, strength_unit=unit, kn=kn, ks=ks, tensile_strength=tensile,
                                shear_strength=shear, friction=friction,
                                fracture_energy=fracture_energy)
        self.geometry = Geometry(radius_1=r1, radius_2=r2, area_kind=area_kind, thickness=thickness)
        self.state = (C.c_double * 16)()
        self.dim = dim
        self.out = Response()
        self._shear = (C.c_double * 3)(0.0, 0.0, 0.0)
        _check(lib().dembond_bond_create(C.byref(self.params), C.byref(self.geometry), self.state),
               "dembond_bond_create")

    def clone(self):
        b = Bond.__new__(Bond)
        b.params, b.geometry, b.dim = self.params, self.geometry, self.dim
        b.state = (C.c_double * 16)(*self.state)
        b.out = Response()
        b._shear = (C.c_double * 3)(0.0, 0.0, 0.0)
        return b

    def update(self, du_n, du_s=0.0):
        """Advance by the normal increment du_n (m, compression positive); returns the Response."""
        if self.dim == 2:
            st = lib().dembond_bond_update_2d(C.byref(self.params), self.state, du_n, du_s,
                                              C.byref(self.out))
        else:
            self._shear[0] = du_s
            st = lib().dembond_bond_update_3d(C.byref(self.params), self.state, du_n, self._shear,
                                              C.byref(self.out))
        _check(st, "dembond_bond_update_%dd" % self.dim)
        return self.out

    def query(self):
        r = Response()
        _check(lib().dembond_bond_query(C.byref(self.params), self.state, C.byref(r)), "query")
        return r

    # Per-bond constants fixed at creation (read from the state block, not re-derived).
    def strength_normal(self):
        return self.state[SLOT_STRENGTH_NORMAL]

    def fracture_work(self):
        return self.state[SLOT_FRACTURE_WORK]

    def stiffness_normal(self):
        return self.query().stiffness_normal
