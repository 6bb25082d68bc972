//! One-dimensional piecewise-parabolic reconstruction of cell averages on cells of arbitrary
//! widths (P. Colella and P. R. Woodward, "The piecewise parabolic method (PPM) for
//! gas-dynamical simulations", J. Comput. Phys. 54, 174 (1984); "CW84" below).
//!
//! A row holds `n` cells, each with a width in the reconstruction coordinate (a volume, or a
//! mass for the dual mesh) and the cell average of a density in that coordinate.
//! [`Parabolas::build`] pads the row with [`GHOSTS`] ghost cells at each end (periodic wrap,
//! or mirror images across a reflecting wall, with the sign changed for the normal component
//! of a vector), interpolates the interface values (CW84 Eq. 1.6 with the slopes of Eqs.
//! 1.7-1.8; its uniform form Eq. 1.9 where the four widths of the stencil are equal),
//! optionally steepens contacts (Eqs. 1.14-1.17, without the pressure test of Eq. 3.2, which
//! needs the hydrodynamic state), applies the monotonicity constraints (Eq. 1.10) and stores
//! one [`Parabola`] per cell (Eqs. 1.4-1.5).
//!
//! [`Parabolas::transfer`] integrates the reconstruction over the part of the row that a face
//! sweeps, walking through several donor cells when the swept amount exceeds one cell.

/// Ghost cells on each side of a row: the interface stencil reaches two cells beyond a face.
pub const GHOSTS: usize = 2;

/// Contact steepening constants eta^(1), eta^(2) and epsilon (CW84 Sec. 1).
const STEEPENING_GAIN: f64 = 20.0;
const STEEPENING_THRESHOLD: f64 = 0.05;
const STEEPENING_MIN_JUMP: f64 = 0.01;

/// Boundary condition at one end of a row.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum End {
    /// The row wraps around; both ends must be periodic.
    Periodic,
    /// Reflecting wall: ghost cells mirror the cells next to the wall.
    Mirror,
    /// Reflecting wall for the component of a vector normal to it: the mirror images change sign.
    MirrorOdd,
}

/// Which parts of the CW84 reconstruction are applied.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Reconstruction {
    /// Limited slopes (Eq. 1.8) and the monotonicity constraints (Eq. 1.10).
    pub monotone: bool,
    /// Contact steepening (Eqs. 1.14-1.17).
    pub contact_steepening: bool,
}

impl Default for Reconstruction {
    fn default() -> Self {
        Reconstruction { monotone: true, contact_steepening: false }
    }
}

/// The parabola of one cell in its local coordinate x in [0, 1] (CW84 Eq. 1.4).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Parabola {
    /// a_L: value at the cell's left (low) face.
    pub left: f64,
    /// a_R: value at the cell's right (high) face.
    pub right: f64,
    /// The cell average a.
    pub mean: f64,
}

impl Parabola {
    /// a_6 = 6 (a - (a_L + a_R) / 2) (CW84 Eq. 1.5).
    #[inline]
    pub fn curvature(&self) -> f64 {
        6.0 * (self.mean - 0.5 * (self.left + self.right))
    }

    /// a(x) = a_L + x (Delta a + a_6 (1 - x)) (CW84 Eq. 1.4).
    #[inline]
    pub fn value(&self, x: f64) -> f64 {
        self.left + x * (self.right - self.left + self.curvature() * (1.0 - x))
    }

    /// Mean over the last fraction `s` of the cell, x in [1 - s, 1] (CW84 Eq. 1.12, f_{j+1/2,L}).
    #[inline]
    pub fn average_over_right_fraction(&self, s: f64) -> f64 {
        self.right - 0.5 * s * (self.right - self.left - (1.0 - 2.0 / 3.0 * s) * self.curvature())
    }

    /// Mean over the first fraction `s` of the cell, x in [0, s] (CW84 Eq. 1.12, f_{j+1/2,R}).
    #[inline]
    pub fn average_over_left_fraction(&self, s: f64) -> f64 {
        self.left + 0.5 * s * (self.right - self.left + (1.0 - 2.0 / 3.0 * s) * self.curvature())
    }

    /// Monotonicity constraints (CW84 Eq. 1.10): flat at an extremum, otherwise the face value
    /// that would make the parabola overshoot is moved until its derivative vanishes at the
    /// opposite face.
    fn monotonized(self) -> Parabola {
        let (a, left, right) = (self.mean, self.left, self.right);
        if (right - a) * (a - left) <= 0.0 {
            return Parabola { left: a, right: a, mean: a };
        }
        let jump = right - left;
        let overshoot = jump * self.curvature();
        if overshoot > jump * jump {
            Parabola { left: 3.0 * a - 2.0 * right, ..self }
        } else if -jump * jump > overshoot {
            Parabola { right: 3.0 * a - 2.0 * left, ..self }
        } else {
            self
        }
    }
}

/// The width-only factors of the slope of cell j (CW84 Eq. 1.7): w_j / (w_{j-1} + w_j +
/// w_{j+1}), (2 w_{j-1} + w_j) / (w_{j+1} + w_j) and (w_j + 2 w_{j+1}) / (w_{j-1} + w_j).
/// Every quantity reconstructed on the same widths shares them; the slope they give has the
/// bits of the formula evaluated in one expression.
#[derive(Clone, Copy, Debug, Default)]
struct SlopeFactors([f64; 3]);

impl SlopeFactors {
    #[inline]
    fn new(w: [f64; 3]) -> SlopeFactors {
        let [w0, w1, w2] = w;
        SlopeFactors([w1 / (w0 + w1 + w2), (2.0 * w0 + w1) / (w2 + w1), (w1 + 2.0 * w2) / (w0 + w1)])
    }

    /// Slope delta a_j of the parabola through the averages of cells j-1, j, j+1 (CW84 Eq. 1.7).
    #[inline]
    fn slope(&self, a: [f64; 3]) -> f64 {
        let [scale, up, down] = self.0;
        scale * (up * (a[2] - a[1]) + down * (a[1] - a[0]))
    }

    /// delta_m a_j: the slope limited so that interface values stay between neighbours (CW84 Eq. 1.8).
    #[inline]
    fn limited_slope(&self, a: [f64; 3]) -> f64 {
        let (up, down) = (a[2] - a[1], a[1] - a[0]);
        if up * down <= 0.0 {
            return 0.0;
        }
        let d = self.slope(a);
        d.abs().min(2.0 * down.abs()).min(2.0 * up.abs()).copysign(d)
    }
}

/// The width-only factors of the interface value between cells j and j+1 (CW84 Eq. 1.6 on
/// the widths w_{j-1} .. w_{j+2}, or its uniform form Eq. 1.9 where the four are equal).
#[derive(Clone, Copy, Debug, Default)]
struct FaceFactors {
    uniform: bool,
    /// w_j / (w_j + w_{j+1}).
    jump: f64,
    /// 2 w_{j+1} w_j / (w_j + w_{j+1}) (low - high), with low = (w_{j-1} + w_j) / (2 w_j +
    /// w_{j+1}) and high = (w_{j+2} + w_{j+1}) / (2 w_{j+1} + w_j).
    cross: f64,
    /// w_j low and w_{j+1} high.
    low: f64,
    high: f64,
    /// w_{j-1} + w_j + w_{j+1} + w_{j+2}.
    total: f64,
}

impl FaceFactors {
    #[inline]
    fn new(w: [f64; 4]) -> FaceFactors {
        if w[0] == w[1] && w[1] == w[2] && w[2] == w[3] {
            FaceFactors { uniform: true, ..FaceFactors::default() }
        } else {
            FaceFactors::general(w)
        }
    }

    /// The factors of the general form (Eq. 1.6), whatever the widths.
    #[inline]
    fn general(w: [f64; 4]) -> FaceFactors {
        let [w0, w1, w2, w3] = w;
        let low = (w0 + w1) / (2.0 * w1 + w2);
        let high = (w3 + w2) / (2.0 * w2 + w1);
        FaceFactors {
            uniform: false,
            jump: w1 / (w1 + w2),
            cross: 2.0 * w2 * w1 / (w1 + w2) * (low - high),
            low: w1 * low,
            high: w2 * high,
            total: w0 + w1 + w2 + w3,
        }
    }

    /// Interface value a_{j+1/2} from the averages of cells j-1..j+2 and the slopes of cells j
    /// and j+1 (the bits of Eq. 1.6 evaluated in one expression).
    #[inline]
    fn value(&self, a: [f64; 4], slopes: [f64; 2]) -> f64 {
        if self.uniform {
            return uniform_interface_value(a, slopes);
        }
        let jump = a[2] - a[1];
        let correction = self.cross * jump - self.low * slopes[1] + self.high * slopes[0];
        a[1] + self.jump * jump + correction / self.total
    }
}

/// Parabolas of one row with the ghost-padded scratch they are built from. Capacity is fixed
/// at construction; [`Parabolas::build`] never allocates for rows up to that length.
///
/// A row is built in two parts: the widths with the width-only factors of Eqs. 1.6-1.7
/// ([`Parabolas::set_widths`]), then the parabolas of one quantity on them
/// ([`Parabolas::reconstruct`]); every quantity of a remap sweep with the same widths reuses
/// the first part. [`Parabolas::build`] does both.
#[derive(Clone, Debug)]
pub struct Parabolas {
    ends: [End; 2],
    /// Whether the widths were set for periodic ends.
    periodic: bool,
    /// Interior cell each ghost cell images: the low ghosts -1, -2, then the high ghosts n, n+1.
    ghost: [usize; 2 * GHOSTS],
    /// Widths, ghost-padded: cell j is at index j + GHOSTS.
    width: Vec<f64>,
    slope_factors: Vec<SlopeFactors>,
    /// Factors of the interface value at the low face of cell k, k = 0..=n.
    face_factors: Vec<FaceFactors>,
    /// Cell averages, ghost-padded.
    mean: Vec<f64>,
    /// Slopes delta a (or delta_m a), ghost-padded; zero in the outermost ghosts.
    slope: Vec<f64>,
    /// Interface values: `face[k]` is at the low face of cell k, k = 0..=n.
    face: Vec<f64>,
    cells: Vec<Parabola>,
}

impl Parabolas {
    /// Scratch for rows of up to `capacity` cells.
    pub fn with_capacity(capacity: usize) -> Parabolas {
        let padded = capacity + 2 * GHOSTS;
        Parabolas {
            ends: [End::Periodic; 2],
            periodic: true,
            ghost: [0; 2 * GHOSTS],
            width: Vec::with_capacity(padded),
            slope_factors: Vec::with_capacity(padded),
            face_factors: Vec::with_capacity(capacity + 1),
            mean: Vec::with_capacity(padded),
            slope: Vec::with_capacity(padded),
            face: Vec::with_capacity(capacity + 1),
            cells: Vec::with_capacity(capacity),
        }
    }

    /// Number of cells in the row last built.
    pub fn len(&self) -> usize {
        self.cells.len()
    }

    pub fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }

    /// The parabola of cell `j`.
    #[inline]
    pub fn cell(&self, j: usize) -> Parabola {
        self.cells[j]
    }

    /// Reconstruct the row whose cells are given as (width, average) pairs, low to high.
    pub fn build(&mut self, cells: impl IntoIterator<Item = (f64, f64)>, ends: [End; 2], options: Reconstruction) {
        debug_assert_eq!(ends[0] == End::Periodic, ends[1] == End::Periodic, "periodic ends come in pairs");
        self.width.clear();
        self.mean.clear();
        self.width.extend(std::iter::repeat_n(0.0, GHOSTS));
        self.mean.extend(std::iter::repeat_n(0.0, GHOSTS));
        for (w, a) in cells {
            self.width.push(w);
            self.mean.push(a);
        }
        self.prepare_widths(ends[0] == End::Periodic);
        self.reconstruct_loaded(ends, options);
    }

    /// Set the widths of the row's cells, low to high, for periodic ends or walls, with the
    /// width-only factors of the reconstruction.
    pub fn set_widths(&mut self, widths: impl IntoIterator<Item = f64>, periodic: bool) {
        self.width.clear();
        self.width.extend(std::iter::repeat_n(0.0, GHOSTS));
        self.width.extend(widths);
        self.prepare_widths(periodic);
    }

    /// Reconstruct one quantity, its cell averages low to high, on the widths last set.
    pub fn reconstruct(&mut self, means: impl IntoIterator<Item = f64>, ends: [End; 2], options: Reconstruction) {
        debug_assert_eq!(ends.map(|e| e == End::Periodic), [self.periodic; 2], "ends match the widths");
        let n = self.width.len() - 2 * GHOSTS;
        let mut count = 0;
        for (m, a) in self.mean[GHOSTS..GHOSTS + n].iter_mut().zip(means) {
            *m = a;
            count += 1;
        }
        assert_eq!(count, n, "one average per cell");
        self.reconstruct_loaded(ends, options);
    }

    /// Ghost widths (periodic wrap or mirror images) and the width-only factors; sizes every
    /// buffer for the row (no allocation within the capacity).
    fn prepare_widths(&mut self, periodic: bool) {
        let n = self.width.len() - GHOSTS;
        assert!(n > 0, "a row needs at least one cell");
        self.periodic = periodic;
        for g in 0..GHOSTS {
            self.ghost[g] = ghost_source(-1 - g as isize, n, periodic);
            self.ghost[GHOSTS + g] = ghost_source((n + g) as isize, n, periodic);
        }
        for g in 0..GHOSTS {
            self.width[GHOSTS - 1 - g] = self.width[GHOSTS + self.ghost[g]];
        }
        for g in 0..GHOSTS {
            self.width.push(self.width[GHOSTS + self.ghost[GHOSTS + g]]);
        }
        let w = &self.width[..];
        let padded = w.len();
        self.slope_factors.clear();
        self.slope_factors.push(SlopeFactors::default());
        self.slope_factors.extend((1..padded - 1).map(|p| SlopeFactors::new([w[p - 1], w[p], w[p + 1]])));
        self.slope_factors.push(SlopeFactors::default());
        self.face_factors.clear();
        self.face_factors.extend((0..=n).map(|k| {
            let p = GHOSTS + k - 1;
            FaceFactors::new([w[p - 1], w[p], w[p + 1], w[p + 2]])
        }));
        self.mean.resize(padded, 0.0);
        self.slope.resize(padded, 0.0);
        self.face.resize(n + 1, 0.0);
        self.cells.resize(n, Parabola::default());
    }

    /// The parabolas of the averages in `mean` (interior cells loaded) on the current widths.
    fn reconstruct_loaded(&mut self, ends: [End; 2], options: Reconstruction) {
        self.ends = ends;
        let n = self.cells.len();
        let padded = n + 2 * GHOSTS;
        let mean = &mut self.mean[..padded];
        let sign = |end: End| if end == End::MirrorOdd { -1.0 } else { 1.0 };
        for g in 0..GHOSTS {
            mean[GHOSTS - 1 - g] = sign(ends[0]) * mean[GHOSTS + self.ghost[g]];
            mean[GHOSTS + n + g] = sign(ends[1]) * mean[GHOSTS + self.ghost[GHOSTS + g]];
        }
        let mean = &self.mean[..padded];
        // Slopes (Eq. 1.7, limited by Eq. 1.8); zero in the outermost ghosts.
        let (factors, slope) = (&self.slope_factors[..padded], &mut self.slope[..padded]);
        slope[0] = 0.0;
        slope[padded - 1] = 0.0;
        for p in 1..padded - 1 {
            let a = [mean[p - 1], mean[p], mean[p + 1]];
            slope[p] = if options.monotone { factors[p].limited_slope(a) } else { factors[p].slope(a) };
        }
        // Interface values (Eq. 1.6) and the parabolas.
        let (factors, face, slope) = (&self.face_factors[..=n], &mut self.face[..=n], &self.slope[..padded]);
        for k in 0..=n {
            let p = GHOSTS + k - 1;
            face[k] = factors[k].value([mean[p - 1], mean[p], mean[p + 1], mean[p + 2]], [slope[p], slope[p + 1]]);
        }
        let cells = &mut self.cells[..n];
        for j in 0..n {
            cells[j] = Parabola { left: face[j], right: face[j + 1], mean: mean[GHOSTS + j] };
        }
        if options.contact_steepening {
            self.steepen_contacts();
        }
        if options.monotone {
            for p in self.cells.iter_mut() {
                *p = p.monotonized();
            }
        }
    }

    /// Blend the face values towards the discontinuity-resolving ones where the third
    /// derivative signals a contact (CW84 Eqs. 1.14-1.17).
    fn steepen_contacts(&mut self) {
        for j in 0..self.cells.len() {
            let p = GHOSTS + j;
            let w = [self.width[p - 1], self.width[p], self.width[p + 1]];
            let a = [self.mean[p - 1], self.mean[p], self.mean[p + 1]];
            let d2 = [self.second_difference(p - 1), self.second_difference(p + 1)];
            let eta = steepening_weight(w, a, d2);
            if eta > 0.0 {
                // CW84 Eq. 1.15
                let left_discontinuous = a[0] + 0.5 * self.slope[p - 1];
                let right_discontinuous = a[2] - 0.5 * self.slope[p + 1];
                // CW84 Eq. 1.14
                let cell = &mut self.cells[j];
                cell.left = cell.left * (1.0 - eta) + left_discontinuous * eta;
                cell.right = cell.right * (1.0 - eta) + right_discontinuous * eta;
            }
        }
    }

    /// delta^2 a at padded index `p` (CW84 Eq. 1.17).
    #[inline]
    fn second_difference(&self, p: usize) -> f64 {
        let w = [self.width[p - 1], self.width[p], self.width[p + 1]];
        second_difference(w, [self.mean[p - 1], self.mean[p], self.mean[p + 1]])
    }

    /// Next cell from `j` one step in direction `step` (+1 or -1); `None` past a wall.
    #[inline]
    fn neighbour(&self, j: usize, step: isize) -> Option<usize> {
        let n = self.cells.len() as isize;
        let k = j as isize + step;
        if self.ends[0] == End::Periodic {
            Some(k.rem_euclid(n) as usize)
        } else if (0..n).contains(&k) {
            Some(k as usize)
        } else {
            None
        }
    }

    /// Amount of the reconstructed quantity carried from the low to the high side of face
    /// `face` (the low face of cell `face`, 0..=n) when the coordinate amount `swept` crosses
    /// it: positive `swept` takes the high end of cell `face - 1` (and further cells if
    /// needed), negative `swept` takes the low end of cell `face` and returns a negative
    /// amount. Past a wall the last cell's average stands in for the missing cells.
    #[inline]
    pub fn transfer(&self, face: usize, swept: f64) -> f64 {
        if swept > 0.0 {
            let donor = if face == 0 { self.neighbour(0, -1) } else { Some(face - 1) };
            self.integrate_from_face(donor, -1, swept)
        } else if swept < 0.0 {
            let donor = if face == self.cells.len() { self.neighbour(face - 1, 1) } else { Some(face) };
            -self.integrate_from_face(donor, 1, -swept)
        } else {
            0.0
        }
    }

    /// Integral over the first `amount` of coordinate from the face of cell `donor` that
    /// faces away from direction `step`, continuing cell by cell in direction `step`.
    #[inline]
    fn integrate_from_face(&self, donor: Option<usize>, step: isize, amount: f64) -> f64 {
        let Some(mut j) = donor else { return 0.0 };
        let mut remaining = amount;
        let mut integral = 0.0;
        loop {
            let width = self.width[GHOSTS + j];
            let cell = self.cells[j];
            if remaining <= width {
                let s = if width > 0.0 { remaining / width } else { 0.0 };
                let mean = if step < 0 { cell.average_over_right_fraction(s) } else { cell.average_over_left_fraction(s) };
                return integral + remaining * mean;
            }
            integral += width * cell.mean;
            remaining -= width;
            match self.neighbour(j, step) {
                Some(k) => j = k,
                None => return integral + remaining * cell.mean,
            }
        }
    }
}

/// Interior cell whose image ghost cell `j` (< 0 or >= n) is: periodic wrap, or the mirror
/// image across the wall.
fn ghost_source(j: isize, n: usize, periodic: bool) -> usize {
    let ni = n as isize;
    let mirrored = if j < 0 { -1 - j } else { 2 * ni - 1 - j };
    if periodic {
        j.rem_euclid(ni) as usize
    } else {
        mirrored.clamp(0, ni - 1) as usize
    }
}

/// a_{j+1/2} = (a_j + a_{j+1}) / 2 - (delta a_{j+1} - delta a_j) / 6 (CW84 Eq. 1.9 form of 1.6).
#[inline]
fn uniform_interface_value(a: [f64; 4], slopes: [f64; 2]) -> f64 {
    0.5 * (a[1] + a[2]) - (slopes[1] - slopes[0]) / 6.0
}

/// Fourth-order interpolation of the interface value on cells of unequal widths (CW84 Eq. 1.6).
#[cfg(test)]
fn nonuniform_interface_value(w: [f64; 4], a: [f64; 4], slopes: [f64; 2]) -> f64 {
    FaceFactors::general(w).value(a, slopes)
}

/// delta^2 a_j, the second divided difference of the averages (CW84 Eq. 1.17).
#[inline]
fn second_difference(w: [f64; 3], a: [f64; 3]) -> f64 {
    let [w0, w1, w2] = w;
    ((a[2] - a[1]) / (w2 + w1) - (a[1] - a[0]) / (w1 + w0)) / (w0 + w1 + w2)
}

/// Contact steepening weight eta_j in [0, 1] from the third derivative eta~_j (CW84 Eqs.
/// 1.16-1.17); `d2` holds delta^2 a of cells j-1 and j+1.
#[inline]
fn steepening_weight(w: [f64; 3], a: [f64; 3], d2: [f64; 2]) -> f64 {
    let jump = a[2] - a[0];
    let small_jump = jump.abs() - STEEPENING_MIN_JUMP * a[0].abs().min(a[2].abs()) <= 0.0;
    if d2[0] * d2[1] >= 0.0 || small_jump {
        return 0.0;
    }
    let [w0, w1, w2] = w;
    let (below, above) = (0.5 * (w0 + w1), 0.5 * (w1 + w2));
    let third = (d2[0] - d2[1]) * (below.powi(3) + above.powi(3)) / ((below + above) * jump); // CW84 Eq. 1.17
    (STEEPENING_GAIN * (third - STEEPENING_THRESHOLD)).clamp(0.0, 1.0) // CW84 Eq. 1.16
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    /// Cell averages of the density `f` with antiderivative `big_f` over cells of widths `w`
    /// starting at 0; returns the face coordinates too.
    fn averages(w: &[f64], big_f: impl Fn(f64) -> f64) -> (Vec<f64>, Vec<f64>) {
        let mut faces = vec![0.0];
        for &wi in w {
            faces.push(faces.last().unwrap() + wi);
        }
        let a = w.iter().enumerate().map(|(j, &wi)| (big_f(faces[j + 1]) - big_f(faces[j])) / wi).collect();
        (a, faces)
    }

    fn unlimited() -> Reconstruction {
        Reconstruction { monotone: false, contact_steepening: false }
    }

    fn random_widths(n: usize, seed: u64) -> Vec<f64> {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        (0..n).map(|_| 0.5 + rng.random_range(0.0..1.0)).collect()
    }

    #[test]
    fn interfaces_are_exact_for_cubics_on_unequal_cells() {
        let w = random_widths(12, 7);
        let f = |x: f64| 1.0 + x * (0.3 + x * (-0.2 + 0.05 * x));
        let big_f = |x: f64| x * (1.0 + x * (0.15 + x * (-0.2 / 3.0 + 0.0125 * x)));
        let (a, faces) = averages(&w, big_f);
        let mut row = Parabolas::with_capacity(12);
        row.build(w.iter().copied().zip(a.iter().copied()), [End::Mirror; 2], unlimited());
        for j in 2..10 {
            let p = row.cell(j);
            assert!((p.left - f(faces[j])).abs() < 1e-12, "left face {j}: {} vs {}", p.left, f(faces[j]));
            assert!((p.right - f(faces[j + 1])).abs() < 1e-12);
        }
    }

    #[test]
    fn uniform_form_equals_general_form_on_equal_widths() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for _ in 0..100 {
            let a = [rng.random_range(0.0..1.0), rng.random_range(0.0..1.0), rng.random_range(0.0..1.0), rng.random_range(0.0..1.0)];
            let slopes = [rng.random_range(0.0..1.0) - 0.5, rng.random_range(0.0..1.0) - 0.5];
            let h = 0.1 + rng.random_range(0.0..1.0);
            let general = nonuniform_interface_value([h; 4], a, slopes);
            assert!((general - uniform_interface_value(a, slopes)).abs() < 1e-14);
        }
    }

    #[test]
    fn fraction_averages_integrate_the_parabola() {
        let p = Parabola { left: 0.3, right: 1.7, mean: 1.2 };
        for s in [0.0, 0.1, 0.37, 0.5, 0.93, 1.0] {
            let m = 2000;
            let midpoint = |x0: f64| (0..m).map(|i| p.value(x0 + s * (i as f64 + 0.5) / m as f64)).sum::<f64>() / m as f64;
            assert!((p.average_over_left_fraction(s) - midpoint(0.0)).abs() < 1e-7);
            assert!((p.average_over_right_fraction(s) - midpoint(1.0 - s)).abs() < 1e-7);
        }
        assert!((p.average_over_left_fraction(1.0) - p.mean).abs() < 1e-15);
        assert!((p.average_over_right_fraction(1.0) - p.mean).abs() < 1e-15);
    }

    #[test]
    fn limited_parabolas_stay_within_neighbouring_averages() {
        let n = 64;
        let w = random_widths(n, 11);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let a: Vec<f64> = (0..n).map(|_| rng.random_range(0.0..1.0)).collect();
        let mut row = Parabolas::with_capacity(n);
        row.build(w.iter().copied().zip(a.iter().copied()), [End::Periodic; 2], Reconstruction::default());
        for j in 0..n {
            let (lo, hi) = [a[(j + n - 1) % n], a[j], a[(j + 1) % n]]
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| (lo.min(v), hi.max(v)));
            let p = row.cell(j);
            for i in 0..=20 {
                let v = p.value(i as f64 / 20.0);
                assert!(v >= lo - 1e-14 && v <= hi + 1e-14, "cell {j}: {v} outside [{lo}, {hi}]");
            }
            if (a[(j + 1) % n] - a[j]) * (a[j] - a[(j + n - 1) % n]) <= 0.0 {
                assert_eq!((p.left, p.right), (a[j], a[j]), "extremum flattened");
            }
        }
    }

    #[test]
    fn odd_mirror_makes_the_wall_value_vanish() {
        let w = [1.0, 1.2, 0.9, 1.1, 1.0];
        let a = [0.4, 0.9, 1.2, 1.3, 1.35];
        let mut row = Parabolas::with_capacity(5);
        row.build(w.iter().copied().zip(a.iter().copied()), [End::MirrorOdd, End::Mirror], unlimited());
        assert!(row.cell(0).left.abs() < 1e-15);
        row.build(w.iter().copied().zip(a.iter().copied()), [End::Mirror, End::MirrorOdd], unlimited());
        assert!(row.cell(4).right.abs() < 1e-15);
    }

    #[test]
    fn transfers_walk_through_several_cells() {
        let w = [1.0, 0.5, 0.25, 2.0];
        let a = [3.0, 1.0, 2.0, 0.5];
        let mut row = Parabolas::with_capacity(4);
        row.build(w.iter().copied().zip(a.iter().copied()), [End::Periodic; 2], Reconstruction::default());
        let whole = |j: usize| w[j] * a[j];
        let partial = 0.1 * w[1] * row.cell(1).average_over_right_fraction(0.1);
        assert!((row.transfer(3, 0.25 + 0.1 * 0.5) - (whole(2) + partial)).abs() < 1e-14);
        let wrapped = 0.5 * row.cell(1).average_over_left_fraction(0.5) * 0.5;
        assert!((row.transfer(4, -(1.0 + 0.25)) + (whole(0) + wrapped)).abs() < 1e-14);
        let total: f64 = (0..4).map(whole).sum();
        assert!((row.transfer(0, 3.75) - total).abs() < 1e-14, "a full period carries the whole row");
    }

    #[test]
    fn steepening_sharpens_a_smeared_step() {
        let n = 16;
        let w = vec![1.0; n];
        let a: Vec<f64> = (0..n).map(|j| [1.0, 0.6, 0.2, 0.1][j.saturating_sub(6).min(3)]).collect();
        let mut plain = Parabolas::with_capacity(n);
        plain.build(w.iter().copied().zip(a.iter().copied()), [End::Mirror; 2], Reconstruction::default());
        let mut steep = Parabolas::with_capacity(n);
        let options = Reconstruction { monotone: true, contact_steepening: true };
        steep.build(w.iter().copied().zip(a.iter().copied()), [End::Mirror; 2], options);
        let jump = |p: Parabola| (p.left - p.right).abs();
        assert!(jump(steep.cell(7)) > jump(plain.cell(7)) + 0.05, "{:?} vs {:?}", steep.cell(7), plain.cell(7));
        for j in 0..n {
            assert!(steep.cell(j).left <= 1.0 + 1e-15 && steep.cell(j).right >= 0.1 - 1e-15);
        }
    }
}
