//! A grasp from arbitrary bytes through the whole kernel analysis.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    grasp_fuzz::analysis(data);
});
