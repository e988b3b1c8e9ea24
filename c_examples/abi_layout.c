/*
 * Prints the ABI facts of the header it is compiled against, one "name value" per line: the ABI
 * version, the state length and slots, the enum values, and sizeof and field offsets of every
 * public struct. tests/abi_layout.rs compares them with the Rust side and with the table
 * committed for this ABI version (tests/data/abi_v<N>.txt).
 */
#include "dembond.h"

#include <stddef.h>
#include <stdio.h>

#define VALUE(name) printf("%s %lu\n", #name, (unsigned long)(name))
#define FIELD(type, field) printf("offsetof(%s.%s) %lu\n", #type, #field, (unsigned long)offsetof(type, field))

static void constants(void) {
    VALUE(DEMBOND_ABI_VERSION);
    printf("dembond_abi_version() %lu\n", (unsigned long)dembond_abi_version());
    VALUE(DEMBOND_STATE_LEN);
    VALUE(DEMBOND_SLOT_TAG);
    VALUE(DEMBOND_SLOT_FORCE_NORMAL);
    VALUE(DEMBOND_SLOT_FORCE_SHEAR);
    VALUE(DEMBOND_SLOT_APPROACH);
    VALUE(DEMBOND_SLOT_DAMAGE);
    VALUE(DEMBOND_SLOT_BROKEN);
    VALUE(DEMBOND_SLOT_STRENGTH_NORMAL);
    VALUE(DEMBOND_SLOT_STRENGTH_SHEAR);
    VALUE(DEMBOND_SLOT_DISSIPATED_NORMAL);
    VALUE(DEMBOND_SLOT_DISSIPATED_SHEAR);
    VALUE(DEMBOND_SLOT_FRICTION_WORK);
    VALUE(DEMBOND_SLOT_APPROACH_REFERENCE);
    VALUE(DEMBOND_SLOT_APPROACH_PLASTIC);
    VALUE(DEMBOND_SLOT_AREA);
    VALUE(DEMBOND_NEWTON_DEFAULT_MAX_ITERATIONS);
    VALUE(DEMBOND_NEWTON_MAX_ITERATIONS);
    VALUE(DEMBOND_LAW_KIND_CONTACT_BOND);
    VALUE(DEMBOND_LAW_KIND_LINEAR_SOFTENING);
    VALUE(DEMBOND_LAW_KIND_EXPONENTIAL_SOFTENING);
    VALUE(DEMBOND_STRENGTH_UNIT_FORCE);
    VALUE(DEMBOND_STRENGTH_UNIT_STRESS);
    VALUE(DEMBOND_AREA_KIND_DISK2D);
    VALUE(DEMBOND_AREA_KIND_SPHERE);
    VALUE(DEMBOND_AREA_KIND_GIVEN);
    VALUE(DEMBOND_INVERSION_METHOD_PAPER);
    VALUE(DEMBOND_INVERSION_METHOD_PAPER_FROM_ESTIMATE);
    VALUE(DEMBOND_INVERSION_METHOD_LOG_NEWTON);
    VALUE(DEMBOND_INVERSION_METHOD_LAMBERT_W);
    VALUE(DEMBOND_INVERSION_METHOD_PAPER_FROM_FORCE);
}

static void statuses(void) {
    VALUE(DEMBOND_STATUS_OK);
    VALUE(DEMBOND_STATUS_NULL_POINTER);
    VALUE(DEMBOND_STATUS_UNKNOWN_LAW);
    VALUE(DEMBOND_STATUS_INVALID_PARAMETER);
    VALUE(DEMBOND_STATUS_INVALID_GEOMETRY);
    VALUE(DEMBOND_STATUS_SNAP_BACK);
    VALUE(DEMBOND_STATUS_NON_FINITE_INPUT);
    VALUE(DEMBOND_STATUS_INVALID_STATE);
    VALUE(DEMBOND_STATUS_LAW_MISMATCH);
    VALUE(DEMBOND_STATUS_PANIC);
    VALUE(DEMBOND_STATUS_PARAMETER_MISMATCH);
    VALUE(sizeof(DembondStatus));
}

static void inputs(void) {
    VALUE(sizeof(DembondLawParams));
    FIELD(DembondLawParams, law);
    FIELD(DembondLawParams, strength_unit);
    FIELD(DembondLawParams, kn);
    FIELD(DembondLawParams, ks);
    FIELD(DembondLawParams, tensile_strength);
    FIELD(DembondLawParams, shear_strength);
    FIELD(DembondLawParams, friction);
    FIELD(DembondLawParams, fracture_energy);
    FIELD(DembondLawParams, newton_relative_tolerance);
    FIELD(DembondLawParams, newton_max_iterations);
    FIELD(DembondLawParams, inversion);
    VALUE(sizeof(DembondGeometry));
    FIELD(DembondGeometry, radius_1);
    FIELD(DembondGeometry, radius_2);
    FIELD(DembondGeometry, area_kind);
    FIELD(DembondGeometry, reserved);
    FIELD(DembondGeometry, thickness);
    FIELD(DembondGeometry, area);
    FIELD(DembondGeometry, overlap);
}

static void outputs(void) {
    VALUE(sizeof(DembondResponse));
    FIELD(DembondResponse, force_normal);
    FIELD(DembondResponse, force_shear);
    FIELD(DembondResponse, damage);
    FIELD(DembondResponse, elastic_energy);
    FIELD(DembondResponse, dissipated_normal);
    FIELD(DembondResponse, dissipated_shear);
    FIELD(DembondResponse, friction_work);
    FIELD(DembondResponse, stiffness_normal);
    FIELD(DembondResponse, stiffness_shear);
    FIELD(DembondResponse, broken);
    FIELD(DembondResponse, newton_iterations);
    FIELD(DembondResponse, newton_fallback);
    FIELD(DembondResponse, status);
    VALUE(sizeof(DembondBondProperties));
    FIELD(DembondBondProperties, strength_normal);
    FIELD(DembondBondProperties, strength_shear);
    FIELD(DembondBondProperties, area);
    FIELD(DembondBondProperties, fracture_work);
    FIELD(DembondBondProperties, law);
    FIELD(DembondBondProperties, broken);
    VALUE(sizeof(DembondDirectionLimits));
    FIELD(DembondDirectionLimits, alpha);
    FIELD(DembondDirectionLimits, stiffness);
    FIELD(DembondDirectionLimits, strength);
    FIELD(DembondDirectionLimits, elastic_limit);
    FIELD(DembondDirectionLimits, softening_limit);
    FIELD(DembondDirectionLimits, fracture_energy);
}

int main(void) {
    constants();
    statuses();
    inputs();
    outputs();
    return 0;
}
