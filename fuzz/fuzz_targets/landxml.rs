//! The CLI's LandXML reader on arbitrary text, then the core on what it read.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((&opt, rest)) = data.split_first() else {
        return;
    };
    let Ok(text) = std::str::from_utf8(rest) else {
        return;
    };
    let read = islets_cli::formats::landxml::read("fuzz.xml", text);
    islets_fuzz::run_terrain(opt, read);
});
