//! Random sequences of FMI 3.0 calls with random arguments against every
//! FMU of the one list (first byte: which), see afsmc_fuzz::fmi3::run_calls3.
#![no_main]
use libfuzzer_sys::fuzz_target;
use std::sync::OnceLock;

static TARGETS: OnceLock<Vec<afsmc_fuzz::fmi3::Target3>> = OnceLock::new();

fuzz_target!(|data: &[u8]| {
    let t = TARGETS.get_or_init(afsmc_fuzz::fmi3::compiled_in3);
    if let Some((&which, rest)) = data.split_first() {
        afsmc_fuzz::fmi3::run_calls3(&t[which as usize % t.len()], rest);
    }
});
