//! A time series of bounded size, for the HTML report's plots of q(t): a settle or a
//! reach leg runs for any number of steps, the plot needs a couple of hundred points.

/// At most [`Series::MAX_POINTS`] points however long the run. Samples fall into
/// buckets of `width` consecutive samples, each keeping its lowest and highest one;
/// when the buckets fill up, neighbours merge and `width` doubles. Extremes survive
/// (a drift spike, the turning point of a swing), which keeping every n-th sample
/// would drop.
#[derive(Clone, Debug)]
pub struct Series {
    width: usize,
    closed: Vec<Bucket>,
    open: Option<Bucket>,
    in_open: usize,
}

/// The lowest and highest (t, v) of a run of samples.
#[derive(Clone, Copy, Debug)]
struct Bucket {
    lo: (f64, f64),
    hi: (f64, f64),
}

impl Bucket {
    fn merge(self, other: Bucket) -> Bucket {
        Bucket {
            lo: if other.lo.1 < self.lo.1 {
                other.lo
            } else {
                self.lo
            },
            hi: if other.hi.1 > self.hi.1 {
                other.hi
            } else {
                self.hi
            },
        }
    }
}

impl Default for Series {
    fn default() -> Series {
        Series {
            width: 1,
            closed: Vec::new(),
            open: None,
            in_open: 0,
        }
    }
}

impl Series {
    /// Two points (lowest, highest) per bucket, at most this many.
    pub const MAX_POINTS: usize = 200;
    const BUCKETS: usize = Self::MAX_POINTS / 2;

    /// Adds a sample; non-finite ones are dropped (a plot cannot place them; the
    /// settle and reach verdicts report a non-finite state themselves).
    pub fn push(&mut self, t: f64, v: f64) {
        if !(t.is_finite() && v.is_finite()) {
            return;
        }
        let sample = Bucket {
            lo: (t, v),
            hi: (t, v),
        };
        self.open = Some(self.open.map_or(sample, |b| b.merge(sample)));
        self.in_open += 1;
        if self.in_open < self.width {
            return;
        }
        self.closed.extend(self.open.take());
        self.in_open = 0;
        // Full, counting the next open bucket: halve the resolution.
        if self.closed.len() >= Self::BUCKETS {
            self.closed = self
                .closed
                .chunks(2)
                .map(|c| c.iter().copied().reduce(Bucket::merge).expect("non-empty"))
                .collect();
            self.width *= 2;
        }
    }

    /// The kept samples in time order.
    pub fn points(&self) -> Vec<(f64, f64)> {
        let mut out = Vec::new();
        for b in self.closed.iter().chain(&self.open) {
            let (first, second) = if b.lo.0 <= b.hi.0 {
                (b.lo, b.hi)
            } else {
                (b.hi, b.lo)
            };
            out.push(first);
            if second != first {
                out.push(second);
            }
        }
        out
    }

    pub fn is_empty(&self) -> bool {
        self.closed.is_empty() && self.open.is_none()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_long_run_keeps_at_most_max_points_in_order_with_its_extremes() {
        let mut s = Series::default();
        let n = 100_000;
        for k in 0..n {
            let t = k as f64 * 1e-3;
            // A slow wave with one spike that a stride would miss.
            let v = if k == 77_777 { 5.0 } else { t.sin() };
            s.push(t, v);
        }
        s.push(1.0, f64::NAN);
        let p = s.points();
        assert!(
            p.len() <= Series::MAX_POINTS && p.len() >= 100,
            "{}",
            p.len()
        );
        assert!(p.windows(2).all(|w| w[0].0 < w[1].0), "time order");
        assert!(
            p.iter()
                .any(|&(t, v)| v == 5.0 && (t - 77.777).abs() < 1e-9)
        );
        let lowest = p.iter().map(|q| q.1).fold(f64::INFINITY, f64::min);
        assert!((lowest + 1.0).abs() < 1e-6, "{lowest}");
        assert_eq!(p[0], (0.0, 0.0));
    }

    #[test]
    fn a_short_run_keeps_every_sample() {
        let mut s = Series::default();
        assert!(s.is_empty());
        for k in 0..50 {
            s.push(k as f64, (k * k) as f64);
        }
        let p = s.points();
        assert_eq!(p.len(), 50);
        assert_eq!(p[49], (49.0, 2401.0));
    }
}
