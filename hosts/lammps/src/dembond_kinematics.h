/* The positions-based bond kinematics of bond_style dembond (see hosts/lammps/README.md,
 * "How it works"): plain functions of two atoms' positions, spins and radii, shared by 2D and 3D.
 *
 * A bond runs from atom a (the lower tag) to atom b. Per step, from the bond vector d = x_b - x_a
 * now and d0 at the bond's last update:
 *   du_n = -(|d| - |d0|)                                   (compression positive, Eq. (7))
 *   ds   = (d - d0) - r_a (R(w_a dt) n0 - n0) - r_b (R(w_b dt) n0 - n0)
 * ds is the slip of b's contact point (x_b - r_b n) against a's (x_a + r_a n): the arms r n0 turn
 * with their atoms by the finite rotations R(phi) of the step (Rodrigues), so a pair of touching
 * atoms that turns rigidly slips by nothing. The shear increment is ds in the tangent plane of
 * the new normal n = d/|d| (3D), or ds.t with t = z x n (2D). */
#ifndef DEMBOND_KINEMATICS_H
#define DEMBOND_KINEMATICS_H

#include <cmath>

namespace dembond_kinematics {

inline void cross(const double a[3], const double b[3], double out[3])
{
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}

inline double dot(const double a[3], const double b[3])
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* s1 = sin(t)/t and s2 = (1 - cos t)/t^2 from t2 = t^2. */
inline void turn_coefficients(double t2, double &s1, double &s2)
{
  if (t2 < 1e-8) {    // t < 1e-4: the series, to well inside the last bit
    s1 = 1.0 - t2 / 6.0;
    s2 = 0.5 - t2 / 24.0;
  } else {
    const double t = std::sqrt(t2), h = std::sin(0.5 * t);
    s1 = std::sin(t) / t;
    s2 = 2.0 * h * h / t2;
  }
}

/* R(phi) n0 - n0 for a unit vector n0 and the rotation vector phi (rad):
   s1 phi x n0 + s2 phi x (phi x n0). */
inline void arm_turn(const double n0[3], const double phi[3], double out[3])
{
  double s1, s2;
  turn_coefficients(dot(phi, phi), s1, s2);
  double c1[3], c2[3];
  cross(phi, n0, c1);
  cross(phi, c1, c2);
  for (int k = 0; k < 3; k++) out[k] = s1 * c1[k] + s2 * c2[k];
}

/* One bond's step. In: d, d0 (bond vectors, m), the atoms' radii and rotation vectors phi_a,
   phi_b (w dt, rad; zero where no time passes). Out: the new normal n, du_n, the slip ds (m). */
inline void step(const double d[3], const double d0[3], double r_a, double r_b,
                 const double phi_a[3], const double phi_b[3], double n[3], double &du_n,
                 double ds[3])
{
  const double len = std::sqrt(dot(d, d)), len0 = std::sqrt(dot(d0, d0));
  const double inv = 1.0 / len, inv0 = 1.0 / len0;
  const double n0[3] = {d0[0] * inv0, d0[1] * inv0, d0[2] * inv0};
  for (int k = 0; k < 3; k++) n[k] = d[k] * inv;
  du_n = -(len - len0);
  double ta[3], tb[3];
  arm_turn(n0, phi_a, ta);
  arm_turn(n0, phi_b, tb);
  for (int k = 0; k < 3; k++) ds[k] = (d[k] - d0[k]) - r_a * ta[k] - r_b * tb[k];
}

/* The same in 2D (z = 0, spins phi about z): the new normal n, du_n and du_s = ds.t, t = z x n.
   There R(phi) n0 - n0 = s1 phi t0 - s2 phi^2 n0. */
inline void step_2d(const double d[2], const double d0[2], double r_a, double r_b, double phi_a,
                    double phi_b, double n[2], double &du_n, double &du_s)
{
  const double len = std::sqrt(d[0] * d[0] + d[1] * d[1]);
  const double len0 = std::sqrt(d0[0] * d0[0] + d0[1] * d0[1]);
  const double inv = 1.0 / len, inv0 = 1.0 / len0;
  const double n0x = d0[0] * inv0, n0y = d0[1] * inv0;
  n[0] = d[0] * inv;
  n[1] = d[1] * inv;
  du_n = -(len - len0);
  double sa1, sa2, sb1, sb2;
  turn_coefficients(phi_a * phi_a, sa1, sa2);
  turn_coefficients(phi_b * phi_b, sb1, sb2);
  const double ta = r_a * sa1 * phi_a, na = r_a * sa2 * phi_a * phi_a;
  const double tb = r_b * sb1 * phi_b, nb = r_b * sb2 * phi_b * phi_b;
  const double dsx = (d[0] - d0[0]) - (-(ta + tb) * n0y - (na + nb) * n0x);
  const double dsy = (d[1] - d0[1]) - ((ta + tb) * n0x - (na + nb) * n0y);
  du_s = -dsx * n[1] + dsy * n[0];
}

}    // namespace dembond_kinematics

#endif
