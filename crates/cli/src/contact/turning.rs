//! The 3D single contact whose shear direction turns (`dembond contact --dim 3 --path turning`).
//!
//! The normal is e_3 and the tangent plane is spanned by e_1, e_2; t̂(θ) = (cos θ, sin θ, 0).
//! Every position is given in closed form and each step's increment is the difference of two
//! consecutive positions (normal counted compression positive, so an opening is u_n < 0):
//!
//! 1. **Preload**: the pull of [`super::run`] at angle α along t̂(φ) to the load λ₁ = p·S_α,
//!    u = λ·(−cos α/K_n, (sin α/K_s)·t̂(φ)), in N₁ = ⌈λ₁/Δλ⌉ equal steps of λ (Δλ the pull's
//!    increment), elastic since p < 1. It ends at the opening o₁ = λ₁ cos α/K_n with the shear
//!    displacement of magnitude ρ = λ₁ sin α/K_s.
//! 2. **Turning**: step j opens the bond by δ per step while the shear displacement turns on the
//!    circle of radius ρ: u_n = −(o₁ + jδ), u_s = ρ·t̂(φ + ω·jδ/u_e0), where u_e0 = S_n/K_n is
//!    the elastic limit of a pure opening, ω the turning rate (`turn_deg` degrees per opening
//!    u_e0) and δ the pure-tension pull's increment (the expected end of that pull × 1.02 / steps).
//!
//! While the bond is elastic, F = K·u: |F_s| = K_s ρ stays constant while F_s turns with u_s and
//! F_n = K_n u_n grows, until the trial force meets the initial surface. Past it the law softens
//! the trial force F + K·Δu in its own direction (Eq. (17)), so the force lags the displacement.
//! The run stops when the bond breaks or the resultant has fallen below `stop_fraction` of its
//! peak. The work of the imposed displacements, ∫F_n du_n + ∫F_s·du_s by the trapezoidal rule,
//! is set against what the law reports: stored elastic energy, fracture energy and friction work.

use super::{checked_angle, checked_azimuth, checked_steps, expected_end, Summary};
use dembond::api::{self, Geometry, LawParams, Response};
use serde::Serialize;

/// One turning-shear experiment.
#[derive(Clone, Debug)]
pub struct Case {
    /// The law and its parameters.
    pub params: LawParams,
    /// The two particles (3D: spheres).
    pub geometry: Geometry,
    /// Angle α of the preload's resultant from the tensile normal (degrees, 0 … 90).
    pub alpha_deg: f64,
    /// Azimuth φ of the preload's shear axis in the tangent plane (degrees).
    pub azimuth_deg: f64,
    /// Preload p: the fraction of S_α the preload reaches (0 ≤ p < 1).
    pub preload: f64,
    /// Turning rate ω: degrees the shear displacement turns per opening u_e0 = S_n/K_n.
    pub turn_deg: f64,
    /// Increments of the pure-tension pull up to the expected end of its curve: δ.
    pub steps: u32,
    /// Stop when the resultant force is below this fraction of its peak.
    pub stop_fraction: f64,
}

/// One point of the path (compression positive); the default is the unloaded start. Energies
/// are the bond's cumulative ones (J).
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct Point {
    /// Step number (0 is the unloaded start).
    pub step: u32,
    /// Normal displacement u_n (m).
    pub u_n: f64,
    /// Shear displacement along e_1 and e_2 (m).
    pub u_s: [f64; 2],
    /// Normal force F_n (N).
    pub f_n: f64,
    /// Shear force along e_1 and e_2 (N).
    pub f_s: [f64; 2],
    /// Damage D_f.
    pub damage: f64,
    /// Work of the imposed displacements so far (trapezoidal rule).
    pub work: f64,
    /// Elastic energy in the springs.
    pub elastic_energy: f64,
    /// Fracture energy of the normal spring.
    pub dissipated_normal: f64,
    /// Fracture energy of the shear spring.
    pub dissipated_shear: f64,
    /// Friction work.
    pub friction_work: f64,
    /// Newton–Raphson iterations of this step.
    pub newton_iterations: u32,
}

impl Point {
    /// |F_s| (N).
    pub fn shear_force(&self) -> f64 {
        self.f_s[0].hypot(self.f_s[1])
    }

    /// The resultant |F| (N).
    pub fn resultant(&self) -> f64 {
        self.f_n.hypot(self.shear_force())
    }

    /// Work less everything the law accounts for (J): zero for an exact balance.
    pub fn balance_error(&self) -> f64 {
        self.work
            - (self.elastic_energy
                + self.dissipated_normal
                + self.dissipated_shear
                + self.friction_work)
    }
}

/// The turning path's figures in the summary (`"turning"` in the JSON).
#[derive(Clone, Debug, Serialize)]
pub struct Balance {
    /// Preload p (fraction of S_α).
    pub preload: f64,
    /// Turning rate ω (degrees per opening u_e0).
    pub turn_deg: f64,
    /// Azimuth φ of the preload (degrees).
    pub azimuth_deg: f64,
    /// Steps of the preload, N₁.
    pub preload_steps: u32,
    /// Radius ρ of the shear displacement's circle (m).
    pub shear_radius_m: f64,
    /// Angle the shear displacement turned through in all (degrees).
    pub shear_turned_deg: f64,
    /// Work of the imposed displacements (J).
    pub work_j: f64,
    /// Elastic energy at the end (J).
    pub elastic_energy_j: f64,
    /// Fracture energy, both springs (J).
    pub dissipated_j: f64,
    /// Friction work (J).
    pub friction_work_j: f64,
    /// Work less stored, dissipated and friction work (J).
    pub balance_error_j: f64,
    /// The largest |balance error| along the path over the bond's fracture work A·g_f
    /// (the released elastic energy S_n²/(2K_n) for the contact bond).
    pub balance_error_max_relative: f64,
}

/// The result of one turning experiment.
pub struct Run {
    /// The path, one point per step.
    pub path: Vec<Point>,
    /// Its summary (the pull's fields, with `turning`).
    pub summary: Summary,
}

/// The imposed positions: the preload's N₁ steps, then the turning circle's.
struct Positions {
    preload_steps: u32,
    /// u at the end of the preload: normal, and the shear along t̂(φ).
    end_n: f64,
    radius: f64,
    phi: f64,
    /// Opening per turning step δ (m) and turning per step (rad).
    delta: f64,
    turn_per_step: f64,
}

impl Positions {
    /// (u_n, u_s) after step `k` (k = 0 is the start).
    fn at(&self, k: u32) -> (f64, [f64; 2]) {
        let n1 = self.preload_steps;
        if k <= n1 {
            let f = if n1 == 0 { 0.0 } else { k as f64 / n1 as f64 };
            let (c, s) = (self.phi.cos(), self.phi.sin());
            return (self.end_n * f, [self.radius * f * c, self.radius * f * s]);
        }
        let j = (k - n1) as f64;
        let theta = self.phi + self.turn_per_step * j;
        (
            self.end_n - j * self.delta,
            [self.radius * theta.cos(), self.radius * theta.sin()],
        )
    }
}

/// The case's numbers, checked.
fn checked(case: &Case) -> api::Result<()> {
    let bad = |message: String| api::Error {
        status: api::Status::InvalidParameter,
        message,
    };
    if !(case.preload.is_finite() && (0.0..1.0).contains(&case.preload)) {
        return Err(bad(format!(
            "preload must be at least 0 and below 1 (a fraction of S_alpha), got {}",
            case.preload
        )));
    }
    if !case.turn_deg.is_finite() {
        return Err(bad(format!(
            "turn must be finite (degrees per opening S_n/K_n), got {}",
            case.turn_deg
        )));
    }
    checked_azimuth(case.azimuth_deg)?;
    checked_steps(case.steps)
}

/// Where the path goes, from the bond's curves.
fn positions(case: &Case, state: &[f64; dembond::state::STATE_LEN]) -> api::Result<Positions> {
    let law = case.params.validate()?;
    let limits = api::direction_limits(&case.params, state, case.alpha_deg.to_radians())?;
    let tension = api::direction_limits(&case.params, state, 0.0)?;
    let steps = case.steps as f64;
    let d_lambda = expected_end(law.kind, &limits) * 1.02 * limits.stiffness / steps;
    let lambda_1 = case.preload * limits.strength;
    let delta = expected_end(law.kind, &tension) * 1.02 / steps;
    Ok(Positions {
        preload_steps: (lambda_1 / d_lambda).ceil() as u32,
        end_n: -lambda_1 * limits.alpha.cos() / law.kn,
        radius: lambda_1 * limits.alpha.sin() / law.ks,
        phi: case.azimuth_deg.to_radians(),
        delta,
        turn_per_step: case.turn_deg.to_radians() * delta / tension.elastic_limit,
    })
}

/// What a run gathers along its path.
#[derive(Default)]
struct Tally {
    /// Work of the normal and of the shear displacements (J).
    work_n: f64,
    work_s: f64,
    /// Peak resultant (N), largest Newton count, fallbacks, worst |balance error| (J).
    peak: f64,
    iterations_max: u32,
    fallbacks: u32,
    worst_balance: f64,
    /// The last response.
    last: Response,
}

impl Tally {
    /// Take one step from `prev` by the increments that reach `u_n`, `u_s`, answered by `r`; its
    /// point.
    fn step(&mut self, prev: &Point, k: u32, (u_n, u_s): (f64, [f64; 2]), r: Response) -> Point {
        let du_n = u_n - prev.u_n;
        let du_s = [u_s[0] - prev.u_s[0], u_s[1] - prev.u_s[1]];
        let f_s = [r.force_shear[0], r.force_shear[1]];
        self.work_n += 0.5 * (prev.f_n + r.force_normal) * du_n;
        self.work_s += 0.5 * ((prev.f_s[0] + f_s[0]) * du_s[0] + (prev.f_s[1] + f_s[1]) * du_s[1]);
        let p = Point {
            step: k,
            u_n,
            u_s,
            f_n: r.force_normal,
            f_s,
            damage: r.damage,
            work: self.work_n + self.work_s,
            elastic_energy: r.elastic_energy,
            dissipated_normal: r.dissipated_normal,
            dissipated_shear: r.dissipated_shear,
            friction_work: r.friction_work,
            newton_iterations: r.newton_iterations,
        };
        self.peak = self.peak.max(p.resultant());
        self.iterations_max = self.iterations_max.max(r.newton_iterations);
        self.fallbacks += r.newton_fallback;
        self.worst_balance = self.worst_balance.max(p.balance_error().abs());
        self.last = r;
        p
    }
}

/// Run one turning experiment.
pub fn run(case: &Case) -> api::Result<Run> {
    case.params.validate()?;
    checked_angle(case.alpha_deg)?;
    checked(case)?;
    let mut state = api::create(&case.params, &case.geometry)?;
    let pos = positions(case, &state)?;
    let bond = api::bond_properties(&case.params, &state)?;
    let mut path = vec![Point::default()];
    let mut tally = Tally::default();
    let max_steps = pos.preload_steps + case.steps.saturating_mul(20);
    let mut k = 0;
    while k < max_steps {
        k += 1;
        let prev = *path.last().expect("path starts with a point");
        let (u_n, u_s) = pos.at(k);
        let du = [u_s[0] - prev.u_s[0], u_s[1] - prev.u_s[1], 0.0];
        let r = api::update_3d(&case.params, &mut state, u_n - prev.u_n, du)?;
        let p = tally.step(&prev, k, (u_n, u_s), r);
        path.push(p);
        let turning = k > pos.preload_steps;
        let fallen =
            p.resultant() < case.stop_fraction * tally.peak && p.resultant() < prev.resultant();
        if r.broken == 1 || (turning && fallen) {
            break;
        }
    }
    let summary = summarize(case, &pos, &bond, &tally, &path)?;
    Ok(Run { path, summary })
}

/// The summary of a finished path: the pull's fields, and the turning path's [`Balance`].
fn summarize(
    case: &Case,
    pos: &Positions,
    bond: &api::BondProperties,
    tally: &Tally,
    path: &[Point],
) -> api::Result<Summary> {
    let law = case.params.validate()?;
    let end = *path.last().expect("path starts with a point");
    let steps = end.step;
    let stored_n = 0.5 * end.f_n * end.f_n / law.kn;
    let stored_s = 0.5 * end.shear_force() * end.shear_force() / law.ks;
    let area = bond.area;
    let (g_n, g_s) = (
        (tally.work_n - stored_n) / area,
        (tally.work_s - stored_s) / area,
    );
    // What the balance is measured against: the fracture work, or the contact bond's release
    // in pure tension (which is also its g_prescribed).
    let release = 0.5 * bond.strength_normal * bond.strength_normal / law.kn;
    let scale = if law.kind.softens() {
        bond.fracture_work
    } else {
        release
    };
    let turned = pos.turn_per_step * steps.saturating_sub(pos.preload_steps) as f64;
    let balance = Balance {
        preload: case.preload,
        turn_deg: case.turn_deg,
        azimuth_deg: case.azimuth_deg,
        preload_steps: pos.preload_steps,
        shear_radius_m: pos.radius,
        shear_turned_deg: turned.to_degrees(),
        work_j: end.work,
        elastic_energy_j: end.elastic_energy,
        dissipated_j: end.dissipated_normal + end.dissipated_shear,
        friction_work_j: end.friction_work,
        balance_error_j: end.balance_error(),
        balance_error_max_relative: tally.worst_balance / scale,
    };
    let last = &tally.last;
    Ok(Summary {
        law: law.kind.key().to_string(),
        alpha_deg: case.alpha_deg,
        g_n,
        g_s,
        g_sum: g_n + g_s,
        g_alpha: g_n + g_s,
        g_prescribed: if law.kind.softens() {
            case.params.fracture_energy
        } else {
            release / area
        },
        g_n_law: last.dissipated_normal / area,
        g_s_law: last.dissipated_shear / area,
        peak_force_n: tally.peak,
        newton_iterations_max: tally.iterations_max,
        newton_fallbacks: tally.fallbacks,
        steps,
        final_force_fraction: end.resultant() / tally.peak.max(f64::MIN_POSITIVE),
        broken: last.broken == 1,
        area_m2: area,
        turning: Some(balance),
    })
}

/// Write the path as CSV.
pub fn write_csv(path: &[Point], out: &mut impl std::io::Write) -> std::io::Result<()> {
    writeln!(
        out,
        "step,u_n_m,u_s1_m,u_s2_m,f_n_n,f_s1_n,f_s2_n,f_s_n,damage,work_j,elastic_energy_j,\
         dissipated_normal_j,dissipated_shear_j,friction_work_j,newton_iterations"
    )?;
    for p in path {
        let e = [
            p.u_n,
            p.u_s[0],
            p.u_s[1],
            p.f_n,
            p.f_s[0],
            p.f_s[1],
            p.shear_force(),
            p.damage,
            p.work,
            p.elastic_energy,
            p.dissipated_normal,
            p.dissipated_shear,
            p.friction_work,
        ];
        write!(out, "{}", p.step)?;
        for v in e {
            write!(out, ",{v:.9e}")?;
        }
        writeln!(out, ",{}", p.newton_iterations)?;
    }
    Ok(())
}
