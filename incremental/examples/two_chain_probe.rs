//! Issue 13 probe: what bounds the banded `LDL^T` at `kd = 8`? Three kernels on a diagonally
//! dominant band of `n` columns, each the column step of `band::factor_fixed` without the pivot
//! growth maxima:
//! - `one`: the single steps, as in the library;
//! - `two`: two independent bands of `n / 2` with their steps interleaved in one loop (two
//!   dependency chains in flight, as a two-ended "twisted" factorisation would have);
//! - `paired`: two pivots per pass (`Chain::step2`: every entry gets the operations of two single
//!   steps in the same order, checked bit for bit, but each trailing column is loaded and
//!   stored once for both pivots).
//!
//! `RUSTFLAGS="-C target-cpu=x86-64-v3" CARGO_TARGET_DIR=/tmp/probe-target cargo run --release
//! -p softbeam-incremental --example two_chain_probe [n] [reps]`. The flags are needed: the
//! probe does not use the library's run-time dispatch, and without them `mul_add` is not fused
//! and the times mean nothing. `PROBE_ONLY=one` or `PROBE_ONLY=paired` runs only that kernel
//! `reps` times, for `valgrind --tool=callgrind`.
//!
//! Findings, 2026-12-25, AMD EPYC, 2 cores, `n = 1200`:
//! - Two chains take 0.87-0.88 of one (13.7-14.0 against 15.8-15.9 us, with a CI build on the
//!   other core) and 0.92-0.95 with the other core idle (17.4-18.4 against 18.4-19.5 us). So
//!   the kernel is bound by its throughput, not by the pivot chain's latency, and a twisted
//!   factorisation would save 5-12%, not the 1.5x issue 13's 2x target needs.
//! - Pairs take 0.79-0.83 of the probe's single steps (15.1-15.8 against 18.4-19.5 us), with
//!   fewer loads and stores. Their instruction count depends on how they are compiled in:
//!   inlined into `main`, callgrind counted 261 against 233 per column; called through a
//!   function pointer (`PROBE_ONLY`, `two_chain_probe 1200 200`), 221 against 258. The probe's single steps are slower than the library's kernel,
//!   though (17.0-17.9 us with the maxima, `band_profile 200 5000`, same session), so the lead
//!   over the library is under 10%.
//! - Ported into `band::factor_fixed` (a loop over pairs before the single step), the pairs
//!   were slower: 22-24 against 17 us, and 404 k against 314 k instructions per factorisation
//!   (callgrind of `band_profile 200 200`: 80-81 M against 63 M for 201 calls). It was as slow
//!   with `target-cpu` flags and with only `kd = 8` instantiated. Callgrind's per-line counts
//!   (`CARGO_PROFILE_RELEASE_DEBUG=line-tables-only`, `callgrind_annotate --auto=yes`) show the
//!   reason: LLVM does not unroll the pair's loop over the in-memory columns. It costs about 26
//!   instructions per column and pair, against 4 per column and pivot in the single-step loop,
//!   which is unrolled. Two loops, one per pivot, were not unrolled either (85 M). Unrolled by
//!   hand (a macro with the column index a literal) it took 73 M, still above 63 M: the fused
//!   pair of multiply-adds per entry costs about 16 instructions per column against 2 x 4. It
//!   was no faster (19.8-28 against 18.6-21.4 us, noisy machine). All reverted.

use std::hint::black_box;
use std::time::Instant;

const KD: usize = 8;
const W: usize = KD + 1;
const P: usize = 2 * KD;

/// The register-carried state of the column loop of `band::factor_fixed` (pivot, column
/// `j`'s undivided sub-diagonal, column `j + 1`).
#[derive(Clone, Copy)]
struct Chain {
    dj: f64,
    cp: [f64; P],
    nx: [f64; P],
}

impl Chain {
    #[inline(always)]
    fn start(l: &[f64]) -> Self {
        let mut cp = [0.0; P];
        cp[..KD].copy_from_slice(&l[1..=KD]);
        let mut nx = [0.0; P];
        nx[..W].copy_from_slice(&l[W..2 * W]);
        Self { dj: l[0], cp, nx }
    }

    /// Column `j`: the operations of `factor_fixed`'s loop body, in its order.
    #[inline(always)]
    fn step(&mut self, l: &mut [f64], j: usize) {
        let win = &mut l[j * W..(j + KD + 1) * W];
        let dj = self.dj;
        let mut lv = [0.0f64; KD];
        for (v, cr) in lv.iter_mut().zip(&self.cp[..KD]) {
            *v = cr / dj;
        }
        win[0] = dj;
        win[1..=KD].copy_from_slice(&lv);
        let l0 = lv[0];
        let dn = (-self.cp[0]).mul_add(l0, self.nx[0]);
        let mut cn = [0.0f64; P];
        for ((v, x), cr) in cn[..KD]
            .iter_mut()
            .zip(&self.nx[1..=KD])
            .zip(&self.cp[1..=KD])
        {
            *v = (-cr).mul_add(l0, *x);
        }
        let l1 = lv[1];
        let mut nn = [0.0f64; P];
        let c2 = &win[2 * W..3 * W];
        for ((v, x), cr) in nn[..KD].iter_mut().zip(&c2[..KD]).zip(&self.cp[1..=KD]) {
            *v = (-cr).mul_add(l1, *x);
        }
        nn[KD] = c2[KD];
        for d in 3..=KD {
            let ld = lv[d - 1];
            let col = &mut win[d * W..d * W + KD];
            for (x, cr) in col.iter_mut().zip(&self.cp[d - 1..d - 1 + KD]) {
                *x = (-cr).mul_add(ld, *x);
            }
        }
        self.dj = dn;
        self.cp = cn;
        self.nx = nn;
    }

    /// Columns `j` and `j + 1` in one pass: the same operations on every entry in the same
    /// order as `step(j)` then `step(j + 1)`, but each trailing column loaded and stored once
    /// for both pivots.
    #[inline(always)]
    fn step2(&mut self, l: &mut [f64], j: usize) {
        let win = &mut l[j * W..(j + KD + 2) * W];
        let dj = self.dj;
        let mut lv = [0.0f64; P];
        for (v, cr) in lv[..KD].iter_mut().zip(&self.cp[..KD]) {
            *v = cr / dj;
        }
        win[0] = dj;
        win[1..=KD].copy_from_slice(&lv[..KD]);
        // Column j + 1 by pivot j (registers): its pivot and undivided column.
        let l0 = lv[0];
        let d1 = (-self.cp[0]).mul_add(l0, self.nx[0]);
        let mut c1 = [0.0f64; P];
        for ((v, x), cr) in c1[..KD]
            .iter_mut()
            .zip(&self.nx[1..=KD])
            .zip(&self.cp[1..=KD])
        {
            *v = (-cr).mul_add(l0, *x);
        }
        let mut lw = [0.0f64; P];
        for (v, cr) in lw[..KD].iter_mut().zip(&c1[..KD]) {
            *v = cr / d1;
        }
        win[W] = d1;
        win[W + 1..W + 1 + KD].copy_from_slice(&lw[..KD]);
        // Column j + 2 (rows j+2..=j+2+KD): pivot j on rows up to j + KD, pivot j + 1 on
        // rows up to j + 1 + KD; the next pivot and its undivided column.
        let c2 = &win[2 * W..3 * W];
        let mut t = [0.0f64; P];
        t[..W].copy_from_slice(c2);
        let l1 = lv[1];
        for (x, cr) in t[..KD].iter_mut().zip(&self.cp[1..=KD]) {
            *x = (-cr).mul_add(l1, *x);
        }
        let m0 = lw[0];
        let d2 = (-c1[0]).mul_add(m0, t[0]);
        let mut c2n = [0.0f64; P];
        for ((v, x), cr) in c2n[..KD].iter_mut().zip(&t[1..=KD]).zip(&c1[1..=KD]) {
            *v = (-cr).mul_add(m0, *x);
        }
        // Column j + 3 (rows j+3..=j+3+KD), the next step's column j + 1, in registers.
        let c3 = &win[3 * W..4 * W];
        let mut u = [0.0f64; P];
        u[..W].copy_from_slice(c3);
        let l2 = lv[2];
        for (x, cr) in u[..KD].iter_mut().zip(&self.cp[2..2 + KD]) {
            *x = (-cr).mul_add(l2, *x);
        }
        let m1 = lw[1];
        for (x, cr) in u[..KD].iter_mut().zip(&c1[1..=KD]) {
            *x = (-cr).mul_add(m1, *x);
        }
        // Columns j + d, d = 4..=KD + 1, in memory: pivot j (rows j+d..=j+KD), then pivot
        // j + 1 (rows j+d..=j+1+KD).
        for d in 4..=KD {
            let la = lv[d - 1];
            let lb = lw[d - 2];
            let col = &mut win[d * W..d * W + KD];
            for (r, x) in col.iter_mut().enumerate() {
                let a = (-self.cp[d - 1 + r]).mul_add(la, *x);
                *x = (-c1[d - 2 + r]).mul_add(lb, a);
            }
        }
        // Column j + KD + 1: pivot j + 1 only (outside pivot j's band).
        let lb = lw[KD - 1];
        let col = &mut win[(KD + 1) * W..(KD + 1) * W + KD];
        for (x, cr) in col.iter_mut().zip(&c1[KD - 1..2 * KD - 1]) {
            *x = (-cr).mul_add(lb, *x);
        }
        self.dj = d2;
        self.cp = c2n;
        self.nx = u;
    }
}

#[inline(always)]
fn one(l: &mut [f64], cols: usize) -> f64 {
    let mut c = Chain::start(l);
    for j in 0..cols {
        c.step(l, j);
    }
    c.dj
}

#[inline(always)]
fn paired(l: &mut [f64], cols: usize) -> f64 {
    let mut c = Chain::start(l);
    let mut j = 0;
    while j + 1 < cols {
        c.step2(l, j);
        j += 2;
    }
    if j < cols {
        c.step(l, j);
    }
    c.dj
}

#[inline(always)]
fn two(a: &mut [f64], b: &mut [f64], cols: usize) -> f64 {
    let mut ca = Chain::start(a);
    let mut cb = Chain::start(b);
    for j in 0..cols {
        ca.step(a, j);
        cb.step(b, j);
    }
    ca.dj + cb.dj
}

/// A diagonally dominant band of `n` columns (its `LDL^T` exists without pivoting).
fn band(n: usize) -> Vec<f64> {
    let mut l = vec![0.0; n * W];
    for j in 0..n {
        for d in 0..W {
            l[j * W + d] = if d == 0 {
                4.0 * KD as f64 + 1.0
            } else {
                (((j + d) * 7 + j * 3) as f64).sin()
            };
        }
    }
    l
}

/// Minimum over batches of 20 calls of `f` (seconds per call).
#[inline(always)]
fn time(reps: usize, mut f: impl FnMut() -> f64) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..reps.div_ceil(20) {
        let t = Instant::now();
        for _ in 0..20 {
            black_box(f());
        }
        best = best.min(t.elapsed().as_secs_f64() / 20.0);
    }
    best
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(1200);
    let reps: usize = args.get(2).and_then(|a| a.parse().ok()).unwrap_or(5000);
    if n < 4 * W {
        eprintln!(
            "n = {n}: at least {} columns (two bands of two windows each)",
            4 * W
        );
        std::process::exit(2);
    }
    let src = band(n);
    let half = band(n / 2);
    if let Ok(only) = std::env::var("PROBE_ONLY") {
        let kernel: fn(&mut [f64], usize) -> f64 = match only.as_str() {
            "one" => one,
            "paired" => paired,
            other => {
                eprintln!("PROBE_ONLY = {other:?}: one of \"one\", \"paired\"");
                std::process::exit(2);
            }
        };
        let mut l = src.clone();
        let mut acc = 0.0;
        for _ in 0..reps {
            l.copy_from_slice(&src);
            acc += kernel(&mut l, n - KD - 1);
        }
        println!("{acc}");
        return;
    }
    let (mut l, mut a, mut b) = (src.clone(), half.clone(), half.clone());
    let t1 = time(
        reps,
        #[inline(always)]
        || {
            l.copy_from_slice(&src);
            one(&mut l, n - KD - 1)
        },
    );
    let t2 = time(
        reps,
        #[inline(always)]
        || {
            a.copy_from_slice(&half);
            b.copy_from_slice(&half);
            two(&mut a, &mut b, n / 2 - KD - 1)
        },
    );
    let th = time(
        reps,
        #[inline(always)]
        || {
            a.copy_from_slice(&half);
            one(&mut a, n / 2 - KD - 1)
        },
    );
    let mut q = src.clone();
    let tp = time(
        reps,
        #[inline(always)]
        || {
            q.copy_from_slice(&src);
            paired(&mut q, n - KD - 1)
        },
    );
    l.copy_from_slice(&src);
    let d1 = one(&mut l, n - KD - 1);
    q.copy_from_slice(&src);
    let d2 = paired(&mut q, n - KD - 1);
    // Columns from `n - KD - 1` on are the loop's final state (not stored by the probe).
    let m = (n - KD - 1) * W;
    let same = d1.to_bits() == d2.to_bits()
        && l[..m]
            .iter()
            .zip(&q[..m])
            .all(|(a, b)| a.to_bits() == b.to_bits());
    println!(
        "kd {KD}: paired steps {:.2} us ({:.2} of single steps; the same factor bit for bit: {same})",
        1e6 * tp,
        tp / t1
    );
    println!(
        "kd {KD}: one band of {n} columns {:.2} us; two bands of {} interleaved {:.2} us \
         ({:.2} of one); one band of {} alone {:.2} us",
        1e6 * t1,
        n / 2,
        1e6 * t2,
        t2 / t1,
        n / 2,
        1e6 * th
    );
}
