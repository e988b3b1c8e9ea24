//! The C harness `c_examples/single_contact.c` builds against the committed header and the
//! static library, prints Table 1, and its forces along the path are bit-identical to the Rust
//! API's.

mod common;

use dembond::api;
use dembond::laws::LawKind;

#[test]
fn c_single_contact_prints_table1_and_matches_rust_bit_for_bit() {
    let exe = common::build_c_example("single_contact");
    let dump = common::target_dir().join("single_contact_dump.txt");
    let output = std::process::Command::new(&exe)
        .arg("--dump")
        .arg(&dump)
        .output()
        .expect("single_contact runs");
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let table = String::from_utf8(output.stdout).unwrap();
    println!("{table}");

    // Table 1 as printed by the C program, against the paper.
    let paper = common::paper();
    let rows = paper["single_contact"]["table1"].as_array().unwrap();
    let printed: Vec<Vec<f64>> = table
        .lines()
        .filter_map(|l| {
            let v: Vec<f64> = l
                .split_whitespace()
                .filter_map(|w| w.parse().ok())
                .collect();
            (v.len() == 7).then_some(v)
        })
        .collect();
    assert_eq!(printed.len(), 5, "five rows of Table 1");
    for (row, p) in printed.iter().zip(rows) {
        let num = |k: &str| {
            p[k].as_float()
                .or(p[k].as_integer().map(|i| i as f64))
                .unwrap()
        };
        assert_eq!(row[0], num("alpha_deg"));
        assert!((row[1] - num("g_n")).abs() <= 0.02, "g_n {row:?}");
        assert!((row[2] - num("g_s")).abs() <= 0.02, "g_s {row:?}");
        assert!((row[4] - num("g_alpha")).abs() <= 0.02, "g_alpha {row:?}");
    }

    // Replay the C program's increments through the Rust API: identical bits.
    let (params, geometry) = common::section31(LawKind::ExponentialSoftening);
    let text = std::fs::read_to_string(&dump).unwrap();
    let mut state = api::create(&params, &geometry).unwrap();
    let mut current_alpha = f64::NAN;
    let mut compared = 0;
    for line in text.lines() {
        let w: Vec<&str> = line.split_whitespace().collect();
        let alpha: f64 = w[0].parse().unwrap();
        if alpha != current_alpha {
            current_alpha = alpha;
            state = api::create(&params, &geometry).unwrap();
        }
        let f = |i: usize| f64::from_bits(u64::from_str_radix(w[i], 16).unwrap());
        let r = api::update_2d(&params, &mut state, f(2), f(3)).unwrap();
        assert_eq!(r.force_normal.to_bits(), f(4).to_bits(), "F_n at {line}");
        assert_eq!(r.force_shear[0].to_bits(), f(5).to_bits(), "F_s at {line}");
        assert_eq!(r.damage.to_bits(), f(6).to_bits(), "D_f at {line}");
        compared += 1;
    }
    assert!(compared > 5 * 1000, "compared {compared} steps");
}

#[test]
fn readme_example_compiles_and_softens() {
    let exe = common::build_c_example("minimal");
    let out = std::process::Command::new(&exe)
        .output()
        .expect("minimal runs");
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    // 3 μm opening is past u_e = 35e3/33e9 ≈ 1.06 μm: softened, still carrying tension.
    let value = |key: &str| -> f64 {
        let rest = &text[text.find(key).unwrap() + key.len()..];
        rest.split_whitespace()
            .next()
            .unwrap()
            .trim_end_matches(',')
            .parse()
            .unwrap()
    };
    let (f_n, d) = (value("F_n = "), value("D_f = "));
    assert!(f_n < 0.0 && f_n > -35e3, "{text}");
    assert!(d > 0.0 && d < 1.0, "{text}");
}
