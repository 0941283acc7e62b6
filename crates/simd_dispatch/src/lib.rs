//! Runtime choice of the vector instruction set for the simulator's hot loops.
//!
//! The wake field and the strip kernel are written as plain branch-free loops over slices, which
//! the compiler vectorizes. A portable build may only assume SSE2 (two doubles per instruction);
//! this crate runs such a loop inside a function compiled for AVX2 or AVX-512 when the CPU has
//! them (detected once), so the same binary uses four or eight lanes where it can. The `pulp`
//! crate holds the one `unsafe` call this needs, so the workspace itself stays free of it.
//!
//! Why the results do not depend on the choice: every loop uses IEEE-754 `+ - * / sqrt`, compares
//! and bit moves only, which are exact per lane at any width, and Rust never fuses a multiply and
//! an add on its own (`mul_add` is never used in these loops). The sim's tests fly a whole
//! encounter both ways and compare the outputs bit for bit.

use std::sync::OnceLock;
use std::sync::atomic::{AtomicBool, Ordering};

pub use pulp::{Simd, WithSimd};

/// Set by `set_baseline_only`: every `run` takes the baseline path.
static BASELINE_ONLY: AtomicBool = AtomicBool::new(false);

/// The detected instruction set, probed once.
fn detected() -> pulp::Arch {
    static ARCH: OnceLock<pulp::Arch> = OnceLock::new();
    *ARCH.get_or_init(pulp::Arch::new)
}

/// Run `op` with the widest instruction set detected on this CPU (or the baseline one, after
/// `set_baseline_only(true)`). `op.with_simd` should be `#[inline(always)]` and call only
/// inlined code, so that its loops are compiled for that instruction set.
#[inline(always)]
pub fn run<Op: WithSimd>(op: Op) -> Op::Output {
    if BASELINE_ONLY.load(Ordering::Relaxed) {
        run_baseline(op)
    } else {
        detected().dispatch(op)
    }
}

/// Run `op` compiled for the build's baseline instruction set only (SSE2 on x86-64): the
/// reference that `run` must match bit for bit.
#[inline(always)]
pub fn run_baseline<Op: WithSimd>(op: Op) -> Op::Output {
    pulp::Scalar::new().vectorize(op)
}

/// Make every later `run` in this process take the baseline path (for benchmarks of the
/// portable code and for the bit-identity tests), or undo that.
pub fn set_baseline_only(on: bool) {
    BASELINE_ONLY.store(on, Ordering::Relaxed);
}

/// The instruction set `run` uses now: "avx512", "avx2" or "baseline" on x86-64 ("native" on
/// other targets, where the choice is pulp's).
pub fn isa_name() -> &'static str {
    if BASELINE_ONLY.load(Ordering::Relaxed) {
        return "baseline";
    }
    isa_of(detected())
}

#[cfg(target_arch = "x86_64")]
#[allow(unreachable_patterns)]
fn isa_of(arch: pulp::Arch) -> &'static str {
    match arch {
        pulp::Arch::V4(_) => "avx512",
        pulp::Arch::V3(_) => "avx2",
        _ => "baseline",
    }
}

#[cfg(not(target_arch = "x86_64"))]
fn isa_of(_arch: pulp::Arch) -> &'static str {
    "native"
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A loop of every operation the hot loops use, over awkward inputs (zeros, signed zeros,
    /// subnormals, huge values, NaN): the dispatched and the baseline results have equal bits.
    struct Mix<'a>(&'a [f64], &'a mut [f64]);
    impl WithSimd for Mix<'_> {
        type Output = ();
        #[inline(always)]
        fn with_simd<S: Simd>(self, _simd: S) {
            let n = self.0.len();
            let (a, out) = (self.0, &mut self.1[..n]);
            for i in 0..n {
                let x = a[i];
                let y = a[n - 1 - i];
                let s = (x * x + y * y).sqrt();
                let t = if x.abs() < y.abs() { x } else { y } / (s + 1e-300);
                let c = if t > 0.5 { t - 0.5 } else { -t };
                let b = f64::from_bits(
                    (c.to_bits() & 0x7fff_ffff_ffff_ffff) | (y.to_bits() & (1 << 63)),
                );
                out[i] = b * x - s * (y + 1.0);
            }
        }
    }

    #[test]
    fn dispatched_and_baseline_loops_give_the_same_bits() {
        let mut v = vec![
            0.0,
            -0.0,
            f64::MIN_POSITIVE / 3.0,
            1e300,
            -1e-300,
            f64::NAN,
            f64::INFINITY,
            1.0,
            -2.5,
        ];
        v.extend((0..997).map(|i| ((i as f64) * 0.731).sin() * 10f64.powi(i % 9 - 4)));
        let mut a = vec![0.0; v.len()];
        let mut b = vec![0.0; v.len()];
        run(Mix(&v, &mut a));
        run_baseline(Mix(&v, &mut b));
        let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&a), bits(&b), "on {}", isa_name());
    }

    #[test]
    fn the_instruction_set_is_named() {
        assert!(["avx512", "avx2", "baseline", "native"].contains(&isa_name()));
    }
}
