//! The size effect's beams (sections 4.2–4.4): four heights, geometrically similar for the
//! softening laws (one packing per specimen, scaled), and each law's bond parameters, Table 3's
//! or calibrated to Table 2 on our packing.

use super::super::*;
use super::{calibrate_stiffness, calibrate_strengths, StiffnessCalibration, StrengthCalibration};

/// The study's beams: the heights (m), the specimens (seeds), R̄/D of the softening laws, the
/// contact bond's R̄ (m) and the laws, each once in ABI order (the order of the runs).
pub(super) struct Plan {
    pub(super) heights: Vec<f64>,
    pub(super) seeds: Vec<u64>,
    pub(super) r_over_d: f64,
    pub(super) r_contact: f64,
    pub(super) laws: Vec<LawKind>,
}

impl Plan {
    /// The four heights of Table 4 and three specimens each at R̄ = D/150 (the quick variant:
    /// the three smallest, one specimen, R̄ = D/50), from the paper data's `[size_effect]`.
    pub(super) fn new(opts: &StudyOptions, se: &toml::Value) -> Result<Plan, String> {
        let all_heights = floats(&se["heights_m"]);
        let (heights, mut seeds, r_over_d): (Vec<f64>, Vec<u64>, f64) = if opts.quick {
            (all_heights[..3].to_vec(), vec![1], 1.0 / 50.0)
        } else {
            (all_heights.clone(), vec![1, 2, 3], opts.coarsen / 150.0)
        };
        if let Some(n) = opts.seeds {
            seeds = (1..=n.max(1) as u64).collect();
        }
        let r_contact = se["mean_radius_contact_bond_m"]
            .as_float()
            .unwrap_or(0.5e-3);
        let laws: Vec<LawKind> = LawKind::all()
            .into_iter()
            .filter(|l| opts.laws.contains(l))
            .collect();
        if laws.is_empty() {
            return Err("size effect: no law to run (--laws)".into());
        }
        Ok(Plan {
            heights,
            seeds,
            r_over_d,
            r_contact,
            laws,
        })
    }

    /// The jobs, law by law, height by height, seed by seed, and the packings they share. The
    /// softening laws have R̄ = r_over_d·D at every height, so one packing per seed at the
    /// largest height, scaled to the others (geometrically similar specimens, as in Bažant's
    /// tests).
    pub(super) fn jobs(
        &self,
        opts: &StudyOptions,
        micro: &dyn Fn(LawKind) -> Micro,
    ) -> Result<(Vec<Job>, Vec<SharedPacking>), String> {
        let base = self.base_scenes(opts, micro);
        std::fs::create_dir_all(&opts.out).map_err(|e| format!("{}: {e}", opts.out.display()))?;
        let packings = shared_packings(&base, opts);
        Ok((self.job_list(opts, micro, &base), packings))
    }

    /// The beams of the shared packings: one per seed at the largest height.
    pub(super) fn base_scenes(
        &self,
        opts: &StudyOptions,
        micro: &dyn Fn(LawKind) -> Micro,
    ) -> Vec<BendingScene> {
        let d_max = self.heights.iter().fold(0.0f64, |a, &b| a.max(b));
        self.seeds
            .iter()
            .map(|&seed| {
                let mut s = beam_scene(
                    LawKind::ExponentialSoftening,
                    d_max,
                    self.r_over_d * d_max,
                    seed,
                    micro(LawKind::ExponentialSoftening),
                    opts.stop_fraction,
                );
                graded_per(opts, &mut s);
                s
            })
            .collect()
    }

    /// The jobs on the shared packings of `base` ([`Plan::base_scenes`]), in run order.
    pub(super) fn job_list(
        &self,
        opts: &StudyOptions,
        micro: &dyn Fn(LawKind) -> Micro,
        base: &[BendingScene],
    ) -> Vec<Job> {
        let d_max = self.heights.iter().fold(0.0f64, |a, &b| a.max(b));
        let mut jobs = vec![];
        for &law in &self.laws {
            for &d in &self.heights {
                for (si, &seed) in self.seeds.iter().enumerate() {
                    let soft = law.softens();
                    let r = if soft {
                        self.r_over_d * d
                    } else {
                        self.r_contact
                    };
                    let mut scene = beam_scene(law, d, r, seed, micro(law), opts.stop_fraction);
                    graded_per(opts, &mut scene);
                    if soft && base[si].graded.is_none() {
                        // The shared packing is the base's: uniform at every height, then.
                        scene.graded = None;
                    }
                    jobs.push(Job {
                        name: format!("{}_D{:.1}mm_s{}", law.key(), d * 1e3, seed),
                        scene,
                        packing: soft.then_some((si, d / d_max)),
                        picture: si == 0,
                    });
                }
            }
        }
        jobs
    }
}

/// Table 3's parameters of `law` from the paper data's `[limestone.table3]` (`t3`).
fn table3(t3: &toml::Value, law: LawKind) -> Micro {
    let t = &t3[law.key()];
    Micro {
        kn: t["kn"].as_float().unwrap_or(19e9),
        ks: t["ks"].as_float().unwrap_or(13.57e9),
        tensile: t["sigma_t_pa"].as_float().unwrap_or(0.0),
        shear: t["sigma_s_pa"].as_float().unwrap_or(0.0),
        fracture_energy: t.get("g_f").and_then(|g| g.as_float()).unwrap_or(0.0),
    }
}

/// The bond parameters of each law: Table 3's, with the stiffnesses and then the strengths
/// calibrated to Table 2 where the options ask.
pub(super) struct Parameters<'a> {
    t3: &'a toml::Value,
    pub(super) stiffness: Option<BTreeMap<String, StiffnessCalibration>>,
    pub(super) strengths: Option<BTreeMap<String, StrengthCalibration>>,
}

impl<'a> Parameters<'a> {
    /// Table 3's parameters, not calibrated.
    pub(super) fn table3(data: &'a toml::Table) -> Parameters<'a> {
        Parameters {
            t3: &data["limestone"]["table3"],
            stiffness: None,
            strengths: None,
        }
    }

    /// Run the calibrations the options ask for, on the paper data `data`.
    pub(super) fn calibrated(
        opts: &StudyOptions,
        data: &'a toml::Table,
    ) -> Result<Parameters<'a>, String> {
        let t3 = &data["limestone"]["table3"];
        let table2 = &data["limestone"]["table2"];
        let mut p = Parameters {
            t3,
            stiffness: None,
            strengths: None,
        };
        p.stiffness = opts
            .calibrate_stiffness
            .then(|| calibrate_stiffness(opts, &|law| table3(t3, law), table2))
            .transpose()?;
        p.strengths = opts
            .calibrate_strengths
            .then(|| calibrate_strengths(opts, &|law| p.stiffened(law), table2))
            .transpose()?;
        Ok(p)
    }

    /// Table 3's parameters with the calibrated stiffnesses.
    fn stiffened(&self, law: LawKind) -> Micro {
        let m = table3(self.t3, law);
        match self.stiffness.as_ref().and_then(|c| c.get(law.key())) {
            Some(c) => Micro {
                kn: c.kn_n_per_m,
                ks: c.ks_n_per_m,
                ..m
            },
            None => m,
        }
    }

    /// The parameters of `law`'s runs: stiffened, and the strengths times their factor.
    pub(super) fn micro(&self, law: LawKind) -> Micro {
        let m = self.stiffened(law);
        let c = self
            .strengths
            .as_ref()
            .and_then(|c| c.get(law.key()))
            .map_or(1.0, |c| c.factor);
        Micro {
            tensile: c * m.tensile,
            shear: c * m.shear,
            ..m
        }
    }
}
