//! The gate before any output file is written: a result that is not finite, or that has
//! positions the map and mission writers cannot convert to lat/lon, is an error — never a
//! file (docs/cli.md § "Limits and failure behaviour").
//!
//! [`non_finite_path`] walks any `Serialize` value (the same view `summary.json` has) and
//! names the first NaN/infinite number by its JSON path, so the check cannot drift from the
//! model as fields are added.

use super::model::RunReport;
use serde::ser::{self, Serialize};
use std::fmt;

/// Checks `report` before writing: every number finite, every position within the local
/// frame's range of the origin (so lat/lon are defined).
pub fn check(report: &RunReport) -> Result<(), String> {
    if let Some(path) = non_finite_path(report) {
        return Err(format!(
            "the result has a non-finite value at `{path}`; no files written"
        ));
    }
    let limit = lob_core::geodesy::GeoFrame::MAX_RANGE_M;
    let far = |what: &str, p: &[f64; 2]| -> Result<(), String> {
        let d = p[0].hypot(p[1]);
        if d > limit {
            Err(format!(
                "{what} [{}, {}] is {d:.0} m from the origin, beyond the local frame's {limit:.0} m range; no map or mission written",
                p[0], p[1]
            ))
        } else {
            Ok(())
        }
    };
    for s in &report.steps {
        far(&format!("step {} position", s.index), &s.position)?;
        if let Some(e) = &s.estimate {
            far(&format!("step {} estimate", s.index), e)?;
        }
    }
    far("the final position", &report.final_position)?;
    for t in report.targets.iter().chain(std::iter::once(&report.final_)) {
        for p in t
            .estimate
            .iter()
            .chain(t.truth.iter())
            .chain(t.region.iter())
        {
            far(&format!("target `{}`", t.name), p)?;
        }
    }
    for p in report.fence.iter().flatten() {
        far("the fence", p)?;
    }
    Ok(())
}

/// The JSON path (e.g. `steps[3].position[0]`) of the first non-finite number in `value`.
pub fn non_finite_path<T: Serialize + ?Sized>(value: &T) -> Option<String> {
    let mut w = Walker { path: Vec::new() };
    match value.serialize(&mut w) {
        Err(Found(path)) => Some(path),
        Ok(()) => None,
    }
}

#[derive(Debug)]
struct Found(String);

impl fmt::Display for Found {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}
impl std::error::Error for Found {}
impl ser::Error for Found {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        Found(format!("<{msg}>"))
    }
}

enum Seg {
    Key(String),
    Index(usize),
}

struct Walker {
    path: Vec<Seg>,
}

impl Walker {
    fn here(&self) -> String {
        let mut s = String::new();
        for seg in &self.path {
            match seg {
                Seg::Key(k) => {
                    if !s.is_empty() {
                        s.push('.');
                    }
                    s.push_str(k);
                }
                Seg::Index(i) => s.push_str(&format!("[{i}]")),
            }
        }
        if s.is_empty() {
            s.push('.');
        }
        s
    }
    fn float(&self, v: f64) -> Result<(), Found> {
        if v.is_finite() {
            Ok(())
        } else {
            Err(Found(self.here()))
        }
    }
}

/// Compound serializer state: counts elements for indices.
struct Compound<'a> {
    w: &'a mut Walker,
    next: usize,
}

impl Compound<'_> {
    fn element<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), Found> {
        self.w.path.push(Seg::Index(self.next));
        self.next += 1;
        let r = v.serialize(&mut *self.w);
        self.w.path.pop();
        r
    }
    fn field<T: Serialize + ?Sized>(&mut self, key: &str, v: &T) -> Result<(), Found> {
        self.w.path.push(Seg::Key(key.to_string()));
        let r = v.serialize(&mut *self.w);
        self.w.path.pop();
        r
    }
}

macro_rules! ok_prims {
    ($($f:ident: $t:ty),*) => { $(fn $f(self, _: $t) -> Result<(), Found> { Ok(()) })* };
}

impl<'a> ser::Serializer for &'a mut Walker {
    type Ok = ();
    type Error = Found;
    type SerializeSeq = Compound<'a>;
    type SerializeTuple = Compound<'a>;
    type SerializeTupleStruct = Compound<'a>;
    type SerializeTupleVariant = Compound<'a>;
    type SerializeMap = Compound<'a>;
    type SerializeStruct = Compound<'a>;
    type SerializeStructVariant = Compound<'a>;

    ok_prims!(serialize_bool: bool, serialize_i8: i8, serialize_i16: i16, serialize_i32: i32,
        serialize_i64: i64, serialize_u8: u8, serialize_u16: u16, serialize_u32: u32,
        serialize_u64: u64, serialize_char: char, serialize_str: &str, serialize_bytes: &[u8]);

    fn serialize_f32(self, v: f32) -> Result<(), Found> {
        self.float(f64::from(v))
    }
    fn serialize_f64(self, v: f64) -> Result<(), Found> {
        self.float(v)
    }
    fn serialize_none(self) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, v: &T) -> Result<(), Found> {
        v.serialize(self)
    }
    fn serialize_unit(self) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_unit_variant(self, _: &'static str, _: u32, _: &'static str) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        v: &T,
    ) -> Result<(), Found> {
        v.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        v: &T,
    ) -> Result<(), Found> {
        Compound { w: self, next: 0 }.field(variant, v)
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Compound<'a>, Found> {
        Ok(Compound { w: self, next: 0 })
    }
    fn serialize_tuple(self, _: usize) -> Result<Compound<'a>, Found> {
        Ok(Compound { w: self, next: 0 })
    }
    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Compound<'a>, Found> {
        Ok(Compound { w: self, next: 0 })
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Compound<'a>, Found> {
        Ok(Compound { w: self, next: 0 })
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Compound<'a>, Found> {
        Ok(Compound { w: self, next: 0 })
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Compound<'a>, Found> {
        Ok(Compound { w: self, next: 0 })
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Compound<'a>, Found> {
        Ok(Compound { w: self, next: 0 })
    }
}

/// The sequence-like compounds: every element is checked, nothing else is written.
macro_rules! elements {
    ($($trait:ident :: $method:ident),+ $(,)?) => {$(
        impl ser::$trait for Compound<'_> {
            type Ok = ();
            type Error = Found;
            fn $method<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), Found> {
                self.element(v)
            }
            fn end(self) -> Result<(), Found> {
                Ok(())
            }
        }
    )+};
}
elements!(
    SerializeSeq::serialize_element,
    SerializeTuple::serialize_element,
    SerializeTupleStruct::serialize_field,
    SerializeTupleVariant::serialize_field,
);
impl ser::SerializeMap for Compound<'_> {
    type Ok = ();
    type Error = Found;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, _: &T) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), Found> {
        self.element(v)
    }
    fn end(self) -> Result<(), Found> {
        Ok(())
    }
}
impl ser::SerializeStruct for Compound<'_> {
    type Ok = ();
    type Error = Found;
    fn serialize_field<T: Serialize + ?Sized>(
        &mut self,
        key: &'static str,
        v: &T,
    ) -> Result<(), Found> {
        self.field(key, v)
    }
    fn end(self) -> Result<(), Found> {
        Ok(())
    }
}
impl ser::SerializeStructVariant for Compound<'_> {
    type Ok = ();
    type Error = Found;
    fn serialize_field<T: Serialize + ?Sized>(
        &mut self,
        key: &'static str,
        v: &T,
    ) -> Result<(), Found> {
        self.field(key, v)
    }
    fn end(self) -> Result<(), Found> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::non_finite_path;
    use serde::Serialize;

    #[derive(Serialize)]
    struct Step {
        position: [f64; 2],
        semi_major: Option<f64>,
    }
    #[derive(Serialize)]
    struct Report {
        name: String,
        steps: Vec<Step>,
    }

    #[test]
    fn names_the_first_non_finite_number_by_path() {
        let mut r = Report {
            name: "x".into(),
            steps: vec![
                Step {
                    position: [0.0, 1.0],
                    semi_major: None,
                },
                Step {
                    position: [2.0, 3.0],
                    semi_major: Some(4.0),
                },
            ],
        };
        assert_eq!(non_finite_path(&r), None);
        r.steps[1].position[1] = f64::NAN;
        assert_eq!(non_finite_path(&r).as_deref(), Some("steps[1].position[1]"));
        r.steps[1].position[1] = 0.0;
        r.steps[0].semi_major = Some(f64::INFINITY);
        assert_eq!(non_finite_path(&r).as_deref(), Some("steps[0].semi_major"));
    }
}
