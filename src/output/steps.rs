//! `steps.csv`: one row per attempted step — its start, length, whether it was accepted, Newton's
//! iterations, the local error estimate, the points' travel, and the step size chosen next with
//! the reason ([`crate::simulation::Reason`]). Rewritten whole (atomically) with every checkpoint;
//! a resumed run reads it back and continues it, so it is the file of the run that never stopped.

use super::atomic::write_atomic;
use crate::simulation::{Reason, StepRecord};
use std::path::Path;

const HEADER: &str = "step,time,dt,accepted,newton_iterations,local_error,travel_cells,next_dt,reason";

const REASONS: [Reason; 9] =
    [Reason::Error, Reason::Cells, Reason::Newton, Reason::Growth, Reason::Max, Reason::Min, Reason::Rejected, Reason::Cut, Reason::Fixed];

/// The shortest decimal that reads back as the same f64: a resumed run's summary (its shortest
/// and longest step) is computed from the log it reads back.
fn number(v: f64) -> String {
    if v.is_nan() { String::new() } else { format!("{v:e}") }
}

pub fn write(path: &Path, log: &[StepRecord]) -> std::io::Result<()> {
    let mut s = String::with_capacity(100 * (log.len() + 1));
    s.push_str(HEADER);
    s.push('\n');
    for r in log {
        let row = [
            r.step.to_string(),
            number(r.time),
            number(r.dt),
            (r.accepted as u8).to_string(),
            r.iterations.to_string(),
            number(r.local_error),
            number(r.travel),
            number(r.next_dt),
            r.reason.name().to_string(),
        ];
        s.push_str(&row.join(","));
        s.push('\n');
    }
    write_atomic(path, s.as_bytes())
}

/// The records of `path` that started before `time` (those of a run resumed at `time`); none
/// when there is no such file.
pub fn read(path: &Path, time: f64) -> Result<Vec<StepRecord>, String> {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(format!("{}: {e}", path.display())),
    };
    let mut lines = text.lines();
    if lines.next() != Some(HEADER) {
        return Err(format!("{}: not a talus step log (its header differs)", path.display()));
    }
    let mut log = Vec::new();
    for (k, line) in lines.enumerate() {
        let bad = || format!("{}: line {} is not a step record: {line:?}", path.display(), k + 2);
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != 9 {
            return Err(bad());
        }
        let num = |s: &str| if s.is_empty() { Ok(f64::NAN) } else { s.parse::<f64>().map_err(|_| bad()) };
        let r = StepRecord {
            step: f[0].parse().map_err(|_| bad())?,
            time: num(f[1])?,
            dt: num(f[2])?,
            accepted: f[3] == "1",
            iterations: f[4].parse().map_err(|_| bad())?,
            local_error: num(f[5])?,
            travel: num(f[6])?,
            next_dt: num(f[7])?,
            reason: *REASONS.iter().find(|r| r.name() == f[8]).ok_or_else(bad)?,
        };
        if r.time < time - 1e-9 * r.dt {
            log.push(r);
        }
    }
    Ok(log)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_log_reads_back_as_written_up_to_the_resume_time() {
        let rec = |step, time, accepted, reason| StepRecord {
            step,
            time,
            dt: 1e-3 / 3.0,
            accepted,
            iterations: 4,
            local_error: if accepted { 1.234_567_890_123e-7 } else { f64::NAN },
            travel: if accepted { 0.3 } else { f64::NAN },
            next_dt: 2e-3 / 3.0,
            reason,
        };
        let log =
            vec![rec(0, 0.0, true, Reason::Growth), rec(1, 1e-3 / 3.0, false, Reason::Rejected), rec(1, 1e-3 / 3.0, true, Reason::Error)];
        let dir = std::env::temp_dir().join(format!("talus-steps-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("steps.csv");
        write(&path, &log).unwrap();
        let back = read(&path, 1.0).unwrap();
        // Numbers read back exactly, and rewriting what was read gives the same bytes.
        let again = dir.join("again.csv");
        write(&again, &back).unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), std::fs::read(&again).unwrap());
        assert_eq!(back.len(), 3);
        assert_eq!((back[0].dt, back[2].local_error), (log[0].dt, log[2].local_error));
        assert_eq!(back[1].reason, Reason::Rejected);
        assert!(back[1].local_error.is_nan() && !back[1].accepted);
        // Resumed at the second step's start: only the first record belongs to the run so far.
        assert_eq!(read(&path, 1e-3 / 3.0).unwrap().len(), 1);
        assert!(read(&dir.join("none.csv"), 1.0).unwrap().is_empty());
        std::fs::write(&again, "time,dt\n").unwrap();
        assert!(read(&again, 1.0).unwrap_err().contains("not a talus step log"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
