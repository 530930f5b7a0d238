//! `steps.csv`: one row per LOB, the same columns for `run` and `replay`: `estimate_*` is
//! the reported estimate (run: the ellipse centre once bounded, else the point estimate;
//! replay: the point estimate), `ellipse_center_*` and `point_estimate_*` the two apart.

use super::model::RunReport;
use lob_scenario::GeoFrame;

/// The CSV text of every step.
pub fn steps_csv(r: &RunReport) -> Result<String, csv::Error> {
    let frame = GeoFrame::new(r.origin.latlon());
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([
        "index",
        "measurement",
        "time_s",
        "target",
        "x_m",
        "y_m",
        "lat_deg",
        "lon_deg",
        "heading_deg",
        "heading_azimuth_deg",
        "bearing_deg",
        "bearing_azimuth_deg",
        "true_bearing_deg",
        "epsilon_deg",
        "semi_major_m",
        "estimate_x_m",
        "estimate_y_m",
        "ellipse_center_x_m",
        "ellipse_center_y_m",
        "point_estimate_x_m",
        "point_estimate_y_m",
        "miss_distance_m",
        "bounded",
        "status",
        "warnings",
    ])?;
    let opt = |v: Option<f64>| v.map_or(String::new(), |x| format!("{x}"));
    for s in &r.steps {
        let ll = frame.to_latlon(s.position);
        w.write_record([
            s.index.to_string(),
            s.measurement.to_string(),
            format!("{}", s.time_s),
            (s.target + 1).to_string(),
            format!("{}", s.position[0]),
            format!("{}", s.position[1]),
            format!("{:.9}", ll.lat_deg),
            format!("{:.9}", ll.lon_deg),
            format!("{}", s.heading),
            format!("{:.6}", frame.local_bearing_to_azimuth_deg(ll, s.heading)),
            format!("{}", s.bearing),
            format!("{:.6}", frame.local_bearing_to_azimuth_deg(ll, s.bearing)),
            opt(s.true_bearing),
            format!("{}", s.epsilon_deg),
            opt(s.semi_major),
            opt(s.estimate.map(|e| e[0])),
            opt(s.estimate.map(|e| e[1])),
            opt(s.ellipse_center.map(|e| e[0])),
            opt(s.ellipse_center.map(|e| e[1])),
            opt(s.point_estimate.map(|e| e[0])),
            opt(s.point_estimate.map(|e| e[1])),
            opt(s.miss_distance),
            s.bounded.to_string(),
            s.status.clone(),
            s.warnings.join(";"),
        ])?;
    }
    let bytes = w.into_inner().map_err(|e| e.into_error())?;
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}
