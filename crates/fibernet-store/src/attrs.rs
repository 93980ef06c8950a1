//! Typed reads of a group's attributes: a required attribute that is
//! missing, or of another type than the layout writes, is an error that
//! names the file, the scene and the attribute; never a default.

use std::collections::HashMap;

use hdf5_pure::AttrValue;

use crate::error::StoreError;

/// The attributes of one group of a result file, with where they are from.
pub struct Attrs<'a> {
    map: &'a HashMap<String, AttrValue>,
    path: &'a str,
    scene: &'a str,
}

impl<'a> Attrs<'a> {
    /// The attributes `map` of a group of scene `scene` (empty: not a
    /// scene's) in the file shown as `path`.
    pub fn new(map: &'a HashMap<String, AttrValue>, path: &'a str, scene: &'a str) -> Self {
        Attrs { map, path, scene }
    }

    fn error(&self, reason: String) -> StoreError {
        StoreError::Layout {
            path: self.path.to_string(),
            scene: self.scene.to_string(),
            reason,
        }
    }

    fn need<T>(
        &self,
        name: &str,
        ty: &str,
        f: impl Fn(&AttrValue) -> Option<T>,
    ) -> Result<T, StoreError> {
        match self.map.get(name) {
            None => Err(self.error(format!("it has no attribute `{name}`"))),
            Some(v) => {
                f(v).ok_or_else(|| self.error(format!("its attribute `{name}` is not {ty}")))
            }
        }
    }

    /// A required string attribute.
    pub fn str(&self, name: &str) -> Result<String, StoreError> {
        self.need(name, "a string", |v| v.as_str().map(str::to_string))
    }

    /// A required integer attribute.
    pub fn int(&self, name: &str) -> Result<i64, StoreError> {
        self.need(name, "an integer", AttrValue::as_i64)
    }

    /// A required non-negative integer attribute (a count, an index).
    pub fn count(&self, name: &str) -> Result<usize, StoreError> {
        let v = self.int(name)?;
        usize::try_from(v)
            .map_err(|_| self.error(format!("its attribute `{name}` is {v}: must be >= 0")))
    }

    /// A required floating-point attribute (NaN where the layout writes
    /// NaN for "none").
    pub fn f64(&self, name: &str) -> Result<f64, StoreError> {
        self.need(name, "a number", AttrValue::as_f64)
    }

    /// An optional attribute as text for people (one older files may lack):
    /// its value, or `-` where it is absent.
    pub fn show(&self, name: &str) -> String {
        match self.map.get(name) {
            None => "-".to_string(),
            Some(v) => {
                if let Some(s) = v.as_str() {
                    s.to_string()
                } else if let Some(i) = v.as_i64() {
                    i.to_string()
                } else if let Some(x) = v.as_f64() {
                    format!("{x}")
                } else {
                    format!("{v:?}")
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn missing_and_mistyped_attributes_are_named() {
        let map: HashMap<String, AttrValue> = [
            ("n".to_string(), AttrValue::I64(-2)),
            ("s".to_string(), AttrValue::VarLenString("x".into())),
            ("f".to_string(), AttrValue::F64(1.5)),
        ]
        .into_iter()
        .collect();
        let a = Attrs::new(&map, "r.h5", "c1");
        assert_eq!(a.str("s").unwrap(), "x");
        assert_eq!(a.f64("f").unwrap(), 1.5);
        assert_eq!(a.int("n").unwrap(), -2);
        let e = a.int("gone").unwrap_err().to_string();
        assert!(
            e.contains("r.h5") && e.contains("c1") && e.contains("`gone`"),
            "{e}"
        );
        let e = a.int("s").unwrap_err().to_string();
        assert!(e.contains("`s` is not an integer"), "{e}");
        let e = a.count("n").unwrap_err().to_string();
        assert!(e.contains("`n` is -2: must be >= 0"), "{e}");
        assert_eq!(a.show("units"), "-");
        assert_eq!(a.show("n"), "-2");
        assert_eq!(a.show("f"), "1.5");
    }
}
