//! The coordinate reference system of a terrain, carried from the inputs that name one
//! (GeoJSON, LAS, LandXML) to the outputs that can hold one.

use std::fmt;

/// A coordinate reference system: its WKT when a file gives it, and its EPSG code when
/// one is known (given by the file, or read from the WKT's outermost `AUTHORITY` / `ID`).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Crs {
    /// The WKT (1 or 2), as the file gave it.
    pub wkt: Option<String>,
    /// The EPSG code.
    pub epsg: Option<u32>,
}

impl Crs {
    /// The CRS with EPSG code `code` and no WKT.
    pub fn epsg(code: u32) -> Self {
        Crs {
            wkt: None,
            epsg: Some(code),
        }
    }

    /// The CRS a WKT describes; its EPSG code is the WKT's own last `AUTHORITY["EPSG",..]`
    /// or `ID["EPSG",..]`, which in a well-formed WKT names the whole CRS.
    pub fn from_wkt(wkt: &str) -> Self {
        Crs {
            wkt: Some(wkt.trim().to_string()),
            epsg: epsg_of_wkt(wkt),
        }
    }

    /// The CRS that a name of GeoJSON's (2008) `crs` member or of a user gives:
    /// `urn:ogc:def:crs:EPSG::25832`, `EPSG:25832`, or OGC's `CRS84` (longitude, latitude
    /// on WGS 84, taken as EPSG 4326 with x the longitude). `None` for any other name.
    pub fn from_name(name: &str) -> Option<Self> {
        let n = name.trim();
        let upper = n.to_ascii_uppercase();
        if upper.ends_with(":CRS84") || upper == "CRS84" {
            return Some(Crs::epsg(4326));
        }
        let code = upper
            .strip_prefix("URN:OGC:DEF:CRS:EPSG:")
            .map(|rest| rest.rsplit(':').next().unwrap_or(""))
            .or_else(|| upper.strip_prefix("EPSG:"))?;
        code.parse::<u32>().ok().filter(|&c| c > 0).map(Crs::epsg)
    }

    /// The OGC URN, e.g. `urn:ogc:def:crs:EPSG::25832`, when the EPSG code is known.
    pub fn urn(&self) -> Option<String> {
        self.epsg.map(|c| format!("urn:ogc:def:crs:EPSG::{c}"))
    }

    /// The text of a `.prj` file: the WKT, or `EPSG:code` when only the code is known
    /// (which pyproj's `CRS.from_user_input` and GDAL's `SetFromUserInput` read).
    pub fn prj(&self) -> String {
        match (&self.wkt, self.epsg) {
            (Some(w), _) => w.clone(),
            (None, Some(c)) => format!("EPSG:{c}"),
            (None, None) => String::new(),
        }
    }

    /// Whether the two name the same system: equal EPSG codes when both have one, else
    /// equal WKT.
    pub fn same(&self, other: &Crs) -> bool {
        match (self.epsg, other.epsg) {
            (Some(a), Some(b)) => a == b,
            _ => self.wkt.is_some() && self.wkt == other.wkt,
        }
    }
}

impl fmt::Display for Crs {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.epsg, &self.wkt) {
            (Some(c), _) => write!(f, "EPSG:{c}"),
            (None, Some(w)) => {
                let name: String = w.chars().take(60).collect();
                write!(f, "the CRS {name}...")
            }
            (None, None) => f.write_str("no CRS"),
        }
    }
}

/// The EPSG code of the outermost object's own `AUTHORITY["EPSG","n"]` (WKT 1) or
/// `ID["EPSG",n]` (WKT 2): the one directly inside its brackets. An inner object's
/// identifier (a datum's, a projection method's) names only that part, so a WKT whose
/// outermost object has none has no code.
fn epsg_of_wkt(wkt: &str) -> Option<u32> {
    let bytes = wkt.as_bytes();
    let (mut depth, mut quoted) = (0usize, false);
    let mut found = None;
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        if quoted {
            quoted = c != b'"';
        } else if c == b'"' {
            quoted = true;
        } else if c == b'[' || c == b'(' {
            depth += 1;
        } else if c == b']' || c == b')' {
            depth = depth.saturating_sub(1);
        } else if depth == 1
            && c.is_ascii_alphabetic()
            && (i == 0 || !bytes[i - 1].is_ascii_alphanumeric())
        {
            // An ASCII letter starts a character, so `i` is a boundary of `wkt`.
            if let Some(code) = wkt.get(i..).and_then(identifier_at) {
                found = Some(code);
            }
        }
        i += 1;
    }
    found
}

/// The EPSG code of an `AUTHORITY["EPSG", "n"]` or `ID["EPSG", n]` at the start of `s`.
fn identifier_at(s: &str) -> Option<u32> {
    let upper = s.get(..s.len().min(10))?.to_ascii_uppercase();
    let skip = ["AUTHORITY", "ID"]
        .iter()
        .find(|k| upper.starts_with(*k) && upper[k.len()..].trim_start().starts_with(['[', '(']))?
        .len();
    let rest = s[skip..].trim_start();
    let body = &rest[1..rest.find([']', ')'])?];
    let mut args = body.split(',').map(|a| a.trim().trim_matches('"'));
    if !args.next()?.eq_ignore_ascii_case("EPSG") {
        return None;
    }
    args.next()?.parse::<u32>().ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn epsg_code_of_the_outermost_object() {
        let wkt1 = r#"PROJCS["ETRS89 / UTM zone 32N",GEOGCS["ETRS89",AUTHORITY["EPSG","4258"]],UNIT["metre",1,AUTHORITY["EPSG","9001"]],AUTHORITY["EPSG","25832"]]"#;
        assert_eq!(Crs::from_wkt(wkt1).epsg, Some(25832));
        let wkt2 = r#"PROJCRS["WGS 84 / UTM zone 33N",BASEGEOGCRS["WGS 84",ID["EPSG",4326]],ID["EPSG",32633]]"#;
        assert_eq!(Crs::from_wkt(wkt2).epsg, Some(32633));
        assert_eq!(Crs::from_wkt(r#"LOCAL_CS["site grid"]"#).epsg, None);
        // An inner identifier (the projection method's) is not the CRS's.
        let inner = r#"PROJCRS["x",BASEGEOGCRS["WGS 84",ID["EPSG",4326]],CONVERSION["tm",METHOD["Transverse Mercator",ID["EPSG",9807]]]]"#;
        assert_eq!(Crs::from_wkt(inner).epsg, None);
        // Text that is not ASCII (a degree sign next to a keyword) is no trouble.
        let unicode = "GEOGCS[\"x\",UNIT[\"°\",1],°ID[\"EPSG\",4326],AUTHORITY[\"EPSG\",\"4258\"]]";
        assert_eq!(Crs::from_wkt(unicode).epsg, Some(4258));
        // Brackets in a quoted name do not count.
        let quoted = r#"GEOGCS["a [b] (c",AUTHORITY["EPSG","4258"]]"#;
        assert_eq!(Crs::from_wkt(quoted).epsg, Some(4258));
        assert_eq!(Crs::epsg(25832).prj(), "EPSG:25832");
        assert!(Crs::epsg(4326).same(&Crs::from_wkt(r#"GEOGCS["x",ID["EPSG",4326]]"#)));
        assert!(!Crs::epsg(4326).same(&Crs::epsg(4258)));
        assert_eq!(
            Crs::from_name("urn:ogc:def:crs:EPSG::25832"),
            Some(Crs::epsg(25832))
        );
        assert_eq!(
            Crs::from_name("urn:ogc:def:crs:EPSG:6.6:2056"),
            Some(Crs::epsg(2056))
        );
        assert_eq!(Crs::from_name("EPSG:4258"), Some(Crs::epsg(4258)));
        assert_eq!(
            Crs::from_name("urn:ogc:def:crs:OGC:1.3:CRS84"),
            Some(Crs::epsg(4326))
        );
        assert_eq!(Crs::from_name("site grid"), None);
        assert_eq!(Crs::from_name("EPSG:x"), None);
    }
}
