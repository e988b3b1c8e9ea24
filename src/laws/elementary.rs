//! Elementary functions inlined into the softening update, each within a stated number of ulps
//! of libm's (the tests below measure them).
//!
//! The exponential law's common softening update evaluates one e^x, for the check of its start
//! of Eq. (15), and one e^x − 1, for the step along Eq. (10). A call to libm there costs more
//! than its arithmetic: every floating-point value live across the call is spilled to the stack
//! and reloaded (the x86-64 ABI saves no xmm register), so the check takes the inlined [`exp`]
//! (what that saves is measured in `docs/performance.md`). The Newton iterations of Eq. (15)
//! use [`exp_fused`] (and [`exp_fused_lanes`] for several bonds at once): with FMA instructions
//! its dependent chain is as short as libm's, without the call, and several of them pack into
//! vector registers.

/// Beyond this |x| [`exp`] hands over to libm (overflow, subnormal results, NaN).
const EXP_RANGE: f64 = 700.0;

/// 2^(j/64), j = 0 … 63, rounded to nearest (computed to 60 digits by
/// `scripts/exp_table.py`).
static EXP2_SIXTY_FOURTHS: [u64; 64] = [
    0x3ff0_0000_0000_0000,
    0x3ff0_2c9a_3e77_8061,
    0x3ff0_59b0_d315_8574,
    0x3ff0_8745_1875_9bc8,
    0x3ff0_b558_6cf9_890f,
    0x3ff0_e3ec_32d3_d1a2,
    0x3ff1_1301_d012_5b51,
    0x3ff1_429a_aea9_2de0,
    0x3ff1_72b8_3c7d_517b,
    0x3ff1_a35b_eb6f_cb75,
    0x3ff1_d487_3168_b9aa,
    0x3ff2_063b_8862_8cd6,
    0x3ff2_387a_6e75_6238,
    0x3ff2_6b45_65e2_7cdd,
    0x3ff2_9e9d_f51f_dee1,
    0x3ff2_d285_a6e4_030b,
    0x3ff3_06fe_0a31_b715,
    0x3ff3_3c08_b264_16ff,
    0x3ff3_71a7_373a_a9cb,
    0x3ff3_a7db_34e5_9ff7,
    0x3ff3_dea6_4c12_3422,
    0x3ff4_160a_21f7_2e2a,
    0x3ff4_4e08_6061_892d,
    0x3ff4_86a2_b5c1_3cd0,
    0x3ff4_bfda_d536_2a27,
    0x3ff4_f9b2_769d_2ca7,
    0x3ff5_342b_569d_4f82,
    0x3ff5_6f47_36b5_27da,
    0x3ff5_ab07_dd48_5429,
    0x3ff5_e76f_15ad_2148,
    0x3ff6_247e_b03a_5585,
    0x3ff6_6238_8255_2225,
    0x3ff6_a09e_667f_3bcd,
    0x3ff6_dfb2_3c65_1a2f,
    0x3ff7_1f75_e8ec_5f74,
    0x3ff7_5feb_5642_67c9,
    0x3ff7_a114_73eb_0187,
    0x3ff7_e2f3_36cf_4e62,
    0x3ff8_2589_994c_ce13,
    0x3ff8_68d9_9b44_92ed,
    0x3ff8_ace5_422a_a0db,
    0x3ff8_f1ae_9915_7736,
    0x3ff9_3737_b0cd_c5e5,
    0x3ff9_7d82_9fde_4e50,
    0x3ff9_c491_82a3_f090,
    0x3ffa_0c66_7b5d_e565,
    0x3ffa_5503_b23e_255d,
    0x3ffa_9e6b_5579_fdbf,
    0x3ffa_e89f_995a_d3ad,
    0x3ffb_33a2_b84f_15fb,
    0x3ffb_7f76_f2fb_5e47,
    0x3ffb_cc1e_904b_c1d2,
    0x3ffc_199b_dd85_529c,
    0x3ffc_67f1_2e57_d14b,
    0x3ffc_b720_dcef_9069,
    0x3ffd_072d_4a07_897c,
    0x3ffd_5818_dcfb_a487,
    0x3ffd_a9e6_03db_3285,
    0x3ffd_fc97_337b_9b5f,
    0x3ffe_502e_e78b_3ff6,
    0x3ffe_a4af_a2a4_90da,
    0x3ffe_fa1b_ee61_5a27,
    0x3fff_5076_5b6e_4540,
    0x3fff_a7c1_819e_90d8,
];

/// 64/ln 2, for k = the integer nearest to 64x/ln 2 in [`exp`] and [`exp_fused`].
const SIXTY_FOUR_OVER_LN2: f64 = 64.0 * std::f64::consts::LOG2_E;
/// ln 2/64 = LN2_64_HI + LN2_64_LO; the first has its low 21 bits clear, so k times it is exact
/// for |k| < 2²¹ (Cody–Waite).
const LN2_64_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000) / 64.0;
const LN2_64_LO: f64 = 2.981_585_826_985_293_3e-12;
/// Rounds to nearest when added (1.5·2⁵²; the baseline x86-64 target has no `roundsd`); the low
/// bits of the sum hold k as an integer.
const SHIFTER: f64 = 6_755_399_441_055_744.0;

/// 2^m·2^(j/64) for k = 64m + j held in the low bits of `shifted` (x·64/ln 2 + [`SHIFTER`]): the
/// table's entry with m added to its exponent field (the result stays normal for |x| ≤ 700).
#[inline(always)]
fn scale_of(shifted: f64) -> f64 {
    let k_bits = shifted.to_bits() as i64;
    let table = EXP2_SIXTY_FOURTHS[(k_bits & 63) as usize];
    f64::from_bits(table.wrapping_add(((k_bits >> 6) as u64) << 52))
}

/// e^x, within 2 ulps of libm's `exp` (the test finds at most 1), with no call for |x| ≤ 700.
///
/// x = (64m + j)·ln 2/64 + r, with k = 64m + j the integer nearest to 64x/ln 2 and ln 2/64 in
/// two parts (Cody–Waite: k times the first is exact), so |r| ≤ ln 2/128; then e^x =
/// 2^m·2^(j/64)·e^r, 2^(j/64) from the table, 2^m added to its exponent bits, and e^r by its
/// Taylor polynomial of degree 5 (the first term left out, r⁶/720, is below 4e-17 of e^r),
/// its terms below 1 summed first (Estrin's scheme: four multiplications deep), so that 1 + r
/// rounds once.
#[inline(always)]
#[allow(clippy::neg_cmp_op_on_partial_ord)] // the negation sends a NaN to libm: one compare
pub fn exp(x: f64) -> f64 {
    if !(x.abs() <= EXP_RANGE) {
        return x.exp();
    }
    let shifted = x * SIXTY_FOUR_OVER_LN2 + SHIFTER;
    let k = shifted - SHIFTER;
    let r = (x - k * LN2_64_HI) - k * LN2_64_LO;
    let scale = scale_of(shifted);
    let (r2, r4) = (r * r, (r * r) * (r * r));
    let small = (r + r2 * (1.0 / 2.0 + r * (1.0 / 6.0))) + r4 * (1.0 / 24.0 + r * (1.0 / 120.0));
    scale * (1.0 + small)
}

/// e^x by fused multiply-adds (`f64::mul_add`, rounded once each), within 2 ulps of libm's `exp`
/// (the test finds at most 1), with no call for |x| ≤ 700: the argument reduction and table of
/// [`exp`], its polynomial in Estrin's scheme with each product and sum fused. For the
/// iterations of Eq. (15), whose dependent chain this shortens against [`exp`] (and against a
/// call to libm) where the caller is compiled with FMA instructions
/// (`exponential_softening`'s dispatch); elsewhere `mul_add` is correct and slow (a call to
/// libm's `fma`), with the same result to the bit.
#[inline(always)]
#[allow(clippy::neg_cmp_op_on_partial_ord)] // the negation sends a NaN to libm: one compare
pub fn exp_fused(x: f64) -> f64 {
    if !(x.abs() <= EXP_RANGE) {
        return x.exp();
    }
    exp_fused_in_range([x])[0]
}

/// [`exp_fused`] of `N` arguments at once, each lane bit for bit `exp_fused(x[k])`: the same
/// operations lane by lane, which the compiler packs into vector registers (the table read lane
/// by lane). Where any |x| exceeds 700 (or is a NaN) every lane goes through [`exp_fused`].
#[inline(always)]
pub fn exp_fused_lanes<const N: usize>(x: [f64; N]) -> [f64; N] {
    if !x.iter().fold(true, |all, v| all & (v.abs() <= EXP_RANGE)) {
        return x.map(exp_fused);
    }
    exp_fused_in_range(x)
}

/// The arithmetic of [`exp_fused`] for arguments with |x| ≤ 700.
#[inline(always)]
fn exp_fused_in_range<const N: usize>(x: [f64; N]) -> [f64; N] {
    let shifted: [f64; N] = std::array::from_fn(|k| x[k].mul_add(SIXTY_FOUR_OVER_LN2, SHIFTER));
    let r: [f64; N] = std::array::from_fn(|k| {
        let kf = shifted[k] - SHIFTER;
        (-kf).mul_add(LN2_64_LO, (-kf).mul_add(LN2_64_HI, x[k]))
    });
    let scale: [f64; N] = std::array::from_fn(|k| scale_of(shifted[k]));
    std::array::from_fn(|k| {
        let r = r[k];
        let (r2, r4) = (r * r, (r * r) * (r * r));
        let low = r2.mul_add(r.mul_add(1.0 / 6.0, 1.0 / 2.0), r);
        let small = r4.mul_add(r.mul_add(1.0 / 120.0, 1.0 / 24.0), low);
        scale[k].mul_add(small, scale[k])
    })
}

/// Below this |x| [`exp_m1_nonpositive`] is a polynomial: a step of an explicit DEM moves κ by a
/// small fraction of the decay length δ, and libm's `exp_m1` is the slowest link of the update
/// (about twice `exp`).
pub(crate) const EXP_M1_POLYNOMIAL_RANGE: f64 = 1.0 / 64.0;

/// e^x − 1 for x ≤ 0: for |x| ≤ 1/64 the Taylor polynomial of degree 7 (the first term left out,
/// x⁸/8!, is below 1.2e-17 of the result; degree 5 below |x| = 1/1024), evaluated by Estrin's
/// scheme (no fused multiply-add on the baseline x86-64 target), within 2 ulps of `exp_m1`;
/// `exp_m1` beyond.
#[inline(always)]
pub fn exp_m1_nonpositive(x: f64) -> f64 {
    if x < -EXP_M1_POLYNOMIAL_RANGE {
        return x.exp_m1();
    }
    const C: [f64; 8] = [
        1.0,
        1.0 / 2.0,
        1.0 / 6.0,
        1.0 / 24.0,
        1.0 / 120.0,
        1.0 / 720.0,
        1.0 / 5040.0,
        1.0 / 40320.0,
    ];
    let (x2, x4) = (x * x, x * x * (x * x));
    let (a, b) = (C[0] + C[1] * x, C[2] + C[3] * x);
    if x >= -EXP_M1_SHORT_RANGE {
        // Degree 5: the first term left out, x⁶/720, is below 1.3e-18 of the result.
        return x * ((a + b * x2) + C[4] * x4);
    }
    let (c, d) = (C[4] + C[5] * x, C[6] + C[7] * x);
    x * ((a + b * x2) + (c + d * x2) * x4)
}

/// Below this |x| [`exp_m1_nonpositive`]'s polynomial has degree 5 (an explicit DEM's step is
/// mostly far below it).
const EXP_M1_SHORT_RANGE: f64 = 1.0 / 1024.0;

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance in ulps between two finite doubles of the same sign.
    fn ulps(a: f64, b: f64) -> u64 {
        a.to_bits().abs_diff(b.to_bits())
    }

    #[test]
    fn the_table_matches_exp2() {
        for (j, &bits) in EXP2_SIXTY_FOURTHS.iter().enumerate() {
            let t = f64::from_bits(bits);
            assert!(ulps(t, (j as f64 / 64.0).exp2()) <= 1, "j = {j}");
        }
    }

    #[test]
    fn exp_is_within_two_ulps_of_libm() {
        let mut worst = 0;
        let mut seed = 12345u64;
        for i in 0..400_000 {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let unit = (seed >> 11) as f64 / (1u64 << 53) as f64;
            // The Newton step's range (0 to a few tens) densely, then the whole inlined range.
            let x = if i % 2 == 0 {
                40.0 * unit
            } else {
                EXP_RANGE * (2.0 * unit - 1.0)
            };
            worst = worst.max(ulps(exp(x), x.exp()));
        }
        assert!(worst <= 2, "worst {worst} ulps");
        let ln2 = std::f64::consts::LN_2;
        for x in [1e-300, -1e-300, 1e-10, ln2 / 128.0, ln2, 700.0, -700.0] {
            assert!(ulps(exp(x), x.exp()) <= 2, "x = {x}");
        }
        assert_eq!(exp(0.0), 1.0);
        assert_eq!(exp(-0.0), 1.0);
        for x in [
            709.0,
            710.0,
            -745.0,
            -800.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ] {
            assert_eq!(exp(x), x.exp(), "x = {x}");
        }
        assert!(exp(f64::NAN).is_nan());
    }

    #[test]
    fn the_fused_exp_is_within_two_ulps_of_libm_and_the_same_in_lanes() {
        let mut worst = 0;
        let mut seed = 987u64;
        for i in 0..100_000 {
            let x: [f64; 4] = std::array::from_fn(|_| {
                seed = seed
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                let unit = (seed >> 11) as f64 / (1u64 << 53) as f64;
                if i % 2 == 0 {
                    40.0 * unit
                } else {
                    EXP_RANGE * (2.0 * unit - 1.0)
                }
            });
            let lanes = exp_fused_lanes(x);
            for k in 0..4 {
                assert_eq!(
                    lanes[k].to_bits(),
                    exp_fused(x[k]).to_bits(),
                    "x = {}",
                    x[k]
                );
                worst = worst.max(ulps(lanes[k], x[k].exp()));
            }
        }
        assert!(worst <= 2, "worst {worst} ulps");
        assert_eq!(exp_fused(0.0), 1.0);
        for odd in [710.0, -800.0, f64::INFINITY, f64::NEG_INFINITY] {
            let lanes = exp_fused_lanes([1.0, odd]);
            assert_eq!(lanes[0].to_bits(), exp_fused(1.0).to_bits());
            assert_eq!(lanes[1], odd.exp(), "x = {odd}");
        }
        assert!(exp_fused_lanes([1.0, f64::NAN])[1].is_nan());
    }

    #[test]
    fn the_polynomial_exp_m1_is_within_two_ulps() {
        let sweep = |range: f64| (0..=20_000).map(move |i| -(i as f64 / 20_000.0) * range * 1.01);
        for x in sweep(EXP_M1_POLYNOMIAL_RANGE).chain(sweep(EXP_M1_SHORT_RANGE)) {
            let (ours, libm) = (exp_m1_nonpositive(x), x.exp_m1());
            assert!(
                (ours - libm).abs() <= 2.0 * f64::EPSILON * libm.abs(),
                "x = {x}: {ours} vs {libm}"
            );
        }
        for x in [-1e-300, -1e-20, -1e-10, -5e-324, 0.0] {
            assert_eq!(exp_m1_nonpositive(x), x.exp_m1(), "x = {x}");
        }
    }
}
