//! Names of choices (samplers, strategies, problems…) and the error of a name that is none of
//! them.

use std::fmt;

/// An unknown name where one of a fixed set was expected: says what was being named, what was
/// given, and every valid name.
///
/// # Example
/// ```
/// use mcint::sampler::SamplerKind;
///
/// let e = "sobel".parse::<SamplerKind>().unwrap_err();
/// assert_eq!(e.to_string(), "unknown sampler 'sobel'; expected one of uniform, stratified, lhs, sobol, halton");
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnknownName {
    what: &'static str,
    got: String,
    known: Vec<&'static str>,
}

impl UnknownName {
    /// `got` is not a valid `what`; the valid ones are `known`.
    pub fn new(what: &'static str, got: &str, known: &[&'static str]) -> Self {
        UnknownName {
            what,
            got: got.to_owned(),
            known: known.to_vec(),
        }
    }

    /// The name given.
    pub fn got(&self) -> &str {
        &self.got
    }

    /// The valid names.
    pub fn known(&self) -> &[&'static str] {
        &self.known
    }
}

impl fmt::Display for UnknownName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "unknown {} '{}'; expected one of {}",
            self.what,
            self.got,
            self.known.join(", ")
        )
    }
}

impl std::error::Error for UnknownName {}

/// Finds the value named `s` among `all` by `name`, or says which names are valid.
pub(crate) fn parse<T: Copy>(
    what: &'static str,
    s: &str,
    all: &[T],
    name: impl Fn(T) -> &'static str,
) -> Result<T, UnknownName> {
    all.iter().copied().find(|&v| name(v) == s).ok_or_else(|| {
        let known: Vec<&'static str> = all.iter().map(|&v| name(v)).collect();
        UnknownName::new(what, s, &known)
    })
}
