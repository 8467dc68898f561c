//! Fixed-size arrays of the input files (scenes, gains files, the robot data file) read with
//! their length checked on both sides.
//!
//! serde's `[T; N]` reads N elements and leaves the rest to the format, and `toml` drops them:
//! `q = [...]` with 9 values would load as its first 8 while 7 are refused. Every fixed-size
//! array of a file schema is read through [`exact`] (or [`exact_opt`], [`exact_vec`]) instead:
//!
//! ```
//! #[derive(serde::Deserialize)]
//! struct Stand {
//!     #[serde(deserialize_with = "uam_model::fixed_len::exact")]
//!     top: [f64; 3],
//! }
//! let s: Stand = toml::from_str("top = [1, 2, 3]").unwrap();
//! assert_eq!(s.top, [1.0, 2.0, 3.0]);
//! let e = toml::from_str::<Stand>("top = [1, 2, 3, 4]").err().unwrap();
//! assert!(e.message().contains("invalid length 4, expected an array of length 3"));
//! ```
//!
//! The message is serde's own for a short array ("invalid length L, expected an array of
//! length N"), so both sides read the same.

use std::fmt;
use std::marker::PhantomData;

use serde::de::{Deserialize, Deserializer, Error, IgnoredAny, SeqAccess, Visitor};

/// An array of exactly `N` elements; any other length is an `invalid_length` error.
struct Exact<T, const N: usize>([T; N]);

struct ExactVisitor<T, const N: usize>(PhantomData<T>);

impl<'de, T: Deserialize<'de>, const N: usize> Visitor<'de> for ExactVisitor<T, N> {
    type Value = Exact<T, N>;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "an array of length {N}")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
        let mut items = Vec::with_capacity(N);
        while items.len() < N {
            match seq.next_element()? {
                Some(x) => items.push(x),
                None => return Err(A::Error::invalid_length(items.len(), &self)),
            }
        }
        // The extras are counted, whatever their type, for the message.
        let mut len = N;
        while seq.next_element::<IgnoredAny>()?.is_some() {
            len += 1;
        }
        if len != N {
            return Err(A::Error::invalid_length(len, &self));
        }
        match items.try_into() {
            Ok(a) => Ok(Exact(a)),
            Err(_) => Err(A::Error::invalid_length(len, &self)),
        }
    }
}

impl<'de, T: Deserialize<'de>, const N: usize> Deserialize<'de> for Exact<T, N> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_seq(ExactVisitor(PhantomData))
    }
}

/// `#[serde(deserialize_with = "uam_model::fixed_len::exact")]` for a `[T; N]` field.
pub fn exact<'de, D: Deserializer<'de>, T: Deserialize<'de>, const N: usize>(
    d: D,
) -> Result<[T; N], D::Error> {
    Exact::<T, N>::deserialize(d).map(|e| e.0)
}

/// [`exact`] for an `Option<[T; N]>` field (with `#[serde(default)]`: absent is `None`).
pub fn exact_opt<'de, D: Deserializer<'de>, T: Deserialize<'de>, const N: usize>(
    d: D,
) -> Result<Option<[T; N]>, D::Error> {
    Option::<Exact<T, N>>::deserialize(d).map(|o| o.map(|e| e.0))
}

/// [`exact`] for each element of a `Vec<[T; N]>` field (any number of elements, each of N).
pub fn exact_vec<'de, D: Deserializer<'de>, T: Deserialize<'de>, const N: usize>(
    d: D,
) -> Result<Vec<[T; N]>, D::Error> {
    Vec::<Exact<T, N>>::deserialize(d).map(|v| v.into_iter().map(|e| e.0).collect())
}

#[cfg(test)]
mod tests {
    use serde::Deserialize;

    #[derive(Debug, Deserialize, PartialEq)]
    struct Fields {
        #[serde(deserialize_with = "super::exact")]
        a: [f64; 3],
        #[serde(default, deserialize_with = "super::exact_opt")]
        b: Option<[f64; 2]>,
        #[serde(default, deserialize_with = "super::exact_vec")]
        c: Vec<[f64; 2]>,
    }

    fn list(n: usize) -> String {
        let v: Vec<String> = (0..n).map(|i| format!("{i}.5")).collect();
        format!("[{}]", v.join(", "))
    }

    #[test]
    fn only_the_declared_length_is_accepted() {
        for n in 0..=8 {
            let a = toml::from_str::<Fields>(&format!("a = {}", list(n)));
            assert_eq!(a.is_ok(), n == 3, "a with {n}: {a:?}");
            let b = toml::from_str::<Fields>(&format!("a = {}\nb = {}", list(3), list(n)));
            assert_eq!(b.is_ok(), n == 2, "b with {n}: {b:?}");
            let c = toml::from_str::<Fields>(&format!(
                "a = {}\nc = [{}, {}]",
                list(3),
                list(2),
                list(n)
            ));
            assert_eq!(c.is_ok(), n == 2, "c with {n}: {c:?}");
            if n != 3 {
                let e = a.unwrap_err();
                assert!(
                    e.message().contains(&format!(
                        "invalid length {n}, expected an array of length 3"
                    )),
                    "{e}"
                );
            }
        }
        let f: Fields = toml::from_str("a = [1, 2, 3]\nc = [[1, 2]]").unwrap();
        assert_eq!(
            f,
            Fields {
                a: [1.0, 2.0, 3.0],
                b: None,
                c: vec![[1.0, 2.0]]
            }
        );
    }

    #[test]
    fn extras_of_another_type_are_counted_too() {
        let e = toml::from_str::<Fields>("a = [1, 2, 3, \"x\", {}]").unwrap_err();
        assert!(e.message().contains("invalid length 5"), "{e}");
    }
}
