//! What a run may take of the machine, checked before it starts: the dry-run estimate
//! ([`crate::estimate`]) against the memory this machine has available and the free
//! space where the cache lives (or the limits a user sets), so a request that cannot
//! fit is refused with the estimate and the limit, not started until an allocation
//! aborts or the disk fills. A degenerate scene (no lattice to speak of) is refused
//! as bad input whatever the limits.

use crate::estimate::{Estimate, size};
use std::path::Path;

/// What a run may use.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Memory, bytes.
    pub memory: f64,
    /// Disk where the cache is, bytes.
    pub disk: f64,
}

/// Why a request is refused.
#[derive(Clone, Debug, PartialEq)]
pub enum Refusal {
    /// The scene is degenerate: bad input, whatever the limits.
    Degenerate(String),
    /// It would exceed a limit (a user who knows better may go on).
    TooLarge(String),
}

impl std::fmt::Display for Refusal {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Refusal::Degenerate(m) => write!(f, "{m}"),
            Refusal::TooLarge(m) => write!(
                f,
                "{m}; refused before starting (--ignore-limits runs it anyway, \
                 --max-memory and --max-disk set other limits, in GB)"
            ),
        }
    }
}

/// The memory available now, bytes (MemAvailable of /proc/meminfo), if known.
pub fn available_memory() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024.0)
}

/// The free space of the filesystem that holds `path` (or its nearest existing
/// ancestor, for a cache not made yet), bytes, if known.
pub fn available_disk(path: &Path) -> Option<f64> {
    let absolute = std::path::absolute(path).ok()?;
    let existing = absolute.ancestors().find(|p| p.exists())?;
    let s = rustix::fs::statvfs(existing).ok()?;
    Some(s.f_bavail as f64 * s.f_frsize as f64)
}

impl Limits {
    /// This machine's, for a cache at `cache`; what a user gives (GB) replaces either.
    pub fn of_machine(cache: &Path, max_memory_gb: Option<f64>, max_disk_gb: Option<f64>) -> Self {
        Self {
            memory: max_memory_gb
                .map(|g| g * 1e9)
                .or_else(available_memory)
                .unwrap_or(f64::INFINITY),
            disk: max_disk_gb
                .map(|g| g * 1e9)
                .or_else(|| available_disk(cache))
                .unwrap_or(f64::INFINITY),
        }
    }
}

/// Whether a need fits a limit; a need that is not a number (an overflowed estimate)
/// never does.
fn fits(need: f64, limit: f64) -> bool {
    need <= limit
}

/// Refuse a run of `e` that is degenerate or exceeds `limits`.
pub fn check_run(e: &Estimate, limits: &Limits) -> Result<(), Refusal> {
    let (nx, ny) = e.shape;
    if !(nx >= 2.0 && (e.dims == 1 || ny >= 1.0)) {
        return Err(Refusal::Degenerate(format!(
            "geometry: the lattice spacing (diameter / particles_per_diameter = {:e} m) leaves \
             {nx:.0} particles along x and {ny:.0} across: no scene to simulate",
            e.spacing
        )));
    }
    if !(e.steps.is_finite() && e.steps > 0.0) {
        return Err(Refusal::Degenerate(format!(
            "impact: {:e} time steps to t_end: no run to make",
            e.steps
        )));
    }
    if !fits(e.memory, limits.memory) {
        return Err(Refusal::TooLarge(format!(
            "memory: the run needs about {} ({:.3e} particles, {:.3e} steps of history), \
             {} available",
            size(e.memory),
            e.particles,
            e.steps,
            size(limits.memory)
        )));
    }
    // Published outputs plus the unfinished impact's snapshots and checkpoint.
    let disk = e.outputs + e.output;
    if !fits(disk, limits.disk) {
        return Err(Refusal::TooLarge(format!(
            "disk: the run writes about {} ({:.0} snapshots of {:.3e} particles), {} free \
             where the cache is",
            size(disk),
            e.snapshots,
            e.particles,
            size(limits.disk)
        )));
    }
    Ok(())
}

/// Refuse a study whose runs, each within the limits, together need more disk than
/// there is (`disk` for the runs not yet cached).
pub fn check_study(runs: usize, disk: f64, limits: &Limits) -> Result<(), Refusal> {
    if !fits(disk, limits.disk) {
        return Err(Refusal::TooLarge(format!(
            "disk: the study's {runs} runs to compute write about {} together, {} free where \
             the cache is",
            size(disk),
            size(limits.disk)
        )));
    }
    Ok(())
}

/// Refuse `jobs` runs at once whose largest together need `memory`, more than the
/// machine has (each run alone was checked by [`check_run`]).
pub fn check_at_once(jobs: usize, memory: f64, limits: &Limits) -> Result<(), Refusal> {
    if jobs > 1 && !fits(memory, limits.memory) {
        return Err(Refusal::TooLarge(format!(
            "memory: {jobs} runs at once need up to about {} together, {} available: give \
             fewer --jobs",
            size(memory),
            size(limits.memory)
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::load;
    use crate::estimate::estimate;

    fn scene(edit: impl Fn(&mut crate::config::PipelineConfig)) -> Estimate {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("pipeline.yaml");
        let mut c = load(&path).unwrap();
        edit(&mut c);
        estimate(&c, 2).unwrap()
    }

    const PLENTY: Limits = Limits {
        memory: 24e9,
        disk: 100e9,
    };

    #[test]
    fn the_default_pipeline_fits() {
        assert_eq!(check_run(&scene(|_| {}), &PLENTY), Ok(()));
    }

    #[test]
    fn impossible_requests_are_refused_with_the_estimate_and_the_limit() {
        type Edit = Box<dyn Fn(&mut crate::config::PipelineConfig)>;
        let cases: [(&str, Edit); 4] = [
            ("memory", Box::new(|c| c.geometry.fluid_length = 1e308)),
            (
                "memory",
                Box::new(|c| c.geometry.particles_per_diameter = 1_000_000_000),
            ),
            ("memory", Box::new(|c| c.geometry.cross_section = 2e-3)),
            ("memory", Box::new(|c| c.average.bin_width = 1e-12)),
        ];
        for (what, edit) in cases {
            let e = scene(edit);
            match check_run(&e, &PLENTY) {
                Err(Refusal::TooLarge(m)) => {
                    assert!(m.starts_with(what), "{m}");
                    assert!(m.contains("available"), "{m}");
                }
                other => panic!("{e:?}: {other:?}"),
            }
        }
        let e = scene(|_| {});
        let small = Limits {
            memory: 24e9,
            disk: 1e6,
        };
        assert!(
            matches!(check_run(&e, &small), Err(Refusal::TooLarge(m)) if m.starts_with("disk"))
        );
    }

    #[test]
    fn a_scene_without_a_lattice_is_bad_input() {
        let e = scene(|c| c.geometry.diameter = 1e300);
        assert!(
            matches!(check_run(&e, &PLENTY), Err(Refusal::Degenerate(m)) if m.contains("no scene"))
        );
    }

    #[test]
    fn this_machine_says_what_it_has() {
        assert!(available_memory().is_some_and(|m| m > 1e8));
        assert!(available_disk(Path::new("no/such/folder/yet")).is_some_and(|d| d > 0.0));
    }
}
