//! The adaptive time step (docs/method.md, "Time integration"): the signal-speed
//! (CFL) limit dt = C min_i d_i / max_j (A_i + B_i |u*_ij - u_i|), no pair closing more
//! than a quarter of its distance, and no density changing by more than 5 % per step.
//! Each limit carries the particle that set it, for the collapse diagnostic.

/// The smallest admissible dt of one rule and the particle that set it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limit {
    /// Raw time scale, s (before the rule's safety factor).
    pub dt: f64,
    /// Particle index.
    pub particle: usize,
}

impl Limit {
    /// No limit.
    pub const NONE: Limit = Limit {
        dt: f64::INFINITY,
        particle: usize::MAX,
    };

    /// Tighten with a candidate; ties keep the lower index, so the result is order-free.
    #[inline]
    pub fn tighten(&mut self, dt: f64, particle: usize) {
        if dt < self.dt || (dt == self.dt && particle < self.particle) {
            self.dt = dt;
            self.particle = particle;
        }
    }

    /// The tighter of two limits.
    #[inline]
    pub fn min(mut self, other: Limit) -> Limit {
        self.tighten(other.dt, other.particle);
        self
    }
}

/// Raw time scales of one evaluation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeScales {
    /// d_i / signal speed, s.
    pub signal: Limit,
    /// r_ij / closing speed, s.
    pub pair: Limit,
    /// rho_i / |drho_i/dt|, s.
    pub density: Limit,
}

impl Default for TimeScales {
    fn default() -> Self {
        Self {
            signal: Limit::NONE,
            pair: Limit::NONE,
            density: Limit::NONE,
        }
    }
}

impl TimeScales {
    /// Combine two sets (minimum of each).
    pub fn min(self, o: TimeScales) -> TimeScales {
        TimeScales {
            signal: self.signal.min(o.signal),
            pair: self.pair.min(o.pair),
            density: self.density.min(o.density),
        }
    }
}

/// The rule's parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeStepRule {
    /// CFL number C on the signal-speed limit.
    pub cfl: f64,
    /// Largest fraction of its distance a pair may close in one step.
    pub max_pair_closing: f64,
    /// Largest relative density change in one step.
    pub max_density_change: f64,
    /// Floor, s: a step the rules limit below this stops the run.
    pub dt_min: f64,
    /// Floor relative to the signal-speed (CFL) step: a step the pair or density rule
    /// limits below this fraction of it stops the run. Without it a particle pressed
    /// against its own mirror ghost (whose push vanishes with the distance, as the
    /// kernel's slope does) makes the pair rule shrink the step geometrically towards
    /// 1e-21 s and the run stands still (measured on a water layer at a wall after
    /// 7.9 ns at 12.3 GPa); with it the run stops with the particle named.
    pub min_fraction_of_signal_step: f64,
    /// Ceiling, s (for states with no signal, e.g. cold gas at rest).
    pub dt_max: f64,
}

impl Default for TimeStepRule {
    fn default() -> Self {
        Self {
            cfl: 0.3,
            max_pair_closing: 0.25,
            max_density_change: 0.05,
            dt_min: 1e-30,
            min_fraction_of_signal_step: 1e-6,
            dt_max: f64::INFINITY,
        }
    }
}

/// The chosen step and why.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Choice {
    /// Time step, s.
    pub dt: f64,
    /// Which rule set it: "signal", "pair", "density", "ceiling".
    pub limiter: &'static str,
    /// The particle behind it (usize::MAX for the ceiling).
    pub particle: usize,
}

impl TimeStepRule {
    /// The smallest step these time scales may take before the run counts as stalled:
    /// the absolute floor, or the fraction of the signal-speed step, whichever is larger.
    pub fn floor(&self, s: &TimeScales) -> f64 {
        let relative = self.min_fraction_of_signal_step * self.cfl * s.signal.dt;
        if relative.is_finite() {
            self.dt_min.max(relative)
        } else {
            self.dt_min
        }
    }

    /// The admissible step for these time scales.
    pub fn choose(&self, s: &TimeScales) -> Choice {
        let mut best = Choice {
            dt: self.dt_max,
            limiter: "ceiling",
            particle: usize::MAX,
        };
        for (factor, lim, name) in [
            (self.cfl, s.signal, "signal"),
            (self.max_pair_closing, s.pair, "pair"),
            (self.max_density_change, s.density, "density"),
        ] {
            let dt = factor * lim.dt;
            if dt < best.dt {
                best = Choice {
                    dt,
                    limiter: name,
                    particle: lim.particle,
                };
            }
        }
        best
    }
}
