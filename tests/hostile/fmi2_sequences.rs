//! Random sequences of FMI calls with random arguments (the decoder and
//! oracle of `tests/hostile_support/sequence.rs`, shared with the cargo-fuzz
//! target `fuzz/fuzz_targets/api_sequence.rs`), from a seeded PRNG: the same
//! sequences every run. A short run by default; a long one with
//! `HOSTILE_SEQUENCES=100000 HOSTILE_SEED=7 cargo test --release --test hostile -- fmi2_sequences:: --nocapture`.

use crate::sequence;
use std::time::{Duration, Instant};

/// xorshift64*: a small PRNG that needs no dependency.
struct Prng(u64);

impl Prng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    /// `n` random bytes.
    fn bytes(&mut self, n: usize) -> Vec<u8> {
        (0..n).map(|_| self.next() as u8).collect()
    }
}

fn env_or(name: &str, default: u64) -> u64 {
    std::env::var(name).ok().and_then(|v| v.parse().ok()).unwrap_or(default)
}

/// The controller as a target of the sequences.
fn controller() -> &'static sequence::Target {
    use fmi_export::fmi2::instance::Instance;
    use pd_controller::controller::{model_description as md, PdController};
    static TARGET: std::sync::OnceLock<sequence::Target> = std::sync::OnceLock::new();
    TARGET.get_or_init(|| sequence::Target {
        api: fmi_export::fmi2::c_api::Api::of::<PdController>(),
        guid: md::GUID,
        variables: md::VARIABLES,
        log_categories: md::LOG_CATEGORIES,
        // SAFETY: `c` is a live controller instance by the field's contract.
        state: |c| unsafe { Instance::<PdController>::from_raw(c) }.expect("live").state,
        model_exchange: false,
        fmu_state: <PdController as fmi_export::Model>::CAPABILITIES.can_get_and_set_fmu_state,
    })
}

#[test]
fn random_call_sequences_keep_the_oracle() {
    sequences(sequence::Target::pendulum());
}

#[test]
fn random_call_sequences_keep_the_oracle_controller() {
    sequences(controller());
}

fn sequences(target: &'static sequence::Target) {
    let (count, seed) = (env_or("HOSTILE_SEQUENCES", 3000), env_or("HOSTILE_SEED", 1));
    let mut prng = Prng(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1);
    let mut total = sequence::Stats::default();
    let started = Instant::now();
    let mut slowest = (Duration::ZERO, 0);
    for i in 0..count {
        let len = 16 + (prng.next() % 1024) as usize;
        let data = prng.bytes(len);
        let t = Instant::now();
        total += sequence::run_on(target, &data);
        let took = t.elapsed();
        assert!(took < Duration::from_secs(60), "sequence {i} (seed {seed}) hung: {took:?}");
        slowest = slowest.max((took, i));
    }
    println!(
        "[hostile] {count} random sequences (seed {seed}): {total:?} in {:?}, slowest #{} {:?}",
        started.elapsed(),
        slowest.1,
        slowest.0
    );
    assert!(total.instances > count / 2 && total.ok > total.calls / 10, "{total:?}");
    // real FMU states were restored and read back from their bytes, where the FMU has them
    let with_states = total.restored > 0 && total.deserialized > 0;
    assert_eq!(with_states, target.fmu_state, "{total:?}");
}
