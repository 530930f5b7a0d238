//! `[environment]`: the wind the simulated vehicle flies in (SPEC §5 item 6b). Every key
//! defaults to 0 (still air).

use super::Resolver;
use crate::model::Environment;
use crate::schema::EnvironmentFile;

/// The largest `[vehicle] heading_lag_s`, s.
pub(super) const MAX_HEADING_LAG_S: f64 = 60.0;

/// The largest `[environment] gust_time_constant_s`, s.
const MAX_GUST_TIME_CONSTANT_S: f64 = 3600.0;

impl Resolver<'_> {
    /// `[environment]`; the wind and the gust must stay below the vehicle's speed
    /// `speed_mps` (`None` when `[agent]` had a problem: then only the signs are checked).
    pub(super) fn environment(
        &mut self,
        e: Option<&EnvironmentFile>,
        speed_mps: Option<f64>,
    ) -> Environment {
        let none = EnvironmentFile::default();
        let e = e.unwrap_or(&none);
        let below = speed_mps.unwrap_or(f64::INFINITY);
        let rule = match speed_mps {
            Some(v) => format!("must be ≥ 0 and below the agent's speed_mps ({v} m/s)"),
            None => "must be ≥ 0".to_string(),
        };
        let wind_speed_mps = self.num(
            &e.wind_speed_mps,
            0.0,
            "wind_speed_mps",
            |w| (0.0..below).contains(&w),
            &rule,
        );
        let wind_from_deg = self.num(
            &e.wind_from_deg,
            0.0,
            "wind_from_deg",
            |a| (-360.0..=360.0).contains(&a),
            "must be an azimuth in [-360, 360] degrees (clockwise from north)",
        );
        let gust_sigma_mps = self.num(
            &e.gust_sigma_mps,
            0.0,
            "gust_sigma_mps",
            |s| (0.0..below).contains(&s),
            &rule,
        );
        let gust_time_constant_s = self.num(
            &e.gust_time_constant_s,
            0.0,
            "gust_time_constant_s",
            |t| (0.0..=MAX_GUST_TIME_CONSTANT_S).contains(&t),
            "must be in [0, 3600] s",
        );
        if gust_sigma_mps > 0.0 && gust_time_constant_s == 0.0 {
            if let Some(s) = &e.gust_sigma_mps {
                self.problem(
                    s.span(),
                    "a gust (`gust_sigma_mps` > 0) needs `gust_time_constant_s` > 0",
                    "gust without a time constant",
                );
            }
        }
        Environment {
            wind_speed_mps,
            wind_from_deg,
            gust_sigma_mps,
            gust_time_constant_s,
        }
    }
}

#[cfg(test)]
mod tests {
    fn parse(extra: &str) -> Result<crate::Scenario, String> {
        let text =
            format!("[agent]\nstart = [-2000.0, -2000.0]\n[[targets]]\nxy = [0.0, 0.0]\n{extra}");
        crate::parse_str("wind.toml", &text).map_err(|e| format!("{e:?}"))
    }

    #[test]
    fn the_keys_reach_the_mission_and_default_to_still_air() {
        let s = parse("").unwrap();
        assert_eq!(s.environment, crate::Environment::default());
        assert_eq!(s.vehicle.heading_lag_s, 0.0);
        let s = parse(
            "[environment]\nwind_speed_mps = 8.0\nwind_from_deg = 270.0\n\
             gust_sigma_mps = 1.5\ngust_time_constant_s = 30.0\n\
             [vehicle]\nheading_lag_s = 1.0\n[planner]\nwind = \"known\"\n",
        )
        .unwrap();
        let c = s.mission_config(None).unwrap();
        assert_eq!(c.environment.wind_speed_mps, 8.0);
        assert_eq!(c.environment.wind_from_deg, 270.0);
        assert_eq!(c.environment.gust_sigma_mps, 1.5);
        assert_eq!(c.environment.gust_time_constant_s, 30.0);
        assert_eq!(c.agent.heading_lag_s, 1.0);
        assert_eq!(c.planner.wind, lob_core::plan::WindMode::Known);
        // Written back and read again, the scenario is the same.
        assert_eq!(s.checked().unwrap(), s);
    }

    #[test]
    fn out_of_range_values_are_errors_at_their_line_and_column() {
        for (extra, key, line) in [
            (
                "[environment]\nwind_speed_mps = 16.0\n",
                "wind_speed_mps",
                6,
            ),
            (
                "[environment]\nwind_speed_mps = -1.0\n",
                "wind_speed_mps",
                6,
            ),
            ("[environment]\nwind_from_deg = 400.0\n", "wind_from_deg", 6),
            (
                "[environment]\ngust_sigma_mps = 1.0\n",
                "gust_time_constant_s",
                6,
            ),
            ("[vehicle]\nheading_lag_s = -0.5\n", "heading_lag_s", 6),
            ("[planner]\nwind = \"guessed\"\n", "wind", 6),
        ] {
            let e = parse(extra).unwrap_err();
            assert!(e.contains(key), "{extra}: {e}");
            assert!(e.contains(&format!("line: {line}")), "{extra}: {e}");
        }
    }
}
