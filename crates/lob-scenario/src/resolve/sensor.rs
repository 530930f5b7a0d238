//! `[sensor]` and `[sensor.noise]`: the wedge half-width ε, the simulated noise, bias and
//! outliers, and the sensor's position error.

use super::Resolver;
use crate::defaults as d;
use crate::model::{NoiseModel, Sensor};
use crate::schema::{NoiseFile, SensorFile};
use toml::Spanned;

impl Resolver<'_> {
    /// `[sensor]`: the sensor (`None` after a problem) and its ε (the default after a
    /// problem), which `[integrity]` is checked against.
    pub(super) fn sensor(&mut self, s: SensorFile) -> (Option<Sensor>, f64) {
        let epsilon_deg = self.num(
            &s.epsilon_deg,
            d::EPSILON_DEG,
            "epsilon_deg",
            |v| v > 0.0 && v < 90.0,
            "must satisfy 0 < ε < 90",
        );
        let noise = match &s.noise {
            None => Some(NoiseModel::Uniform {
                low_deg: d::NOISE_LOW_DEG,
                high_deg: d::NOISE_HIGH_DEG,
            }),
            Some(n) => self.noise(n),
        };
        let bias_deg = self.offset_deg(&s.bias_deg, d::BIAS_DEG, "bias_deg");
        let outlier_rate = self.num(
            &s.outlier_rate,
            d::OUTLIER_RATE,
            "outlier_rate",
            |v| (0.0..=1.0).contains(&v),
            "must be in [0, 1]",
        );
        let outlier_magnitude_deg = self.num(
            &s.outlier_magnitude_deg,
            d::OUTLIER_MAGNITUDE_DEG,
            "outlier_magnitude_deg",
            |v| (0.0..180.0).contains(&v),
            "must be in [0, 180)",
        );
        let position_sigma_m = self.num(
            &s.position_sigma_m,
            0.0,
            "position_sigma_m",
            |v| (0.0..=1000.0).contains(&v),
            "must be in [0, 1000] m",
        );
        let sigma_deg = s.sigma_deg.as_ref().map(|_| {
            self.num(
                &s.sigma_deg,
                1.0,
                "sigma_deg",
                |v| v > 0.0 && v < 90.0,
                "must be in (0, 90)",
            )
        });
        let sensor = noise.map(|noise| Sensor {
            epsilon_deg,
            noise,
            bias_deg,
            outlier_rate,
            outlier_magnitude_deg,
            sigma_deg,
            position_sigma_m,
        });
        (sensor, epsilon_deg)
    }

    /// `[sensor.noise]`: `kind` and the keys that apply to it.
    pub(super) fn noise(&mut self, n: &Spanned<NoiseFile>) -> Option<NoiseModel> {
        let span = n.span();
        let f = n.get_ref();
        let kind = f.kind.get_ref().as_str();
        let allowed: &[&str] = match kind {
            "none" => &[],
            "uniform" => &["low_deg", "high_deg"],
            "gaussian" => &["sigma_deg"],
            "truncated_gaussian" => &["sigma_deg", "k"],
            other => {
                self.problem(f.kind.span(), format!("noise `kind` = \"{other}\" is not one of `none`, `uniform`, `gaussian`, `truncated_gaussian`"), "unknown noise kind");
                return None;
            }
        };
        let given: [(&str, &Option<Spanned<f64>>); 4] = [
            ("low_deg", &f.low_deg),
            ("high_deg", &f.high_deg),
            ("sigma_deg", &f.sigma_deg),
            ("k", &f.k),
        ];
        for (key, v) in given {
            if let Some(v) = v {
                if !allowed.contains(&key) {
                    self.problem(
                        v.span(),
                        format!("`{key}` does not apply to `{kind}` noise"),
                        "not used by this noise kind",
                    );
                }
            }
        }
        let sigma = |r: &mut Self| {
            if f.sigma_deg.is_none() {
                r.problem(
                    span.clone(),
                    format!("`{kind}` noise needs `sigma_deg`"),
                    "missing sigma_deg",
                );
            }
            r.num(&f.sigma_deg, 1.0, "sigma_deg", |v| v > 0.0, "must be > 0")
        };
        match kind {
            "none" => Some(NoiseModel::None),
            "uniform" => {
                let low = self.offset_deg(&f.low_deg, d::NOISE_LOW_DEG, "low_deg");
                let high = self.offset_deg(&f.high_deg, d::NOISE_HIGH_DEG, "high_deg");
                if !(low < high) {
                    self.problem(
                        span,
                        format!("uniform noise needs low_deg < high_deg, got [{low}, {high})"),
                        "empty interval",
                    );
                    return None;
                }
                Some(NoiseModel::Uniform {
                    low_deg: low,
                    high_deg: high,
                })
            }
            "gaussian" => Some(NoiseModel::Gaussian {
                sigma_deg: sigma(self),
            }),
            _ => {
                let s = sigma(self);
                let k = self.num(&f.k, d::NOISE_TRUNCATION_K, "k", |v| v > 0.0, "must be > 0");
                Some(NoiseModel::TruncatedGaussian { sigma_deg: s, k })
            }
        }
    }
}
