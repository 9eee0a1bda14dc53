//! The core's named enums as command-line values (`--fill`, `--crossings`,
//! `--placement`): the names and their order are the core's (`ALL`, `name`), the value
//! is read with the core's `FromStr`; only the line of `--help` about each is the
//! command line's own.

use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
use islets::{Crossings, Fill, ParseError, Placement};

/// A core enum given by name on the command line.
pub trait Named: std::str::FromStr<Err = ParseError> + Copy + Send + Sync + 'static {
    /// Every value, in the core's order (its `ALL`).
    const VALUES: &'static [Self];
    /// The value's name (the core's `name`).
    fn name(self) -> &'static str;
    /// What the value does, for `--help`.
    fn help(self) -> &'static str;
}

/// The value parser of a [`Named`] enum: clap checks the name against the core's list
/// (and lists them in `--help` and in its error), the core's `FromStr` reads it.
pub fn parser<T: Named>() -> impl TypedValueParser<Value = T> {
    PossibleValuesParser::new(
        T::VALUES
            .iter()
            .map(|&v| PossibleValue::new(v.name()).help(v.help())),
    )
    .try_map(|name| name.parse::<T>())
}

impl Named for Fill {
    const VALUES: &'static [Self] = &Fill::ALL;

    fn name(self) -> &'static str {
        Fill::name(self)
    }

    fn help(self) -> &'static str {
        match self {
            Fill::EvenOdd => "Land inside an odd number of rings; ring orientation does not matter",
            Fill::Winding => {
                "Land where the rings' winding numbers sum to more than 0, orientation as given \
                 (GeoJSON and WKT rings are oriented by their role: exteriors counter-clockwise, \
                 holes clockwise): overlapping polygons unite"
            }
        }
    }
}

impl Named for Crossings {
    const VALUES: &'static [Self] = &Crossings::ALL;

    fn name(self) -> &'static str {
        Crossings::name(self)
    }

    fn help(self) -> &'static str {
        match self {
            Crossings::Resolve => {
                "Add a point at each crossing, merge overlaps, accept pinched rings"
            }
            Crossings::Refuse => "Stop with the named error instead (no point is added)",
        }
    }
}

impl Named for Placement {
    const VALUES: &'static [Self] = &Placement::ALL;

    fn name(self) -> &'static str {
        Placement::name(self)
    }

    fn help(self) -> &'static str {
        match self {
            Placement::OffCenter => {
                "Its circumcenter, or its off-center when that is nearer its shortest edge"
            }
            Placement::Petal => {
                "The point of its shortest edge's petal making the fewest new bad triangles"
            }
            Placement::Farthest => {
                "Of its usual point and five of its shortest edge's petal, the one farthest \
                 from the six vertices around it (its corners and the apexes across its edges)"
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every value the core lists is offered, and reads back to itself.
    fn offers_every_value<T: Named + PartialEq + std::fmt::Debug>() {
        let cmd = clap::Command::new("t");
        let p = parser::<T>();
        let offered: Vec<String> = p
            .possible_values()
            .expect("a list")
            .map(|v| v.get_name().to_string())
            .collect();
        let names: Vec<&str> = T::VALUES.iter().map(|v| v.name()).collect();
        assert_eq!(offered, names);
        for &v in T::VALUES {
            let got = p.parse_ref(&cmd, None, v.name().as_ref()).expect("parses");
            assert_eq!(got, v);
            assert!(!v.help().is_empty());
        }
        assert!(p.parse_ref(&cmd, None, "nonsense".as_ref()).is_err());
    }

    #[test]
    fn every_core_value_is_offered_and_read() {
        offers_every_value::<Fill>();
        offers_every_value::<Crossings>();
        offers_every_value::<Placement>();
    }
}
