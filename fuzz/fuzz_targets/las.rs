//! The CLI's LAS/LAZ reader on arbitrary bytes, then the core on what it read.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((&opt, rest)) = data.split_first() else {
        return;
    };
    let filter = islets_cli::formats::Filter::default();
    let read = islets_cli::formats::las::read_from("fuzz.las", std::io::Cursor::new(rest.to_vec()), &filter);
    islets_fuzz::run_terrain(opt, read);
});
