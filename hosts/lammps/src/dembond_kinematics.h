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

/* An atom's part of the step, the same for all its bonds: its radius r, rotation vector
   phi = w dt (rad) and the coefficients s1, s2 of R(phi) (turn_coefficients). */
struct Arm {
  double r, phi[3], s1, s2;
};

inline Arm arm(double r, const double phi[3])
{
  Arm m{r, {phi[0], phi[1], phi[2]}, 0.0, 0.0};
  turn_coefficients(dot(phi, phi), m.s1, m.s2);
  return m;
}

/* One bond's step. In: d, d0 (bond vectors, m), len0 = |d0| and n0 = d0 / len0 (the previous
   step's len and n), len = |d| and inv = 1 / len (the caller computes them for many bonds at
   once), the atoms' arms. Out: the new normal n = d / len, du_n, the slip ds (m). */
inline void step(const double d[3], const double d0[3], double len0, const double n0[3],
                 const Arm &a, const Arm &b, double len, double inv, double n[3], double &du_n,
                 double ds[3])
{
  for (int k = 0; k < 3; k++) n[k] = d[k] * inv;
  du_n = -(len - len0);
  double ta[3], tb[3], c1[3], c2[3];
  cross(a.phi, n0, c1);
  cross(a.phi, c1, c2);
  for (int k = 0; k < 3; k++) ta[k] = a.s1 * c1[k] + a.s2 * c2[k];
  cross(b.phi, n0, c1);
  cross(b.phi, c1, c2);
  for (int k = 0; k < 3; k++) tb[k] = b.s1 * c1[k] + b.s2 * c2[k];
  for (int k = 0; k < 3; k++) ds[k] = (d[k] - d0[k]) - a.r * ta[k] - b.r * tb[k];
}

/* An atom's part of the 2D step (spin phi about z): R(phi) n0 - n0 = s1 phi t0 - s2 phi^2 n0,
   times the radius r, as its components t = r s1 phi along t0 and p = r s2 phi^2 along n0. */
struct Arm2 {
  double t, p;
};

inline Arm2 arm_2d(double r, double phi)
{
  double s1, s2;
  turn_coefficients(phi * phi, s1, s2);
  return Arm2{r * s1 * phi, r * s2 * phi * phi};
}

/* The same in 2D (z = 0), given len = |d| and inv = 1 / len (the caller computes them for many
   bonds at once): the new normal n, du_n and du_s = ds.t, t = z x n. */
inline void step_2d(const double d[2], const double d0[2], double len0, const double n0[2],
                    Arm2 a, Arm2 b, double len, double inv, double n[2], double &du_n,
                    double &du_s)
{
  n[0] = d[0] * inv;
  n[1] = d[1] * inv;
  du_n = -(len - len0);
  const double t = a.t + b.t, p = a.p + b.p;
  const double dsx = (d[0] - d0[0]) - (-t * n0[1] - p * n0[0]);
  const double dsy = (d[1] - d0[1]) - (t * n0[0] - p * n0[1]);
  du_s = -dsx * n[1] + dsy * n[0];
}

}    // namespace dembond_kinematics

#endif
