// A C++ program that uses an installed dembond (scripts/install.sh): one exponential softening
// bond, one tensile step past its elastic limit. Exits nonzero unless 0 < D_f < 1.
#include <dembond.h>

#include <cstdio>

int main() {
    if (dembond_abi_version() != DEMBOND_ABI_VERSION) {
        std::fprintf(stderr, "library ABI %u, header ABI %u\n", dembond_abi_version(),
                     static_cast<unsigned>(DEMBOND_ABI_VERSION));
        return 1;
    }
    // Fields by name, so that a renamed field fails to compile; the rest stay zero (defaults).
    DembondLawParams law{};
    law.law = DEMBOND_LAW_KIND_EXPONENTIAL_SOFTENING;
    law.strength_unit = DEMBOND_STRENGTH_UNIT_FORCE;
    law.kn = 33e9;
    law.ks = 16.5e9;
    law.tensile_strength = 35e3;
    law.shear_strength = 35e3;
    law.friction = 0.5;
    law.fracture_energy = 25.0;
    DembondGeometry geo{};
    geo.radius_1 = 5e-3;
    geo.radius_2 = 5e-3;
    geo.area_kind = DEMBOND_AREA_KIND_DISK2D;
    geo.thickness = 1.0;

    double state[DEMBOND_STATE_LEN];
    DembondStatus status = dembond_bond_create(&law, &geo, state);
    if (status == DEMBOND_STATUS_OK) {
        const double elastic_limit = law.tensile_strength / law.kn;  // m
        // Compression positive: an opening of 1.5 elastic limits in one step.
        status = dembond_bond_update_2d(&law, state, -1.5 * elastic_limit, 0.0, nullptr);
    }
    DembondResponse r{};
    if (status == DEMBOND_STATUS_OK) status = dembond_bond_query(&law, state, &r);
    if (status != DEMBOND_STATUS_OK) {
        char message[256];
        dembond_last_error_message(message, sizeof message);
        std::fprintf(stderr, "dembond: %s (%s)\n", dembond_status_message(status), message);
        return 1;
    }
    std::printf("dembond %s, ABI %u: F_n = %.6g N, D_f = %.6g\n", dembond_version(),
                dembond_abi_version(), r.force_normal, r.damage);
    return r.damage > 0.0 && r.damage < 1.0 ? 0 : 1;
}
