//! Random sequences of FMI 2.0 calls with random arguments, decoded from
//! libFuzzer's bytes by the same decoder and oracle as the deterministic
//! driver tests/abuse_sequences.rs (tests/abuse_support/sequence.rs).
//! Any assertion of the oracle, any panic (also one the FMU catches: the
//! panic hook of libfuzzer-sys aborts first), any memory error under the
//! address sanitizer and any hang (-timeout) is reported as a crash.
#![no_main]

use libfuzzer_sys::fuzz_target;

#[path = "../../tests/abuse_support/sequence.rs"]
mod sequence;

fuzz_target!(|data: &[u8]| {
    sequence::run(data);
});
