//! A YAML document as a generic tree with the position of every key and value.
//!
//! serde-saphyr reads a format's serde structs directly; this tree is the second view of the
//! same text, for what serde cannot say: every unknown and missing field at once
//! ([`super::field_errors`]), and the key path (`joints[2].link.mass`) of a position
//! ([`path_in`]). A format without serde structs (the program format) reads it and walks it
//! itself.

use serde::Deserialize;
use serde::de::{self, MapAccess, SeqAccess, Visitor};
use serde_saphyr::Spanned;

/// A YAML value.
#[derive(Debug)]
pub enum Value {
    /// A mapping, in file order (with every duplicate key when the parser passes them through).
    Map(Vec<(Spanned<String>, Node)>),
    /// A sequence.
    Seq(Vec<Node>),
    /// A string scalar.
    Str(String),
    /// A number.
    Num(f64),
    /// `true` or `false`.
    Bool(bool),
    /// `~`, `null` or an empty value.
    Null,
}

/// A value and where it is.
pub type Node = Spanned<Value>;

impl Value {
    /// What kind of value this is, for "found ..." messages.
    pub fn kind(&self) -> &'static str {
        match self {
            Value::Map(_) => "a mapping",
            Value::Seq(_) => "a list",
            Value::Str(_) => "a string",
            Value::Num(_) => "a number",
            Value::Bool(_) => "a boolean",
            Value::Null => "nothing",
        }
    }
}

impl<'de> Deserialize<'de> for Value {
    fn deserialize<D: de::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Value;
            fn expecting(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                f.write_str("any YAML value")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Value, A::Error> {
                let mut entries = Vec::new();
                while let Some(key) = map.next_key::<Spanned<Key>>()? {
                    let value = map.next_value::<Node>()?;
                    entries.push((
                        Spanned {
                            value: key.value.0,
                            referenced: key.referenced,
                            defined: key.defined,
                        },
                        value,
                    ));
                }
                Ok(Value::Map(entries))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Value, A::Error> {
                let mut items = Vec::new();
                while let Some(item) = seq.next_element::<Node>()? {
                    items.push(item);
                }
                Ok(Value::Seq(items))
            }
            fn visit_bool<E>(self, v: bool) -> Result<Value, E> {
                Ok(Value::Bool(v))
            }
            fn visit_i64<E>(self, v: i64) -> Result<Value, E> {
                Ok(Value::Num(v as f64))
            }
            fn visit_u64<E>(self, v: u64) -> Result<Value, E> {
                Ok(Value::Num(v as f64))
            }
            fn visit_i128<E>(self, v: i128) -> Result<Value, E> {
                Ok(Value::Num(v as f64))
            }
            fn visit_u128<E>(self, v: u128) -> Result<Value, E> {
                Ok(Value::Num(v as f64))
            }
            fn visit_f64<E>(self, v: f64) -> Result<Value, E> {
                Ok(Value::Num(v))
            }
            fn visit_str<E>(self, v: &str) -> Result<Value, E> {
                Ok(Value::Str(v.to_owned()))
            }
            fn visit_bytes<E>(self, _: &[u8]) -> Result<Value, E> {
                Ok(Value::Null)
            }
            fn visit_unit<E>(self) -> Result<Value, E> {
                Ok(Value::Null)
            }
            fn visit_none<E>(self) -> Result<Value, E> {
                Ok(Value::Null)
            }
            fn visit_some<D: de::Deserializer<'de>>(self, d: D) -> Result<Value, D::Error> {
                Value::deserialize(d)
            }
        }
        deserializer.deserialize_any(V)
    }
}

/// Any scalar map key, as text.
struct Key(String);

impl<'de> Deserialize<'de> for Key {
    fn deserialize<D: de::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct K;
        impl Visitor<'_> for K {
            type Value = Key;
            fn expecting(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                f.write_str("a scalar key")
            }
            fn visit_str<E>(self, v: &str) -> Result<Key, E> {
                Ok(Key(v.to_owned()))
            }
            fn visit_bool<E>(self, v: bool) -> Result<Key, E> {
                Ok(Key(v.to_string()))
            }
            fn visit_i64<E>(self, v: i64) -> Result<Key, E> {
                Ok(Key(v.to_string()))
            }
            fn visit_u64<E>(self, v: u64) -> Result<Key, E> {
                Ok(Key(v.to_string()))
            }
            fn visit_f64<E>(self, v: f64) -> Result<Key, E> {
                Ok(Key(v.to_string()))
            }
            fn visit_unit<E>(self) -> Result<Key, E> {
                Ok(Key("~".to_owned()))
            }
        }
        deserializer.deserialize_any(K)
    }
}

/// The key path (`joints[2].link.mass`) of the node at `line:column` of the document `root`,
/// and whether that position is the key itself.
pub fn path_in(root: &Node, line: usize, column: usize) -> Option<(String, bool)> {
    if line == 0 {
        return None;
    }
    let target = (line as u64, column as u64);
    let pos = |l: &serde_saphyr::Location| (l.line(), l.column());
    let mut path = String::new();
    let mut node = root;
    let mut on_key = false;
    loop {
        match &node.value {
            Value::Map(entries) => {
                // The entry holding the target is the one whose key starts last at or before it
                // (by position, not list order: merged `<<` entries come after explicit ones).
                let Some((key, value)) = entries
                    .iter()
                    .filter(|(k, _)| pos(&k.referenced) <= target)
                    .max_by_key(|(k, _)| pos(&k.referenced))
                else {
                    break;
                };
                if !path.is_empty() {
                    path.push('.');
                }
                path.push_str(&key.value);
                if pos(&key.referenced) == target {
                    on_key = true;
                    break;
                }
                if pos(&value.referenced) > target {
                    break;
                }
                node = value;
            }
            Value::Seq(items) => {
                let Some((i, item)) = items
                    .iter()
                    .enumerate()
                    .filter(|(_, it)| pos(&it.referenced) <= target)
                    .max_by_key(|(_, it)| pos(&it.referenced))
                else {
                    break;
                };
                path.push_str(&format!("[{i}]"));
                node = item;
            }
            _ => break,
        }
    }
    Some((path, on_key))
}
