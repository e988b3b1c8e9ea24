"""Minimal ctypes binding of libdembond (include/dembond.h, ABI 3), for the YADE cross-checks.

Only what the comparisons need: create a bond, update it in 2D or 3D, query it, and read the
per-bond constants (S_n, A*g_f) that `dembond_bond_create` wrote into the caller-owned state block.
Nothing of the library's tables is repeated here: the state length comes from
`dembond_state_len()`, the slots from `dembond_state_slot_key(i)` (`SLOTS`, key -> slot, and
`SLOT_<KEY>`), the law ids from `dembond_law_kind_from_key` (`LAWS`, `LAW_<KEY>`), all read when
the library is loaded, on first use of any of them. The library is found in
${CARGO_TARGET_DIR:-<repo>/target}/release and built with `cargo build --release` if it is missing.
"""

import ctypes as C
import os
import subprocess

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.abspath(os.path.join(HERE, "..", ".."))

# Enumerations the library has no key table for (DEMBOND_STRENGTH_UNIT_*, DEMBOND_AREA_KIND_*).
UNIT_FORCE = 0
UNIT_STRESS = 1
AREA_DISK2D = 0
AREA_SPHERE = 1

# The laws this binding names, by the library's keys; their ids are the library's
# (dembond_law_kind_from_key), bound to LAW_<KEY> at load.
LAW_KEYS = ("contact_bond", "linear_softening", "exponential_softening")

# Bound from the library when it is loaded (lib(), on first use of any of them):
#   STATE_LEN   dembond_state_len()
#   SLOTS       state slot key -> index, from dembond_state_slot_key(i), i < STATE_LEN
#   SLOT_<KEY>  each of those, e.g. SLOT_DAMAGE
#   LAWS        law key -> DEMBOND_LAW_KIND_* value, from dembond_law_kind_from_key
#   LAW_<KEY>   each of those, e.g. LAW_EXPONENTIAL_SOFTENING
_LOADED_NAMES = ("STATE_LEN", "SLOTS", "LAWS")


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
        # ABI 3: relative to the direction's u_e (dimensionless), 0 = the default 1e-6; it was an
        # absolute length (m), `newton_tolerance`, before.
        ("newton_relative_tolerance", C.c_double),
        ("newton_max_iterations", C.c_uint32),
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
        # ABI 3: this bond's status (a DembondStatus; `reserved` before).
        ("status", C.c_int32),
    ]


class BondProperties(C.Structure):
    _fields_ = [
        ("strength_normal", C.c_double),
        ("strength_shear", C.c_double),
        ("area", C.c_double),
        ("fracture_work", C.c_double),
        ("law", C.c_uint32),
        ("broken", C.c_uint32),
    ]


def release_dir():
    return os.path.join(os.environ.get("CARGO_TARGET_DIR") or os.path.join(REPO, "target"), "release")


def library_path(build=True):
    path = os.path.join(release_dir(), "libdembond.so")
    if build and not os.path.exists(path):
        subprocess.run(["cargo", "build", "--release", "--lib"], cwd=REPO, check=True)
    return path


# ABI versions whose struct layouts and entry points are the ones declared here.
KNOWN_ABI = (3,)


def header_abi_version():
    with open(os.path.join(REPO, "include", "dembond.h")) as f:
        for line in f:
            if line.startswith("#define DEMBOND_ABI_VERSION"):
                return int(line.split()[2])
    return None


_LIB = None


def _declare(L):
    L.dembond_abi_version.restype = C.c_uint32
    L.dembond_state_len.restype = C.c_size_t
    L.dembond_status_message.restype = C.c_char_p
    L.dembond_status_message.argtypes = [C.c_int32]
    L.dembond_last_error_message.restype = C.c_size_t
    L.dembond_last_error_message.argtypes = [C.c_char_p, C.c_size_t]
    L.dembond_state_slot_key.restype = C.c_char_p
    L.dembond_state_slot_key.argtypes = [C.c_size_t]
    L.dembond_state_slot_from_key.restype = C.c_int32
    L.dembond_state_slot_from_key.argtypes = [C.c_char_p, C.POINTER(C.c_size_t)]
    L.dembond_law_kind_from_key.restype = C.c_int32
    L.dembond_law_kind_from_key.argtypes = [C.c_char_p, C.POINTER(C.c_uint32)]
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
    L.dembond_bond_properties.restype = C.c_int32
    L.dembond_bond_properties.argtypes = [
        C.POINTER(LawParams), C.POINTER(C.c_double), C.POINTER(BondProperties)]


def _last_error(L):
    buf = C.create_string_buffer(1024)
    L.dembond_last_error_message(buf, 1024)
    return buf.value.decode()


def _tables(L):
    """The state length, slot keys and law ids, from the library's own tables."""
    n = L.dembond_state_len()
    slots = {}
    for i in range(n):
        key = L.dembond_state_slot_key(i)
        if key is None:
            raise RuntimeError("dembond: state slot %d of %d has no key" % (i, n))
        back = C.c_size_t()
        if L.dembond_state_slot_from_key(key, C.byref(back)) != 0 or back.value != i:
            raise RuntimeError("dembond: slot key %r does not map back to slot %d" % (key, i))
        slots[key.decode()] = i
    laws = {}
    for key in LAW_KEYS:
        law = C.c_uint32()
        if L.dembond_law_kind_from_key(key.encode(), C.byref(law)) != 0:
            raise RuntimeError("dembond: law %r: %s" % (key, _last_error(L)))
        laws[key] = law.value
    return n, slots, laws


def lib():
    global _LIB, STATE_LEN, SLOTS, LAWS
    if _LIB is None:
        L = C.CDLL(library_path())
        L.dembond_abi_version.restype = C.c_uint32
        version = L.dembond_abi_version()
        header = header_abi_version()
        if version not in KNOWN_ABI or version != header:
            raise RuntimeError("dembond ABI mismatch: library %d, include/dembond.h %s, this binding "
                               "knows %s" % (version, header, KNOWN_ABI))
        _declare(L)
        STATE_LEN, SLOTS, LAWS = _tables(L)
        g = globals()
        for key, i in SLOTS.items():
            g["SLOT_" + key.upper()] = i
        for key, law in LAWS.items():
            g["LAW_" + key.upper()] = law
        _LIB = L
    return _LIB


def __getattr__(name):
    """STATE_LEN, SLOTS, LAWS, SLOT_<KEY> and LAW_<KEY> load the library on first use."""
    if name in _LOADED_NAMES or name.startswith(("SLOT_", "LAW_")):
        lib()
        if name in globals():
            return globals()[name]
    raise AttributeError("module %r has no attribute %r" % (__name__, name))


def _check(status, what):
    if status != 0:
        raise RuntimeError("%s: %s (%s)" % (what, lib().dembond_status_message(status).decode(),
                                            _last_error(lib())))


class Bond:
    """One bond: parameters, geometry and its caller-owned state block."""

    def __init__(self, law, kn, ks, tensile, shear, friction, fracture_energy, r1, r2,
                 area_kind=AREA_DISK2D, thickness=1.0, unit=UNIT_FORCE, dim=2):
        L = lib()
        self.params = LawParams(law=law, strength_unit=unit, kn=kn, ks=ks, tensile_strength=tensile,
                                shear_strength=shear, friction=friction,
                                fracture_energy=fracture_energy)
        self.geometry = Geometry(radius_1=r1, radius_2=r2, area_kind=area_kind, thickness=thickness)
        self.state = (C.c_double * STATE_LEN)()
        self.dim = dim
        self.out = Response()
        self._shear = (C.c_double * 3)(0.0, 0.0, 0.0)
        _check(L.dembond_bond_create(C.byref(self.params), C.byref(self.geometry), self.state),
               "dembond_bond_create")

    def clone(self):
        b = Bond.__new__(Bond)
        b.params, b.geometry, b.dim = self.params, self.geometry, self.dim
        b.state = (C.c_double * STATE_LEN)(*self.state)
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

    def slot(self, key):
        """The state block's value under the library's slot key (dembond_state_slot_key)."""
        return self.state[SLOTS[key]]

    # Per-bond constants fixed at creation (read from the state block, not re-derived).
    def strength_normal(self):
        return self.slot("strength_normal")

    def fracture_work(self):
        """A*g_f (J): the area is in the state, the work from dembond_bond_properties."""
        p = BondProperties()
        _check(lib().dembond_bond_properties(C.byref(self.params), self.state, C.byref(p)),
               "dembond_bond_properties")
        return p.fracture_work

    def stiffness_normal(self):
        return self.query().stiffness_normal
