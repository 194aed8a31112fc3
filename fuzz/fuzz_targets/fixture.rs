//! Arbitrary text through the fixture parser, and what parses through the report.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    grasp_fuzz::fixture(data);
});
