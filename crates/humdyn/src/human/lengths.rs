//! The subject's own segment lengths, set in
//! [`HumanOptions::lengths`](super::HumanOptions::lengths): each one given
//! replaces the table value of [`table_lengths`](super::table_lengths).

use std::fmt;

/// Segment lengths of a subject, m; each `None` keeps the model's table
/// value ([`table_lengths`](super::table_lengths)). All are distances in the standing pose.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SegmentLengths {
    /// Hip joint centre to knee joint centre.
    pub thigh: Option<f64>,
    /// Knee joint centre to ankle joint centre.
    pub shank: Option<f64>,
    /// Heel to toe tip (the foot's long axis, parallel to the floor).
    pub foot: Option<f64>,
    /// Ankle joint centre above the sole (the floor when standing).
    pub ankle_height: Option<f64>,
    /// Between the two hip joint centres.
    pub hip_separation: Option<f64>,
    /// From the heel forward to the ankle joint centre, along the foot.
    pub heel_behind_ankle: Option<f64>,
    /// Mid-hip point (between the hip joint centres) up to C7 (de Leva's
    /// CERV, the top of the upper trunk).
    pub trunk: Option<f64>,
    /// Shoulder joint centre to elbow joint centre.
    pub upper_arm: Option<f64>,
    /// Elbow joint centre to wrist joint centre.
    pub forearm: Option<f64>,
}

impl SegmentLengths {
    /// The field names, in declaration order.
    pub const FIELDS: [&'static str; 9] = [
        "thigh",
        "shank",
        "foot",
        "ankle_height",
        "hip_separation",
        "heel_behind_ankle",
        "trunk",
        "upper_arm",
        "forearm",
    ];

    /// Each field's name and value, in declaration order.
    pub fn entries(&self) -> [(&'static str, Option<f64>); 9] {
        let v = [
            self.thigh,
            self.shank,
            self.foot,
            self.ankle_height,
            self.hip_separation,
            self.heel_behind_ankle,
            self.trunk,
            self.upper_arm,
            self.forearm,
        ];
        let mut out = [("", None); 9];
        for (k, o) in out.iter_mut().enumerate() {
            *o = (Self::FIELDS[k], v[k]);
        }
        out
    }

    /// The field named `name`, or `None` for an unknown name.
    pub fn field_mut(&mut self, name: &str) -> Option<&mut Option<f64>> {
        Some(match name {
            "thigh" => &mut self.thigh,
            "shank" => &mut self.shank,
            "foot" => &mut self.foot,
            "ankle_height" => &mut self.ankle_height,
            "hip_separation" => &mut self.hip_separation,
            "heel_behind_ankle" => &mut self.heel_behind_ankle,
            "trunk" => &mut self.trunk,
            "upper_arm" => &mut self.upper_arm,
            "forearm" => &mut self.forearm,
            _ => return None,
        })
    }

    /// Whether no length is given.
    pub fn is_empty(&self) -> bool {
        self.entries().iter().all(|(_, v)| v.is_none())
    }

    /// These lengths, with `other`'s where these have none.
    pub fn or(self, other: SegmentLengths) -> SegmentLengths {
        let mut out = self;
        for (name, v) in other.entries() {
            if let Some(f) = out.field_mut(name)
                && f.is_none()
            {
                *f = v;
            }
        }
        out
    }
}

impl fmt::Display for SegmentLengths {
    /// `thigh 0.4541 m, shank 0.4251 m, ...` (given fields only; `none`).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let given: Vec<String> =
            self.entries().iter().filter_map(|(n, v)| v.map(|v| format!("{n} {v:.4} m"))).collect();
        if given.is_empty() { write!(f, "none") } else { write!(f, "{}", given.join(", ")) }
    }
}
