//! Growth rates of enstrophy histories, and what the discrete theory says about a window.
//!
//! A rate is half the least-squares slope of ln E over a window (E ~ |u|^2, so the rate is
//! that of sqrt(E), as in the rt study), with the slope's standard error from the residuals.
//! The standard error measures the scatter about a straight line, not the bias of a window
//! that starts before the start-up transient has decayed: [`RtModel::window_bias`] gives that
//! bias for a perfect run of the discretisation (the linear replay of the same start), and
//! [`RtModel::settled_start`] the earliest window start where it is below a tolerance.

use super::normal_modes::{RtModel, State};

/// A fitted growth rate of sqrt(E) over [t0, t1].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RateFit {
    pub rate: f64,
    /// Standard error of `rate` from the residuals of the straight-line fit of ln E.
    pub stderr: f64,
    pub t0: f64,
    pub t1: f64,
    pub points: usize,
}

/// Half the least-squares slope of ln E over the samples with t in [t0, t1].
pub fn fit_rate(history: &[(f64, f64)], t0: f64, t1: f64) -> RateFit {
    let eps = 1e-9 * t1.abs().max(1.0);
    let pts: Vec<(f64, f64)> =
        history.iter().filter(|p| p.0 >= t0 - eps && p.0 <= t1 + eps && p.1 > 0.0).map(|p| (p.0, p.1.ln())).collect();
    let n = pts.len();
    if n < 3 {
        return RateFit { rate: f64::NAN, stderr: f64::NAN, t0, t1, points: n };
    }
    let nf = n as f64;
    let (mt, my) = (pts.iter().map(|p| p.0).sum::<f64>() / nf, pts.iter().map(|p| p.1).sum::<f64>() / nf);
    let stt: f64 = pts.iter().map(|p| (p.0 - mt).powi(2)).sum();
    let slope = pts.iter().map(|p| (p.0 - mt) * (p.1 - my)).sum::<f64>() / stt;
    let residual: f64 = pts.iter().map(|p| (p.1 - my - slope * (p.0 - mt)).powi(2)).sum();
    let se = (residual / (nf - 2.0) / stt).sqrt();
    RateFit { rate: 0.5 * slope, stderr: 0.5 * se, t0, t1, points: n }
}

/// The last sample time before sqrt(E) first exceeds `limit` after `after` (the end of the
/// linear phase by the rt study's rule); the last sample if it never does.
pub fn linear_end(history: &[(f64, f64)], after: f64, limit: f64) -> f64 {
    let mut last = history.first().map_or(0.0, |p| p.0);
    for p in history {
        if p.0 > after && p.1.sqrt() > limit {
            return last;
        }
        last = p.0;
    }
    last
}

impl RtModel {
    /// Relative bias of a fit over [t0, t1] of a perfect run from `start` (the linear replay)
    /// against the fastest mode's rate.
    pub fn window_bias(&self, start: &State, t0: f64, t1: f64) -> f64 {
        let steps = (t1 / self.dt).ceil() as usize;
        let replay = self.replay(start, steps);
        fit_rate(&replay, t0, t1).rate / self.fastest().rate - 1.0
    }

    /// The earliest window start t0 (on the step grid, with at least `min_length` before t1)
    /// from which a perfect run's fit over [t0, t1] is within `tol` of the fastest mode's rate;
    /// `None` if no such start exists.
    pub fn settled_start(&self, start: &State, t1: f64, min_length: f64, tol: f64) -> Option<f64> {
        let steps = (t1 / self.dt).ceil() as usize;
        let replay = self.replay(start, steps);
        let rate = self.fastest().rate;
        replay
            .iter()
            .map(|p| p.0)
            .take_while(|&t0| t0 <= t1 - min_length + 1e-9)
            .find(|&t0| (fit_rate(&replay, t0, t1).rate / rate - 1.0).abs() < tol)
    }
}

/// The rate of a run fitted on the settled window: from the earliest start where a perfect
/// run's fit is within `tol` of the mode (at least `min_length` long) to the end of the linear
/// phase (sqrt(E) = `limit`, the rt study's 0.05); `None` where no such window exists.
pub fn settled_fit(model: &RtModel, start: &State, history: &[(f64, f64)], limit: f64, min_length: f64, tol: f64) -> Option<RateFit> {
    let t1 = linear_end(history, 1.0, limit);
    let t0 = model.settled_start(start, t1, min_length, tol)?;
    Some(fit_rate(history, t0, t1))
}

/// Enstrophy of Fourier mode `mode` across y of a cell field of vorticities (row-major, ny rows
/// of nx cells, as the run's `vorticity.npy`) on a uniform mesh: (ny / 2) sum_i V |w_i|^2 with
/// w_i = (2 / ny) sum_j w_ij e^{-i k (j + 1/2) dy}. The total enstrophy of a run mixes in the
/// harmonics that PPM's interface fluxes seed; this is the mode's share.
pub fn mode_enstrophy(vorticity: &[f64], nx: usize, ny: usize, cell_volume: f64, mode: usize) -> f64 {
    let theta = 2.0 * std::f64::consts::PI * mode as f64 / ny as f64;
    (0..nx)
        .map(|i| {
            let a: super::column::C64 = (0..ny).map(|j| super::column::phase(-theta * (j as f64 + 0.5)) * vorticity[j * nx + i]).sum();
            (a * (2.0 / ny as f64)).norm_sqr()
        })
        .sum::<f64>()
        * 0.5
        * ny as f64
        * cell_volume
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fit_recovers_an_exponential_and_its_scatter() {
        let h: Vec<(f64, f64)> = (0..=100).map(|n| (0.1 * n as f64, 3.0 * (1.4 * 0.1 * n as f64).exp())).collect();
        let f = fit_rate(&h, 2.0, 8.0);
        assert!((f.rate - 0.7).abs() < 1e-12 && f.stderr < 1e-12 && f.points == 61);
        // Alternating noise of 1% in E: the standard error is what the residuals say.
        let noisy: Vec<(f64, f64)> = h.iter().enumerate().map(|(n, p)| (p.0, p.1 * if n % 2 == 0 { 1.01 } else { 0.99 })).collect();
        let f = fit_rate(&noisy, 2.0, 8.0);
        assert!((f.rate - 0.7).abs() < 3.0 * f.stderr && f.stderr > 1e-4, "{f:?}");
        // sqrt(E) = sqrt(3) e^{0.7 t} passes sqrt(3) e^{0.7 x 5.05} between t = 5.0 and 5.1.
        assert!((linear_end(&h, 1.0, 3f64.sqrt() * (0.7f64 * 5.05).exp()) - 5.0).abs() < 1e-12);
    }

    #[test]
    fn mode_enstrophy_picks_one_mode() {
        // w = cos(k y) (mode 1) + 3 cos(2 k y) (mode 2) on 4 x 12 cells: the shares are
        // (ny / 2) V nx a^2 for each.
        let (nx, ny, v) = (4, 12, 0.5);
        let dy = 2.0 * std::f64::consts::PI / ny as f64;
        let w: Vec<f64> = (0..ny * nx)
            .map(|q| {
                let y = (q / nx) as f64 * dy + 0.5 * dy;
                y.cos() + 3.0 * (2.0 * y).cos()
            })
            .collect();
        let e = |m| mode_enstrophy(&w, nx, ny, v, m);
        assert!((e(1) - 6.0 * v * 4.0).abs() < 1e-12 && (e(2) - 6.0 * v * 36.0).abs() < 1e-12 && e(3) < 1e-24);
    }
}
