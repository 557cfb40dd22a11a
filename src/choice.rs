//! Named choices of the core (methods, measures, boundary shapes, …): each variant has one
//! name, used on the command line, in reports and in session files.
//!
//! The core parses with [`std::str::FromStr`] and names its variants itself, so that it does
//! not depend on clap; the command line adapts these names to its own parser.

/// An enum whose variants each have a stable, kebab-case name.
pub trait Choice: Sized + Copy + PartialEq + 'static {
    /// Every variant, in the order menus and help list them.
    const ALL: &'static [Self];
    /// What kind of value this is, for error messages ("method", "measure").
    const WHAT: &'static str;
    /// The variant's name.
    fn name(self) -> &'static str;

    /// The variant called `text` (ASCII case ignored).
    fn from_name(text: &str) -> Result<Self, UnknownChoice> {
        Self::ALL
            .iter()
            .copied()
            .find(|v| v.name().eq_ignore_ascii_case(text.trim()))
            .ok_or_else(|| UnknownChoice {
                what: Self::WHAT,
                given: text.to_string(),
                allowed: Self::ALL.iter().map(|v| v.name()).collect(),
            })
    }
}

/// A name that is none of a choice's variants.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown {what} `{given}`; use one of: {}", allowed.join(", "))]
pub struct UnknownChoice {
    pub what: &'static str,
    pub given: String,
    pub allowed: Vec<&'static str>,
}

/// Implements [`std::str::FromStr`] and [`std::fmt::Display`] through [`Choice`].
#[macro_export]
macro_rules! choice_text {
    ($type:ty) => {
        impl std::str::FromStr for $type {
            type Err = $crate::choice::UnknownChoice;
            fn from_str(text: &str) -> Result<Self, Self::Err> {
                <$type as $crate::choice::Choice>::from_name(text)
            }
        }
        impl std::fmt::Display for $type {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str($crate::choice::Choice::name(*self))
            }
        }
    };
}
