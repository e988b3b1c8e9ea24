//! What the quick variant (`--quick`) of each case changes from the paper's setting: the help
//! of its flag, and the lines that head its report so that a quick figure is not read as the
//! paper's.

/// `paper tension --quick`.
pub const TENSION_HELP: &str = "The quick variant for CI: a specimen 0.4 times as long and as \
    wide (116 × 40 mm, about 640 disks instead of 4,200); the same radii, law and loading";

/// `paper size-dependency --quick`.
pub const SIZE_DEPENDENCY_HELP: &str = "The quick variant for CI: D = 50 mm instead of 100 mm, \
    R̄ = 1, 0.8 and 0.65 mm instead of 1, 0.75 and 0.5 mm";

/// `paper size-effect --quick`.
pub const SIZE_EFFECT_HELP: &str = "The quick variant for CI: the three smaller heights only \
    (12.7-50.8 mm, not 101.6), one specimen per height instead of three, R̄ = D/50 instead of \
    D/150 for the softening laws (the contact bond keeps R̄ = 0.5 mm)";

/// `paper calibration --quick`.
pub const CALIBRATION_HELP: &str = "The quick variant for CI: specimens 25 mm wide instead of \
    50 mm (the same R̄ = 0.5 mm)";

/// `paper all --quick`.
pub const ALL_HELP: &str = "The quick variant of every case (each case's --help says what it \
    changes): a smaller tension specimen, smaller and fewer beams, smaller calibration \
    specimens; minutes instead of hours";

/// What the quick variant of the case in `folder` (`tension`, `size_dependency`,
/// `calibration`, `size_effect`) changes from the paper's setting, one item each.
pub fn differences(case: &str) -> Vec<String> {
    let items: &[&str] = match case {
        "tension" => &[
            "specimen 116 × 40 mm (0.4 times the paper's 290 × 100 mm), about 640 disks \
             instead of 4,200",
        ],
        "size_dependency" => &[
            "beam depth D = 50 mm (paper: 100 mm)",
            "mean radii R̄ = 1, 0.8 and 0.65 mm (paper: 1, 0.75 and 0.5 mm)",
        ],
        "size_effect" => &[
            "three heights, 12.7, 25.4 and 50.8 mm (paper: also 101.6 mm)",
            "one specimen per height (paper: three)",
            "softening laws' R̄ = D/50, three times coarser than the paper's D/150",
        ],
        "calibration" => &["specimens 25 mm wide (paper: 50 mm), about a quarter of the disks"],
        _ => &[],
    };
    items.iter().map(|s| s.to_string()).collect()
}

/// The lines that head a case's report (Markdown): what the quick variant changed, and how to
/// read its figures; empty for the paper's setting.
pub fn report_caveat(differences: &[String]) -> String {
    if differences.is_empty() {
        return String::new();
    }
    let mut md = String::from(
        "> **Quick variant (`--quick`), not the paper's setting.** It differs from the paper \
         in:\n",
    );
    md.push_str(">\n");
    for d in differences {
        md.push_str(&format!("> - {d}\n"));
    }
    md.push_str(
        ">\n> Smaller and coarser specimens scatter more and sit further from the paper's \
         figures: a spread or an error here is not a failure of the method. Compare with the \
         paper on the full run (the same command without `--quick`).\n\n",
    );
    md
}

/// A report's "Warnings" section (Markdown) from the run's `warnings`; empty when there are
/// none.
pub fn warnings_section(warnings: &[String]) -> String {
    if warnings.is_empty() {
        return String::new();
    }
    let mut md = String::from("## Warnings\n\n");
    for w in warnings {
        md.push_str(&format!("- {w}\n"));
    }
    md.push('\n');
    md
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_case_has_its_differences_and_the_caveat_lists_them() {
        for case in ["tension", "size_dependency", "size_effect", "calibration"] {
            let d = differences(case);
            assert!(!d.is_empty(), "{case}");
            let md = report_caveat(&d);
            assert!(
                md.contains("not the paper's setting") && md.contains(&d[0]),
                "{md}"
            );
        }
        assert_eq!(report_caveat(&[]), "");
        assert_eq!(warnings_section(&[]), "");
        assert!(warnings_section(&["x".into()]).starts_with("## Warnings\n\n- x\n"));
    }
}
