//! Progress of a sweep: indicatif bars on a terminal (scenes done of total
//! with ETA, and one bar per running scene with its contraction), plain log
//! lines otherwise (batch jobs, CI, pipes).

use std::io::IsTerminal;
use std::time::Instant;

use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Sweep progress, shared by the worker threads.
pub struct Progress {
    bars: Option<(MultiProgress, ProgressBar)>,
    total: usize,
    start: Instant,
    quiet: bool,
}

/// The progress of one running scene.
pub struct SceneProgress {
    bar: Option<ProgressBar>,
}

impl Progress {
    /// Bars when stderr is a terminal (and not `quiet`), else plain lines.
    pub fn new(total: usize, quiet: bool) -> Self {
        let bars = (!quiet && std::io::stderr().is_terminal()).then(|| {
            let mp = MultiProgress::with_draw_target(ProgressDrawTarget::stderr());
            let main = mp.add(ProgressBar::new(total as u64));
            main.set_style(
                ProgressStyle::with_template(
                    "scenes {pos}/{len} [{bar:30}] {elapsed_precise} elapsed, ETA {eta}",
                )
                .expect("valid template")
                .progress_chars("=> "),
            );
            (mp, main)
        });
        Progress {
            bars,
            total,
            start: Instant::now(),
            quiet,
        }
    }

    /// A scene starts.
    pub fn start(&self, id: &str, steps: usize) -> SceneProgress {
        let bar = self.bars.as_ref().map(|(mp, main)| {
            let b = mp.insert_before(main, ProgressBar::new(steps as u64));
            b.set_style(
                ProgressStyle::with_template("  {prefix:28} [{bar:20}] {msg}")
                    .expect("valid template")
                    .progress_chars("=> "),
            );
            b.set_prefix(id.to_string());
            b
        });
        SceneProgress { bar }
    }

    /// A scene is written; `done` scenes of this run so far.
    pub fn finish(&self, scene: SceneProgress, done: usize, line: &str) {
        if let Some(b) = scene.bar {
            b.finish_and_clear();
        }
        match &self.bars {
            Some((mp, main)) => {
                main.set_position(done as u64);
                mp.println(line).ok();
            }
            None if !self.quiet => {
                eprintln!(
                    "[{done}/{}] {:>7.1} s  {line}",
                    self.total,
                    self.start.elapsed().as_secs_f64()
                );
            }
            None => {}
        }
    }

    /// Remove the bars.
    pub fn close(&self) {
        if let Some((_, main)) = &self.bars {
            main.finish_and_clear();
        }
    }
}

impl SceneProgress {
    /// A step converged with the load quantity `name` at `value`.
    pub fn step(&self, step: usize, name: &str, value: f64) {
        if let Some(b) = &self.bar {
            b.set_position(step as u64);
            b.set_message(format!("{name} {value:.3}"));
        }
    }
}
