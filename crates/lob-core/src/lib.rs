//! # lob-core
//!
//! Emitter localization from lines of bearing (LOBs) and the planner that flies the
//! sensor. `no_std` by default-capable: build with `--no-default-features --features libm`
//! for a microcontroller. No allocation on the hot path: regions are fixed-capacity and
//! every overflow is a [`Result`].
//!
//! Conventions (SPEC §2): local frame in metres, x = east, y = north; bearings and
//! headings are *math* angles (counter-clockwise from +x, radians). Real direction finders
//! report *azimuth* (clockwise from north, degrees); convert with [`angle::Azimuth`].
//!
//! ```
//! use lob_core::prelude::*;
//!
//! let eps = HalfWidth::from_deg(3.0).unwrap();
//! let mut region: ConvexRegion<64> =
//!     ConvexRegion::from_search_area(&SearchArea::square(Point::new(0.0, 0.0), 5_000.0)).unwrap();
//! // Two LOBs toward an emitter at (0, 0).
//! region.add_lob(&Lob::new(Point::new(-1000.0, -1000.0), Angle::from_deg(45.0), eps).unwrap()).unwrap();
//! region.add_lob(&Lob::new(Point::new(1000.0, -1000.0), Angle::from_deg(135.0), eps).unwrap()).unwrap();
//! assert!(region.contains(Point::new(0.0, 0.0)));
//! assert!(region.is_bounded());
//! ```
#![cfg_attr(not(feature = "std"), no_std)]
#![cfg_attr(docsrs, feature(doc_cfg))]

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!("lob-core needs either the `std` or the `libm` feature for float maths");

#[cfg(feature = "alloc")]
extern crate alloc;

pub mod angle;
pub mod calibration;
pub mod crlb;
pub mod ellipse;
pub mod estimate;
pub mod frame;
#[cfg(feature = "geodesy")]
pub mod geodesy;
pub mod geometry;
pub mod integrity;
pub mod kinematics;
pub mod lob;
pub mod math;
pub mod plan;
#[cfg(feature = "alloc")]
pub mod reference;
#[cfg(feature = "sim")]
pub mod sim;
pub mod track;
pub mod vocabulary;

/// `docs/mission-api.md`, whose Rust blocks run as doctests (the guidance step's example).
#[cfg(doctest)]
#[doc = include_str!("../../../docs/mission-api.md")]
pub struct MissionApiDoc;

/// The types most users need, in one import.
pub mod prelude {
    pub use crate::angle::{Angle, Azimuth, HalfWidth};
    pub use crate::ellipse::{ellipse_of, Ellipse, EllipseError, EllipseMethod};
    pub use crate::frame::Point;
    pub use crate::geometry::{
        ClipOutcome, ConvexRegion, GeometryError, HalfPlane, SearchArea, Wedge,
    };
    pub use crate::integrity::{AddReport, ConsistentRegion, IntegrityError, Policy};
    pub use crate::lob::{InputError, Lob};
    pub use crate::track::{LobFate, LobOutcome, Observation, Track, TrackConfig};
}
