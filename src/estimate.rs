//! What a pipeline will cost before it runs, for `run --dry-run`: the particle count
//! (the lattice exactly as the geometry stage builds it), memory and disk from the
//! measured bytes per particle, the number of steps from the time-step rule with
//! signal speeds calibrated on measured runs, and the wall time from the measured
//! throughput (docs/benchmarks.md). So a user learns that a scene takes weeks on this
//! machine before starting it, not after. The constants are measurements on the 2-core
//! development machine (2026-12); each says where it comes from.

use crate::config::{IntegratorName, OrderName, Outflow, PipelineConfig, resolve};
use crate::io::schema::PROFILE_VARS;
use crate::physics::hugoniot::shock_from_reference;
use crate::physics::mixture::{contact_time, transmitted_shock_at_reference};
use std::fmt;

/// Solver memory per particle in 3D, bytes: the peak of a step, state plus scratch
/// (cargo bench --bench throughput, 2026-12-18: 391-393 B at 1-2 M particles first
/// order, 490 B at 1 M second order on 2 threads), first and second order. 1D and 2D need less (fewer
/// neighbours); the 3D figure is used as the bound.
const BYTES_PER_PARTICLE: [f64; 2] = [400.0, 500.0];

/// Particle-steps per second on one thread and on two (the same benchmark), first and
/// second order: a little below the slowest of the fourth session of 2026-12-18, whose
/// batched, vectorised pair loops measured 2.8-3.1e5 and 5.0-5.9e5 first order and
/// 2.0e5 and 3.7-3.8e5 second at 1 M particles (the machine's speed varied by a
/// fifth within the session; the code before measured 2.1e5 and 3.9e5, 1.6e5 and
/// 3.0e5 back to back).
const THROUGHPUT: [[f64; 2]; 2] = [[2.8e5, 5.0e5], [1.8e5, 3.3e5]];

/// The leapfrog's particle-steps per second over SSP-RK2's in the full box (one rate
/// evaluation a step instead of two; the same benchmark measured 1.46-2.08 at 1 M
/// particles, the lower end here).
const LEAPFROG_SPEEDUP: f64 = 1.45;

/// The same in a window, which evaluates afresh wherever it lets particles in or out
/// (about 1.07 evaluations a step; the paper's window to 6 ns after the contact ran
/// 1.74 times faster than with SSP-RK2, docs/benchmarks.md).
const WINDOW_LEAPFROG_SPEEDUP: f64 = 1.7;

/// The leapfrog's carried rates, bytes a particle in 3D.
const CARRIED_BYTES: f64 = 40.0;

/// The signal speed that sets dt, over the fluid's shock speed c + s v0 relative to the
/// fluid, while the shock is in the pure fluid and once it is in the suspension: the
/// mean dt of the default pipeline.yaml's impact (gold in water, 2000 m/s, 6 per D),
/// 5.84 ps before the contact and 3.14 ps after, give 8 560 and 15 900 m/s against
/// 6 160 m/s. Away from gold in water at 2000 m/s the estimate is rougher (a factor of
/// about two).
const SIGNAL_OVER_SHOCK_SPEED: [f64; 2] = [1.39, 2.58];

/// The cost of one pipeline's impact. Counts are floating point so that an absurd
/// request (a box of 1e308 m) is reported as the number it is, not wrapped round.
#[derive(Clone, Debug, PartialEq)]
pub struct Estimate {
    /// Particles in the lattice.
    pub particles: f64,
    /// Lattice nodes along x and across each periodic axis.
    pub shape: (f64, f64),
    /// The lattice spacing, m.
    pub spacing: f64,
    /// Dimensions.
    pub dims: u8,
    /// Memory at the peak of the run, bytes: the solver's, or the average stage's
    /// profiles if larger.
    pub memory: f64,
    /// The impact's output file, bytes.
    pub output: f64,
    /// Every stage's output together, bytes.
    pub outputs: f64,
    /// Snapshots the impact writes (the requested ones and t_end).
    pub snapshots: f64,
    /// Steps to t_end.
    pub steps: f64,
    /// Particles held on average over the steps: all of them in a full box; in a
    /// window fewer than at its peak, as it fills while the front advances.
    pub mean_held: f64,
    /// Wall time of the impact at the measured throughput, s.
    pub seconds: f64,
    /// Threads the time is for.
    pub threads: usize,
    /// For a window scene, what the full box would cost for the same physical time:
    /// its particles and steps.
    pub full_box: Option<(f64, f64)>,
}

/// The compression of shocked material the window estimate allows for (the water's
/// wall and reshock states are 1.48 and 1.73 times compressed; the paper's suspension
/// at 2000 m/s about 1.5), in the particles it holds and in the pairs each has:
/// experiments/paper-window-late.yaml's first 1579 steps ran at 8.2-9.0e4
/// particle-steps/s on 2 threads, where the benchmark's throughput at h = 1.3 d gives
/// 2.3e5 uncompressed and 1.4e5 compressed (docs/window.md, "Cost").
const WINDOW_COMPRESSION: f64 = 1.6;

/// The estimate for `c` on `threads` threads.
pub fn estimate(c: &PipelineConfig, threads: usize) -> Result<Estimate, String> {
    let g = &c.geometry;
    let spacing = g.diameter / g.particles_per_diameter as f64;
    // As the geometry stage rounds them (lattice_shape), without its integer casts.
    let nx = ((g.fluid_length + g.suspension_length) / spacing).round();
    let ny = (g.cross_section / spacing).round();
    let particles = nx * ny.powi(i32::from(g.dims) - 1);
    let fluid =
        resolve(&g.fluid, &c.materials).ok_or_else(|| format!("unknown material '{}'", g.fluid))?;
    let i = &c.impact;
    // A shock tube (no impact) is timed by the largest sound speed of its two states,
    // a wall impact by the fluid's shock speed; the tube never reaches a suspension.
    let (shock_speed, contact) = match &g.initial {
        Some(tube) => {
            let mut c_max: f64 = 0.0;
            for s in [tube.fluid, tube.suspension] {
                let e = fluid
                    .eos
                    .energy_at(s.rho, s.p)
                    .map_err(|e| format!("{e:?}"))?;
                let state = fluid.eos.state(s.rho, e).map_err(|e| format!("{e:?}"))?;
                c_max = c_max.max(state.c);
            }
            (c_max, i.t_end)
        }
        None => (
            shock_from_reference(&fluid, i.v0)?.us,
            contact_time(&fluid, i.v0, g.fluid_length)?.min(i.t_end),
        ),
    };
    let dt = |phase: usize| i.cfl * spacing / (SIGNAL_OVER_SHOCK_SPEED[phase] * shock_speed);
    let suspension = if g.phi > 0.0 { 1 } else { 0 };
    let full_steps = contact / dt(0) + (i.t_end - contact) / dt(suspension);
    let per_layer = ny.powi(i32::from(g.dims) - 1);
    // A window starts at the contact; it holds at most the material within `behind`
    // (and a diameter more, the slack before a cut) of the front, compressed, and
    // `ahead` of it, or its start, and behind a cut a buffer two kernel supports (4 h)
    // deep; every layer of the suspension may have entered it by the end (the output's
    // particle axis).
    let (steps, held, mean_held, everyone) = match &g.window {
        None => (full_steps, particles, particles, particles),
        Some(w) => {
            let buffer = match w.outflow {
                Outflow::Buffer => 4.0 * i.smoothing * spacing,
                Outflow::Mirror => 0.0,
            };
            let peak = ((w.behind + g.diameter + buffer) * WINDOW_COMPRESSION + w.ahead) / spacing;
            let start = ((w.fluid / spacing).round() + (w.ahead / spacing).ceil()).max(1.0);
            let peak = peak.max(start).min(nx);
            // The front sweeps the suspension at its shock speed relative to it (the
            // equilibrium mixture's); where that is not known, take the window full.
            let metal = resolve(&g.metal, &c.materials);
            let sweep = metal
                .and_then(|m| transmitted_shock_at_reference(&fluid, &m, g.phi, i.v0).ok())
                .map_or(f64::INFINITY, |t| t.mixture.us / spacing);
            (
                (i.t_end - contact) / dt(suspension),
                peak * per_layer,
                mean_layers(start, sweep, peak, i.t_end - contact) * per_layer,
                ((w.fluid / spacing).round() + (g.suspension_length / spacing).round()) * per_layer,
            )
        }
    };
    let order = match i.scheme.order {
        OrderName::First => 0,
        OrderName::Second => 1,
    };
    // The pair count, which sets the cost per step, grows as h^D; and as the density,
    // in a window whose material is nearly all shocked.
    let compression = if g.window.is_some() {
        WINDOW_COMPRESSION
    } else {
        1.0
    };
    let leapfrog = i.scheme.integrator == IntegratorName::Leapfrog;
    let speedup = match (leapfrog, g.window.is_some()) {
        (false, _) => 1.0,
        (true, false) => LEAPFROG_SPEEDUP,
        (true, true) => WINDOW_LEAPFROG_SPEEDUP,
    };
    let rate = match threads {
        0 | 1 => THROUGHPUT[order][0],
        t => THROUGHPUT[order][1] * t as f64 / 2.0,
    } / i.smoothing.powi(g.dims as i32)
        / compression
        * speedup;
    let bytes_per_particle = BYTES_PER_PARTICLE[order] + if leapfrog { CARRIED_BYTES } else { 0.0 };
    let n = held;
    // Each snapshot: position, velocity (D each), density, energy; mass and material
    // once; a window's snapshots hold a slot for every particle that was ever in it.
    let per_snapshot = everyone * (2 * g.dims as usize + 2) as f64 * 8.0;
    let records = i.series_count as f64 + 1.0;
    // As Bins::of counts them, in floating point.
    let length = g.fluid_length + g.suspension_length;
    let bins = |width: f64| ((length / (width * g.diameter)) - 1e-9).ceil().max(1.0);
    let series_bins = bins(i.series_bin_width);
    let snapshots = (i.snapshots.len() + 1) as f64;
    // The history (one row of schema::history_columns, 8 values, a step) and the time
    // series stay in memory.
    let history = steps * 64.0;
    let series = records * (1.0 + PROFILE_VARS.len() as f64 * series_bins) * 8.0;
    let output = per_snapshot * snapshots + everyone * 9.0 + history + series;
    // The average stage holds every snapshot's profiles.
    let profiles = snapshots * PROFILE_VARS.len() as f64 * bins(c.average.bin_width) * 8.0;
    Ok(Estimate {
        particles: held,
        shape: (nx, ny),
        spacing,
        dims: g.dims,
        memory: (n * bytes_per_particle + history + series).max(profiles),
        output,
        // Geometry and relax hold one state each; average its profiles, analysis less.
        outputs: output + 2.0 * (per_snapshot + n * 9.0) + 2.0 * profiles,
        snapshots,
        steps,
        mean_held,
        seconds: steps * mean_held / rate,
        threads: threads.max(1),
        full_box: g.window.map(|_| (particles, full_steps)),
    })
}

/// The lattice layers a window holds on average over `duration` seconds: `start` at
/// first, `sweep` more a second as the front advances, at most `peak`.
fn mean_layers(start: f64, sweep: f64, peak: f64, duration: f64) -> f64 {
    if start >= peak || duration <= 0.0 {
        return start.min(peak);
    }
    // The window is full from `full` seconds on.
    let full = (peak - start) / sweep;
    if duration <= full {
        start + 0.5 * sweep * duration
    } else {
        (0.5 * (start + peak) * full + peak * (duration - full)) / duration
    }
}

/// A duration in the largest unit that keeps it above 1.
pub fn duration(s: f64) -> String {
    if s < 120.0 {
        format!("{s:.0} s")
    } else if s < 7200.0 {
        format!("{:.0} min", s / 60.0)
    } else if s < 2.0 * 86400.0 {
        format!("{:.1} h", s / 3600.0)
    } else {
        format!("{:.0} days", s / 86400.0)
    }
}

/// A count as an integer, or in powers of ten where it is too large to read as one.
fn count(n: f64) -> String {
    if n < 1e12 {
        format!("{n:.0}")
    } else {
        format!("{n:.2e}")
    }
}

/// Bytes in GB or MB.
pub fn size(b: f64) -> String {
    if b >= 1e9 {
        format!("{:.1} GB", b / 1e9)
    } else {
        format!("{:.1} MB", b / 1e6)
    }
}

impl fmt::Display for Estimate {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        let (nx, ny) = (count(self.shape.0), count(self.shape.1));
        let lattice = match self.dims {
            1 => nx,
            2 => format!("{nx} x {ny}"),
            _ => format!("{nx} x {ny} x {ny}"),
        };
        match self.full_box {
            None => writeln!(
                f,
                "particles: {} ({lattice} lattice)",
                count(self.particles)
            )?,
            Some(_) => writeln!(
                f,
                "particles: about {} held at most by the window (of a {lattice} virtual lattice)",
                count(self.particles)
            )?,
        }
        writeln!(
            f,
            "memory: about {} for the solver; the impact's output about {} (twice that on disk until it is published)",
            size(self.memory),
            size(self.output)
        )?;
        write!(
            f,
            "impact: about {:.2e} steps, {:.2e} particle-steps: about {} on {} thread{} at the measured throughput (estimate good to about a factor of two)",
            self.steps,
            self.steps * self.mean_held,
            duration(self.seconds),
            self.threads,
            if self.threads == 1 { "" } else { "s" }
        )?;
        if let Some((particles, steps)) = self.full_box {
            write!(
                f,
                "\nthe full box for the same time: {} particles, about {:.2e} steps, {:.2e} particle-steps ({:.0} times the window's): about {}",
                count(particles),
                steps,
                steps * particles,
                steps * particles / (self.steps * self.mean_held),
                duration(self.seconds * steps * particles / (self.steps * self.mean_held))
            )?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::load;
    use std::path::Path;

    fn pipeline(name: &str) -> PipelineConfig {
        load(&Path::new(env!("CARGO_MANIFEST_DIR")).join(name)).unwrap()
    }

    /// The default pipeline's lattice is the one the geometry stage builds (10 368
    /// particles), and its step count is the one measured (414), within the
    /// calibration's rounding.
    #[test]
    fn default_pipeline_matches_what_it_runs() {
        let e = estimate(&pipeline("pipeline.yaml"), 2).unwrap();
        assert_eq!(e.particles, 10_368.0);
        assert!((e.steps - 414.0).abs() < 10.0, "{}", e.steps);
    }

    /// The paper's scene as the paper states it: 24.3 M particles (60 x 60 across).
    #[test]
    fn paper_full_is_the_papers_particle_count() {
        let e = estimate(&pipeline("experiments/paper-full.yaml"), 2).unwrap();
        assert_eq!(e.shape, (6750.0, 60.0));
        assert_eq!(e.particles, 24_300_000.0);
    }

    #[test]
    fn a_window_holds_on_average_what_it_has_filled() {
        // Starting with 10 layers, 5 more a second, at most 20: full after 2 s.
        assert_eq!(mean_layers(10.0, 5.0, 20.0, 1.0), 12.5);
        assert_eq!(mean_layers(10.0, 5.0, 20.0, 2.0), 15.0);
        // 2 s filling (mean 15), then 2 s full.
        assert_eq!(mean_layers(10.0, 5.0, 20.0, 4.0), 17.5);
        assert_eq!(mean_layers(10.0, f64::INFINITY, 20.0, 4.0), 20.0);
        assert_eq!(mean_layers(30.0, 5.0, 20.0, 4.0), 20.0);
    }

    /// The paper's window to 6 ns after the contact at 5 per D (a 3 D cross-section):
    /// its impact did 1545 steps and 3.27e7 particle-steps, holding 33 300 at most.
    #[test]
    fn an_early_window_is_costed_as_it_fills() {
        let mut c = pipeline("experiments/paper-window.yaml");
        c.geometry.cross_section = 3.0e-6;
        c.impact.t_end = 54.8e-9;
        c.impact.snapshots = vec![0.8e-9, 2.0e-9, 3.0e-9, 4.0e-9, 5.0e-9, 6.0e-9];
        let e = estimate(&c, 2).unwrap();
        let work = e.steps * e.mean_held;
        assert!(
            (work / 3.27e7 - 1.0).abs() < 0.5,
            "{work:.3e} particle-steps"
        );
        assert!((e.steps / 1545.0 - 1.0).abs() < 0.5, "{} steps", e.steps);
    }

    #[test]
    fn durations_read_in_the_largest_unit() {
        assert_eq!(duration(30.0), "30 s");
        assert_eq!(duration(600.0), "10 min");
        assert_eq!(duration(36000.0), "10.0 h");
        assert_eq!(duration(40.0 * 86400.0), "40 days");
    }
}
