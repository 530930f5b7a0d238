//! `track.gpx`: the flown (or recorded) path as a GPX 1.1 track, one `trkpt` per
//! measurement position with elevation (home altitude above mean sea level + the flight
//! altitude) and UTC time, and one waypoint per final target estimate. Valid against the
//! GPX 1.1 schema (`tests/schemas/gpx-1.1.xsd`). A mission without `[vehicle] start_time`
//! counts its times from the nominal start 2000-01-01T00:00:00Z (said in the metadata); a
//! report with a time no UTC time stamp can hold has no times at all (said there too).

use super::model::RunReport;
use super::xml::escape as esc;
use lob_scenario::GeoFrame;
use std::fmt::Write;

/// The GPX document.
pub fn track(r: &RunReport) -> String {
    let frame = GeoFrame::new(r.origin.latlon());
    // Every time, or none (said in the metadata): never a made-up one.
    let writable = r.times_writable();
    let time = |t: f64| {
        lob_scenario::time::format_utc(r.unix_time_or_nominal(t))
            .filter(|_| writable)
            .map_or_else(String::new, |t| format!("<time>{t}</time>"))
    };
    let mut o = String::from(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<gpx version=\"1.1\" creator=\"lob-cli\" xmlns=\"http://www.topografix.com/GPX/1/1\">\n",
    );
    let note = if let Some(why) = r.unwritable_times_note() {
        why
    } else if r.start_unix_s.is_some() {
        "times UTC".to_string()
    } else if r.is_replay() {
        "the log's times are relative: counted from the nominal start 2000-01-01T00:00:00Z"
            .to_string()
    } else {
        "times counted from the nominal start 2000-01-01T00:00:00Z (no [vehicle] start_time)"
            .to_string()
    };
    let _ = writeln!(
        o,
        "  <metadata><name>{}</name><desc>{}</desc>{}</metadata>",
        esc(&r.scenario),
        esc(&format!(
            "lob {}: {} LOBs; elevation = home {} m AMSL + flight altitude; {note}",
            if r.is_replay() { "replay" } else { "mission" },
            r.steps.len(),
            r.vehicle.home_altitude_amsl_m
        )),
        time(r.steps.first().map_or(0.0, |s| s.time_s))
    );
    for t in &r.targets {
        if let Some(e) = t.estimate {
            let ll = frame.to_latlon(e);
            let _ = writeln!(
                o,
                "  <wpt lat=\"{:.9}\" lon=\"{:.9}\"><name>{} estimate</name><desc>target {}: semi-major {} m</desc><type>estimate</type></wpt>",
                ll.lat_deg,
                ll.lon_deg,
                esc(&t.name),
                t.target + 1,
                t.semi_major.map_or_else(|| "-".to_string(), |a| format!("{a:.2}"))
            );
        }
    }
    let _ = writeln!(
        o,
        "  <trk><name>{}</name><type>{}</type><trkseg>",
        esc(&r.scenario),
        if r.is_replay() { "recorded" } else { "flown" }
    );
    let mut last = None;
    for s in &r.steps {
        if last == Some(s.measurement) {
            continue;
        }
        last = Some(s.measurement);
        let ll = frame.to_latlon(s.position);
        let ele = r.vehicle.home_altitude_amsl_m + s.altitude_m.unwrap_or(r.altitude_m);
        let _ = writeln!(
            o,
            "    <trkpt lat=\"{:.9}\" lon=\"{:.9}\"><ele>{ele:.2}</ele>{}</trkpt>",
            ll.lat_deg,
            ll.lon_deg,
            time(s.time_s)
        );
    }
    o.push_str("  </trkseg></trk>\n</gpx>\n");
    o
}
