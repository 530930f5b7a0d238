//! The uncertainty of the acquired estimates that the keep-out margin is widened by
//! (SPEC §5.6): the largest CRLB 1σ semi-major of the acquired tracks.

use super::Track;

/// The largest CRLB 1σ semi-major (m) over the acquired tracks (SPEC §5.6), 0 when no
/// acquired track has a CRLB. The guidance step (`plan::Guide::planning_zones`) and the
/// live loop feed it to the keep-out margin.
///
/// ```
/// use lob_core::geometry::SearchArea;
/// use lob_core::frame::Point;
/// use lob_core::track::{largest_acquired_crlb_semi_major_m, Track, TrackConfig};
///
/// let area = SearchArea::square(Point::zeros(), 1000.0);
/// let t: Track<32, 16> = Track::new(&area, TrackConfig::default())?;
/// assert_eq!(largest_acquired_crlb_semi_major_m([&t]), 0.0);
/// # Ok::<(), lob_core::track::TrackError>(())
/// ```
#[must_use]
pub fn largest_acquired_crlb_semi_major_m<'a, const N: usize, const L: usize>(
    tracks: impl IntoIterator<Item = &'a Track<N, L>>,
) -> f64 {
    let mut largest_m: f64 = 0.0;
    for t in tracks.into_iter().filter(|t| t.is_acquired()) {
        if let Some(j) = t.crlb() {
            largest_m = largest_m.max(j.semi_major_m());
        }
    }
    largest_m
}
