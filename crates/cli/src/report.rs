//! The one report: `DIR/report.md` gathers every result found under DIR.
//!
//! - Each sub-folder with a `summary.json` is one of the paper's cases (tension, size dependency,
//!   calibration, size effect; recognised by the keys of its summary): one entry each in an index,
//!   with its headline figures beside the paper's, the command, the date and the machine; then
//!   its own `report.md` (the paper's tables beside ours) inlined.
//! - Each sub-folder with a `report.md` and no summary is inlined whole, its headings one level
//!   down and its relative links rewritten to stay valid: `studies/` (the accuracy-against-cost
//!   charts of `dembond study all`) and `speed/` (`bash scripts/speed.sh --out DIR/speed`, the
//!   speed table against YADE and LAMMPS) come first.
//!
//! `dembond paper all` writes it at its end; `dembond report --out DIR` writes it alone.

use crate::output;
use serde_json::Value;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The paper's cases, in the paper's order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Case {
    Tension,
    SizeDependency,
    Calibration,
    SizeEffect,
    Other,
}

impl Case {
    /// Which case wrote `summary`.
    fn of(summary: &Value) -> Case {
        let has = |k: &str| summary.get(k).is_some();
        if has("energy_balance_gap_rel") {
            Case::Tension
        } else if has("exponential_kic_spread_rel") {
            Case::SizeDependency
        } else if has("average_error_n") {
            Case::SizeEffect
        } else if has("dembond") && has("size_m") {
            Case::Calibration
        } else {
            Case::Other
        }
    }

    fn title(self) -> &'static str {
        match self {
            Case::Tension => "Uniaxial tension (section 3.2)",
            Case::SizeDependency => "Particle-size dependency (section 3.3, Figs. 12–13)",
            Case::Calibration => "Calibration (section 4.1, Table 2)",
            Case::SizeEffect => "Size effect (sections 4.2–4.4, Table 4, Figs. 14–16)",
            Case::Other => "Other results",
        }
    }
}

const LAWS: [(&str, &str); 3] = [
    ("contact_bond", "contact bond"),
    ("linear_softening", "linear softening"),
    ("exponential_softening", "exponential softening"),
];

fn num(v: &Value, path: &[&str]) -> Option<f64> {
    path.iter().try_fold(v, |v, k| v.get(k))?.as_f64()
}

fn fmt(x: Option<f64>, digits: usize) -> String {
    x.map_or("–".into(), |x| format!("{x:.digits$}"))
}

fn mean(v: &Value) -> Option<f64> {
    let xs: Vec<f64> = v.as_array()?.iter().filter_map(Value::as_f64).collect();
    (!xs.is_empty()).then(|| xs.iter().sum::<f64>() / xs.len() as f64)
}

/// The headline figures of one case's summary, beside the paper's.
fn headline(case: Case, s: &Value) -> String {
    match case {
        Case::Tension => format!(
            "|G_macro − G_micro| / G_macro {} % (paper 0.07 %); G_micro {} J (paper {}); peak \
             stress {} MPa; {} particles, {} bonds; completed: {}",
            fmt(num(s, &["energy_balance_gap_rel"]).map(|x| 100.0 * x), 3),
            fmt(num(s, &["g_micro_j"]), 3),
            fmt(num(s, &["paper", "g_micro_j"]), 3),
            fmt(num(s, &["peak_stress_pa"]).map(|x| 1e-6 * x), 3),
            s["n_particles"],
            s["n_bonds"],
            s["completed"],
        ),
        Case::SizeDependency => {
            let exp = &s["kic_mpa_sqrt_m"]["exponential_softening"];
            let per_radius: Vec<String> = exp
                .as_array()
                .map(|a| a.iter().map(|k| fmt(k.as_f64(), 3)).collect())
                .unwrap_or_default();
            let radii: Vec<String> = s["mean_radius_m"]
                .as_array()
                .map(|a| {
                    a.iter()
                        .map(|r| fmt(r.as_f64().map(|r| r * 1e3), 2))
                        .collect()
                })
                .unwrap_or_default();
            let specimens = match &s["seeds"] {
                Value::Array(a) => a.len(),
                Value::Number(n) => n.as_u64().unwrap_or(1) as usize,
                _ => 1,
            };
            format!(
                "exponential K_IC {} MPa√m at R̄ = {} mm ({specimens} specimen{} per radius): \
                 spread {} % (target ≤ 5 %), mean {} MPa√m, {} % on the paper's {}; contact \
                 bond α = {} (paper {})",
                per_radius.join(" / "),
                radii.join(" / "),
                if specimens == 1 { "" } else { "s" },
                fmt(
                    num(s, &["exponential_kic_spread_rel"]).map(|x| 100.0 * x),
                    1
                ),
                fmt(mean(exp), 3),
                fmt(
                    num(s, &["exponential_kic_vs_paper_rel"]).map(|x| 100.0 * x),
                    1
                ),
                fmt(num(s, &["paper_kic_exponential_mpa_sqrt_m"]), 3),
                fmt(num(s, &["contact_bond_alpha"]), 2),
                fmt(num(s, &["paper_contact_bond_alpha"]), 2),
            )
        }
        Case::Calibration => LAWS
            .iter()
            .map(|(key, label)| {
                format!(
                    "{label}: E {} GPa (paper {}), f_t {} MPa (paper {})",
                    fmt(num(s, &["dembond", key, "e_gpa"]), 2),
                    fmt(num(s, &["paper", key, "e_gpa"]), 2),
                    fmt(num(s, &["dembond", key, "ft_mpa"]), 2),
                    fmt(num(s, &["paper", key, "ft_mpa"]), 2),
                )
            })
            .collect::<Vec<_>>()
            .join("; "),
        Case::SizeEffect => {
            let errors: Vec<String> = LAWS
                .iter()
                .map(|(key, label)| {
                    format!(
                        "{label} {} (paper {})",
                        fmt(num(s, &["average_error_n", key]), 1),
                        fmt(num(s, &["paper_average_error_n", key]), 1),
                    )
                })
                .collect();
            let holds = |k: &str| match s[k].as_bool() {
                Some(true) => "holds",
                Some(false) => "does not hold",
                None => "not recorded",
            };
            format!(
                "average error (N): {}; contact bond < experiment < linear softening {}; contact \
                 bond < exponential < linear softening {}",
                errors.join(", "),
                holds("experiment_bracketed"),
                holds("ordering_holds"),
            )
        }
        Case::Other => String::new(),
    }
}

/// `text` with its headings `levels` levels down (outside code fences) and its relative
/// Markdown links and images prefixed with `prefix/`.
fn inline(text: &str, prefix: &str, levels: usize) -> String {
    let mut out = String::with_capacity(text.len() + 64);
    let mut fenced = false;
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
        }
        if fenced || line.trim_start().starts_with("```") {
            out.push_str(line);
        } else {
            let line = if line.starts_with('#') {
                format!("{}{line}", "#".repeat(levels))
            } else {
                line.to_string()
            };
            let mut rest = line.as_str();
            while let Some(at) = rest.find("](") {
                let (head, tail) = rest.split_at(at + 2);
                out.push_str(head);
                let relative = !(tail.starts_with("http://")
                    || tail.starts_with("https://")
                    || tail.starts_with('/')
                    || tail.starts_with('#'));
                if relative {
                    out.push_str(prefix);
                    out.push('/');
                }
                rest = tail;
            }
            out.push_str(rest);
        }
        out.push('\n');
    }
    out
}

/// Write `dir/report.md` from what is in `dir` (see the module's doc), after `preamble`
/// (Markdown, may be empty). Returns its path.
pub fn write(dir: &Path, preamble: &str) -> Result<PathBuf, String> {
    let (cases, inlined) = gather(dir)?;
    let mut md = String::from("# dembond: results\n\n");
    if !preamble.is_empty() {
        let _ = writeln!(md, "{}\n", preamble.trim_end());
    }
    let _ = writeln!(
        md,
        "Gathered from `{}` by `dembond report` (or at the end of `dembond paper all`): an \
         index of the paper's cases with their headline figures, each case's report (the \
         paper's tables beside ours), then {}.\n",
        dir.display(),
        if inlined.is_empty() {
            "nothing else (no studies or speed report found)".to_string()
        } else {
            inlined
                .iter()
                .map(|(n, _)| format!("`{n}/`"))
                .collect::<Vec<_>>()
                .join(", ")
        }
    );
    index(&cases, &mut md);
    // Each case's own report in full (the paper's tables beside ours), in the same order.
    if !cases.is_empty() {
        let _ = writeln!(md, "## Each case's report\n");
    }
    for (case, folder, _) in &cases {
        if let Ok(text) = std::fs::read_to_string(dir.join(folder).join("report.md")) {
            // Its title is the heading below (with the folder); its sections one level under it.
            let body = match text.split_once('\n') {
                Some((first, rest)) if first.starts_with("# ") => rest,
                _ => text.as_str(),
            };
            let _ = writeln!(md, "### {}: `{folder}/`", case.title());
            md.push_str(&inline(body, folder, 2));
            md.push('\n');
        }
    }
    for (folder, text) in &inlined {
        md.push_str(&inline(text, folder, 1));
        md.push('\n');
    }
    let path = dir.join("report.md");
    output::write_atomic(&path, md.as_bytes()).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(path)
}

/// A case found under DIR: which, its folder and its summary.
type Found = (Case, String, Value);

/// Another report to inline whole: its folder and its text.
type Inlined = (String, String);

/// The sub-folders of `dir`: the cases (a `summary.json`), in the paper's order, and the other
/// reports to inline whole, `studies/` and `speed/` first.
fn gather(dir: &Path) -> Result<(Vec<Found>, Vec<Inlined>), String> {
    let io = |e: std::io::Error| format!("{}: {e}", dir.display());
    let mut subdirs: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(io)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_dir())
        .collect();
    subdirs.sort();
    let name = |p: &Path| {
        p.file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default()
    };
    let mut cases: Vec<Found> = vec![];
    let mut inlined: Vec<Inlined> = vec![];
    for sub in &subdirs {
        let summary = std::fs::read_to_string(sub.join("summary.json"))
            .ok()
            .and_then(|t| serde_json::from_str::<Value>(&t).ok());
        match summary {
            Some(s) => cases.push((Case::of(&s), name(sub), s)),
            None => {
                if let Ok(md) = std::fs::read_to_string(sub.join("report.md")) {
                    inlined.push((name(sub), md));
                }
            }
        }
    }
    cases.sort_by(|a, b| (a.0, &a.1).cmp(&(b.0, &b.1)));
    let first = |n: &str| match n {
        "studies" => 0,
        "speed" => 1,
        _ => 2,
    };
    inlined.sort_by(|a, b| (first(&a.0), &a.0).cmp(&(first(&b.0), &b.0)));

    Ok((cases, inlined))
}

/// The index of the cases: one entry each, grouped by case, with the command, the date, the
/// machine, the wall time and the headline figures.
fn index(cases: &[Found], md: &mut String) {
    let _ = writeln!(md, "## The paper's cases\n");
    if cases.is_empty() {
        let _ = writeln!(md, "None found (no sub-folder with a `summary.json`).\n");
    }
    let mut last = None;
    for (case, folder, s) in cases {
        if last != Some(*case) {
            if last.is_some() {
                md.push('\n');
            }
            let _ = writeln!(md, "### {}\n", case.title());
            last = Some(*case);
        }
        let p = s.get("provenance").unwrap_or(&Value::Null);
        let wall = num(p, &["wall_s"]).map_or(String::new(), |w| format!(", {:.1} min", w / 60.0));
        let differs = strings(&s["differs_from_paper"]);
        let caveat = match differs.is_empty() {
            true => String::new(),
            false => format!(
                "**Not the paper's setting** (quick variant: {}): a check of the method, not \
                 figures to read against the paper's. ",
                differs.join("; ")
            ),
        };
        let _ = writeln!(
            md,
            "- **[{folder}]({folder}/report.md)** (`{}`; {}, {}{wall}): {caveat}{}.",
            p["command"].as_str().unwrap_or("command not recorded"),
            p["date"].as_str().unwrap_or("date not recorded"),
            p["machine"].as_str().unwrap_or("machine not recorded"),
            headline(*case, s),
        );
    }
    md.push('\n');
    warnings(cases, md);
}

/// The strings of a JSON array (none if it is not one).
fn strings(v: &Value) -> Vec<String> {
    v.as_array()
        .map(|a| {
            a.iter()
                .filter_map(|x| x.as_str().map(String::from))
                .collect()
        })
        .unwrap_or_default()
}

/// The "Warnings" section of the index: every case's warnings (its summary's `warnings`), by
/// folder; "none" when no case has any.
fn warnings(cases: &[Found], md: &mut String) {
    let _ = writeln!(md, "## Warnings\n");
    let mut any = false;
    for (_, folder, s) in cases {
        let w = strings(&s["warnings"]);
        if w.is_empty() {
            continue;
        }
        any = true;
        let _ = writeln!(md, "- `{folder}/` ({}):", w.len());
        for line in w {
            let _ = writeln!(md, "  - {line}");
        }
    }
    if !any {
        let _ = writeln!(md, "None: no case recorded a warning.");
    }
    md.push('\n');
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inlined_reports_keep_their_links_and_code() {
        let text = "# Speed\n\n```\n# a comment in the output\n```\n\n![chart](newton/pareto.svg) \
                    [web](https://example.org) [here](#speed)\n";
        let out = inline(text, "studies", 1);
        assert!(out.starts_with("## Speed\n"));
        assert!(out.contains("\n# a comment in the output\n"));
        assert!(out.contains("](studies/newton/pareto.svg)"));
        assert!(out.contains("](https://example.org)"));
        assert!(out.contains("](#speed)"));
    }

    #[test]
    fn cases_are_recognised_by_their_summaries() {
        let case = |json: &str| Case::of(&serde_json::from_str(json).unwrap());
        assert_eq!(case(r#"{"energy_balance_gap_rel": 0.001}"#), Case::Tension);
        assert_eq!(
            case(r#"{"exponential_kic_spread_rel": 0.02}"#),
            Case::SizeDependency
        );
        assert_eq!(case(r#"{"average_error_n": {}}"#), Case::SizeEffect);
        assert_eq!(
            case(r#"{"dembond": {}, "size_m": 0.05}"#),
            Case::Calibration
        );
        assert_eq!(case("{}"), Case::Other);
    }
}
