//! Order statistics and the log-log fit of the scaling study.

/// The `q`-quantile (`0 <= q <= 1`) of `values`, linearly interpolated between order statistics
/// (Hyndman and Fan's type 7, as R and NumPy default); `None` if empty. An infinite value counts
/// as larger than every finite one, so an infeasible linearized point (excess `+inf`) pushes the
/// upper quantiles to `inf` instead of vanishing. NaN values are not allowed (callers filter).
pub fn quantile(values: &[f64], q: f64) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let h = (v.len() - 1) as f64 * q.clamp(0.0, 1.0);
    let (lo, hi) = (h.floor() as usize, h.ceil() as usize);
    if lo == hi || v[lo] == v[hi] {
        return Some(v[lo]);
    }
    Some(v[lo] + (h - lo as f64) * (v[hi] - v[lo]))
}

/// The median (`quantile(values, 0.5)`).
pub fn median(values: &[f64]) -> Option<f64> {
    quantile(values, 0.5)
}

/// The largest value; `None` if empty.
pub fn max(values: &[f64]) -> Option<f64> {
    values.iter().copied().reduce(f64::max)
}

/// A least-squares line `log y = a + slope log x` with the 95% confidence interval of the slope.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fit {
    /// The fitted exponent: cost grows as `x^slope`.
    pub slope: f64,
    /// Lower end of the 95% interval (Student's t with `n - 2` degrees of freedom).
    pub low: f64,
    /// Upper end of the 95% interval.
    pub high: f64,
    /// Points fitted.
    pub n: usize,
}

/// Fits `log y` against `log x` over the points with both positive and finite; `None` with fewer
/// than three such points (no interval can be given) or if all `x` are equal.
pub fn loglog_fit(points: &[(f64, f64)]) -> Option<Fit> {
    let pts: Vec<(f64, f64)> = points
        .iter()
        .filter(|(x, y)| x.is_finite() && y.is_finite() && *x > 0.0 && *y > 0.0)
        .map(|(x, y)| (x.ln(), y.ln()))
        .collect();
    let n = pts.len();
    if n < 3 {
        return None;
    }
    let nf = n as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / nf;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / nf;
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    if sxx <= 0.0 {
        return None;
    }
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let slope = sxy / sxx;
    let a = my - slope * mx;
    let sse: f64 = pts.iter().map(|p| (p.1 - a - slope * p.0).powi(2)).sum();
    let se = (sse / (nf - 2.0) / sxx).sqrt();
    let half = t_975(n - 2) * se;
    Some(Fit {
        slope,
        low: slope - half,
        high: slope + half,
        n,
    })
}

/// The 0.975 quantile of Student's t with `df >= 1` degrees of freedom (table to 30, then the
/// Cornish-Fisher expansion, within 1e-3 of the exact value).
pub fn t_975(df: usize) -> f64 {
    const TABLE: [f64; 30] = [
        12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160,
        2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056,
        2.052, 2.048, 2.045, 2.042,
    ];
    match df {
        0 => f64::INFINITY,
        1..=30 => TABLE[df - 1],
        _ => {
            let z: f64 = 1.959_964;
            let d = df as f64;
            z + (z.powi(3) + z) / (4.0 * d)
                + (5.0 * z.powi(5) + 16.0 * z.powi(3) + 3.0 * z) / (96.0 * d * d)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn quantiles_interpolate_like_numpy() {
        let v = [3.0, 1.0, 2.0, 4.0];
        assert_eq!(median(&v), Some(2.5));
        assert_eq!(quantile(&v, 0.0), Some(1.0));
        assert_eq!(quantile(&v, 1.0), Some(4.0));
        // numpy.percentile([1, 2, 3, 4], 95) = 3.85
        assert_relative_eq!(quantile(&v, 0.95).unwrap_or(0.0), 3.85, epsilon = 1e-12);
        assert_eq!(median(&[]), None);
        assert_eq!(quantile(&[1.0, f64::INFINITY], 1.0), Some(f64::INFINITY));
        assert_eq!(quantile(&[1.0, 2.0, f64::INFINITY], 0.5), Some(2.0));
    }

    #[test]
    fn fit_recovers_a_power_law_and_its_interval_covers_it() {
        // y = 3 x^1.5 with multiplicative noise of a few percent.
        let noise = [1.02, 0.97, 1.01, 0.99, 1.03, 0.98, 1.0, 1.01];
        let pts: Vec<(f64, f64)> = (0..8)
            .map(|i| {
                let x = 10f64.powi(i);
                (x, 3.0 * x.powf(1.5) * noise[i as usize])
            })
            .collect();
        let f = loglog_fit(&pts).expect("eight points");
        assert!((f.slope - 1.5).abs() < 0.01, "{f:?}");
        assert!(f.low < 1.5 && 1.5 < f.high, "{f:?}");
        assert!(f.high - f.low < 0.02, "{f:?}");
        // Exact data: a zero-width interval.
        let exact: Vec<(f64, f64)> = (1..5).map(|i| (i as f64, (i as f64).powi(2))).collect();
        let f = loglog_fit(&exact).expect("four points");
        assert_relative_eq!(f.slope, 2.0, epsilon = 1e-12);
        assert_relative_eq!(f.high - f.low, 0.0, epsilon = 1e-9);
        assert!(loglog_fit(&exact[..2]).is_none());
    }

    #[test]
    fn t_quantiles_match_tables() {
        assert_eq!(t_975(1), 12.706);
        assert_eq!(t_975(10), 2.228);
        // t_{0.975}(60) = 2.000, t(120) = 1.980
        assert!((t_975(60) - 2.000).abs() < 2e-3);
        assert!((t_975(120) - 1.980).abs() < 2e-3);
    }
}
