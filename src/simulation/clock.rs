//! The phase clock: wall time spent in each phase of the computation step, for the
//! performance study. Off unless a driver turns it on ([`super::Simulation::time_phases`]):
//! then it reads the monotonic clock once between consecutive phases, so the phases of a step
//! tile it without gaps. Reading it changes no number of the run, and it allocates nothing.

use std::time::{Duration, Instant};

/// A phase of the computation step, as the clock times it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// The time step from the material Courant number and the explicit terms' limits.
    TimeStep,
    /// Step 1 in the back end: particles -> grid, and what depends on the projected B (with
    /// the check of the grid); the vertex sums that run beside the projection count here for
    /// the time they outlast it.
    ToGrid,
    /// Step 1's projection (Eqs. 11-12): a solve with the Laplacian factored once per mesh (its
    /// own time, the back end's vertex sums running beside it).
    Projection,
    /// Step 2's implicit total pressure: assembly, numeric factorisation and solve.
    Pressure,
    /// The rest of the Lagrangean phase (step 2).
    Lagrangean,
    /// Step 3: grid -> particles (Eq. 24 or its alternatives, Eq. 36) in the back end.
    ToParticles,
    /// Step 4: convection back to the Eulerian mesh (FLIP: move, locate and sort; PPM: the
    /// remap), or the convexity check of a kept Lagrangean mesh.
    Convection,
    /// A history row: totals, enstrophy, Ohmic heating, div B and the scene's columns.
    Diagnostics,
}

impl Phase {
    pub const ALL: [Phase; 8] = [
        Phase::TimeStep,
        Phase::ToGrid,
        Phase::Projection,
        Phase::Pressure,
        Phase::Lagrangean,
        Phase::ToParticles,
        Phase::Convection,
        Phase::Diagnostics,
    ];

    /// A stable key (e.g. for a study's stored results).
    pub fn key(self) -> &'static str {
        match self {
            Phase::TimeStep => "time_step",
            Phase::ToGrid => "to_grid",
            Phase::Projection => "projection",
            Phase::Pressure => "pressure",
            Phase::Lagrangean => "lagrangean_rest",
            Phase::ToParticles => "to_particles",
            Phase::Convection => "convection",
            Phase::Diagnostics => "diagnostics",
        }
    }
}

/// Wall time per [`Phase`] since the clock was turned on.
#[derive(Clone, Copy, Debug, Default)]
pub struct PhaseClock {
    on: bool,
    /// The end of the last timed phase, while a step is being timed.
    last: Option<Instant>,
    spent: [Duration; 8],
}

impl PhaseClock {
    pub(super) fn turn_on(&mut self) {
        self.on = true;
    }

    pub fn is_on(&self) -> bool {
        self.on
    }

    /// A timed stretch begins (a step, a history row).
    pub(super) fn begin(&mut self) {
        if self.on {
            self.last = Some(Instant::now());
        }
    }

    /// `phase` ended now: it took the time since the last phase ended (or `begin`).
    pub(super) fn lap(&mut self, phase: Phase) {
        if let Some(t) = self.last {
            let now = Instant::now();
            self.spent[phase as usize] += now - t;
            self.last = Some(now);
        }
    }

    /// `phase` ran `took` of the time since the last phase ended, with `beside` running
    /// alongside it: `beside` gets the rest of that time (what it added to the wall time).
    pub(super) fn lap_beside(&mut self, phase: Phase, took: Duration, beside: Phase) {
        if let Some(t) = self.last {
            let now = Instant::now();
            let own = took.min(now - t);
            self.spent[phase as usize] += own;
            self.spent[beside as usize] += now - t - own;
            self.last = Some(now);
        }
    }

    /// Move `d` of what `from` took to `to` (a sub-phase timed inside another).
    pub(super) fn split(&mut self, from: Phase, to: Phase, d: Duration) {
        if self.on {
            let d = d.min(self.spent[from as usize]);
            self.spent[from as usize] -= d;
            self.spent[to as usize] += d;
        }
    }

    /// Time spent in `phase` so far.
    pub fn spent(&self, phase: Phase) -> Duration {
        self.spent[phase as usize]
    }

    /// Time spent in all phases so far.
    pub fn total(&self) -> Duration {
        self.spent.iter().sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn laps_tile_the_timed_stretch_and_an_idle_clock_records_nothing() {
        let mut off = PhaseClock::default();
        off.begin();
        off.lap(Phase::Pressure);
        off.split(Phase::Pressure, Phase::Lagrangean, Duration::from_secs(1));
        assert_eq!(off.total(), Duration::ZERO);
        let mut c = PhaseClock::default();
        c.turn_on();
        let t0 = Instant::now();
        c.begin();
        std::thread::sleep(Duration::from_millis(2));
        c.lap(Phase::Lagrangean);
        c.lap(Phase::ToGrid);
        let wall = t0.elapsed();
        assert!(c.spent(Phase::Lagrangean) >= Duration::from_millis(2) && c.total() <= wall);
        c.split(Phase::Lagrangean, Phase::Pressure, Duration::from_millis(1));
        assert_eq!(c.spent(Phase::Pressure), Duration::from_millis(1));
        // A phase run beside another: the other gets the rest of the lap, so the laps still
        // tile the wall time.
        let before = c.total();
        std::thread::sleep(Duration::from_millis(2));
        c.lap_beside(Phase::Projection, Duration::from_millis(1), Phase::ToGrid);
        assert_eq!(c.spent(Phase::Projection), Duration::from_millis(1));
        assert!(c.total() - before >= Duration::from_millis(2) && c.total() <= t0.elapsed());
        // A split never takes more than the phase had: the phases still sum to the same.
        let before = c.total();
        c.split(Phase::ToGrid, Phase::Pressure, Duration::from_secs(5));
        assert_eq!((c.total(), c.spent(Phase::ToGrid)), (before, Duration::ZERO));
    }
}
