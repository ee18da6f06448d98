//! Runs of a study at once on one machine (`study --jobs N`): N workers, each with its
//! own pool of the threads split between them, take the runs in order, one at a time.
//! Runs that share a stage meet at its key's lock in the cache, so the first computes
//! it and the others wait and read it; every result lands at its run's index, so what
//! is written from them is the same whatever the number of jobs (and threads never
//! change a result).

use super::pipelines::{Failure, bad, threads_or_cores};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// How a study's runs share the machine.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Jobs {
    /// Runs computed at once.
    pub jobs: usize,
    /// Threads in all, split between them.
    pub threads: usize,
}

impl Jobs {
    /// `--jobs` (default 1) over `--threads` (default every core): each job needs a
    /// thread of its own, so more jobs than threads is bad input.
    pub fn new(jobs: Option<usize>, threads: Option<usize>) -> Result<Self, Failure> {
        let threads = threads_or_cores(threads)?;
        let jobs = jobs.unwrap_or(1);
        if jobs == 0 {
            return Err(bad("--jobs 0: give at least one job"));
        }
        if jobs > threads {
            return Err(bad(format!(
                "--jobs {jobs} with {threads} thread{}: each run computed at once needs a \
                 thread of its own; give --threads {jobs} or more, or fewer jobs",
                if threads == 1 { "" } else { "s" }
            )));
        }
        Ok(Self { jobs, threads })
    }

    /// The threads of job `j`: the split as even as it goes, the first jobs taking one
    /// more where it does not divide.
    pub fn threads_of(&self, j: usize) -> usize {
        self.threads / self.jobs + usize::from(j < self.threads % self.jobs)
    }

    /// The fewest threads any job has: what each run's estimate is made for.
    pub fn threads_per_run(&self) -> usize {
        self.threads / self.jobs
    }

    /// The wall time of runs taking `seconds` each, taken in order by the first job to
    /// be free.
    pub fn makespan(&self, seconds: impl Iterator<Item = f64>) -> f64 {
        let mut free_at = vec![0.0_f64; self.jobs];
        for s in seconds {
            let first = (0..self.jobs)
                .min_by(|&a, &b| free_at[a].total_cmp(&free_at[b]))
                .expect("at least one job");
            free_at[first] += s;
        }
        free_at.into_iter().fold(0.0, f64::max)
    }

    /// The most memory the runs can hold at once: the sum of the largest `jobs` of
    /// their needs.
    pub fn memory_at_once(&self, memory: impl Iterator<Item = f64>) -> f64 {
        let mut m: Vec<f64> = memory.collect();
        m.sort_by(|a, b| b.total_cmp(a));
        m.iter().take(self.jobs).sum()
    }

    /// `work(k)` for every k below `count`, up to `jobs` at once, the results in order
    /// of k. With one job they run here, one after another, on the pool the caller
    /// sized; with more, each worker installs its own pool, and the lines a run prints
    /// start with `label(k)`. A failure stops the workers taking new runs; those
    /// running finish (their work stays in the cache), then the failure of the
    /// lowest k is returned.
    pub fn each<R: Send>(
        &self,
        count: usize,
        label: impl Fn(usize) -> String + Sync,
        work: impl Fn(usize, usize) -> Result<R, Failure> + Sync,
    ) -> Result<Vec<R>, Failure> {
        let workers = self.jobs.min(count);
        if workers <= 1 {
            return (0..count).map(|k| work(k, self.threads)).collect();
        }
        // The files are then opened on the pools' threads first, where netCDF would
        // quiet HDF5 only for the first: quiet this thread (the summary's) and theirs.
        crate::io::netcdf_file::quiet_hdf5_on_this_thread();
        let pools = (0..workers)
            .map(|j| {
                rayon::ThreadPoolBuilder::new()
                    .num_threads(self.threads_of(j))
                    .start_handler(|_| crate::io::netcdf_file::quiet_hdf5_on_this_thread())
                    .build()
                    .map_err(|e| bad(format!("--jobs {}: {e}", self.jobs)))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let next = AtomicUsize::new(0);
        let stop = AtomicBool::new(false);
        let results: Mutex<Vec<Option<Result<R, Failure>>>> =
            Mutex::new((0..count).map(|_| None).collect());
        std::thread::scope(|scope| {
            for (j, pool) in pools.iter().enumerate() {
                let (next, stop, results, label, work) = (&next, &stop, &results, &label, &work);
                scope.spawn(move || {
                    while !stop.load(Ordering::SeqCst) {
                        let k = next.fetch_add(1, Ordering::SeqCst);
                        if k >= count {
                            break;
                        }
                        let threads = self.threads_of(j);
                        let r = pool.install(|| {
                            crate::console::with_prefix(&label(k), || work(k, threads))
                        });
                        if r.is_err() {
                            stop.store(true, Ordering::SeqCst);
                        }
                        results.lock().unwrap_or_else(|e| e.into_inner())[k] = Some(r);
                    }
                });
            }
        });
        let results = results.into_inner().unwrap_or_else(|e| e.into_inner());
        if let Some(Err(f)) = results.iter().flatten().find(|r| r.is_err()) {
            return Err(f.clone());
        }
        Ok(results
            .into_iter()
            .map(|r| match r {
                Some(Ok(v)) => v,
                _ => unreachable!("every run below count ran when none failed"),
            })
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn threads_split_as_evenly_as_they_go() {
        let j = Jobs {
            jobs: 3,
            threads: 8,
        };
        assert_eq!(
            (0..3).map(|k| j.threads_of(k)).collect::<Vec<_>>(),
            [3, 3, 2]
        );
        assert_eq!(j.threads_per_run(), 2);
    }

    #[test]
    fn the_first_free_job_takes_the_next_run() {
        let two = Jobs {
            jobs: 2,
            threads: 2,
        };
        // 4 | 1, then 2 and 3 to the job free at 1: 4 | 1 + 2 + 3 = 6.
        assert_eq!(two.makespan([4.0, 1.0, 2.0, 3.0].into_iter()), 6.0);
        assert_eq!(two.memory_at_once([1.0, 5.0, 2.0, 4.0].into_iter()), 9.0);
        let one = Jobs {
            jobs: 1,
            threads: 2,
        };
        assert_eq!(one.makespan([4.0, 1.0, 2.0].into_iter()), 7.0);
        assert_eq!(one.memory_at_once([1.0, 5.0].into_iter()), 5.0);
    }

    #[test]
    fn more_jobs_than_threads_or_none_is_bad_input() {
        let e = Jobs::new(Some(3), Some(2)).unwrap_err();
        assert_eq!(e.exit_code(), 2);
        assert!(e.message().contains("--jobs 3 with 2 threads"), "{e}");
        assert!(Jobs::new(Some(0), Some(2)).is_err());
        assert_eq!(
            Jobs::new(None, Some(2)).unwrap(),
            Jobs {
                jobs: 1,
                threads: 2
            }
        );
    }

    #[test]
    fn results_come_in_order_and_run_on_the_jobs_pools() {
        let j = Jobs {
            jobs: 2,
            threads: 3,
        };
        let out = j
            .each(
                5,
                |k| format!("run {k}: "),
                |k, threads| Ok((k, threads, rayon::current_num_threads())),
            )
            .unwrap();
        assert_eq!(out.iter().map(|r| r.0).collect::<Vec<_>>(), [0, 1, 2, 3, 4]);
        for (_, threads, pool) in out {
            assert_eq!(threads, pool);
            assert!(threads == 1 || threads == 2);
        }
    }

    #[test]
    fn a_failure_stops_new_runs_and_the_lowest_is_returned() {
        let j = Jobs {
            jobs: 2,
            threads: 2,
        };
        let ran = AtomicUsize::new(0);
        let e = j
            .each(
                50,
                |_| String::new(),
                |k, _| {
                    ran.fetch_add(1, Ordering::SeqCst);
                    if k == 3 || k == 4 {
                        Err(bad(format!("run {k}")))
                    } else {
                        Ok(k)
                    }
                },
            )
            .unwrap_err();
        // Run 3 is always taken before run 4, so its failure is the one told.
        assert_eq!(e.message(), "run 3");
        assert!(ran.load(Ordering::SeqCst) < 50);
    }
}
