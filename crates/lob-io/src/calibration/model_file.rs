//! The error-model file (TOML): what `lob-cli calibrate --out` writes and `replay
//! --error-model`, scenarios and the live loop read (SPEC §12).
//!
//! ```toml
//! format = "lob-error-model"
//! version = 2
//!
//! [model]                      # lob_core::calibration::ErrorModel
//! kind = "wrapped_normal_uniform_fix_offset"   # or wrapped_normal, wrapped_normal_uniform,
//!                              # wrapped_normal_fix_offset
//! bias_deg = -3.1              # mean error, measured − true azimuth; subtracted from bearings
//! sigma_deg = 14.2             # σ of the wrapped normal core
//! outlier_fraction = 0.08      # weight of the uniform tail (0 without one)
//! fix_offset_sigma_deg = 9.5   # τ of the offset shared by a fix's bearings (0 without one)
//!
//! [prior]
//! max_range_m = 1200.0         # the emitter lies within this of every sensor that heard it
//!
//! [calibration]                # where the model came from (optional, not read back)
//! log = "pippy-park-2018.csv"
//! fixes = 19
//! bearings = 63
//! ```
//!
//! Versions: this build writes [`ERROR_MODEL_VERSION`] (2) and reads every version from
//! [`OLDEST_ERROR_MODEL_VERSION`] (1) on. Version 1 had no fix offset: its models read with
//! `fix_offset_sigma_deg` = 0, and a version-1 file that names a fix-offset kind or τ is
//! refused. Unknown keys, a wrong `format`, another `version` and parameters out of range are
//! refused with file:line:column.

use lob_core::calibration::{ErrorModel, ERROR_MODEL_VERSION, OLDEST_ERROR_MODEL_VERSION};
use serde::{Deserialize, Serialize};

/// The `format` value of an error-model file.
pub const FORMAT: &str = "lob-error-model";

/// The flat prior of a credible region.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Prior {
    /// The largest distance from a sensor at which the device takes a bearing of the emitter,
    /// m: the prior is flat on the intersection of the discs of this radius around the
    /// sensors of a fix (a heavy-tailed model needs a bounded prior).
    pub max_range_m: f64,
}

/// Where a model came from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct Provenance {
    /// The calibration log.
    pub log: String,
    /// Fixes in it.
    pub fixes: usize,
    /// Bearings in it.
    pub bearings: usize,
    /// The p of `epsilon_deg`.
    pub epsilon_probability: Option<f64>,
    /// ε(p), degrees (absent when no wedge below 90° reaches p).
    pub epsilon_deg: Option<f64>,
}

/// An error-model file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ErrorModelFile {
    /// Always [`FORMAT`].
    pub format: String,
    /// [`ERROR_MODEL_VERSION`].
    pub version: u32,
    /// The model.
    pub model: ErrorModel,
    /// The credible region's prior.
    pub prior: Prior,
    /// Provenance.
    #[serde(default)]
    pub calibration: Option<Provenance>,
}

impl ErrorModelFile {
    /// A file for `model` with `prior`.
    #[must_use]
    pub fn new(model: ErrorModel, prior: Prior, calibration: Option<Provenance>) -> Self {
        ErrorModelFile {
            format: FORMAT.to_string(),
            version: ERROR_MODEL_VERSION,
            model,
            prior,
            calibration,
        }
    }

    /// The TOML text, with a header comment.
    pub fn to_toml(&self) -> String {
        let body = toml::to_string(self).unwrap_or_default();
        format!("# lob error model (SPEC §12; docs/confidence.md)\n{body}")
    }

    /// Parse and check a file's text; `file` names it in errors.
    pub fn parse(file: &str, text: &str) -> Result<Self, ModelFileError> {
        let at = |span: Option<std::ops::Range<usize>>| {
            let start = span.map_or(0, |s| s.start).min(text.len());
            let before = &text[..start];
            let line = before.matches('\n').count() + 1;
            let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
            (line, column)
        };
        let bad = |span, message: String| {
            let (line, column) = at(span);
            ModelFileError::Invalid {
                file: file.to_string(),
                line,
                column,
                message,
            }
        };
        let m: ErrorModelFile =
            toml::from_str(text).map_err(|e| bad(e.span(), e.message().to_string()))?;
        let key_span = |key: &str| {
            text.find(&format!("\n{key}"))
                .map(|i| i + 1..i + 1 + key.len())
                .or(text.starts_with(key).then_some(0..key.len()))
        };
        if m.format != FORMAT {
            return Err(bad(
                key_span("format"),
                format!(
                    "format = {:?}: not an error-model file (expected {FORMAT:?})",
                    m.format
                ),
            ));
        }
        if !(OLDEST_ERROR_MODEL_VERSION..=ERROR_MODEL_VERSION).contains(&m.version) {
            return Err(bad(
                key_span("version"),
                format!(
                    "version = {}: this build reads versions {OLDEST_ERROR_MODEL_VERSION} to \
                     {ERROR_MODEL_VERSION}",
                    m.version
                ),
            ));
        }
        if m.version < 2 {
            let named = key_span("fix_offset_sigma_deg");
            if m.model.kind.has_fix_offset() || named.is_some() {
                return Err(bad(
                    named.or(key_span("kind")),
                    format!(
                        "a version-1 error model has no fix offset (kind {:?}): write \
                         version = 2",
                        m.model.kind.name()
                    ),
                ));
            }
        }
        if let Err(e) = m.model.validate() {
            return Err(bad(key_span("[model]"), e.to_string()));
        }
        if !(m.prior.max_range_m.is_finite() && m.prior.max_range_m > 0.0) {
            return Err(bad(
                key_span("max_range_m"),
                format!(
                    "max_range_m = {} must be finite and > 0",
                    m.prior.max_range_m
                ),
            ));
        }
        Ok(m)
    }
}

/// An error-model file cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ModelFileError {
    /// Cannot read it.
    #[error("cannot read error model {path}: {message}")]
    Io {
        /// The path.
        path: String,
        /// Why.
        message: String,
    },
    /// Bad contents.
    #[error("{file}:{line}:{column}: {message}")]
    Invalid {
        /// The file.
        file: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What is wrong.
        message: String,
    },
}

/// The largest error-model file read, bytes.
pub const MAX_FILE_BYTES: u64 = 1 << 20;

/// Read and check an error-model file (the one loader of replay, scenarios and the live loop).
pub fn load_error_model(path: &std::path::Path) -> Result<ErrorModelFile, ModelFileError> {
    use std::io::Read;
    let name = path.display().to_string();
    let io = |e: std::io::Error| ModelFileError::Io {
        path: name.clone(),
        message: e.to_string(),
    };
    let mut text = String::new();
    std::fs::File::open(path)
        .map_err(io)?
        .take(MAX_FILE_BYTES + 1)
        .read_to_string(&mut text)
        .map_err(io)?;
    if text.len() as u64 > MAX_FILE_BYTES {
        return Err(ModelFileError::Io {
            path: name,
            message: format!("larger than the limit of {MAX_FILE_BYTES} bytes"),
        });
    }
    ErrorModelFile::parse(&name, &text)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips_and_refuses_bad_files() {
        let m = ErrorModel::wrapped_normal_uniform(-3.0, 14.0, 0.08).unwrap();
        let f = ErrorModelFile::new(
            m,
            Prior {
                max_range_m: 1200.0,
            },
            None,
        );
        let text = f.to_toml();
        assert!(text.contains("kind = \"wrapped_normal_uniform\""));
        assert_eq!(ErrorModelFile::parse("m.toml", &text).unwrap(), f);
        let e = ErrorModelFile::parse("m.toml", &text.replace("version = 2", "version = 7"))
            .unwrap_err();
        assert!(e.to_string().starts_with("m.toml:3:1: version = 7"), "{e}");
        let e = ErrorModelFile::parse("m.toml", &text.replace("sigma_deg", "sigma")).unwrap_err();
        assert!(e.to_string().contains("m.toml:"), "{e}");
        let e = ErrorModelFile::parse("m.toml", &text.replace("= 14.0", "= 0.0")).unwrap_err();
        assert!(e.to_string().contains("sigma_deg"), "{e}");
        let e = ErrorModelFile::parse("m.toml", &text.replace("1200.0", "-1.0")).unwrap_err();
        assert!(e.to_string().contains("max_range_m"), "{e}");
        let o = ErrorModel::wrapped_normal_uniform_fix_offset(-3.0, 12.0, 0.05, 9.0).unwrap();
        let f = ErrorModelFile::new(o, f.prior, None);
        let text = f.to_toml();
        assert!(text.contains("fix_offset_sigma_deg = 9.0"), "{text}");
        assert_eq!(ErrorModelFile::parse("m.toml", &text).unwrap(), f);
        let e = ErrorModelFile::parse("m.toml", &text.replace("version = 2", "version = 1"))
            .unwrap_err();
        assert!(e.to_string().contains("version-1"), "{e}");
    }

    #[test]
    fn a_version_1_file_still_loads() {
        // As lob wrote it before the fix offset existed.
        let text = "# lob error model (SPEC §12; docs/confidence.md)\n\
                    format = \"lob-error-model\"\nversion = 1\n\n[model]\n\
                    kind = \"wrapped_normal_uniform\"\nbias_deg = -1.82\nsigma_deg = 18.54\n\
                    outlier_fraction = 0.04\n\n[prior]\nmax_range_m = 1282.2\n\n\
                    [calibration]\nlog = \"pippy-park-2018.csv\"\nfixes = 19\nbearings = 63\n\
                    epsilon_probability = 0.95\nepsilon_deg = 43.06\n";
        let f = ErrorModelFile::parse("old.toml", text).unwrap();
        assert_eq!(f.version, 1);
        assert_eq!(f.model.fix_offset_sigma_deg, 0.0);
        assert_eq!(f.model.sigma_deg, 18.54);
        let e = ErrorModelFile::parse(
            "old.toml",
            &text.replace(
                "outlier_fraction = 0.04",
                "outlier_fraction = 0.04\nfix_offset_sigma_deg = 3.0",
            ),
        )
        .unwrap_err();
        assert!(
            e.to_string().starts_with("old.toml:10:1: a version-1"),
            "{e}"
        );
    }
}
