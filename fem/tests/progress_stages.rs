//! The progress stages ([`fem::progress`]): a stage counts from its threads to its total.

use fem::progress::*;
use std::sync::Mutex;

struct Log(Mutex<Vec<(Stage, u64, u64)>>);
impl Observer for Log {
    fn progress(&self, stage: Stage, done: u64, total: u64) {
        if let Ok(mut v) = self.0.lock() {
            v.push((stage, done, total));
        }
    }
}

#[test]
fn a_stage_counts_from_threads_to_its_total() {
    let log = Log(Mutex::new(Vec::new()));
    let c = StageCounter::new(&log, Stage::Positions, 0);
    c.add_total(40);
    std::thread::scope(|s| {
        for _ in 0..4 {
            s.spawn(|| (0..10).for_each(|_| c.advance(1)));
        }
    });
    let v = log.0.lock().expect("not poisoned").clone();
    assert_eq!(v.first(), Some(&(Stage::Positions, 0, 0)));
    assert_eq!(v.len(), 2 + 40, "one report per unit done");
    assert!(v.iter().any(|&(_, d, t)| d == 40 && t == 40), "{v:?}");
    assert!(v.iter().all(|&(_, d, t)| d <= t));
}
