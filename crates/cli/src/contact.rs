//! The single-contact explorer of section 3.1 (Table 1, Fig. 7), a client of [`dembond::api`].
//!
//! Displacement is imposed along the direction whose elastic resultant force lies at angle α
//! from the tensile normal: u = λ·(−cos α/K_n, sin α/K_s) (normal counted compression positive),
//! so that F = λ(−cos α, sin α) while elastic, and the projected displacement of Eq. (5) is
//! u_α = λ/K_α. The softening laws keep the force direction (Eq. (17)), so the whole path stays
//! at angle α. The run stops when the resultant falls below `stop_fraction` of its peak.
//!
//! Fracture energies are reported two ways: from the enclosed areas of the F_n–u_n, F_s–u_s and
//! F_α–u_α curves (the paper's definition, by the trapezoidal rule, less the elastic energy still
//! stored), and from the law's own closed-form bookkeeping.
//!
//! In 3D ([`Shear::Axis`]) the same pull runs through the 3D update: the normal is e_3 and the
//! shear lies along the tangent axis t̂ = (cos φ, sin φ, 0) at azimuth φ, so that u_s and F_s
//! are the components along t̂ and the path is the 2D one of a bond of the same area.
//! [`turning`] is the 3D path whose shear direction turns.

pub mod turning;

use dembond::api::{self, DirectionLimits, Geometry, LawParams, Response};
use dembond::laws::LawKind;
use serde::Serialize;

/// One single-contact experiment.
#[derive(Clone, Debug)]
pub struct Case {
    /// The law and its parameters.
    pub params: LawParams,
    /// The two particles.
    pub geometry: Geometry,
    /// Angle α of the resultant force from the tensile normal (degrees, 0 … 90).
    pub alpha_deg: f64,
    /// How the shear is given to the law: 2D, or 3D along one tangent axis.
    pub shear: Shear,
    /// Number of equal increments up to the expected end of the curve.
    pub steps: u32,
    /// Stop when the resultant force is below this fraction of its peak.
    pub stop_fraction: f64,
}

/// How a pull gives its shear to the law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shear {
    /// 2D: the scalar shear of `update_2d`.
    Planar,
    /// 3D: `update_3d` with the normal e_3 and the shear along the tangent axis
    /// t̂ = (cos φ, sin φ, 0), φ = `azimuth_deg` (degrees).
    Axis {
        /// Azimuth φ of the shear axis in the tangent plane (degrees).
        azimuth_deg: f64,
    },
}

impl Shear {
    /// The unit shear axis t̂ (first two components; the third is zero), or None in 2D.
    fn axis(self) -> Option<[f64; 2]> {
        match self {
            Shear::Planar => None,
            Shear::Axis { azimuth_deg } => {
                let phi = azimuth_deg.to_radians();
                Some([phi.cos(), phi.sin()])
            }
        }
    }

    /// Update the bond by `du_n` and the shear `du_s` along the axis (m); the response with the
    /// shear force along the axis in `force_shear[0]`.
    fn update(
        self,
        params: &LawParams,
        state: &mut [f64; dembond::state::STATE_LEN],
        du_n: f64,
        du_s: f64,
    ) -> api::Result<Response> {
        let Some([c, s]) = self.axis() else {
            return api::update_2d(params, state, du_n, du_s);
        };
        let mut r = api::update_3d(params, state, du_n, [du_s * c, du_s * s, 0.0])?;
        r.force_shear = [r.force_shear[0] * c + r.force_shear[1] * s, 0.0, 0.0];
        Ok(r)
    }
}

/// One point of the path (library sign convention: compression positive); the default is the
/// unloaded start.
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct Point {
    /// Step number (0 is the unloaded start).
    pub step: u32,
    /// Normal increment applied in this step (m).
    pub du_n: f64,
    /// Shear increment applied in this step (m).
    pub du_s: f64,
    /// Normal displacement u_n (m), compression positive.
    pub u_n: f64,
    /// Shear displacement u_s (m).
    pub u_s: f64,
    /// Projected displacement u_α of Eq. (5) (m).
    pub u_alpha: f64,
    /// Normal force F_n (N), compression positive.
    pub f_n: f64,
    /// Shear force F_s (N).
    pub f_s: f64,
    /// Resultant force F_α (N).
    pub f_alpha: f64,
    /// Damage D_f.
    pub damage: f64,
    /// Newton–Raphson iterations of this step.
    pub newton_iterations: u32,
}

/// Summary of one experiment (energies per unit bond area, N/m).
#[derive(Clone, Debug, Serialize)]
pub struct Summary {
    /// Law key.
    pub law: String,
    /// α (degrees).
    pub alpha_deg: f64,
    /// Normal fracture energy from the F_n–u_n curve (N/m).
    pub g_n: f64,
    /// Shear fracture energy from the F_s–u_s curve (N/m).
    pub g_s: f64,
    /// g_n + g_s (N/m).
    pub g_sum: f64,
    /// Resultant fracture energy from the F_α–u_α curve (N/m).
    pub g_alpha: f64,
    /// Prescribed g_f (N/m); for the contact bond, the theoretical released energy S_α²/(2K_α A).
    pub g_prescribed: f64,
    /// Normal fracture energy from the law's bookkeeping (N/m).
    pub g_n_law: f64,
    /// Shear fracture energy from the law's bookkeeping (N/m).
    pub g_s_law: f64,
    /// Peak resultant force (N).
    pub peak_force_n: f64,
    /// Largest Newton–Raphson iteration count of one step.
    pub newton_iterations_max: u32,
    /// Steps in which the log-space fallback was needed.
    pub newton_fallbacks: u32,
    /// Steps run.
    pub steps: u32,
    /// Resultant at the end over the peak.
    pub final_force_fraction: f64,
    /// Whether the bond broke.
    pub broken: bool,
    /// Bond area A (m²).
    pub area_m2: f64,
    /// The turning path's own figures (absent for the pull).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub turning: Option<turning::Balance>,
}

/// The result of one experiment.
pub struct Run {
    /// The path, one point per step.
    pub path: Vec<Point>,
    /// Its summary.
    pub summary: Summary,
}

/// Expected projected displacement u_α at the end of the curve (m), to size the increments: where
/// the contact bond breaks (u_e), where the linear branch ends (u_f), where the exponential
/// strength has fallen to 1e-4 of its peak (u_e + (u_f − u_e)·ln 1e4, Eq. (10)).
fn expected_end(kind: LawKind, limits: &DirectionLimits) -> f64 {
    let (u_e, u_f) = (limits.elastic_limit, limits.softening_limit);
    match kind {
        LawKind::ContactBond | LawKind::LinearSoftening => u_f,
        LawKind::ExponentialSoftening => u_e + (u_f - u_e) * (1e4f64).ln(),
    }
}

/// Fewest increments a run takes: below, the first increments overshoot the elastic limit and
/// the curve is not resolved at all (10 increments give g_α 16.6 N/m for the paper's 25 at
/// α = 30°, exponential law; 1 gives 0.02).
pub const MIN_STEPS: u32 = 10;

/// Below this many increments the curve is coarse: the peak force falls between increments
/// (the exponential law's 35 kN peak at α = 30° is found 6 % low with 100, 3.5 % with 200,
/// 0.7 % with 500, 0.2 % with the default 2000) and the energies carry per-mille errors.
pub const FEW_STEPS: u32 = 500;

/// The warning for a run of `steps` increments, if that resolution is coarse.
pub fn steps_warning(steps: u32) -> Option<String> {
    (steps < FEW_STEPS).then(|| {
        format!(
            "--steps {steps} is a coarse resolution: the peak force may be found a few per cent \
             low (below {FEW_STEPS} increments; the default 2000 resolves it to 0.2 %)"
        )
    })
}

/// An angle α, checked: within 0 and 90 degrees.
fn checked_angle(alpha_deg: f64) -> api::Result<f64> {
    if alpha_deg.is_finite() && (0.0..=90.0).contains(&alpha_deg) {
        return Ok(alpha_deg);
    }
    Err(api::Error {
        status: api::Status::InvalidParameter,
        message: format!("angle must be within 0 and 90 degrees, got {alpha_deg}"),
    })
}

/// A number of increments, checked: at least [`MIN_STEPS`].
fn checked_steps(steps: u32) -> api::Result<()> {
    if steps >= MIN_STEPS {
        return Ok(());
    }
    Err(api::Error {
        status: api::Status::InvalidParameter,
        message: format!(
            "steps must be at least {MIN_STEPS} (increments up to the end of the curve), got {steps}"
        ),
    })
}

/// An azimuth, checked: finite.
fn checked_azimuth(azimuth_deg: f64) -> api::Result<()> {
    if azimuth_deg.is_finite() {
        return Ok(());
    }
    Err(api::Error {
        status: api::Status::InvalidParameter,
        message: format!("azimuth must be finite (degrees), got {azimuth_deg}"),
    })
}

/// Run one experiment.
pub fn run(case: &Case) -> api::Result<Run> {
    let law = case.params.validate()?;
    checked_angle(case.alpha_deg)?;
    checked_steps(case.steps)?;
    if let Shear::Axis { azimuth_deg } = case.shear {
        checked_azimuth(azimuth_deg)?;
    }
    let mut state = api::create(&case.params, &case.geometry)?;
    let bond = api::bond_properties(&case.params, &state)?;
    let limits = api::direction_limits(&case.params, &state, case.alpha_deg.to_radians())?;
    let (area, k_alpha) = (bond.area, limits.stiffness);
    let (cos, sin) = (limits.alpha.cos(), limits.alpha.sin());
    let end = expected_end(law.kind, &limits);
    let steps = case.steps;
    // Increment of λ (N): u_α = λ/K_α.
    let d_lambda = end * 1.02 * k_alpha / steps as f64;
    let du_n = -d_lambda * cos / law.kn;
    let du_s = d_lambda * sin / law.ks;

    let mut path = vec![Point::default()];
    let (mut work_n, mut work_s, mut work_alpha) = (0.0, 0.0, 0.0);
    let (mut peak, mut iter_max, mut fallbacks) = (0.0f64, 0u32, 0u32);
    let mut last = Response::default();
    let max_steps = steps.saturating_mul(20);
    let mut step = 0;
    while step < max_steps {
        step += 1;
        let prev = *path.last().expect("path starts with a point");
        let r = case.shear.update(&case.params, &mut state, du_n, du_s)?;
        let (u_n, u_s) = (prev.u_n + du_n, prev.u_s + du_s);
        let (f_n, f_s) = (r.force_normal, r.force_shear[0]);
        let f_alpha = f_n.hypot(f_s);
        let u_alpha = -u_n * cos + u_s * sin; // Eq. (5): projection on the force direction
        work_n += 0.5 * (prev.f_n + f_n) * du_n;
        work_s += 0.5 * (prev.f_s + f_s) * du_s;
        work_alpha += 0.5 * (prev.f_alpha + f_alpha) * (u_alpha - prev.u_alpha);
        peak = peak.max(f_alpha);
        iter_max = iter_max.max(r.newton_iterations);
        fallbacks += r.newton_fallback;
        path.push(Point {
            step,
            du_n,
            du_s,
            u_n,
            u_s,
            u_alpha,
            f_n,
            f_s,
            f_alpha,
            damage: r.damage,
            newton_iterations: r.newton_iterations,
        });
        last = r;
        if r.broken == 1 || (f_alpha < case.stop_fraction * peak && f_alpha < prev.f_alpha) {
            break;
        }
    }
    let stored_n = 0.5 * last.force_normal * last.force_normal / law.kn;
    let stored_s = 0.5 * last.force_shear[0] * last.force_shear[0] / law.ks;
    let g_n = (work_n - stored_n) / area;
    let g_s = (work_s - stored_s) / area;
    let g_alpha = (work_alpha - stored_n - stored_s) / area;
    // The contact bond's: the elastic energy released where it breaks in this direction.
    let g_prescribed = if law.kind.softens() {
        case.params.fracture_energy
    } else {
        limits.fracture_energy / area
    };
    let summary = Summary {
        law: law.kind.key().to_string(),
        alpha_deg: case.alpha_deg,
        g_n,
        g_s,
        g_sum: g_n + g_s,
        g_alpha,
        g_prescribed,
        g_n_law: last.dissipated_normal / area,
        g_s_law: last.dissipated_shear / area,
        peak_force_n: peak,
        newton_iterations_max: iter_max,
        newton_fallbacks: fallbacks,
        steps: step,
        final_force_fraction: path.last().map_or(0.0, |p| p.f_alpha) / peak.max(f64::MIN_POSITIVE),
        broken: last.broken == 1,
        area_m2: area,
        turning: None,
    };
    Ok(Run { path, summary })
}

/// The section 3.1 parameters (R = 5 mm, K_n = 33 GN/m, K_s = 16.5 GN/m, S_n = S_s = 35 kN,
/// μ = 0.5, g_f = 25 N/m, t = 1 m) for a law.
pub fn paper_case(kind: LawKind, alpha_deg: f64, steps: u32) -> Case {
    Case {
        params: LawParams::new(kind, 33e9, 16.5e9, 35e3, 35e3, 0.5, 25.0),
        geometry: Geometry::disk_2d(5e-3, 5e-3, 1.0),
        alpha_deg,
        shear: Shear::Planar,
        steps,
        stop_fraction: 1e-4,
    }
}

/// Two touching spheres of radii `r1`, `r2` (m): the bond area is πR̄² (`DEMBOND_AREA_KIND_SPHERE`).
pub fn sphere_geometry(r1: f64, r2: f64) -> Geometry {
    Geometry {
        area_kind: api::AreaKind::Sphere as u32,
        thickness: 0.0,
        ..Geometry::disk_2d(r1, r2, 1.0)
    }
}

/// The 3D default radius (m): √(2R̄t/π) of the 2D defaults (R̄ = 5 mm, t = 1 m), the sphere whose
/// bond area is the paper's section 3.1 bond's, so that the default 3D pull is its curve.
pub fn default_sphere_radius() -> f64 {
    (2.0 * 5e-3 * 1.0 / std::f64::consts::PI).sqrt()
}

/// Write the path as CSV.
pub fn write_csv(path: &[Point], out: &mut impl std::io::Write) -> std::io::Result<()> {
    writeln!(
        out,
        "step,u_n_m,u_s_m,u_alpha_m,f_n_n,f_s_n,f_alpha_n,damage,newton_iterations"
    )?;
    for p in path {
        writeln!(
            out,
            "{},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{}",
            p.step, p.u_n, p.u_s, p.u_alpha, p.f_n, p.f_s, p.f_alpha, p.damage, p.newton_iterations
        )?;
    }
    Ok(())
}

/// One row of the paper's Table 1: α (degrees) and g_n, g_s, g_α (N/m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Table1Row {
    /// α (degrees).
    pub alpha_deg: f64,
    /// Normal fracture energy (N/m).
    pub g_n: f64,
    /// Shear fracture energy (N/m).
    pub g_s: f64,
    /// Resultant fracture energy (N/m).
    pub g_alpha: f64,
}

/// The paper's Table 1 (from its data, `single_contact.table1`), for the section 3.1 bond.
pub fn table1() -> Vec<Table1Row> {
    let data: toml::Table = crate::paper::PAPER_DATA
        .parse()
        .expect("the embedded paper data parses");
    let num = |v: &toml::Value, k: &str| {
        v.get(k)
            .and_then(|x| x.as_float().or_else(|| x.as_integer().map(|i| i as f64)))
            .unwrap_or(f64::NAN)
    };
    data["single_contact"]["table1"]
        .as_array()
        .map(|rows| {
            rows.iter()
                .map(|r| Table1Row {
                    alpha_deg: num(r, "alpha_deg"),
                    g_n: num(r, "g_n"),
                    g_s: num(r, "g_s"),
                    g_alpha: num(r, "g_alpha"),
                })
                .collect()
        })
        .unwrap_or_default()
}

/// Whether a run of `kind` with `params` and `geometry` is the paper's section 3.1 softening
/// bond, for which Table 1 holds: its parameters, and its geometry or (3D) a sphere of its area
/// (to round-off).
pub fn is_table1_case(kind: LawKind, params: &LawParams, geometry: &Geometry) -> bool {
    let paper = paper_case(kind, 0.0, 1);
    let same_area = || match (api::bond_area(geometry), api::bond_area(&paper.geometry)) {
        (Ok(a), Ok(b)) => geometry.overlap == 0.0 && (a - b).abs() <= 1e-12 * b,
        _ => false,
    };
    kind.softens() && *params == paper.params && (*geometry == paper.geometry || same_area())
}

/// The three panels of Fig. 7 (F_α–u_α, F_n–u_n, F_s–u_s), tension drawn positive, in μm and kN;
/// with `table1`, a fourth: the fracture energies against α, ours beside the paper's Table 1.
pub fn fig7_panels(runs: &[&Run], table1: Option<&[Table1Row]>) -> Vec<crate::plot::Panel> {
    use crate::plot::{Panel, Series};
    let series = |f: &dyn Fn(&Point) -> (f64, f64)| -> Vec<Series> {
        runs.iter()
            .map(|r| {
                Series::line(
                    format!(
                        "{}, α = {}° (dembond)",
                        crate::plot::law_label(&r.summary.law),
                        r.summary.alpha_deg
                    ),
                    r.path.iter().map(f).collect(),
                )
            })
            .collect()
    };
    let mut panels = vec![
        Panel {
            title: "(a) F_α – u_α".into(),
            x_label: "u_α (μm)".into(),
            y_label: "F_α (kN)".into(),
            series: series(&|p| (p.u_alpha * 1e6, p.f_alpha * 1e-3)),
        },
        Panel {
            title: "(b) F_n – u_n (tension positive)".into(),
            x_label: "opening −u_n (μm)".into(),
            y_label: "−F_n (kN)".into(),
            series: series(&|p| (-p.u_n * 1e6, -p.f_n * 1e-3)),
        },
        Panel {
            title: "(c) F_s – u_s".into(),
            x_label: "u_s (μm)".into(),
            y_label: "F_s (kN)".into(),
            series: series(&|p| (p.u_s * 1e6, p.f_s * 1e-3)),
        },
    ];
    if let Some(rows) = table1 {
        panels.push(table1_panel(runs, rows));
    }
    panels
}

/// Table 1 as a chart: g_n, g_s and g_α against α, ours (filled) beside the paper's (hollow).
fn table1_panel(runs: &[&Run], rows: &[Table1Row]) -> crate::plot::Panel {
    use crate::plot::{Panel, Series, PALETTE};
    // g_n, g_s or g_α (i = 0, 1, 2) of each run, and of each row of the table.
    let ours = |i: usize| -> Vec<(f64, f64)> {
        runs.iter()
            .map(|r| {
                let s = &r.summary;
                (s.alpha_deg, [s.g_n, s.g_s, s.g_alpha][i])
            })
            .collect()
    };
    let paper = |i: usize| -> Vec<(f64, f64)> {
        rows.iter()
            .map(|r| (r.alpha_deg, [r.g_n, r.g_s, r.g_alpha][i]))
            .collect()
    };
    let mut series = vec![];
    for (i, name) in ["g_n", "g_s", "g_α"].into_iter().enumerate() {
        let c = PALETTE[i + 3];
        series.push(Series::markers(format!("{name} (dembond)"), ours(i)).color(c));
        series.push(Series::paper(format!("{name} (paper, Table 1)"), paper(i)).color(c));
    }
    Panel {
        title: "(d) Table 1: fracture energies".into(),
        x_label: "loading angle α (°)".into(),
        y_label: "fracture energy (N/m)".into(),
        series,
    }
}
