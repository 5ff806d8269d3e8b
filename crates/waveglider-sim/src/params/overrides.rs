//! TOML in and out: a user's file or dict, and the preset files, merged onto a base
//! configuration key by key, then deserialised and validated.
//!
//! One path reads every configuration: [`parse`] the text into a table, [`apply`] it onto a
//! base (merging tables, refusing unknown keys with their dotted path, taking an integer
//! where the base holds a float), deserialise, [`Config::validate`].

use super::{Config, Preset};
use crate::error::ConfigError;

/// Parses TOML text into a table.
pub fn parse(text: &str) -> Result<toml::Table, ConfigError> {
    text.parse()
        .map_err(|e: toml::de::Error| ConfigError::Parse {
            message: e.to_string(),
        })
}

/// `overrides` merged onto `base` (nested tables merge key by key), deserialised and
/// validated.
pub fn apply(base: &Config, overrides: &toml::Table) -> Result<Config, ConfigError> {
    let mut table = toml::Table::try_from(base).map_err(|e| ConfigError::Parse {
        message: e.to_string(),
    })?;
    merge_tables(&mut table, overrides, "")?;
    from_table(table)
}

impl Config {
    /// A preset with a TOML table of overrides merged onto it (nested tables merge key by key).
    pub fn from_preset_with_overrides(
        preset: Preset,
        overrides: &toml::Table,
    ) -> Result<Self, ConfigError> {
        apply(&preset.config(), overrides)
    }

    /// Parses a TOML document. A top-level `preset = "name"` key selects the base preset
    /// (default `"default"`); every other key overrides it.
    pub fn from_toml_str(text: &str) -> Result<Self, ConfigError> {
        Self::from_overrides(&mut parse(text)?)
    }

    /// Like [`Config::from_toml_str`] for an already parsed table: an optional `preset` key
    /// picks the base, the rest overrides it.
    pub fn from_overrides(table: &mut toml::Table) -> Result<Self, ConfigError> {
        let preset = match table.remove("preset") {
            None => Preset::Default,
            Some(toml::Value::String(name)) => Preset::from_name(&name)?,
            Some(other) => {
                return Err(ConfigError::InvalidType {
                    field: "preset".into(),
                    expected: "a preset name string".into(),
                    got: other.type_str().into(),
                });
            }
        };
        Self::from_preset_with_overrides(preset, table)
    }

    /// The configuration as a TOML table (all effective values).
    pub fn to_table(&self) -> toml::Table {
        toml::Table::try_from(self).expect("a Config always serialises")
    }
}

/// A complete table deserialised (naming the field of a type error) and validated.
fn from_table(table: toml::Table) -> Result<Config, ConfigError> {
    let value = toml::Value::Table(table);
    let config: Config = serde_path_to_error::deserialize(value).map_err(|e| {
        let field = e.path().to_string();
        ConfigError::Parse {
            message: format!("field `{field}`: {}", e.into_inner()),
        }
    })?;
    config.validate()?;
    Ok(config)
}

/// Merges `overrides` into `base`, table by table; a key absent from `base` is an error that
/// names the full dotted path, unless the field table declares it (an optional field the
/// base leaves out).
fn merge_tables(
    base: &mut toml::Table,
    overrides: &toml::Table,
    prefix: &str,
) -> Result<(), ConfigError> {
    for (key, value) in overrides {
        let path = if prefix.is_empty() {
            key.clone()
        } else {
            format!("{prefix}.{key}")
        };
        match (base.get_mut(key), value) {
            (Some(toml::Value::Table(b)), toml::Value::Table(o)) => merge_tables(b, o, &path)?,
            (Some(toml::Value::Table(_)), other) => {
                return Err(ConfigError::InvalidType {
                    field: path,
                    expected: "a table".into(),
                    got: other.type_str().into(),
                });
            }
            (Some(slot), v) => *slot = coerce_like(slot, v.clone()),
            (None, v) if Config::spec(&path).is_some() => {
                base.insert(key.clone(), v.clone());
            }
            (None, _) => {
                let known = base.keys().cloned().collect::<Vec<_>>().join(", ");
                return Err(ConfigError::UnknownField { field: path, known });
            }
        }
    }
    Ok(())
}

/// An integer written where the base holds a float (a Python `20` for `limit_deg`) is taken
/// as that float; everything else is left for serde to judge.
fn coerce_like(slot: &toml::Value, value: toml::Value) -> toml::Value {
    match (slot, value) {
        (toml::Value::Float(_), toml::Value::Integer(i)) => toml::Value::Float(i as f64),
        (toml::Value::Array(template), toml::Value::Array(items)) => {
            let float_array = template.iter().all(|v| v.is_float());
            toml::Value::Array(
                items
                    .into_iter()
                    .map(|v| match v {
                        toml::Value::Integer(i) if float_array => toml::Value::Float(i as f64),
                        other => other,
                    })
                    .collect(),
            )
        }
        (_, v) => v,
    }
}
