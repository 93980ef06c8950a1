//! Progress of a sweep: indicatif bars on a terminal (scenes done of total
//! with ETA, and one bar per running scene with its load), plain lines
//! otherwise (batch jobs, CI, pipes): one per finished scene, and one per
//! finished load step of a running scene at most every few seconds, each
//! with the elapsed time and an ETA from the share of the work done.

use std::collections::HashMap;
use std::io::IsTerminal;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Least time between two step lines in plain mode.
pub const STEP_LINE_INTERVAL: Duration = Duration::from_secs(5);

/// Sweep progress, shared by the worker threads.
pub struct Progress {
    bars: Option<(MultiProgress, ProgressBar)>,
    total: usize,
    start: Instant,
    quiet: bool,
    state: Mutex<State>,
}

struct State {
    done: usize,
    last_line: Instant,
    /// Share of its steps each running scene has done.
    running: HashMap<String, f64>,
}

/// The progress of one running scene.
pub struct SceneProgress<'a> {
    bar: Option<ProgressBar>,
    id: String,
    steps: usize,
    start: Instant,
    parent: &'a Progress,
}

/// `1h 02m`, `4m 12s` or `37 s`.
pub fn duration(s: f64) -> String {
    if !s.is_finite() {
        return "?".into();
    }
    let s = s.max(0.0).round() as u64;
    match s {
        0..=59 => format!("{s} s"),
        60..=3599 => format!("{}m {:02}s", s / 60, s % 60),
        _ => format!("{}h {:02}m", s / 3600, (s % 3600) / 60),
    }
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
            state: Mutex::new(State {
                done: 0,
                last_line: Instant::now(),
                running: HashMap::new(),
            }),
        }
    }

    /// Elapsed time and ETA from the share of the work done (finished
    /// scenes plus the step shares of running ones).
    fn clock(&self, st: &State) -> String {
        let elapsed = self.start.elapsed().as_secs_f64();
        let work = st.done as f64 + st.running.values().sum::<f64>();
        let eta = if work > 0.0 {
            elapsed * (self.total as f64 - work) / work
        } else {
            f64::NAN
        };
        format!(
            "{} elapsed, ETA {}",
            duration(elapsed),
            if work > 0.0 {
                duration(eta)
            } else {
                "?".into()
            }
        )
    }

    /// A scene of `steps` load steps starts.
    pub fn start(&self, id: &str, steps: usize) -> SceneProgress<'_> {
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
        if let Ok(mut st) = self.state.lock() {
            st.running.insert(id.to_string(), 0.0);
        }
        SceneProgress {
            bar,
            id: id.to_string(),
            steps: steps.max(1),
            start: Instant::now(),
            parent: self,
        }
    }

    /// A scene is written; `line` says how it ended.
    pub fn finish(&self, scene: SceneProgress<'_>, line: &str) {
        if let Some(b) = &scene.bar {
            b.finish_and_clear();
        }
        let Ok(mut st) = self.state.lock() else {
            return;
        };
        st.running.remove(&scene.id);
        st.done += 1;
        match &self.bars {
            Some((mp, main)) => {
                main.set_position(st.done as u64);
                mp.println(line).ok();
            }
            None if !self.quiet => {
                eprintln!("[{}/{}] {}: {line}", st.done, self.total, self.clock(&st));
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

impl SceneProgress<'_> {
    /// Load step `step` converged, the load quantity `name` at `value`, in
    /// `iterations` iterations.
    pub fn step(&self, step: usize, name: &str, value: f64, iterations: usize) {
        if let Some(b) = &self.bar {
            b.set_position(step as u64);
            b.set_message(format!("{name} {value:.3}"));
            return;
        }
        let p = self.parent;
        let Ok(mut st) = p.state.lock() else {
            return;
        };
        st.running
            .insert(self.id.clone(), step as f64 / self.steps as f64);
        if p.quiet || st.last_line.elapsed() < STEP_LINE_INTERVAL {
            return;
        }
        st.last_line = Instant::now();
        eprintln!(
            "[{}/{}] {}: {} step {step}/{}, {name} {value:.3}, {iterations} iterations, {:.1} s in this scene",
            st.done,
            p.total,
            p.clock(&st),
            self.id,
            self.steps,
            self.start.elapsed().as_secs_f64()
        );
    }
}
