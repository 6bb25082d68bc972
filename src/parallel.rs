//! Loops that run on the rayon pool from a given length and on the calling thread below it,
//! where waking the pool costs more than the loop (a few microseconds a region: a loop of a
//! few thousand cheap items is faster alone). Every loop here is elementwise or a maximum, so
//! the split does not change a single bit.

use rayon::prelude::*;

/// `f(i, &mut items[i])` for every item.
pub fn for_each_indexed<T: Send>(items: &mut [T], parallel_from: usize, f: impl Fn((usize, &mut T)) + Sync + Send) {
    if items.len() >= parallel_from {
        items.par_iter_mut().enumerate().for_each(f);
    } else {
        items.iter_mut().enumerate().for_each(f);
    }
}

/// `f(&items[i])` for every item.
pub fn for_each<T: Sync>(items: &[T], parallel_from: usize, f: impl Fn(&T) + Sync + Send) {
    if items.len() >= parallel_from {
        items.par_iter().for_each(f);
    } else {
        items.iter().for_each(f);
    }
}

/// The largest of 0 and `f(i)` for i in 0..n (a maximum: the same in any order).
pub fn max_over(n: usize, parallel_from: usize, f: impl Fn(usize) -> f64 + Sync + Send) -> f64 {
    if n >= parallel_from {
        (0..n).into_par_iter().map(f).reduce(|| 0.0, f64::max)
    } else {
        (0..n).map(f).fold(0.0, f64::max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each loop gives the same values on the pool as on one thread.
    #[test]
    fn the_split_changes_nothing() {
        let run = |from: usize| {
            let mut v: Vec<f64> = (0..5000).map(|i| i as f64).collect();
            for_each_indexed(&mut v, from, |(i, x)| *x = (*x * 0.37 + i as f64).sin());
            let m = max_over(v.len(), from, |i| v[i].abs());
            let sum = std::sync::Mutex::new(0usize);
            for_each(&v, from, |x| *sum.lock().unwrap() += (*x > 0.0) as usize);
            (v, m, sum.into_inner().unwrap())
        };
        let (a, b) = (run(1), run(usize::MAX));
        assert!(a.0.iter().zip(&b.0).all(|(x, y)| x.to_bits() == y.to_bits()));
        assert_eq!((a.1.to_bits(), a.2), (b.1.to_bits(), b.2));
        assert!(a.1 > 0.99 && a.1 <= 1.0 && a.2 > 1000 && a.2 < 4000, "{} {}", a.1, a.2);
    }
}
