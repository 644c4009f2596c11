//! Progress of a long stage: an `indicatif` bar with the time left when stderr is a terminal,
//! one line when the stage ends otherwise (CI logs stay readable).

use std::io::IsTerminal;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};

pub struct Progress {
    stage: String,
    unit: String,
    total: usize,
    done: std::sync::atomic::AtomicUsize,
    start: Instant,
    bar: Option<ProgressBar>,
}

impl Progress {
    pub fn new(stage: &str, total: usize, unit: &str) -> Self {
        let bar = std::io::stderr().is_terminal().then(|| {
            let b = ProgressBar::new(total as u64);
            b.set_style(
                ProgressStyle::with_template(&format!(
                    "{stage} [{{bar:30}}] {{pos}}/{{len}} {unit} {{msg}} ({{elapsed}}, {{eta}} left)"
                ))
                .expect("a valid template"),
            );
            b
        });
        Progress {
            stage: stage.to_owned(),
            unit: unit.to_owned(),
            total,
            done: 0.into(),
            start: Instant::now(),
            bar,
        }
    }

    /// `done` of the total, with a note.
    pub fn set(&self, done: usize, note: &str) {
        self.done.store(done, std::sync::atomic::Ordering::Relaxed);
        if let Some(b) = &self.bar {
            b.set_position(done as u64);
            b.set_message(note.to_owned());
        }
    }

    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
        eprintln!(
            "{}: {} of {} {} in {:.1} s",
            self.stage,
            self.done.load(std::sync::atomic::Ordering::Relaxed),
            self.total,
            self.unit,
            self.start.elapsed().as_secs_f64()
        );
    }
}
