//! Running a study's beams: the jobs spread over the cores, largest first, each run's files in
//! `out/runs/NAME/`, the finished runs of an interrupted study reused, and the specimens that a
//! defective packing or a mechanism rejects left out and named.

use super::StudyOptions;
use crate::output;
use crate::progress::Stage;
use dembond_engine::bending::{self, Beam2d, BendingResult, BendingScene};
use dembond_engine::model::Particles;
use dembond_engine::packing::PackingReport;
use rayon::prelude::*;
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

/// A packing shared by several runs, with its generation report.
pub(crate) type SharedPacking = (Particles, PackingReport);

/// One run of a study.
pub(crate) struct Job {
    /// The run's folder under `out/runs/`.
    pub(super) name: String,
    /// The beam.
    pub(super) scene: BendingScene,
    /// Index of a shared packing and the factor to scale it by, if the packing is shared.
    pub(super) packing: Option<(usize, f64)>,
    /// Write the crack picture at the peak.
    pub(super) picture: bool,
}

impl Job {
    /// A run of `scene` with its own packing and no crack picture.
    pub(crate) fn new(name: String, scene: BendingScene) -> Self {
        Job {
            name,
            scene,
            packing: None,
            picture: false,
        }
    }

    /// Write the crack picture at the peak too.
    pub(crate) fn with_picture(mut self) -> Self {
        self.picture = true;
        self
    }

    /// The run on the shared packing `index` of [`run_jobs`]' list (at its own scale).
    pub(crate) fn on_packing(mut self, index: usize) -> Self {
        self.packing = Some((index, 1.0));
        self
    }

    /// Expected wall time (s), for scheduling the largest runs first and for the progress.
    fn cost(&self) -> f64 {
        super::beam_seconds(&self.scene)
    }
}

/// Run the jobs over the cores, largest first; each run's files go to `out/runs/NAME/`; `stage`
/// names their progress.
pub(crate) fn run_jobs(
    stage: &str,
    jobs: Vec<Job>,
    packings: &[SharedPacking],
    opts: &StudyOptions,
) -> Result<Vec<BendingResult>, String> {
    let (runs, rejected) = run_jobs_rejecting(stage, jobs, packings, opts)?;
    if let Some(why) = rejected.first() {
        return Err(why.clone());
    }
    Ok(runs
        .into_iter()
        .map(|r| r.expect("every job ran"))
        .collect())
}

/// [`run_jobs`], where a specimen rejected at build time (a defective packing) or whose run
/// lost its load to a mechanism ([`bending::mechanism`]) is left out (`None`) and named in the
/// second list ("NAME: why") instead of stopping the study.
pub(crate) fn run_jobs_rejecting(
    stage: &str,
    jobs: Vec<Job>,
    packings: &[SharedPacking],
    opts: &StudyOptions,
) -> Result<(Vec<Option<BendingResult>>, Vec<String>), String> {
    let mut jobs = jobs;
    if let Some(kind) = &opts.supports {
        for j in &mut jobs {
            if kind == "hinge" {
                j.scene.specimen.hinge();
            } else {
                j.scene.specimen.supports = Some(kind.clone());
            }
        }
    }
    let mut order: Vec<usize> = (0..jobs.len()).collect();
    order.sort_by(|&a, &b| jobs[b].cost().total_cmp(&jobs[a].cost()));
    let costs: Vec<f64> = jobs.iter().map(Job::cost).collect();
    let expected = super::schedule(&costs, rayon::current_num_threads());
    let runner = Runner {
        stage: Stage::items(stage, "beams", costs, opts.quiet).expect(expected),
        results: Mutex::new(vec![None; jobs.len()]),
        rejected: Mutex::new(vec![]),
        jobs,
        packings,
        opts,
    };
    // Largest first, each worker taking the next job when it is free (rayon's splitting of a
    // slice would start the second worker half-way down the list).
    let next = AtomicUsize::new(0);
    let failure: Mutex<Option<String>> = Mutex::new(None);
    let workers = rayon::current_num_threads().min(runner.jobs.len()).max(1);
    (0..workers).into_par_iter().for_each(|_| loop {
        let i = next.fetch_add(1, Ordering::SeqCst);
        if i >= order.len() || failure.lock().expect("lock").is_some() {
            break;
        }
        if let Err(e) = runner.run_one(order[i]) {
            *failure.lock().expect("lock") = Some(e);
        }
    });
    runner.stage.finish();
    if let Some(e) = failure.into_inner().expect("lock") {
        return Err(e);
    }
    let mut rejected = runner.rejected.into_inner().expect("lock");
    rejected.sort();
    Ok((runner.results.into_inner().expect("lock"), rejected))
}

/// The jobs of [`run_jobs_rejecting`] and what their runs give, shared by the workers.
struct Runner<'a> {
    jobs: Vec<Job>,
    packings: &'a [SharedPacking],
    opts: &'a StudyOptions,
    stage: Stage,
    results: Mutex<Vec<Option<BendingResult>>>,
    rejected: Mutex<Vec<String>>,
}

impl Runner<'_> {
    /// Name a rejected specimen ("NAME: why").
    fn reject(&self, why: String) {
        self.stage
            .println(&format!("dembond: warning: {why}"), true);
        self.opts.warnings.keep(why.clone());
        self.rejected.lock().expect("lock").push(why);
    }

    /// Keep run `k`'s result, unless it lost its load to a mechanism: that rejects its specimen,
    /// as a defective packing does. Its warnings are said and kept for the report.
    fn keep(&self, k: usize, r: BendingResult) {
        let name = &self.jobs[k].name;
        let scene = self.opts.out.join("runs").join(name).join("scene.toml");
        for w in &r.warnings {
            let w = format!(
                "{name}: {w} (to rerun this beam slower: `dembond run {} --out DIR` with a \
                 lower `[loading] velocity_m_per_s`)",
                scene.display()
            );
            self.stage.println(&format!("dembond: warning: {w}"), true);
            self.opts.warnings.keep(w);
        }
        match &r.mechanism {
            Some(m) => self.reject(format!("{name}: {}: {m}", bending::REJECTED)),
            None => self.results.lock().expect("lock")[k] = Some(r),
        }
    }

    /// Run job `k` (or reuse its finished run) and write its files.
    fn run_one(&self, k: usize) -> Result<(), String> {
        let (job, opts) = (&self.jobs[k], self.opts);
        self.stage.item_started(k);
        let dir = opts.out.join("runs").join(&job.name);
        let scene_text = toml::to_string(&job.scene).map_err(|e| e.to_string())?;
        if opts.reuse_runs {
            if let Some(mut r) = finished_run(&dir, &scene_text) {
                // Judged again: a run stored before the check was written has none.
                let stop = job.scene.loading.stop_force_fraction;
                r.mechanism = bending::mechanism(&r.rows, r.peak_load_n, stop);
                self.keep(k, r);
                self.stage
                    .item_done(k, &format!("{}: reused (same scene)", job.name));
                return Ok(());
            }
        }
        let start = Instant::now();
        let mut beam = match self.build(job) {
            Err(e) if e.starts_with(bending::REJECTED) => {
                self.reject(format!("{}: {e}", job.name));
                self.stage.item_done(k, &format!("{}: rejected", job.name));
                return Ok(());
            }
            other => other.map_err(|e| format!("{}: {e}", job.name))?,
        };
        // Runs share the cores; each stays serial.
        beam.model.parallel_min_bonds = usize::MAX;
        let finished = bending::load(&job.scene, beam, start, &mut |_: &str| {})
            .map_err(|e| format!("{}: {e}", job.name))?;
        if job.picture {
            crate::bending_output::write_run(&dir, &job.scene, &finished)?;
        } else {
            write_run_data(&dir, &finished.result)?;
        }
        // Last, so that a run folder with this scene file is a finished run.
        output::write_file(&dir.join("scene.toml"), scene_text.as_bytes())?;
        let r = &finished.result;
        let line = format!(
            "{}: peak {:.1} N, {} particles, {} steps, {:.0} s",
            job.name, r.peak_load_n, r.n_particles, r.steps, r.wall_s
        );
        self.keep(k, finished.result);
        self.stage.item_done(k, &line);
        Ok(())
    }

    /// The beam of `job`: on its shared packing (scaled) or generated for it.
    fn build(&self, job: &Job) -> Result<Beam2d, String> {
        let mut quiet = |_: &str| {};
        match job.packing {
            Some((i, factor)) => {
                let (p, report) = &self.packings[i];
                let pk = &job.scene.packing;
                let scaled = bending::scale_packing(
                    p,
                    factor,
                    pk.density_kg_per_m3,
                    job.scene.bond.thickness_m,
                );
                bending::assemble(&job.scene, scaled, report.clone(), &mut quiet)
            }
            None => bending::build(&job.scene, &mut quiet),
        }
    }
}

/// The result of a finished run in `dir` (for `--reuse-runs`): its summary and curve, if the
/// folder's `scene.toml` is `scene_text` (the same beam, packing seed and loading) and both read.
/// The summary's figures come back bit for bit (serde_json's `float_roundtrip`); the curve as
/// `curve.csv` holds it, to ten significant digits (it only draws Fig. 12).
fn finished_run(dir: &Path, scene_text: &str) -> Option<BendingResult> {
    if std::fs::read_to_string(dir.join("scene.toml")).ok()? != scene_text {
        return None;
    }
    let mut r: BendingResult =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).ok()?).ok()?;
    let curve = std::fs::read_to_string(dir.join("curve.csv")).ok()?;
    r.rows = output::parse_csv(&curve)?;
    Some(r)
}

/// A run's summary and curve, without the pictures.
fn write_run_data(dir: &Path, r: &BendingResult) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    output::write_file(&dir.join("curve.csv"), bending::csv(&r.rows).as_bytes())?;
    let json = serde_json::to_string_pretty(r).map_err(|e| e.to_string())?;
    output::write_file(&dir.join("summary.json"), json.as_bytes())
}

/// Generate shared packings over the cores.
pub(super) fn shared_packings(scenes: &[BendingScene], opts: &StudyOptions) -> Vec<SharedPacking> {
    if !opts.quiet {
        eprintln!("dembond: generating {} shared packings", scenes.len());
    }
    scenes
        .par_iter()
        .with_max_len(1)
        .map(|s| bending::generate_packing(s, &mut |_: &str| {}))
        .collect()
}
