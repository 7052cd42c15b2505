//! Marker trajectories: named points over time in a laboratory frame, as
//! a motion-capture file (TRC) gives them, with missing samples.

use nalgebra::Vector3;

/// Marker trajectories in metres: `frames[f][m]` is marker `m` at frame
/// `f`, in the laboratory frame the data came in; all three coordinates
/// NaN where the marker is missing.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Markers {
    /// Marker names, in file order.
    pub names: Vec<String>,
    /// Frame times, s (one per frame).
    pub times: Vec<f64>,
    /// Positions, m: one row per frame, one point per marker.
    pub frames: Vec<Vec<Vector3<f64>>>,
}

impl Markers {
    /// Number of frames.
    pub fn nframes(&self) -> usize {
        self.frames.len()
    }

    /// The index of a marker (exact name).
    pub fn index(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// Marker `m` at frame `f` when it is present there (finite).
    pub fn at(&self, f: usize, m: usize) -> Option<Vector3<f64>> {
        self.frames.get(f)?.get(m).copied().filter(|p| p.iter().all(|v| v.is_finite()))
    }

    /// A marker's trajectory (one position per frame, m; NaN where
    /// missing), or `None` for an unknown name.
    pub fn trajectory(&self, name: &str) -> Option<Vec<Vector3<f64>>> {
        let m = self.index(name)?;
        Some(self.frames.iter().map(|f| f.get(m).copied().unwrap_or(Vector3::repeat(f64::NAN))).collect())
    }

    /// A marker's mean position over the frames where it is present (m):
    /// its place in a static trial. `None` for an unknown name or a marker
    /// missing in every frame.
    pub fn mean_position(&self, name: &str) -> Option<Vector3<f64>> {
        let (sum, n) = self
            .trajectory(name)?
            .into_iter()
            .filter(|p| p.iter().all(|v| v.is_finite()))
            .fold((Vector3::zeros(), 0usize), |(s, n), p| (s + p, n + 1));
        (n > 0).then(|| sum / n as f64)
    }
}
