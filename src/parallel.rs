//! Running independent jobs on scoped threads, results in job order.
//!
//! The jobs of one call own what they work on (typically one move's evaluator each, by
//! `&mut`), so no job sees another's state and the results do not depend on the thread count:
//! the same calls run on the same data in the same order within each job.

/// Worker threads to use when the caller does not say: the machine's available parallelism.
pub fn default_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// `jobs.map(f)` on up to `threads` scoped threads (the calling one included), results in job
/// order. Each thread takes the next job as it finishes one, so slow and fast jobs balance.
/// One thread, or one job, runs on the calling thread alone.
pub fn map<T: Send, R: Send>(jobs: Vec<T>, threads: usize, f: impl Fn(T) -> R + Sync) -> Vec<R> {
    let count = jobs.len();
    let threads = threads.clamp(1, count.max(1));
    if threads == 1 {
        return jobs.into_iter().map(f).collect();
    }
    let queue = std::sync::Mutex::new(jobs.into_iter().enumerate());
    let work = || {
        let mut done = Vec::new();
        loop {
            // A job that panicked poisons nothing worth keeping: the panic is passed on below.
            let next = queue.lock().unwrap_or_else(|p| p.into_inner()).next();
            let Some((k, job)) = next else { break };
            done.push((k, f(job)));
        }
        done
    };
    let mut all = std::thread::scope(|s| {
        let workers: Vec<_> = (1..threads).map(|_| s.spawn(work)).collect();
        let mut all = work();
        for w in workers {
            match w.join() {
                Ok(done) => all.extend(done),
                Err(panic) => std::panic::resume_unwind(panic),
            }
        }
        all
    });
    all.sort_unstable_by_key(|(k, _)| *k);
    all.into_iter().map(|(_, r)| r).collect()
}

#[cfg(test)]
mod tests {
    #[test]
    fn results_come_in_job_order_for_any_thread_count() {
        let jobs: Vec<usize> = (0..37).collect();
        let want: Vec<usize> = jobs.iter().map(|j| j * j).collect();
        for threads in [0, 1, 2, 3, 8, 64] {
            assert_eq!(
                super::map(jobs.clone(), threads, |j| j * j),
                want,
                "{threads}"
            );
        }
        assert!(super::map(Vec::<usize>::new(), 2, |j| j).is_empty());
    }

    #[test]
    fn jobs_may_own_mutable_borrows() {
        let mut v = vec![1.0f64; 10];
        let jobs: Vec<&mut f64> = v.iter_mut().collect();
        let r = super::map(jobs, 2, |x| {
            *x *= 3.0;
            *x
        });
        assert_eq!(r, vec![3.0; 10]);
        assert_eq!(v, vec![3.0; 10]);
    }
}
