//! The codec's value model: what a `Serialize` type becomes before it is
//! laid into a [`crate::tree::Tree`], and what a tree becomes before a
//! `Deserialize` type is read from it. Unlike JSON values it keeps NaN and
//! tells unsigned from signed integers.

use std::fmt;

/// A serialised value.
#[derive(Debug, Clone, PartialEq)]
pub enum Node {
    /// `None`: the field is left out of the tree.
    Absent,
    /// A flag.
    Bool(bool),
    /// A signed integer.
    Int(i64),
    /// An unsigned integer.
    UInt(u64),
    /// A float (NaN included).
    Float(f64),
    /// Text (also a unit enum variant's name).
    Str(String),
    /// A sequence (a `Vec`, a tuple, an array).
    Seq(Vec<Node>),
    /// Named values in order (a struct, a map with string keys).
    Map(Vec<(String, Node)>),
}

/// A codec error: what could not be written or read, in words.
#[derive(Debug, Clone, PartialEq)]
pub struct Error(pub String);

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Error {}

impl serde::ser::Error for Error {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        Error(msg.to_string())
    }
}

impl serde::de::Error for Error {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        Error(msg.to_string())
    }
}

impl Node {
    /// A short name of the node's kind, for messages.
    pub fn what(&self) -> &'static str {
        match self {
            Node::Absent => "nothing",
            Node::Bool(_) => "a flag",
            Node::Int(_) | Node::UInt(_) => "an integer",
            Node::Float(_) => "a number",
            Node::Str(_) => "text",
            Node::Seq(_) => "a sequence",
            Node::Map(_) => "a group",
        }
    }
}
