//! [`Scenario`] → the core's [`MissionConfig`] (the one place where the file format meets
//! `lob_core::sim::config`; see `docs/mission-api.md`).

use crate::model::*;
use lob_core::frame::Point;
use lob_core::sim::config::{
    AgentConfig, BaselinePath, CircleZone, FlightPath, MissionConfig, PlannerConfig, Polygon,
    SearchAreaConfig, SensorConfig, StopConfig, TargetConfig, ZoneConfig, MAX_CIRCLES,
    MAX_POLYGONS, MAX_POLYGON_VERTICES, MAX_TARGETS,
};

/// A resolved scenario that does not fit the core's fixed capacities.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CapacityError {
    /// Too many of something.
    #[error("too many {what}: {count} (the core holds at most {max})")]
    TooMany {
        /// What overflowed.
        what: &'static str,
        /// How many were given.
        count: usize,
        /// The capacity.
        max: usize,
    },
}

fn p(xy: Xy) -> Point {
    Point::new(xy[0], xy[1])
}

fn polygon(vertices: &[Xy], what: &'static str) -> Result<Polygon, CapacityError> {
    let mut out = Polygon::new();
    for v in vertices {
        out.push(p(*v)).map_err(|_| CapacityError::TooMany {
            what,
            count: vertices.len(),
            max: MAX_POLYGON_VERTICES,
        })?;
    }
    Ok(out)
}

impl Scenario {
    /// The mission configuration the core runs. With `forced = Some(p)` (the CLI's
    /// `--preset`), the preset replaces the scenario's and its algorithm overrides are
    /// dropped ([`MissionConfig::with_forced_preset`]).
    pub fn mission_config(&self, forced: Option<Preset>) -> Result<MissionConfig, CapacityError> {
        let mut targets = heapless::Vec::new();
        for t in &self.targets {
            targets
                .push(TargetConfig {
                    position: p(t.position),
                })
                .map_err(|_| CapacityError::TooMany {
                    what: "targets",
                    count: self.targets.len(),
                    max: MAX_TARGETS,
                })?;
        }
        let mut obstacles = heapless::Vec::new();
        let mut polygon_obstacles = heapless::Vec::new();
        let circles = self
            .zones
            .iter()
            .filter(|z| matches!(z, Zone::Circle { .. }))
            .count();
        let polygons = self.zones.len() - circles;
        for z in &self.zones {
            match z {
                Zone::Circle {
                    center, radius_m, ..
                } => obstacles
                    .push(CircleZone {
                        center: p(*center),
                        radius_m: *radius_m,
                    })
                    .map_err(|_| CapacityError::TooMany {
                        what: "circular zones",
                        count: circles,
                        max: MAX_CIRCLES,
                    })?,
                Zone::Polygon { vertices, .. } => polygon_obstacles
                    .push(polygon(vertices, "polygon zone vertices")?)
                    .map_err(|_| CapacityError::TooMany {
                        what: "polygonal zones",
                        count: polygons,
                        max: MAX_POLYGONS,
                    })?,
            }
        }
        let fence = match &self.fence {
            Some(v) => Some(polygon(v, "fence vertices")?),
            None => None,
        };
        let pl = &self.planner;
        let path = match pl.path {
            PathKind::Optimized => FlightPath::Optimized,
            PathKind::Straight => FlightPath::Baseline(BaselinePath::Straight),
            PathKind::Circle { center, .. } => FlightPath::Baseline(BaselinePath::Circle {
                center: center.map(p),
            }),
            PathKind::Spiral {
                center,
                shrink_per_turn_m,
            } => FlightPath::Baseline(BaselinePath::Spiral {
                center: center.map(p),
                shrink_per_turn_m,
            }),
        };
        let planner = PlannerConfig {
            preset: pl.preset,
            cost: pl.cost,
            cost_ellipse: pl.ellipse,
            samples: pl.samples.map(|k| k.min(u32::from(u16::MAX)) as u16),
            horizon: pl.horizon.map(|h| h.min(u32::from(u8::MAX)) as u8),
            thesis_filter: pl.thesis_filter,
            estimator: pl.estimator,
            guidance: pl.guidance,
            keep_out_margin: pl.keep_out_margin,
            keep_out: pl.keep_out,
            min_range_m: pl.min_range_m,
            wind: pl.wind,
            acquisition: pl.acquisition,
            ..PlannerConfig::default()
        };
        let zones = ZoneConfig {
            keep_out_radius_m: (pl.keep_out_radius_m > 0.0).then_some(pl.keep_out_radius_m),
            obstacles,
            polygon_obstacles,
            fence,
        };
        let multi_target = pl.strategy;
        let orbit_radius_m = match pl.path {
            PathKind::Circle { radius_m, .. } => radius_m,
            _ => None,
        };
        let s = &self.sensor;
        let config = MissionConfig {
            agent: AgentConfig {
                start: p(self.agent.start),
                initial_heading_deg: self.agent.heading_deg,
                speed_mps: self.agent.speed_mps,
                dt_s: self.agent.dt_s,
                max_turn_rate_deg_s: self.agent.max_turn_rate_deg_s,
                motion: self.agent.motion,
                second_fix: self.agent.second_fix.map(p),
                heading_lag_s: self.vehicle.heading_lag_s,
            },
            sensor: SensorConfig {
                epsilon_deg: s.epsilon_deg,
                sigma_deg: s.sigma_deg,
                noise: s.noise,
                bias_deg: s.bias_deg,
                outlier_rate: s.outlier_rate,
                // The magnitude only matters with outliers; 0 keeps the config canonical.
                outlier_magnitude_deg: if s.outlier_rate > 0.0 {
                    s.outlier_magnitude_deg
                } else {
                    0.0
                },
                position_sigma_m: s.position_sigma_m,
            },
            targets,
            planner,
            zones,
            multi_target,
            path,
            orbit_radius_m,
            stop: StopConfig {
                goal_semi_major_m: self.goal.semi_major_m,
                ellipse_method: self.goal.ellipse,
                max_measurements: self.goal.max_measurements,
                max_time_s: self.goal.max_time_s,
                policy: self.integrity,
            },
            search_area: match &self.search_area {
                SearchArea::Square {
                    center,
                    half_side_m,
                } => SearchAreaConfig {
                    center: center.map(p),
                    half_side_m: *half_side_m,
                    polygon: None,
                },
                SearchArea::Polygon { vertices } => SearchAreaConfig {
                    polygon: Some(polygon(vertices, "search-area vertices")?),
                    ..SearchAreaConfig::default()
                },
            },
            environment: self.environment,
        };
        Ok(match forced {
            Some(f) => config.with_forced_preset(f),
            None => config,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn load(name: &str) -> Scenario {
        let path = format!("{}/../../scenarios/{name}.toml", env!("CARGO_MANIFEST_DIR"));
        crate::load(std::path::Path::new(&path)).unwrap()
    }

    /// Every `thesis-*` reference file resolves to the core builder of the same scenario
    /// (SPEC §8), up to the planner overrides it spells out and its measurement limit.
    #[test]
    fn reference_files_are_the_core_builders() {
        type Builder = fn(Preset) -> MissionConfig;
        let builders: [(&str, Builder); 5] = [
            ("thesis-single", MissionConfig::thesis_single),
            ("thesis-sample", MissionConfig::thesis_sample),
            ("thesis-multi", MissionConfig::thesis_multi),
            ("thesis-nofly", MissionConfig::thesis_nofly),
            ("thesis-obstacles", MissionConfig::thesis_obstacles),
        ];
        for (name, builder) in builders {
            let c = load(name).mission_config(None).unwrap();
            let mut expected = builder(c.planner.preset);
            expected.planner = c.planner;
            expected.stop.max_measurements = c.stop.max_measurements;
            assert_eq!(c, expected, "{name}");
        }
    }

    #[test]
    fn thesis_single_file_is_the_core_thesis_single() {
        let c = load("thesis-single").mission_config(None).unwrap();
        let mut expected = MissionConfig::thesis_single(Preset::Thesis);
        expected.planner.cost = Some(CostKind::SemiMajor);
        expected.planner.cost_ellipse = Some(EllipseMethod::Vertex);
        expected.stop.max_measurements = 300;
        assert_eq!(c, expected);
    }

    /// `--preset` never drops a scenario property: `paths-circle` keeps its orbit radius.
    #[test]
    fn forced_preset_keeps_the_orbit_radius() {
        let s = load("paths-circle");
        let own = s.mission_config(None).unwrap();
        assert!(own.orbit_radius_m.is_some());
        for preset in [Preset::Thesis, Preset::Default] {
            let forced = s.mission_config(Some(preset)).unwrap();
            assert_eq!(forced.orbit_radius_m, own.orbit_radius_m);
            assert_eq!(forced.path, own.path);
            assert_eq!(forced.zones, own.zones);
        }
    }

    #[test]
    fn forced_preset_replaces_the_scenario_preset() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenarios/thesis-obstacles.toml"
        );
        let s = crate::load(std::path::Path::new(path)).unwrap();
        let c = s.mission_config(Some(Preset::Default)).unwrap();
        assert_eq!(c.planner.preset, Preset::Default);
        assert_eq!(c.planner.cost, None);
        assert_eq!(c.zones.obstacles.len(), 3);
        assert_eq!(c.zones.keep_out_radius_m, Some(300.0));
    }

    /// `[sensor] position_sigma_m` reaches the simulator (simulated GPS error, SPEC §6).
    #[test]
    fn position_sigma_reaches_the_simulator() {
        let base = "[agent]\nstart = [-2000.0, -2000.0]\n[[targets]]\nxy = [0.0, 0.0]\n";
        let ok = format!("{base}[sensor]\nposition_sigma_m = 2.5\n");
        let c = crate::parse_str("gps.toml", &ok)
            .unwrap()
            .mission_config(None)
            .unwrap();
        assert_eq!(c.sensor.position_sigma_m, 2.5);
        let bad = format!("{base}[sensor]\nposition_sigma_m = -1.0\n");
        let e = crate::parse_str("gps.toml", &bad).unwrap_err().to_string();
        assert!(e.contains("position_sigma_m"), "{e}");
    }
}
