//! The settings' text forms: booleans, `X,Y,Z` lists, `versus`, a value's text from its JSON, and
//! the URL query's percent-encoding (which must read back every value exactly).

use super::*;

/// Three comma-separated finite numbers.
pub(super) fn parse_triple(text: &str) -> Option<[f32; 3]> {
    let parts: Option<Vec<f32>> = text
        .split(',')
        .map(|x| x.trim().parse::<f32>().ok().filter(|v| v.is_finite()))
        .collect();
    <[f32; 3]>::try_from(parts?).ok()
}

/// `versus` as JSON: a method's name, or "none".
pub(super) mod versus_text {
    use crate::noise::params::Method;
    use serde::{Deserialize, Deserializer, Serializer};

    pub const NONE: &str = "none";

    pub fn serialize<S: Serializer>(value: &Option<Method>, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(value.map_or(NONE, Method::name))
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Method>, D::Error> {
        let text = String::deserialize(d)?;
        super::parse_versus(&text).map_err(|e| serde::de::Error::custom(e.message))
    }
}

/// A `versus` value from its text: "none" or a method's name.
pub(super) fn parse_versus(text: &str) -> Result<Option<Method>, ParamError> {
    if text == versus_text::NONE {
        return Ok(None);
    }
    Method::from_name(text).map(Some).ok_or_else(|| {
        let names: Vec<&str> = Method::ALL.iter().map(|m| m.name()).collect();
        display_error(
            "versus",
            format!(
                "'{text}' is not allowed; allowed: none, {}",
                names.join(", ")
            ),
        )
    })
}

pub(super) fn display_error(name: &str, message: String) -> ParamError {
    ParamError {
        name: name.to_string(),
        message,
    }
}

pub(super) fn parse_bool(name: &str, text: &str) -> Result<bool, ParamError> {
    match text {
        "true" | "1" => Ok(true),
        "false" | "0" => Ok(false),
        _ => Err(display_error(
            name,
            format!("'{text}' is not allowed; allowed: true, false"),
        )),
    }
}

/// A setting's text form from its JSON value: strings as they are, lists as `X,Y,Z`, numbers
/// and booleans as JSON writes them.
pub fn setting_text(value: &serde_json::Value) -> Option<String> {
    match value {
        serde_json::Value::String(s) => Some(s.clone()),
        serde_json::Value::Array(items) => Some(
            items
                .iter()
                .map(|v| v.to_string())
                .collect::<Vec<_>>()
                .join(","),
        ),
        serde_json::Value::Number(_) | serde_json::Value::Bool(_) => Some(value.to_string()),
        _ => None,
    }
}

/// Decodes `%XX` escapes and '+' (as a space) of a query component, as URLSearchParams does.
pub fn percent_decode(text: &str) -> String {
    percent_encoding::percent_decode_str(&text.replace('+', " "))
        .decode_utf8_lossy()
        .into_owned()
}

/// What a query value keeps unescaped: letters, digits, `-._~` and the lists' `,`. Everything
/// else, '+' of `1e+38` and '&' included, is escaped, so `apply_query(to_query())` reads back
/// every value exactly.
const QUERY_VALUE: &percent_encoding::AsciiSet = &percent_encoding::NON_ALPHANUMERIC
    .remove(b'-')
    .remove(b'.')
    .remove(b'_')
    .remove(b'~')
    .remove(b',');

/// A query component escaped for `to_query`.
pub fn percent_encode(text: &str) -> String {
    percent_encoding::utf8_percent_encode(text, QUERY_VALUE).to_string()
}
