//! Two ways to measure a subject's [`SegmentLengths`](super::SegmentLengths)
//! (set in [`HumanOptions::lengths`](super::HumanOptions::lengths)): from a
//! scaled OpenSim model ([`lengths_from_osim`]) and from a marker trial
//! ([`lengths_from_markers`]).
//!
//! A foot placed 2 cm away from where the force plate saw it changes the
//! ankle moment by the vertical force times 2 cm — more than ten newton-metres
//! in stance —, so the model's joint centres should be the subject's, not
//! the tables'.
//!
//! ```
//! use humdyn::human::{human, HumanOptions, SegmentLengths, Sex};
//! let mut o = HumanOptions::new(1.80, 72.6, Sex::Male);
//! // e.g. from `lengths_from_osim(&humdyn::io::osim::parse_file(path)?.model)?.0`
//! o.lengths = SegmentLengths { thigh: Some(0.454), shank: Some(0.425), foot: Some(0.288), ..Default::default() };
//! assert!(human(&o).is_ok());
//! ```
//!
//! **From an OpenSim model** (the gait models' names: `pelvis`, `femur_r/l`,
//! `tibia_r/l`, `talus_r/l`, `calcn_r/l`, `toes_r/l`, `torso`, and
//! `humerus`, `ulna` or `radius`, `hand` for arms): each joint centre is
//! the origin of its child body's frame (the joint's child frame) at q = 0 —
//! for the knee, the custom joint's spline translation at knee angle 0. The
//! foot runs from the heel marker to the toe-tip marker when the foot
//! carries them (else from the calcaneus origin, with the toe tip estimated
//! from the metatarsophalangeal joint at 72 % of the foot); the ankle height
//! is the ankle centre above the ground in the model's default pose when
//! that pose stands the foot on the ground (its lowest point within 5 cm of
//! it), else above the foot's lowest point. Left and right are averaged.
//!
//! **From markers** (names matched without regard to case or punctuation,
//! `R.ASIS` = `RASI` = `asis_r`): per frame, then averaged over the frames
//! where the markers are present (in a static trial these are the distances
//! between the mean marker positions):
//!
//! - hip joint centres from both ASIS and the sacrum (or the two PSIS) by
//!   Harrington et al. (2007, J. Biomech. 40:595–602), the regression on
//!   pelvic width PW (ASIS–ASIS) and depth PD (mid-ASIS to sacrum): from the
//!   mid-ASIS point, −0.24 PD − 9.9 mm forward, −0.30 PW − 10.9 mm up,
//!   ±(0.33 PW + 7.3 mm) lateral, in the pelvis frame (ISB: z from left to
//!   right ASIS, x forward in the ASIS–sacrum plane); or by Bell et al.
//!   (1990, J. Biomech. 23:617–621: −0.19 PW, −0.30 PW, ±0.36 PW) on request
//!   or when no sacral marker is there (then the pelvis frame takes the
//!   laboratory's vertical);
//! - knee centre: the mid-point of the lateral and medial knee markers; in
//!   a movement trial without both, the functional flexion axis (SARA,
//!   Ehrig et al. 2007) of the thigh and shank marker clusters (three or
//!   more markers each), the centre being the point of the axis nearest the
//!   hip centre, when the knee turns enough (11° RMS; walking does) and
//!   like a hinge; else the lateral marker alone (the lengths come out a
//!   few millimetres long);
//! - ankle centre likewise from the malleoli, or the functional axis of the
//!   shank and foot clusters (the centre nearest the knee centre) — which
//!   walking does not give: its ankle turns too little (the shared trial:
//!   0.008 where 0.02 is needed; forced, the axis put the ankle 19 mm low);
//! - foot from the heel to the toe-tip marker; a Plug-in Gait `RTOE`
//!   (second metatarsal head) is taken at 70 % of the foot from the heel,
//!   where humdyn's own model puts it; the heel's distance behind the ankle
//!   along the heel–toe line;
//! - ankle height (static trials only): the ankle centre's height above the
//!   laboratory's floor (vertical coordinate 0), when the foot markers show
//!   the floor there;
//! - trunk: the height of a C7 marker above the mid-hip point;
//! - upper arm: the shoulder centre 17 % of the acromion–elbow distance
//!   below the acromion marker (Rab, Petuskey & Bagley 2002, Gait Posture
//!   15:113–119) to the elbow centre (epicondyle markers' mid-point, or the
//!   lateral one); forearm: elbow centre to the wrist markers' mid-point.
//!
//! Marker centres sit a marker radius (5–10 mm) outside the skin or shoe:
//! foot lengths from markers include it at both ends, and in shoes the foot
//! is the shoe. In a movement trial only distances between points of one
//! rigid segment are meaningful, and the notes give their spread.

//!
//! - `osim`: the lengths of an OpenSim gait model;
//! - `markers`: the lengths of a marker trial;
//! - `functional`: functional joint axes of marker clusters (SARA);
//! - `names`: landmarks and the marker names they go by;
//! - `stats`: means and spreads of measured lengths, in the notes' words;
//! - `compare`: given lengths beside the tables'.

mod compare;
mod error;
mod functional;
mod markers;
mod names;
mod osim;
mod stats;

pub use compare::compare_with_tables;
pub use error::ScalingError;
pub use markers::{HipRegression, lengths_from_markers, lengths_from_markers_with};
pub use osim::lengths_from_osim;
