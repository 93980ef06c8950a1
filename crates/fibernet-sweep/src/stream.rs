//! A writer thread that streams one scene's converged steps into its file
//! while the next step solves.
//!
//! The solver's thread hands each step's fields over a channel of one slot
//! and goes on; the writer lays them out at the file's precision, compresses
//! them and commits them (hdf5-pure commits are all or nothing). At most
//! three steps' fields are alive at once: the one being computed, the one
//! waiting in the slot and the one being written; a solver faster than the
//! writer waits at the slot, so memory does not grow with the number of
//! steps. The first write error stops the writing and is returned by
//! [`StepWriter::finish`].

use std::sync::mpsc;
use std::thread;
use std::time::Instant;

use fibernet_core::model::Fields;
use fibernet_core::record::SceneRecord;
use fibernet_store::record::{scene_tree, step_fields_tree, FieldLayout, FieldPrecision};
use fibernet_store::sweepfile::SweepFile;
use fibernet_store::StoreError;

use crate::error::SweepError;
use crate::runner::StepSink;

/// One converged step for the writer.
struct Job {
    layout: FieldLayout,
    k: usize,
    fields: Fields,
}

/// What the writer thread hands back when its channel closes.
struct Written {
    file: SweepFile,
    begun: bool,
    error: Option<StoreError>,
    busy_s: f64,
}

/// Where the time of the writing went.
#[derive(Debug, Clone, Copy, Default)]
pub struct WriteTimes {
    /// The writer thread's time laying out, compressing and committing
    /// steps, s (overlapped with the solve).
    pub steps_busy_s: f64,
    /// The caller's wait at the end: for the writer to finish the steps it
    /// holds, then the scene's own record (series, mesh, attributes)
    /// written on the caller's thread, s.
    pub finish_s: f64,
}

/// A scene's steps streamed into `file` by a thread of their own; a
/// [`StepSink`] for the runner.
pub struct StepWriter {
    id: String,
    precision: FieldPrecision,
    tx: Option<mpsc::SyncSender<Job>>,
    handle: Option<thread::JoinHandle<Written>>,
}

impl StepWriter {
    /// Start the writer for scene `id` of `file` (a file without that
    /// scene), the fields at `precision`; an error where the system gives
    /// no thread.
    pub fn start(
        file: SweepFile,
        id: &str,
        precision: FieldPrecision,
    ) -> Result<StepWriter, SweepError> {
        let (tx, rx) = mpsc::sync_channel::<Job>(1);
        let scene = id.to_string();
        let handle = thread::Builder::new()
            .name("fibernet-writer".into())
            .spawn(move || {
                let mut w = Written {
                    file,
                    begun: false,
                    error: None,
                    busy_s: 0.0,
                };
                for job in rx {
                    if w.error.is_some() {
                        continue;
                    }
                    let t = Instant::now();
                    let tree = step_fields_tree(&job.layout, &job.fields, precision);
                    drop(job.fields);
                    let begin = if w.begun {
                        Ok(())
                    } else {
                        w.begun = true;
                        w.file.begin_scene(&scene)
                    };
                    if let Err(e) = begin.and_then(|_| w.file.add_step_fields(&scene, job.k, &tree))
                    {
                        w.error = Some(e);
                    }
                    w.busy_s += t.elapsed().as_secs_f64();
                }
                w
            })
            .map_err(|e| SweepError::Writer {
                scene: id.to_string(),
                reason: format!("could not start: {e}"),
            })?;
        Ok(StepWriter {
            id: id.to_string(),
            precision,
            tx: Some(tx),
            handle: Some(handle),
        })
    }

    /// Wait for the steps handed over, then write the scene's record `rec`
    /// (which holds no fields) and return the file with the times. A step
    /// that could not be written is the error, and the scene is then left
    /// unfinished in the file.
    pub fn finish(mut self, rec: &SceneRecord) -> Result<(SweepFile, WriteTimes), SweepError> {
        let t = Instant::now();
        let w = self.join()?;
        if let Some(e) = w.error {
            return Err(e.into());
        }
        let mut file = w.file;
        let tree = scene_tree(rec, self.precision);
        if w.begun {
            file.finish_scene(&self.id, &tree)?;
        } else {
            file.add_scene(&self.id, &tree)?;
        }
        let times = WriteTimes {
            steps_busy_s: w.busy_s,
            finish_s: t.elapsed().as_secs_f64(),
        };
        Ok((file, times))
    }

    /// Close the channel and wait for the writer (one that panicked is an
    /// error, so that the caller can remove what it left).
    fn join(&mut self) -> Result<Written, SweepError> {
        drop(self.tx.take());
        let handle = self.handle.take().expect("the writer is joined once");
        handle.join().map_err(|panic| SweepError::Writer {
            scene: self.id.clone(),
            reason: format!(
                "panicked: {}",
                panic
                    .downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| panic.downcast_ref::<String>().cloned())
                    .unwrap_or_default()
            ),
        })
    }
}

impl StepSink for StepWriter {
    fn step(&mut self, layout: &FieldLayout, k: usize, fields: Fields) {
        let job = Job {
            layout: layout.clone(),
            k,
            fields,
        };
        // A closed channel means the writer has ended (it only ends when the
        // channel closes or it panics); `finish` reports why.
        if let Some(tx) = &self.tx {
            let _ = tx.send(job);
        }
    }
}

impl Drop for StepWriter {
    /// A writer dropped without [`StepWriter::finish`] (an error on the
    /// caller's side) still ends its thread before the file is closed.
    fn drop(&mut self) {
        if self.handle.is_some() {
            drop(self.tx.take());
            if let Some(h) = self.handle.take() {
                let _ = h.join();
            }
        }
    }
}
