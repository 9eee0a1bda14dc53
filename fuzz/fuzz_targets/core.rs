//! The core on arbitrary points, rings and breaklines (indices possibly out of range,
//! starts possibly malformed; crossing, overlapping, repeated and pinched constraints),
//! every domain, both fill rules, keep mode or not, crossings resolved or refused: every
//! `Ok` mesh passes the checker with its added points and agrees with the firmware path,
//! every error is a clean one.
#![no_main]

use arbitrary::Unstructured;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let mut u = Unstructured::new(data);
    let Ok(case) = islets_fuzz::decode(&mut u) else {
        return;
    };
    islets_fuzz::run_core(&case.input(), &case.options);
});
