//! The typed curve rows: their CSV header and number formats (which the files written before
//! the rows were typed have), reading a table back, and the checkpoint's form of them.

use dembond_engine::bending::BendingRow;
use dembond_engine::checkpoint::Checkpoint;
use dembond_engine::model::{Bonds, Model, Particles};
use dembond_engine::output::{csv, parse_csv, CsvRow};
use dembond_engine::scene::Scene;
use dembond_engine::tension::{RunScalars, TensionCheckpoint, TensionRow};

fn tension_row(step: u64) -> TensionRow {
    TensionRow {
        step,
        time_s: step as f64 * 1.5e-7,
        displacement_m: 1.0 / 3.0 * 1e-6,
        force_n: -1234.5,
        stress_pa: 6.25e6,
        external_work_j: 0.1,
        elastic_energy_j: 2e-3,
        g_micro_j: 0.0,
        friction_work_j: 1e-300,
        damping_work_j: 7.0,
        kinetic_energy_j: 5e-9,
        broken_bonds: 12,
        softened_bonds: 345,
    }
}

#[test]
fn the_curves_keep_their_columns_and_number_formats() {
    assert_eq!(
        TensionRow::COLUMNS.join(","),
        "step,time_s,displacement_m,force_n,stress_pa,external_work_j,elastic_energy_j,\
         g_micro_j,friction_work_j,damping_work_j,kinetic_energy_j,broken_bonds,softened_bonds"
    );
    assert_eq!(
        BendingRow::COLUMNS.join(","),
        "step,deflection_m,cmod_m,load_n,load_per_thickness_n_per_m,external_work_j,\
         elastic_energy_j,g_micro_j,friction_work_j,damping_work_j,kinetic_energy_j,\
         broken_bonds,softened_bonds"
    );
    // Counts as plain integers, the rest with ten significant digits.
    let text = csv(&[tension_row(200)]);
    let line = text.lines().nth(1).unwrap();
    assert_eq!(
        line,
        "200,3.000000000e-5,3.333333333e-7,-1.234500000e3,6.250000000e6,1.000000000e-1,\
         2.000000000e-3,0.000000000e0,1.000000000e-300,7.000000000e0,5.000000000e-9,12,345"
    );
}

#[test]
fn a_table_reads_back_and_another_cases_does_not() {
    let rows = vec![tension_row(0), tension_row(400)];
    let text = csv(&rows);
    let back: Vec<TensionRow> = parse_csv(&text).unwrap();
    assert_eq!(back.len(), 2);
    assert_eq!((back[1].step, back[1].softened_bonds), (400, 345));
    // To the ten digits the file holds.
    assert!((back[1].displacement_m / rows[1].displacement_m - 1.0).abs() < 1e-9);
    assert!(parse_csv::<BendingRow>(&text).is_none(), "another header");
    assert!(parse_csv::<TensionRow>(&text.replace(",345", "")).is_none());
}

#[test]
fn a_checkpoint_holds_its_rows_bit_for_bit_and_refuses_other_columns() {
    let params = Scene::uniaxial_tension().law_params().unwrap();
    let model = Model::new(Particles::default(), Bonds::new(params), 1e-7, 0.7);
    let ck: TensionCheckpoint = Checkpoint {
        scene: "scene".into(),
        model,
        scalars: RunScalars {
            peak_force_n: 1.0 / 3.0,
            critical_dt_s: 2e-7,
            ..RunScalars::default()
        },
        rows: vec![tension_row(0), tension_row(u64::from(u32::MAX))],
    };
    let bytes = ck.to_bytes();
    assert_eq!(&bytes[..8], b"DEMBCKP1");
    assert_eq!(TensionCheckpoint::from_bytes(&bytes).unwrap(), ck);
    // Records of other lengths: refused, not misread.
    let err = Checkpoint::<TensionRow, TensionRow>::from_bytes(&bytes).unwrap_err();
    assert!(err.contains("scalars"), "{err}");
    let err = Checkpoint::<RunScalars, Pair>::from_bytes(&bytes).unwrap_err();
    assert!(err.contains("rows have 13 values"), "{err}");
}

dembond_engine::csv_row! {
    /// A row of two columns.
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct Pair {
        /// A count.
        pub n: u64,
        /// A measure.
        pub x: f64,
    }
}
