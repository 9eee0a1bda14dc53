//! How to triangulate: the domain, the fill rule, crossings, quality refinement, threads,
//! the islet search stack and the observer. The enums read and print their names
//! ([`FromStr`], [`Display`](fmt::Display)), as the command line and Python spell them.

use core::fmt;
use core::num::NonZeroUsize;
use core::str::FromStr;

use crate::error::Error;
use crate::output::{Observer, Phase, Quiet};

/// Which triangles make up the domain.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Domain {
    /// Regions by nesting parity, as CGAL's `mark_domain_in_triangulation`: outside every
    /// ring is out, inside an outermost ring is land (depth 0), a ring inside it is an
    /// islet (depth 1), a ring inside that is an island (depth 2, land), and so on. With no
    /// rings at all the domain is the convex hull.
    #[default]
    Nesting,
    /// The convex hull is the outer boundary (depth 0) and every outermost ring is an
    /// islet (depth 1); nesting continues below that.
    ConvexHull,
    /// Triangle-style: every ring and breakline is a plain constraint; the triangles
    /// reachable from each hole seed, and from the convex hull, without crossing a
    /// constraint are removed (when there is at least one constraint).
    HoleSeeds,
}

/// Which points are inside the rings: the fill rule (docs/topology.md).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Fill {
    /// Land where a point lies inside an odd number of rings (the sum of the rings'
    /// winding numbers is odd). Where rings nest without sharing edges this is the nesting
    /// parity; ring edges that overlap cancel in pairs. Ring orientation does not matter.
    #[default]
    EvenOdd,
    /// Land where the sum of the rings' winding numbers is positive, orientation as given
    /// (exteriors counter-clockwise, holes clockwise, as OGC and RFC 7946): overlapping
    /// polygons unite, polygons sharing edges merge.
    Winding,
}

/// What to do where constraint segments cross.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Crossings {
    /// Split both segments at one added (Steiner) point at the intersection; merge
    /// overlapping pieces; accept rings that pass a point twice or cross themselves.
    #[default]
    Resolve,
    /// Refuse crossings, overlaps and self-touching rings with a named error, and add no
    /// point (the behaviour of islets 0.1).
    Refuse,
}

/// Quality refinement: Delaunay refinement of the finished mesh until every triangle of
/// the domain meets the criteria (docs/refinement.md). Off by default
/// ([`Quality::OFF`]). Refinement adds points (numbered after the input's and the
/// crossings', in [`Output::steiner`](crate::Output::steiner)), so it needs [`Options::steiner_capacity`](crate::Options::steiner_capacity).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quality {
    /// Smallest angle every triangle should have, in degrees, above 0 and below 60;
    /// `None`: no angle criterion. Met for every bound up to 30 except where the input
    /// forces a smaller angle (docs/refinement.md); above 30 a best effort within the
    /// budget.
    pub min_angle: Option<f64>,
    /// Largest triangle area, positive and finite; `None`: no limit.
    pub max_area: Option<f64>,
    /// Most points refinement may add (`None`: no limit); when they run out, refinement
    /// stops and [`Summary::left_budget`](crate::Summary::left_budget) counts the triangles still failing a criterion.
    pub max_steiner: Option<usize>,
    /// Split constraint segments (rings, breaklines, the hull as the domain's edge) where
    /// they are encroached; `false` keeps every input segment whole (Triangle's `-Y`), at
    /// the cost of triangles left below the criteria ([`Summary::left_unsplit`](crate::Summary::left_unsplit)).
    pub split_segments: bool,
    /// Where a triangle below the angle bound gets its point (docs/refinement.md).
    pub placement: Placement,
}

/// Where refinement puts the point of a triangle below the angle bound.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Placement {
    /// Its circumcenter, or its off-center (Üngör) when that is nearer its shortest edge,
    /// as Triangle does (the default of islets 0.3; `ISLETS_PLACEMENT_OFF_CENTER` in C).
    OffCenter,
    /// The point of its shortest edge's petal whose cavity makes the fewest new triangles
    /// below the bound, among 10 (after Erten and Üngör's locally optimal Steiner points):
    /// on the inputs of `benches/run.sh` 0.66 to 0.98 of [`Placement::OffCenter`]'s
    /// points, in 1.2 to 1.6 times its time (benches/RESULTS-refine.md).
    Petal,
    /// The point among its usual one and five of its shortest edge's petal that lies
    /// farthest from the six vertices around the triangle (its corners and the apexes
    /// across its edges): on the inputs of `benches/run.sh` 0.77 to 0.98 of
    /// [`Placement::OffCenter`]'s points (0.43 to 0.77 of Triangle `pq30`'s) in fewer
    /// instructions, the fewer points paying for the choice (docs/refinement.md). The default since islets 0.4: the only placement that meets issue
    /// #13's targets against Triangle on every input of `benches/run.sh`.
    #[default]
    Farthest,
}

impl Quality {
    /// No refinement.
    pub const OFF: Quality = Quality {
        min_angle: None,
        max_area: None,
        max_steiner: None,
        split_segments: true,
        placement: Placement::Farthest,
    };

    /// Refinement to a smallest angle of `degrees`, with no area limit or budget.
    pub const fn angle(degrees: f64) -> Quality {
        Quality {
            min_angle: Some(degrees),
            ..Quality::OFF
        }
    }

    /// Does this ask for refinement at all?
    pub fn is_on(&self) -> bool {
        self.min_angle.is_some() || self.max_area.is_some()
    }

    /// The angle bound in degrees, 0 without one (the criteria's form).
    #[cfg(any(feature = "refine", feature = "check"))]
    pub(crate) fn angle_bound(&self) -> f64 {
        self.min_angle.unwrap_or(0.0)
    }

    /// The area bound, infinity without one (the criteria's form).
    #[cfg(any(feature = "refine", feature = "check"))]
    pub(crate) fn area_bound(&self) -> f64 {
        self.max_area.unwrap_or(f64::INFINITY)
    }
}

impl Default for Quality {
    fn default() -> Self {
        Quality::OFF
    }
}

/// With the `parallel` feature, each thread of the Delaunay phase triangulates a strip of at
/// least this many points ([`Options::threads`](crate::Options::threads)): fewer cost more in threads than they save.
pub const MIN_STRIP_POINTS: usize = 1024;

/// With the `parallel` feature, the most threads the Delaunay phase starts, whatever
/// [`Options::threads`](crate::Options::threads) asks.
pub const MAX_THREADS: usize = 64;

/// Capacity of the islet search stack ([`Options::search_stack`]), in entries of 4 bytes.
pub const DEFAULT_STACK: usize = 1024;

/// How to triangulate. Every field has a default ([`Options::DEFAULT`]); set the ones you
/// need with struct update syntax:
///
/// ```
/// use islets::{Domain, Options, Quality};
/// let options = Options { domain: Domain::HoleSeeds, quality: Quality::angle(30.0), ..Options::DEFAULT };
/// assert!(options.quality.is_on());
/// ```
#[derive(Clone, Copy)]
pub struct Options<'a> {
    /// Which triangles make up the domain.
    pub domain: Domain,
    /// Keep islet triangles (with their region id) instead of removing them.
    pub keep_islets: bool,
    /// Region ids and depths for every kept triangle in delete mode too ([`Mesh`]'s
    /// `regions` and `depths`; land is region 0, its depth tells an island from the outer
    /// land). In keep mode they are always given. [`triangulate_into`](crate::triangulate_into) writes them into
    /// [`Output::regions`] and [`Output::depths`] whenever those are given.
    ///
    /// [`Mesh`]: crate::Mesh
    /// [`Output::regions`]: crate::Output::regions
    /// [`Output::depths`]: crate::Output::depths
    pub regions: bool,
    /// The fill rule for regions.
    pub fill: Fill,
    /// Crossing constraints: resolved with added points, or refused.
    pub crossings: Crossings,
    /// Most points [`triangulate_into`](crate::triangulate_into) may add (with [`Crossings::Resolve`] or
    /// [`Options::quality`](crate::Options::quality)), crossings and refinement together; the workspace
    /// ([`sizing::workspace_words`]) and [`Output::steiner`](crate::Output::steiner) are sized for it. Running out
    /// is [`Error::SteinerCapacity`]. [`triangulate`] sizes it itself
    /// ([`sizing::with_room`]).
    ///
    /// [`triangulate`]: crate::triangulate
    /// [`sizing::workspace_words`]: crate::sizing::workspace_words
    /// [`sizing::with_room`]: crate::sizing::with_room
    /// [`Error::SteinerCapacity`]: crate::Error::SteinerCapacity
    pub steiner_capacity: usize,
    /// Of [`Options::steiner_capacity`](crate::Options::steiner_capacity), the most points crossings may add (with
    /// [`Crossings::Resolve`]); `None`: all of it. Only these take room in the
    /// workspace's edge table (about 270 bytes each; docs/memory.md), so a refinement
    /// that expects few crossings needs far less workspace with a small value here.
    /// Running out is [`Error::SteinerCapacity`] with this capacity. [`triangulate`]
    /// sizes it itself.
    ///
    /// [`triangulate`]: crate::triangulate
    /// [`Error::SteinerCapacity`]: crate::Error::SteinerCapacity
    pub crossing_capacity: Option<usize>,
    /// Quality refinement ([`Quality::OFF`]: none).
    pub quality: Quality,
    /// Threads for the Delaunay phase, `None` for as many as the machine has. Both entry
    /// points honour it with the `parallel` feature, for inputs of at least two strips of
    /// [`MIN_STRIP_POINTS`] points (at most [`MAX_THREADS`]) and without refinement (whose
    /// order follows the mesh's memory layout). Several threads allocate the strips'
    /// copies of the points (24 bytes per point) and a byte per triangle, also in
    /// [`triangulate_into`](crate::triangulate_into); on one thread `triangulate_into` allocates nothing, while
    /// [`triangulate`] builds on a copy of the points in insertion order (from 65,536
    /// points), the same mesh slot for slot. [`Summary::threads`](crate::Summary::threads) says how many ran. The
    /// triangles are the same for any number of threads (docs/threads.md); only their
    /// order in the output differs.
    ///
    /// [`triangulate`]: crate::triangulate
    pub threads: Option<NonZeroUsize>,
    /// Entries of the islet search stack, at most [`DEFAULT_STACK`] (the default). The
    /// result is the same for every size; a small stack only costs rescans of the spill
    /// set (for tests of that path).
    pub search_stack: NonZeroUsize,
    /// Told of each phase as it starts, and of progress within it.
    pub observer: Option<&'a (dyn Observer + Sync)>,
}

impl Options<'_> {
    /// The defaults, usable in `const` items: nesting domain, delete mode, even-odd fill,
    /// crossings resolved, no added points, no refinement, every core, the full search
    /// stack, no observer.
    pub const DEFAULT: Options<'static> = Options {
        domain: Domain::Nesting,
        keep_islets: false,
        regions: false,
        fill: Fill::EvenOdd,
        crossings: Crossings::Resolve,
        steiner_capacity: 0,
        crossing_capacity: None,
        quality: Quality::OFF,
        threads: None,
        search_stack: NonZeroUsize::new(DEFAULT_STACK).unwrap(),
        observer: None,
    };

    /// Checks the options' ranges: `quality.min_angle` above 0 and below 60,
    /// `quality.max_area` positive and finite, `search_stack` at most [`DEFAULT_STACK`].
    /// Both entry points and [`sizing::workspace_words`](crate::sizing::workspace_words)
    /// check this first.
    pub fn check(&self) -> Result<(), Error> {
        self.check_features()?;
        let q = &self.quality;
        if let Some(angle) = q.min_angle {
            if !(angle > 0.0 && angle < 60.0) {
                return Err(Error::InvalidOption {
                    option: "quality.min_angle",
                    value: angle,
                });
            }
        }
        if let Some(area) = q.max_area {
            if !(area > 0.0 && area.is_finite()) {
                return Err(Error::InvalidOption {
                    option: "quality.max_area",
                    value: area,
                });
            }
        }
        if self.search_stack.get() > DEFAULT_STACK {
            return Err(Error::InvalidOption {
                option: "search_stack",
                value: self.search_stack.get() as f64,
            });
        }
        Ok(())
    }

    /// The options a stage left out of this build would serve ([`Error::FeatureOff`]):
    /// the winding rule without feature `resolve`, a quality without `refine`. Without
    /// `resolve`, [`Crossings::Resolve`] refuses crossings as [`Crossings::Refuse`] does.
    fn check_features(&self) -> Result<(), Error> {
        if !cfg!(feature = "resolve") && self.fill == Fill::Winding {
            return Err(Error::FeatureOff {
                option: "fill",
                feature: "resolve",
            });
        }
        if !cfg!(feature = "refine") && self.quality.is_on() {
            return Err(Error::FeatureOff {
                option: "quality",
                feature: "refine",
            });
        }
        Ok(())
    }

    /// Are crossings resolved? [`Crossings::Resolve`] in a build with feature `resolve`.
    pub(crate) fn resolves(&self) -> bool {
        cfg!(feature = "resolve") && self.crossings == Crossings::Resolve
    }

    /// The options without the observer: for comparing, copying across threads, or
    /// keeping beyond the observer's lifetime.
    pub fn without_observer(&self) -> Options<'static> {
        Options {
            observer: None,
            ..*self
        }
    }

    /// Tells the observer (if any) that `phase` starts.
    pub(crate) fn phase(&self, phase: Phase) {
        self.observer_or_quiet().phase(phase);
    }

    /// The observer, or one that ignores everything.
    pub(crate) fn observer_or_quiet(&self) -> &(dyn Observer + Sync) {
        self.observer.unwrap_or(&Quiet)
    }
}

impl Default for Options<'_> {
    fn default() -> Self {
        Options::DEFAULT
    }
}

impl fmt::Debug for Options<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Options")
            .field("domain", &self.domain)
            .field("keep_islets", &self.keep_islets)
            .field("regions", &self.regions)
            .field("fill", &self.fill)
            .field("crossings", &self.crossings)
            .field("steiner_capacity", &self.steiner_capacity)
            .field("crossing_capacity", &self.crossing_capacity)
            .field("quality", &self.quality)
            .field("threads", &self.threads)
            .field("search_stack", &self.search_stack)
            .field("observer", &self.observer.map(|_| "Some(..)"))
            .finish()
    }
}

/// Equal when every field is; observers are equal when they are the same object.
impl PartialEq for Options<'_> {
    fn eq(&self, other: &Self) -> bool {
        let same_observer = match (self.observer, other.observer) {
            (None, None) => true,
            (Some(a), Some(b)) => core::ptr::addr_eq(a, b),
            _ => false,
        };
        same_observer
            && (
                self.domain,
                self.keep_islets,
                self.regions,
                self.fill,
                self.crossings,
            ) == (
                other.domain,
                other.keep_islets,
                other.regions,
                other.fill,
                other.crossings,
            )
            && (
                self.steiner_capacity,
                self.crossing_capacity,
                self.threads,
                self.search_stack,
            ) == (
                other.steiner_capacity,
                other.crossing_capacity,
                other.threads,
                other.search_stack,
            )
            && self.quality == other.quality
    }
}

/// Names for an enum's variants: `ALL`, `name`, [`Display`](fmt::Display) and
/// [`FromStr`] (which also takes `_` for `-`).
macro_rules! named {
    ($ty:ident, $what:literal, [$($variant:ident = $name:literal),+ $(,)?]) => {
        impl $ty {
            /// Every variant, in declaration order.
            pub const ALL: [$ty; [$($name),+].len()] = [$($ty::$variant),+];

            /// The variant's name, as [`FromStr`] reads it.
            pub const fn name(self) -> &'static str {
                match self {
                    $($ty::$variant => $name,)+
                }
            }
        }

        impl fmt::Display for $ty {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(self.name())
            }
        }

        impl FromStr for $ty {
            type Err = ParseError;

            fn from_str(s: &str) -> Result<Self, ParseError> {
                $ty::ALL
                    .into_iter()
                    .find(|v| same_name(v.name(), s))
                    .ok_or_else(|| ParseError::new($what, s, &[$($name),+]))
            }
        }
    };
}

named!(
    Domain,
    "domain",
    [
        Nesting = "nesting",
        ConvexHull = "convex-hull",
        HoleSeeds = "hole-seeds"
    ]
);
named!(
    Fill,
    "fill rule",
    [EvenOdd = "even-odd", Winding = "winding"]
);
named!(
    Crossings,
    "crossings",
    [Resolve = "resolve", Refuse = "refuse"]
);
named!(
    Placement,
    "placement",
    [
        OffCenter = "off-center",
        Petal = "petal",
        Farthest = "farthest"
    ]
);

/// Is `given` the name `name`, with `_` accepted for `-`?
fn same_name(name: &str, given: &str) -> bool {
    name.len() == given.len()
        && name
            .bytes()
            .zip(given.bytes())
            .all(|(a, b)| a == b || (a == b'-' && b == b'_'))
}

/// Bytes of the rejected text a [`ParseError`] keeps.
const KEPT: usize = 32;

/// A name that is not one of an enum's variants. Its message names what was parsed, the
/// text (up to 32 bytes) and the names expected.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ParseError {
    what: &'static str,
    text: [u8; KEPT],
    len: usize,
    cut: bool,
    expected: &'static [&'static str],
}

impl ParseError {
    fn new(what: &'static str, given: &str, expected: &'static [&'static str]) -> ParseError {
        let mut len = given.len().min(KEPT);
        while !given.is_char_boundary(len) {
            len -= 1;
        }
        let mut text = [0u8; KEPT];
        text[..len].copy_from_slice(&given.as_bytes()[..len]);
        ParseError {
            what,
            text,
            len,
            cut: len < given.len(),
            expected,
        }
    }

    /// What was parsed: "domain", "fill rule", "crossings" or "placement".
    pub fn what(&self) -> &'static str {
        self.what
    }

    /// The names that would have been accepted.
    pub fn expected(&self) -> &'static [&'static str] {
        self.expected
    }
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let text = core::str::from_utf8(&self.text[..self.len]).unwrap_or("");
        let more = if self.cut { "..." } else { "" };
        write!(f, "unknown {} '{text}{more}' (expected ", self.what)?;
        for (i, name) in self.expected.iter().enumerate() {
            let sep = match i {
                0 => "",
                _ if i + 1 == self.expected.len() => " or ",
                _ => ", ",
            };
            write!(f, "{sep}{name}")?;
        }
        f.write_str(")")
    }
}

impl core::error::Error for ParseError {}

#[cfg(test)]
mod tests {
    use super::*;
    use std::string::ToString;

    #[test]
    fn every_name_reads_back_to_its_variant() {
        for d in Domain::ALL {
            assert_eq!(d.to_string().parse::<Domain>(), Ok(d));
        }
        for f in Fill::ALL {
            assert_eq!(f.to_string().parse::<Fill>(), Ok(f));
        }
        for c in Crossings::ALL {
            assert_eq!(c.to_string().parse::<Crossings>(), Ok(c));
        }
        for p in Placement::ALL {
            assert_eq!(p.to_string().parse::<Placement>(), Ok(p));
        }
        assert_eq!("hole_seeds".parse::<Domain>(), Ok(Domain::HoleSeeds));
        assert_eq!("off_center".parse::<Placement>(), Ok(Placement::OffCenter));
    }

    #[test]
    fn an_unknown_name_is_named_with_the_expected_ones() {
        let e = "hull".parse::<Domain>().unwrap_err();
        assert_eq!(
            e.to_string(),
            "unknown domain 'hull' (expected nesting, convex-hull or hole-seeds)"
        );
        let long = "x".repeat(40);
        let e = long.parse::<Fill>().unwrap_err();
        assert!(
            e.to_string()
                .contains(&std::format!("'{}...'", "x".repeat(32))),
            "{e}"
        );
        assert!("Nesting".parse::<Domain>().is_err(), "names are lower case");
        assert!("even-odd ".parse::<Fill>().is_err());
    }

    #[test]
    fn check_names_the_option_out_of_its_range() {
        let bad = [
            (Quality::angle(0.0), "quality.min_angle"),
            (Quality::angle(60.0), "quality.min_angle"),
            (Quality::angle(f64::NAN), "quality.min_angle"),
            (
                Quality {
                    max_area: Some(0.0),
                    ..Quality::OFF
                },
                "quality.max_area",
            ),
            (
                Quality {
                    max_area: Some(f64::INFINITY),
                    ..Quality::OFF
                },
                "quality.max_area",
            ),
        ];
        for (quality, name) in bad {
            let o = Options {
                quality,
                ..Options::DEFAULT
            };
            match o.check() {
                Err(Error::InvalidOption { option, .. }) => assert_eq!(option, name),
                r => panic!("{quality:?}: {r:?}"),
            }
        }
        let deep = Options {
            search_stack: NonZeroUsize::new(DEFAULT_STACK + 1).unwrap(),
            ..Options::DEFAULT
        };
        assert!(matches!(
            deep.check(),
            Err(Error::InvalidOption {
                option: "search_stack",
                ..
            })
        ));
        assert_eq!(
            Options {
                quality: Quality::angle(30.0),
                ..Options::DEFAULT
            }
            .check(),
            Ok(())
        );
        assert_eq!(Options::DEFAULT.check(), Ok(()));
    }

    #[test]
    fn options_compare_their_observer_by_address() {
        struct Watch(#[allow(dead_code)] u8);
        impl Observer for Watch {}
        let (a, b) = (Watch(0), Watch(1));
        let with_a = Options {
            observer: Some(&a),
            ..Options::DEFAULT
        };
        assert_eq!(with_a, with_a);
        assert_ne!(
            with_a,
            Options {
                observer: Some(&b),
                ..Options::DEFAULT
            }
        );
        assert_ne!(with_a, Options::DEFAULT);
        assert_eq!(with_a.without_observer(), Options::DEFAULT);
    }
}
