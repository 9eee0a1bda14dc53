//! The CLI's Triangle `.poly` reader on arbitrary text, then the core on what it read.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((&opt, rest)) = data.split_first() else {
        return;
    };
    let Ok(text) = std::str::from_utf8(rest) else {
        return;
    };
    // A `.poly` without vertices asks for its `.node`: give it a second document.
    let (poly, node) = text.split_once("\n%%\n").unwrap_or((text, ""));
    let mut node_file = || Ok(("fuzz.node".to_string(), node.to_string()));
    let read = islets_cli::formats::poly::read_poly("fuzz.poly", poly, &mut node_file);
    islets_fuzz::run_terrain(opt, read);
});
