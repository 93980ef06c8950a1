//! Any `Deserialize` value from a [`Node`]. A sequence asked of a group is
//! read as columns: its element `i` takes row `i` of every column (a
//! `Vec` of structs is stored as a group of column datasets).

use serde::de::{self, DeserializeOwned, IntoDeserializer, Visitor};
use serde::forward_to_deserialize_any;

use super::node::{Error, Node};

/// Deserialise a `T` from `node`.
pub fn from_node<T: DeserializeOwned>(node: Node) -> Result<T, Error> {
    T::deserialize(node)
}

/// The number of rows of a group of columns (its first column's length;
/// attributes beside the columns, such as `units`, are not columns).
fn rows(node: &Node) -> Option<usize> {
    match node {
        Node::Seq(v) => Some(v.len()),
        Node::Map(entries) => entries.iter().find_map(|(_, n)| rows(n)),
        _ => None,
    }
}

fn is_column(n: &Node) -> bool {
    matches!(n, Node::Seq(_) | Node::Map(_))
}

/// Row `i` of a group of columns.
fn row(node: &Node, i: usize) -> Result<Node, Error> {
    match node {
        Node::Seq(v) => v
            .get(i)
            .cloned()
            .ok_or_else(|| Error(format!("a column has {} rows, not {}", v.len(), i + 1))),
        Node::Map(entries) => Ok(Node::Map(
            entries
                .iter()
                .filter(|(_, n)| is_column(n))
                .map(|(k, n)| {
                    row(n, i)
                        .map(|r| (k.clone(), r))
                        .map_err(|e| Error(format!("column `{k}`: {e}")))
                })
                .collect::<Result<_, _>>()?,
        )),
        other => Err(Error(format!(
            "a group of columns holds {}, not a column",
            other.what()
        ))),
    }
}

/// The elements of a sequence, and the index of the next.
struct Seq(std::vec::IntoIter<Node>, usize);

impl<'de> de::SeqAccess<'de> for Seq {
    type Error = Error;
    fn next_element_seed<T: de::DeserializeSeed<'de>>(
        &mut self,
        seed: T,
    ) -> Result<Option<T::Value>, Error> {
        let i = self.1;
        self.1 += 1;
        self.0
            .next()
            .map(|n| {
                seed.deserialize(n)
                    .map_err(|e| Error(format!("element {i}: {e}")))
            })
            .transpose()
    }
    fn size_hint(&self) -> Option<usize> {
        Some(self.0.len())
    }
}

struct Map {
    entries: std::vec::IntoIter<(String, Node)>,
    value: Option<(String, Node)>,
}

impl<'de> de::MapAccess<'de> for Map {
    type Error = Error;
    fn next_key_seed<K: de::DeserializeSeed<'de>>(
        &mut self,
        seed: K,
    ) -> Result<Option<K::Value>, Error> {
        match self.entries.next() {
            Some((k, v)) => {
                let key = seed.deserialize(Key(k.clone())).map(Some);
                self.value = Some((k, v));
                key
            }
            None => Ok(None),
        }
    }
    fn next_value_seed<V: de::DeserializeSeed<'de>>(&mut self, seed: V) -> Result<V::Value, Error> {
        let (k, v) = self
            .value
            .take()
            .ok_or_else(|| Error("a value without its key".into()))?;
        seed.deserialize(v)
            .map_err(|e| Error(format!("`{k}`: {e}")))
    }
}

struct Enum {
    variant: String,
    content: Option<Node>,
}

impl<'de> de::EnumAccess<'de> for Enum {
    type Error = Error;
    type Variant = Variant;
    fn variant_seed<V: de::DeserializeSeed<'de>>(
        self,
        seed: V,
    ) -> Result<(V::Value, Variant), Error> {
        let v = seed.deserialize(self.variant.into_deserializer())?;
        Ok((v, Variant(self.content)))
    }
}

struct Variant(Option<Node>);

impl<'de> de::VariantAccess<'de> for Variant {
    type Error = Error;
    fn unit_variant(self) -> Result<(), Error> {
        Ok(())
    }
    fn newtype_variant_seed<T: de::DeserializeSeed<'de>>(self, seed: T) -> Result<T::Value, Error> {
        seed.deserialize(self.0.unwrap_or(Node::Absent))
    }
    fn tuple_variant<V: Visitor<'de>>(self, _: usize, visitor: V) -> Result<V::Value, Error> {
        de::Deserializer::deserialize_seq(self.0.unwrap_or(Node::Seq(Vec::new())), visitor)
    }
    fn struct_variant<V: Visitor<'de>>(
        self,
        _: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, Error> {
        de::Deserializer::deserialize_map(self.0.unwrap_or(Node::Map(Vec::new())), visitor)
    }
}

impl<'de> de::Deserializer<'de> for Node {
    type Error = Error;

    fn deserialize_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        match self {
            Node::Absent => visitor.visit_none(),
            Node::Bool(b) => visitor.visit_bool(b),
            Node::Int(i) => visitor.visit_i64(i),
            Node::UInt(u) => visitor.visit_u64(u),
            Node::Float(x) => visitor.visit_f64(x),
            Node::Str(s) => visitor.visit_string(s),
            Node::Seq(v) => visitor.visit_seq(Seq(v.into_iter(), 0)),
            Node::Map(entries) => visitor.visit_map(Map {
                entries: entries.into_iter(),
                value: None,
            }),
        }
    }

    fn deserialize_bool<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        match self {
            Node::Int(i) => visitor.visit_bool(i != 0),
            Node::UInt(u) => visitor.visit_bool(u != 0),
            other => other.deserialize_any(visitor),
        }
    }

    fn deserialize_f64<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        match self {
            Node::Int(i) => visitor.visit_f64(i as f64),
            Node::UInt(u) => visitor.visit_f64(u as f64),
            other => other.deserialize_any(visitor),
        }
    }

    fn deserialize_f32<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        self.deserialize_f64(visitor)
    }

    fn deserialize_u64<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        match self {
            // An integer stored beside floats (a tuple `(usize, f64)`).
            Node::Float(x) if x.fract() == 0.0 && x >= 0.0 && x <= u64::MAX as f64 => {
                visitor.visit_u64(x as u64)
            }
            other => other.deserialize_any(visitor),
        }
    }

    fn deserialize_i64<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        match self {
            Node::Float(x) if x.fract() == 0.0 && x.abs() <= i64::MAX as f64 => {
                visitor.visit_i64(x as i64)
            }
            other => other.deserialize_any(visitor),
        }
    }

    fn deserialize_u8<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        self.deserialize_u64(visitor)
    }
    fn deserialize_u16<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        self.deserialize_u64(visitor)
    }
    fn deserialize_u32<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        self.deserialize_u64(visitor)
    }
    fn deserialize_i8<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        self.deserialize_i64(visitor)
    }
    fn deserialize_i16<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        self.deserialize_i64(visitor)
    }
    fn deserialize_i32<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        self.deserialize_i64(visitor)
    }

    fn deserialize_option<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        match self {
            Node::Absent => visitor.visit_none(),
            other => visitor.visit_some(other),
        }
    }

    fn deserialize_unit<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        visitor.visit_unit()
    }

    fn deserialize_unit_struct<V: Visitor<'de>>(
        self,
        _: &'static str,
        visitor: V,
    ) -> Result<V::Value, Error> {
        visitor.visit_unit()
    }

    fn deserialize_newtype_struct<V: Visitor<'de>>(
        self,
        _: &'static str,
        visitor: V,
    ) -> Result<V::Value, Error> {
        visitor.visit_newtype_struct(self)
    }

    fn deserialize_seq<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        match self {
            Node::Map(_) => {
                let n = rows(&self).unwrap_or(0);
                let items = (0..n)
                    .map(|i| row(&self, i))
                    .collect::<Result<Vec<_>, _>>()?;
                visitor.visit_seq(Seq(items.into_iter(), 0))
            }
            other => other.deserialize_any(visitor),
        }
    }

    fn deserialize_tuple<V: Visitor<'de>>(self, _: usize, visitor: V) -> Result<V::Value, Error> {
        self.deserialize_seq(visitor)
    }

    fn deserialize_tuple_struct<V: Visitor<'de>>(
        self,
        _: &'static str,
        _: usize,
        visitor: V,
    ) -> Result<V::Value, Error> {
        self.deserialize_seq(visitor)
    }

    fn deserialize_enum<V: Visitor<'de>>(
        self,
        _: &'static str,
        _: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, Error> {
        match self {
            Node::Str(variant) => visitor.visit_enum(Enum {
                variant,
                content: None,
            }),
            Node::Map(mut entries) if entries.len() == 1 => {
                let (variant, content) = entries.remove(0);
                visitor.visit_enum(Enum {
                    variant,
                    content: Some(content),
                })
            }
            other => Err(Error(format!(
                "an enum is a variant's name or a group of one variant, got {}",
                other.what()
            ))),
        }
    }

    forward_to_deserialize_any! {
        i128 u128 char str string
        bytes byte_buf map struct identifier ignored_any
    }
}

/// A map key: text, or an integer written as text.
struct Key(String);

impl<'de> de::Deserializer<'de> for Key {
    type Error = Error;

    fn deserialize_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        visitor.visit_string(self.0)
    }

    fn deserialize_u64<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        match self.0.parse::<u64>() {
            Ok(u) => visitor.visit_u64(u),
            Err(_) => visitor.visit_string(self.0),
        }
    }

    fn deserialize_i64<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        match self.0.parse::<i64>() {
            Ok(i) => visitor.visit_i64(i),
            Err(_) => visitor.visit_string(self.0),
        }
    }

    fn deserialize_u32<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        self.deserialize_u64(visitor)
    }

    fn deserialize_i32<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        self.deserialize_i64(visitor)
    }

    forward_to_deserialize_any! {
        bool i8 i16 i128 u8 u16 u128 f32 f64 char str string bytes byte_buf option
        unit unit_struct newtype_struct seq tuple tuple_struct map struct enum
        identifier ignored_any
    }
}
