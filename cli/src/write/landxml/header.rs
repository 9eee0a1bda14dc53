//! The head of the document: the root element with its date and time, `Units`,
//! `CoordinateSystem` and `Application`.

use std::io::{self, Write};
use std::time::{SystemTime, UNIX_EPOCH};

use quick_xml::escape::escape;

use super::NAMESPACE;
use crate::terrain::Terrain;

/// The root element's start tag. Its date and time are the moment of writing in UTC, or
/// `SOURCE_DATE_EPOCH` (seconds since 1970) when set, for reproducible files.
pub fn root(w: &mut dyn Write) -> io::Result<()> {
    let secs = std::env::var("SOURCE_DATE_EPOCH")
        .ok()
        .and_then(|s| s.trim().parse::<i64>().ok())
        .unwrap_or_else(|| {
            SystemTime::now()
                .duration_since(UNIX_EPOCH)
                .map_or(0, |d| i64::try_from(d.as_secs()).unwrap_or(0))
        });
    let ([y, mo, d], [h, mi, s]) = civil_date_time(secs);
    writeln!(
        w,
        r#"<LandXML xmlns="{NAMESPACE}" version="1.2" date="{y:04}-{mo:02}-{d:02}" time="{h:02}:{mi:02}:{s:02}">"#
    )
}

/// The UTC calendar date `[year, month, day]` and time `[hour, minute, second]` of
/// `secs` seconds since 1970-01-01T00:00:00Z (the proleptic Gregorian calendar).
pub fn civil_date_time(secs: i64) -> ([i64; 3], [i64; 3]) {
    let days = secs.div_euclid(86_400);
    let rem = secs.rem_euclid(86_400);
    // Days since 0000-03-01, in 400-year eras of 146 097 days; a year starts in March,
    // so that the leap day is the last of its year.
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    ([year, month, day], [rem / 3600, rem % 3600 / 60, rem % 60])
}

/// The linear unit the coordinates are in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LinearUnit {
    /// Metres (the default).
    Meter,
    /// The international foot.
    Foot,
    /// The US survey foot.
    UsSurveyFoot,
}

/// The linear unit of the terrain's CRS: a foot when a `UNIT` or `LENGTHUNIT` of its
/// WKT is named for one (the US survey foot when the name says "US" or "survey"),
/// otherwise metres (also with no CRS, or only an EPSG code). A simple reading: the
/// coordinates are written as given, the unit only labels them.
pub fn linear_unit(t: &Terrain) -> LinearUnit {
    let Some(wkt) = t.crs.as_ref().and_then(|c| c.wkt.as_deref()) else {
        return LinearUnit::Meter;
    };
    let upper = wkt.to_ascii_uppercase();
    let mut unit = LinearUnit::Meter;
    let mut from = 0;
    while let Some(i) = upper[from..].find("UNIT[") {
        let at = from + i;
        from = at + 5;
        let keyword_start = upper[..at]
            .rfind(|c: char| !c.is_ascii_alphabetic())
            .map_or(0, |k| k + 1);
        let keyword = &upper[keyword_start..at];
        if !(keyword.is_empty() || keyword == "LENGTH") {
            continue;
        }
        let name: String = upper[from..]
            .trim_start()
            .trim_start_matches('"')
            .chars()
            .take_while(|&c| c != '"' && c != ',' && c != ']')
            .collect();
        if name.contains("FOOT") || name.contains("FEET") || name.starts_with("FT") {
            unit = if name.contains("US") || name.contains("SURVEY") {
                LinearUnit::UsSurveyFoot
            } else {
                LinearUnit::Foot
            };
        }
    }
    unit
}

/// `Units`: `Metric` in metres, or `Imperial` in (US survey) feet, by [`linear_unit`].
pub fn units(w: &mut dyn Write, t: &Terrain) -> io::Result<()> {
    writeln!(w, "  <Units>")?;
    match linear_unit(t) {
        LinearUnit::Meter => writeln!(
            w,
            r#"    <Metric areaUnit="squareMeter" linearUnit="meter" volumeUnit="cubicMeter" temperatureUnit="celsius" pressureUnit="milliBars"/>"#
        )?,
        unit => writeln!(
            w,
            r#"    <Imperial areaUnit="squareFoot" linearUnit="{}" volumeUnit="cubicFeet" temperatureUnit="fahrenheit" pressureUnit="inchHG"/>"#,
            if unit == LinearUnit::Foot {
                "foot"
            } else {
                "USSurveyFoot"
            }
        )?,
    }
    writeln!(w, "  </Units>")
}

/// `CoordinateSystem` with the EPSG code and the WKT (`ogcWktCode`) the terrain's CRS
/// has; nothing without a CRS.
pub fn coordinate_system(w: &mut dyn Write, t: &Terrain) -> io::Result<()> {
    let Some(crs) = &t.crs else {
        return Ok(());
    };
    if crs.epsg.is_none() && crs.wkt.is_none() {
        return Ok(());
    }
    write!(w, "  <CoordinateSystem")?;
    if let Some(code) = crs.epsg {
        write!(w, r#" epsgCode="{code}""#)?;
    }
    if let Some(wkt) = &crs.wkt {
        // A newline in an attribute would read back as a space: write it as a reference.
        let text = escape(wkt.as_str())
            .replace('\n', "&#10;")
            .replace('\t', "&#9;");
        write!(w, r#" ogcWktCode="{text}""#)?;
    }
    writeln!(w, "/>")
}

/// `Application`: islets and its version.
pub fn application(w: &mut dyn Write) -> io::Result<()> {
    writeln!(
        w,
        r#"  <Application name="islets" version="{}"/>"#,
        env!("CARGO_PKG_VERSION")
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::crs::Crs;

    #[test]
    fn dates() {
        assert_eq!(civil_date_time(0), ([1970, 1, 1], [0, 0, 0]));
        // 2000-02-29T23:59:59Z, a leap day of a century leap year.
        assert_eq!(civil_date_time(951_868_799), ([2000, 2, 29], [23, 59, 59]));
        // 2024-12-31T12:34:56Z.
        assert_eq!(
            civil_date_time(1_735_648_496),
            ([2024, 12, 31], [12, 34, 56])
        );
        assert_eq!(civil_date_time(-1), ([1969, 12, 31], [23, 59, 59]));
    }

    #[test]
    fn feet_from_the_wkt() {
        let mut t = Terrain::default();
        assert_eq!(linear_unit(&t), LinearUnit::Meter);
        t.crs = Some(Crs::from_wkt(
            r#"PROJCS["NAD83 / Texas Central (ftUS)",GEOGCS["NAD83",UNIT["degree",0.0174532925199433]],UNIT["US survey foot",0.304800609601219],AUTHORITY["EPSG","2277"]]"#,
        ));
        assert_eq!(linear_unit(&t), LinearUnit::UsSurveyFoot);
        t.crs = Some(Crs::from_wkt(
            r#"PROJCRS["x",BASEGEOGCRS["y",ANGLEUNIT["degree",0.01745]],CS[Cartesian,2],LENGTHUNIT["foot",0.3048]]"#,
        ));
        assert_eq!(linear_unit(&t), LinearUnit::Foot);
        t.crs = Some(Crs::from_wkt(
            r#"PROJCS["ETRS89 / UTM zone 32N",UNIT["metre",1],AUTHORITY["EPSG","25832"]]"#,
        ));
        assert_eq!(linear_unit(&t), LinearUnit::Meter);
    }
}
