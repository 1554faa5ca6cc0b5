//! Reading a [`Profile`] from TOML. Every key is optional; a file may start from a preset with
//! `preset = "large"` and override single keys. Unknown keys, wrong types and values out of range
//! are errors naming the source, the line and the key.

use crate::profile::{Profile, PRESETS};
use ozomapf_core::InputError;

impl Profile {
    /// Reads a profile from TOML text; `source` names it in errors (a path).
    pub fn from_toml(text: &str, source: &str) -> Result<Profile, InputError> {
        // Pass 1 against the prototype's defaults: finds unknown keys and wrong types with their
        // position in the text.
        let first: Profile = toml::from_str(text).map_err(|e| de_error(text, source, &e))?;
        let profile = if first.preset == "prototype" {
            first
        } else {
            let Some(base) = Profile::preset(&first.preset) else {
                return Err(InputError::new(
                    source,
                    find_key_line(text, "", "preset"),
                    format!("unknown preset '{}' (presets: {})", first.preset, PRESETS.join(", ")),
                ));
            };
            // Pass 2: the file's keys over the preset's values.
            let user: toml::Table = toml::from_str(text).map_err(|e| de_error(text, source, &e))?;
            let mut merged = toml::Table::try_from(&base)
                .map_err(|e| InputError::whole(source, format!("cannot apply the preset: {e}")))?;
            merge(&mut merged, user);
            merged.try_into().map_err(|e: toml::de::Error| InputError::whole(source, e.message().to_string()))?
        };
        profile.check().map_err(|(key, message)| {
            let (section, name) = key.split_once('.').unwrap_or(("", key.as_str()));
            InputError::new(source, find_key_line(text, section, name), format!("{key} {message}"))
        })?;
        Ok(profile)
    }

    /// The profile as TOML text (every key), which [`Profile::from_toml`] reads back.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }
}

fn de_error(text: &str, source: &str, e: &toml::de::Error) -> InputError {
    let line = e.span().map(|r| line_of(text, r.start));
    InputError::new(source, line, e.message().trim().to_string())
}

/// The 1-based line of a byte offset.
fn line_of(text: &str, offset: usize) -> usize {
    text.as_bytes()[..offset.min(text.len())].iter().filter(|b| **b == b'\n').count() + 1
}

/// Recursively puts `over`'s keys into `base`.
fn merge(base: &mut toml::Table, over: toml::Table) {
    for (k, v) in over {
        match (base.get_mut(&k), v) {
            (Some(toml::Value::Table(b)), toml::Value::Table(o)) => merge(b, o),
            (_, v) => {
                base.insert(k, v);
            }
        }
    }
}

/// The line where `key` of `[section]` is set (also as `section.key = ...` at the top level),
/// for errors about values that parse but are out of range.
fn find_key_line(text: &str, section: &str, key: &str) -> Option<usize> {
    let mut current = String::new();
    let dotted = format!("{section}.{key}");
    for (i, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if let Some(h) = line.strip_prefix('[') {
            current = h.trim_end_matches(']').trim().to_string();
            continue;
        }
        let Some((lhs, _)) = line.split_once('=') else { continue };
        let lhs = lhs.trim();
        if (current == section && lhs == key) || (current.is_empty() && !section.is_empty() && lhs == dotted) {
            return Some(i + 1);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_text_is_the_prototype() {
        assert_eq!(Profile::from_toml("", "p.toml").unwrap(), Profile::default());
    }

    #[test]
    fn keys_override_the_defaults() {
        let p =
            Profile::from_toml("name = \"mine\"\n[timing]\ntrail_s = 1.5\n[bars]\nper_tile = 2\n", "p.toml").unwrap();
        assert_eq!(p.name, "mine");
        assert_eq!(p.timing.trail_s, 1.5);
        assert_eq!(p.bars.per_tile, 2);
        assert_eq!(p.display.tile_mm, 52.0);
        assert_eq!(p.closed_loop.follow_slack_s, 0.2);
        let p = Profile::from_toml("[closed_loop]\nfollow_slack_s = 0.5\n", "p.toml").unwrap();
        assert_eq!(p.closed_loop.follow_slack_s, 0.5);
        let e = Profile::from_toml("[closed_loop]\nfollow_slack_s = -1\n", "p.toml").unwrap_err();
        assert_eq!(e.line, Some(2));
    }

    #[test]
    fn a_preset_is_the_base_and_keys_override_it() {
        let p = Profile::from_toml("preset = \"large\"\n[bars]\nper_tile = 1\n", "p.toml").unwrap();
        assert_eq!(p.display.tile_mm, 78.0);
        assert_eq!(p.name, "large");
        assert_eq!(p.bars.per_tile, 1);
        assert_eq!(p.bars.width_mm, 25.0);
    }

    #[test]
    fn unknown_key_is_an_error_naming_the_line() {
        let e = Profile::from_toml("[display]\ntile_mm = 52.0\ntile_size = 3\n", "p.toml").unwrap_err();
        assert_eq!(e.source, "p.toml");
        assert_eq!(e.line, Some(3));
        assert!(e.message.contains("tile_size"), "{}", e.message);
        let e = Profile::from_toml("\n[colour]\n", "p.toml").unwrap_err();
        assert_eq!(e.line, Some(2));
    }

    #[test]
    fn wrong_type_and_bad_toml_name_the_line() {
        let e = Profile::from_toml("[timing]\n\nstep_s = \"slow\"\n", "p.toml").unwrap_err();
        assert_eq!(e.line, Some(3));
        let e = Profile::from_toml("[timing\n", "p.toml").unwrap_err();
        assert_eq!(e.line, Some(1));
    }

    #[test]
    fn value_out_of_range_names_key_and_line() {
        let e = Profile::from_toml("[bars]\nwidth_mm = 20.0\nper_tile = 5\n", "p.toml").unwrap_err();
        assert_eq!(e.line, Some(3));
        assert!(e.message.contains("bars.per_tile"), "{}", e.message);
        let e = Profile::from_toml("display.tile_mm = 80.0\n", "p.toml").unwrap_err();
        assert!(e.message.contains("timing.step_s"), "{}", e.message);
        let e = Profile::from_toml("preset = \"huge\"\n", "p.toml").unwrap_err();
        assert_eq!(e.line, Some(1));
        assert!(e.message.contains("large"));
    }

    #[test]
    fn integers_are_taken_for_numbers() {
        let p = Profile::from_toml("[display]\ntile_mm = 78\n[timing]\nstep_s = 2.43\n", "p.toml").unwrap();
        assert_eq!(p.display.tile_mm, 78.0);
    }

    #[test]
    fn to_toml_round_trips() {
        for name in PRESETS {
            let p = Profile::preset(name).unwrap();
            assert_eq!(Profile::from_toml(&p.to_toml(), "x").unwrap(), p, "{name}");
        }
    }
}
