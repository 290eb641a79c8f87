//! The dynamics at many states in one call: states and results row-major (`count x n` for a
//! vector, `count x n x n` for a matrix), the states split into equal runs over `threads`
//! scoped threads (`1`: the calling thread only). Every result is the single call's, bit for
//! bit, for any thread count: each state is computed by the same function, only elsewhere.
//!
//! ```
//! # fn demo(model: &(dyn robot_energy::RobotDynamics + Sync)) {
//! use robot_energy::{Payload, batch};
//! let (n, count) = (model.dof(), 1000);
//! let q = vec![0.1; count * n];
//! let (qd, qdd) = (vec![0.0; count * n], vec![0.0; count * n]);
//! let mut tau = vec![0.0; count * n];
//! batch::inverse_dynamics(model, &q, &qd, &qdd, &Payload::NONE, &mut tau, 2).unwrap();
//! # }
//! ```

use robot_core::{DimensionError, Payload, RobotDynamics};

/// Checks that each of `inputs` holds `count` states of `n` values, `count` taken from the
/// output `out` of `per_state` values per state; returns `count`.
fn states(
    n: usize,
    inputs: &[(&'static str, &[f64])],
    (out_name, out): (&'static str, &[f64]),
    per_state: usize,
) -> Result<usize, DimensionError> {
    let count = out.len() / per_state.max(1);
    robot_core::check_len(out_name, out.len(), count * per_state)?;
    for (name, x) in inputs {
        robot_core::check_len(name, x.len(), count * n)?;
    }
    Ok(count)
}

/// Runs `f(state, out_of_state)` for every state, the output split into runs of whole states
/// over `threads` threads; the first error (in state order) is returned.
fn each_state<F>(
    out: &mut [f64],
    per_state: usize,
    threads: usize,
    f: F,
) -> Result<(), DimensionError>
where
    F: Fn(usize, &mut [f64]) -> Result<(), DimensionError> + Sync,
{
    let count = out.len() / per_state.max(1);
    let threads = threads.clamp(1, count.max(1));
    let run = |first: usize, chunk: &mut [f64]| -> Result<(), DimensionError> {
        for (k, o) in chunk.chunks_mut(per_state).enumerate() {
            f(first + k, o)?;
        }
        Ok(())
    };
    if threads == 1 {
        return run(0, out);
    }
    let per_thread = count.div_ceil(threads);
    std::thread::scope(|s| {
        let handles: Vec<_> = out
            .chunks_mut(per_thread * per_state)
            .enumerate()
            .map(|(t, chunk)| {
                let run = &run;
                s.spawn(move || run(t * per_thread, chunk))
            })
            .collect();
        // Joined in order, so the first error is the earliest state's.
        let mut first = Ok(());
        for h in handles {
            let r = h.join().unwrap_or_else(|p| std::panic::resume_unwind(p));
            if first.is_ok() {
                first = r;
            }
        }
        first
    })
}

/// `tau` of [`RobotDynamics::inverse_dynamics`] at each of the `count = tau.len() / n`
/// states `(q, qd, qdd)` (each `count x n`).
#[allow(clippy::too_many_arguments)]
pub fn inverse_dynamics<M: RobotDynamics + Sync + ?Sized>(
    model: &M,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    payload: &Payload,
    tau: &mut [f64],
    threads: usize,
) -> Result<(), DimensionError> {
    let n = model.dof();
    states(n, &[("q", q), ("qd", qd), ("qdd", qdd)], ("tau", tau), n)?;
    each_state(tau, n, threads, |k, out| {
        let s = k * n..(k + 1) * n;
        model.inverse_dynamics(&q[s.clone()], &qd[s.clone()], &qdd[s], payload, out)
    })
}

/// `B(q)` of [`RobotDynamics::mass_matrix`] at each of the `count = b.len() / n^2`
/// configurations `q` (`count x n`), `b` `count x n x n`.
pub fn mass_matrix<M: RobotDynamics + Sync + ?Sized>(
    model: &M,
    q: &[f64],
    payload: &Payload,
    b: &mut [f64],
    threads: usize,
) -> Result<(), DimensionError> {
    let n = model.dof();
    states(n, &[("q", q)], ("b", b), n * n)?;
    each_state(b, n * n, threads, |k, out| {
        model.mass_matrix(&q[k * n..(k + 1) * n], payload, out)
    })
}

/// `g(q)` of [`RobotDynamics::gravity`] at each of the `count = g.len() / n` configurations
/// `q` (`count x n`).
pub fn gravity<M: RobotDynamics + Sync + ?Sized>(
    model: &M,
    q: &[f64],
    payload: &Payload,
    g: &mut [f64],
    threads: usize,
) -> Result<(), DimensionError> {
    let n = model.dof();
    states(n, &[("q", q)], ("g", g), n)?;
    each_state(g, n, threads, |k, out| {
        model.gravity(&q[k * n..(k + 1) * n], payload, out)
    })
}
