//! How well one curve follows another: Pearson's r, the RMS difference (in
//! the curves' unit and as % of the reference's range), and the ratio of
//! the peak-to-peak ranges.

/// The agreement of `ours` with `theirs` (the reference).
#[derive(Clone, Copy, Debug)]
pub struct Agreement {
    /// Pearson's correlation.
    pub r: f64,
    /// RMS difference, in the curves' unit.
    pub rms: f64,
    /// RMS difference as % of the reference's range.
    pub rms_percent_of_range: f64,
    /// Our peak-to-peak range over the reference's.
    pub p2p_ratio: f64,
}

/// The agreement of `ours` with `theirs`, sample by sample.
pub fn agreement(ours: &[f64], theirs: &[f64]) -> Agreement {
    let n = ours.len() as f64;
    let (ma, mb) = (ours.iter().sum::<f64>() / n, theirs.iter().sum::<f64>() / n);
    let (mut sab, mut saa, mut sbb, mut se) = (0.0, 0.0, 0.0, 0.0);
    for (a, b) in ours.iter().zip(theirs) {
        sab += (a - ma) * (b - mb);
        saa += (a - ma) * (a - ma);
        sbb += (b - mb) * (b - mb);
        se += (a - b) * (a - b);
    }
    let range = |x: &[f64]| x.iter().copied().fold(f64::MIN, f64::max) - x.iter().copied().fold(f64::MAX, f64::min);
    let rms = (se / n).sqrt();
    Agreement {
        r: sab / (saa * sbb).sqrt(),
        rms,
        rms_percent_of_range: 100.0 * rms / range(theirs),
        p2p_ratio: range(ours) / range(theirs),
    }
}
