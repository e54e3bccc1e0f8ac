//! Bytes into fmi2DeSerializeFMUstate of the three FMUs (first byte:
//! which), see afsmc_fuzz::run_deserialize.
#![no_main]
use libfuzzer_sys::fuzz_target;
use std::sync::OnceLock;

static TARGETS: OnceLock<([afsmc_fuzz::Target; 3], [Vec<u8>; 3])> = OnceLock::new();

fuzz_target!(|data: &[u8]| {
    let (t, valid) = TARGETS.get_or_init(|| {
        let t = afsmc_fuzz::compiled_in();
        let v = [
            afsmc_fuzz::valid_state_bytes(&t[0]),
            afsmc_fuzz::valid_state_bytes(&t[1]),
            afsmc_fuzz::valid_state_bytes(&t[2]),
        ];
        (t, v)
    });
    if let Some((&which, rest)) = data.split_first() {
        let k = which as usize % 3;
        afsmc_fuzz::run_deserialize(&t[k], &valid[k], rest);
    }
});
