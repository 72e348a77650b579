//! Closed sets of named choices (a quaternion order, a resampling method, a log format, a
//! policy): each is an enum that owns its spellings, and every layer parses through it.
//!
//! [`vocab!`](crate::vocab!) declares such an enum and its [`Vocab`] impl in one place, so a new
//! value is one line: its name is then accepted by `parse`, listed in `ALL` (the table that the
//! Python layer reads for its argument choices and type stubs) and named in every error.
//!
//! ```
//! use quat_core::batch::Order;
//! use quat_core::Vocab;
//! assert_eq!(Order::parse("xyzw"), Ok(Order::Xyzw));
//! assert_eq!(Order::Wxyz.name(), "wxyz");
//! let e = Order::parse("zyxw").unwrap_err();
//! assert_eq!(e.to_string(), "unknown quaternion order \"zyxw\"; choose wxyz or xyzw");
//! ```

use core::fmt;
use core::marker::PhantomData;

/// An enum of named choices. Implemented by [`vocab!`](crate::vocab!); `parse(name())` is the
/// identity on every value of `ALL` (a test walks them all).
pub trait Vocab: Copy + Eq + fmt::Debug + Sized + 'static {
    /// The key of the set in the exported table (`"order"`, `"duplicates"`).
    const KEY: &'static str;
    /// What a value is, in errors (`"quaternion order"`).
    const WHAT: &'static str;
    /// Every value, in the order they are listed to users.
    const ALL: &'static [Self];

    /// The value's one spelling.
    fn name(self) -> &'static str;

    /// The value spelled `s` exactly, or an error listing the choices.
    fn parse(s: &str) -> Result<Self, Unknown<'_, Self>> {
        Self::ALL
            .iter()
            .copied()
            .find(|v| v.name() == s)
            .ok_or(Unknown {
                got: s,
                of: PhantomData,
            })
    }

    /// Every spelling, in the order of `ALL`.
    fn names() -> impl Iterator<Item = &'static str> {
        Self::ALL.iter().map(|v| v.name())
    }
}

/// A name that is not one of `T`'s; its message lists the choices:
/// `unknown quaternion order "zyxw"; choose wxyz or xyzw`.
#[derive(Clone, Copy, PartialEq, Eq)]
pub struct Unknown<'a, T> {
    /// The text that was given.
    pub got: &'a str,
    of: PhantomData<T>,
}

impl<T: Vocab> Unknown<'_, T> {
    /// The choices as a list for a sentence: `a, b or c`.
    pub fn choices(f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let n = T::ALL.len();
        for (k, name) in T::names().enumerate() {
            let sep = match k {
                0 => "",
                _ if k + 1 == n => " or ",
                _ => ", ",
            };
            write!(f, "{sep}{name}")?;
        }
        Ok(())
    }
}

impl<T: Vocab> fmt::Display for Unknown<'_, T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "unknown {} {:?}; choose ", T::WHAT, self.got)?;
        Self::choices(f)
    }
}

impl<T: Vocab> fmt::Debug for Unknown<'_, T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

/// Declares an enum of named choices and its [`Vocab`](crate::Vocab) impl: the type's key in the
/// exported table and what a value is called in errors, then each variant with its spelling.
/// The enum derives `Clone, Copy, Debug, PartialEq, Eq, Hash`; other attributes (a doc comment,
/// `#[derive(Default)]` with a `#[default]` variant) are passed through.
///
/// ```
/// quat_core::vocab! {
///     /// How to treat a rainy day.
///     #[derive(Default)]
///     pub enum Rain("rain", "rain policy") {
///         /// Stay in (the default).
///         #[default]
///         Stay = "stay",
///         /// Take an umbrella.
///         Umbrella = "umbrella",
///     }
/// }
/// use quat_core::Vocab;
/// assert_eq!(Rain::parse("umbrella"), Ok(Rain::Umbrella));
/// assert_eq!(Rain::ALL, &[Rain::Stay, Rain::Umbrella]);
/// ```
#[macro_export]
macro_rules! vocab {
    (
        $(#[$meta:meta])*
        $vis:vis enum $T:ident($key:literal, $what:literal) {
            $( $(#[$vmeta:meta])* $V:ident = $name:literal ),+ $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        $vis enum $T {
            $( $(#[$vmeta])* $V ),+
        }

        impl $crate::Vocab for $T {
            const KEY: &'static str = $key;
            const WHAT: &'static str = $what;
            const ALL: &'static [Self] = &[$($T::$V),+];

            fn name(self) -> &'static str {
                match self {
                    $($T::$V => $name),+
                }
            }
        }
    };
}
