//! A computed-torque controller on the generated KUKA KR 5 arc at 1 kHz, for a simulated
//! minute, with the cost of each control cycle measured and every heap allocation counted:
//! `cargo run --release --example realtime_control [seconds]`.
//!
//! - Reference: the KR 5 arc's `start -> goal -> start` motion from its description, two
//!   trapezoidal segments of 2 s (acceleration a quarter of each), repeated; built once by
//!   [`robot_energy::trajectory`] before the loop and only evaluated inside it.
//! - Arm seen from the joints, with the drives' rotors and motor friction (MODEL.md section 3):
//!   `(B(q) + R) qdd + C(q, qd) qd + g(q) + D qd = tau`, `R = diag(N^2 Jm)`,
//!   `D = diag(N^2 Bm)`. Without `R` the wrist's own inertia (the last link weighs 14 g) is
//!   so small that no 1 kHz controller could hold it; the reflected rotors are what the
//!   real drives move.
//! - Controller, every 1 ms: `tau = (B(q) + R) v + C(q, qd) qd + g(q) + D qd` with
//!   `v = qdd_ref + Kd (qd_ref - qd) + Kp (q_ref - q)`, from the generated
//!   `mass_matrix_with_rotors`, `coriolis_matrix` and `gravity` of the nominal model (no
//!   payload). The same torque is also computed with the generated `inverse_dynamics`
//!   (unrolled Newton-Euler) plus `R v + D qd`, and the two are compared, so both forms are
//!   timed and each checks the other.
//! - Plant: the same arm carrying a 5 kg payload the controller does not know about (the
//!   robot's rated load), integrated with classical Runge-Kutta at 0.1 ms with the torque
//!   held over the cycle; its inertia matrix is factored by a fixed-size Cholesky
//!   decomposition. The unknown payload is what the PD part has to absorb, so the tracking
//!   error measures the controller, not only the integrator.
//!
//! The worst case includes whatever the operating system does to the thread (preemption,
//! interrupts); on a desktop kernel it is set by the scheduler, not by the code, which is
//! why the 99.9th percentile is printed beside it. Only the controller's computation is timed (reference sample, control law, both model
//! forms); the plant integration is the stand-in for the real arm. A counting global
//! allocator proves that the loop, plant included, allocates nothing: the run asserts zero
//! allocations and prints the count.
//!
//! `tests/realtime_control.rs` runs a one-second version of [`run`] and checks the
//! allocation count and the tracking error.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::time::Instant;

use robot_energy::Payload;
use robot_energy::sweep::joint_limits;
use robot_energy::trajectory::{Profile, Trajectory};
use robot_generated::Kr5Arc;

/// Counts allocations of the current thread (so that other threads of a test harness do not
/// disturb the count), then defers to the system allocator.
struct CountingAllocator;

thread_local! {
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

fn bump() {
    // During thread teardown the counter may be gone; such allocations are not ours.
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

// SAFETY: every call is forwarded unchanged to `System`, which upholds the contract.
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        bump();
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        bump();
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        bump();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

/// Allocations made by this thread so far.
pub fn allocations() -> u64 {
    ALLOCATIONS.with(Cell::get)
}

/// Joints of the KR 5 arc.
pub const N: usize = Kr5Arc::DOF;
/// Control rate, Hz.
pub const CONTROL_HZ: u32 = 1000;
/// Plant integration steps per control cycle (0.1 ms steps).
pub const PLANT_SUBSTEPS: u32 = 10;
/// Duration of each of the two reference segments, s.
pub const SEGMENT_S: f64 = 2.0;

/// Natural frequency of the closed-loop error dynamics `e'' + 2 zeta w e' + w^2 e = d`, rad/s
/// (`e = q_ref - q`, `d = v - qdd` the acceleration the model error leaves). The error of the
/// unknown payload scales as `1 / w^2`; 60 rad/s keeps it under a degree on every axis of the
/// KR 5 arc, whose torque-sized wrist reflects little rotor inertia (0.19 kg m^2 on A5, so
/// the 5 kg payload is a large part of what A5 moves; 40 rad/s left 1.9 deg there). 60 rad/s
/// is far below the 1 kHz rate (6283 rad/s), so the sampled loop behaves like the continuous
/// one.
pub const OMEGA: f64 = 60.0;
/// Damping ratio of the error dynamics (critically damped).
pub const ZETA: f64 = 1.0;

/// The payload the plant carries and the controller ignores: 5 kg (the KR 5 arc's rated
/// load) 8 cm beyond the flange, a 10 cm solid cube's inertia.
pub fn unknown_payload() -> Payload {
    let i = 5.0 * (0.1f64 * 0.1 + 0.1 * 0.1) / 12.0;
    Payload {
        mass: 5.0,
        com: [0.0, 0.0, 0.08],
        inertia: robot_energy::Inertia {
            xx: i,
            yy: i,
            zz: i,
            ..robot_energy::Inertia::ZERO
        },
    }
}

/// What a run measured.
#[derive(Debug)]
pub struct RunReport {
    /// Control cycles run.
    pub cycles: usize,
    /// Heap allocations made by the control loop (plant included).
    pub allocations: u64,
    /// Time of each cycle's controller computation (reference, the law, and the
    /// `inverse_dynamics` form), ns, sorted.
    pub cycle_ns: Vec<u64>,
    /// Time of the `(B + R) v + C qd + g + D qd` law alone, ns, sorted.
    pub law_ns: Vec<u64>,
    /// Time of the `inverse_dynamics + R v + D qd` form alone, ns, sorted.
    pub rne_ns: Vec<u64>,
    /// Largest `|q_ref - q|` per joint over the run, rad.
    pub max_error: [f64; N],
    /// Largest `|d| = |v - qdd|` per joint at the cycle starts: the acceleration the model
    /// error (the unknown payload) leaves, rad/s^2.
    pub max_disturbance: [f64; N],
    /// Largest `|tau_law - tau_rne| / (1 + |tau_law|)` over the run.
    pub max_form_mismatch: f64,
    /// Largest `|tau|` per joint over the run, N m.
    pub max_torque: [f64; N],
}

fn median(sorted: &[u64]) -> u64 {
    sorted.get(sorted.len() / 2).copied().unwrap_or(0)
}

/// The 99.9th percentile: the worst case without the rare preemptions of a non-real-time OS.
fn p999(sorted: &[u64]) -> u64 {
    sorted
        .get(sorted.len().saturating_sub(1) * 999 / 1000)
        .copied()
        .unwrap_or(0)
}

fn worst(sorted: &[u64]) -> u64 {
    sorted.last().copied().unwrap_or(0)
}

/// Solves `a x = b` for symmetric positive definite `a` in place (`b` becomes `x`) by a
/// Cholesky factorisation `a = L L^T` stored in the lower triangle of `a`. Returns false
/// when `a` is not positive definite (a pivot is not positive or not finite).
fn cholesky_solve(a: &mut [[f64; N]; N], b: &mut [f64; N]) -> bool {
    for j in 0..N {
        let mut d = a[j][j];
        for k in 0..j {
            d -= a[j][k] * a[j][k];
        }
        // NaN fails this comparison too.
        if !(d > 0.0 && d.is_finite()) {
            return false;
        }
        let d = d.sqrt();
        a[j][j] = d;
        for i in j + 1..N {
            let mut s = a[i][j];
            for k in 0..j {
                s -= a[i][k] * a[j][k];
            }
            a[i][j] = s / d;
        }
    }
    for i in 0..N {
        let mut s = b[i];
        for k in 0..i {
            s -= a[i][k] * b[k];
        }
        b[i] = s / a[i][i];
    }
    for i in (0..N).rev() {
        let mut s = b[i];
        for k in i + 1..N {
            s -= a[k][i] * b[k];
        }
        b[i] = s / a[i][i];
    }
    true
}

/// `N^2 Bm` per joint: motor viscous friction seen from the joint, N m s/rad.
pub fn joint_friction() -> [f64; N] {
    let mut d = [0.0; N];
    for (di, drive) in d.iter_mut().zip(Kr5Arc::DRIVES) {
        if let Some(dr) = drive {
            *di = dr.gear_ratio * dr.gear_ratio * dr.motor.b;
        }
    }
    d
}

/// The plant's joint accelerations: `(B_p(q) + R)^-1 (tau - C_p qd - g_p - D qd)`, with
/// `C_p qd + g_p` from the inverse dynamics at zero acceleration.
fn plant_accel(
    q: &[f64; N],
    qd: &[f64; N],
    tau: &[f64; N],
    payload: &Payload,
    friction: &[f64; N],
) -> Result<[f64; N], String> {
    let mut b = Kr5Arc.mass_matrix_with_rotors(q, payload);
    let h = Kr5Arc.inverse_dynamics(q, qd, &[0.0; N], payload);
    let mut x = [0.0; N];
    for i in 0..N {
        x[i] = tau[i] - h[i] - friction[i] * qd[i];
    }
    if cholesky_solve(&mut b, &mut x) {
        Ok(x)
    } else {
        // Unreachable for a physical arm at finite q; the format! only runs on failure.
        Err(format!(
            "the plant's mass matrix is not positive definite at q = {q:?}"
        ))
    }
}

/// One classical Runge-Kutta step of the plant with the torque held; returns the
/// acceleration at the start of the step.
fn plant_step(
    q: &mut [f64; N],
    qd: &mut [f64; N],
    tau: &[f64; N],
    payload: &Payload,
    friction: &[f64; N],
    h: f64,
) -> Result<[f64; N], String> {
    let shift = |x: &[f64; N], dx: &[f64; N], s: f64| {
        let mut y = *x;
        for i in 0..N {
            y[i] += s * dx[i];
        }
        y
    };
    let k1v = plant_accel(q, qd, tau, payload, friction)?;
    let k1q = *qd;
    let (q2, qd2) = (shift(q, &k1q, 0.5 * h), shift(qd, &k1v, 0.5 * h));
    let k2v = plant_accel(&q2, &qd2, tau, payload, friction)?;
    let k2q = qd2;
    let (q3, qd3) = (shift(q, &k2q, 0.5 * h), shift(qd, &k2v, 0.5 * h));
    let k3v = plant_accel(&q3, &qd3, tau, payload, friction)?;
    let k3q = qd3;
    let (q4, qd4) = (shift(q, &k3q, h), shift(qd, &k3v, h));
    let k4v = plant_accel(&q4, &qd4, tau, payload, friction)?;
    let k4q = qd4;
    for i in 0..N {
        q[i] += h / 6.0 * (k1q[i] + 2.0 * k2q[i] + 2.0 * k3q[i] + k4q[i]);
        qd[i] += h / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
    }
    Ok(k1v)
}

/// The computed-torque law `tau = (B(q) + R) v + C(q, qd) qd + g(q) + D qd` of the nominal
/// model.
#[inline(never)]
fn control_law(
    q: &[f64; N],
    qd: &[f64; N],
    v: &[f64; N],
    nominal: &Payload,
    friction: &[f64; N],
) -> [f64; N] {
    let b = Kr5Arc.mass_matrix_with_rotors(q, nominal);
    let c = Kr5Arc.coriolis_matrix(q, qd, nominal);
    let g = Kr5Arc.gravity(q, nominal);
    let mut tau = g;
    for i in 0..N {
        tau[i] += friction[i] * qd[i];
        for j in 0..N {
            tau[i] += b[i][j] * v[j] + c[i][j] * qd[j];
        }
    }
    tau
}

/// Runs the loop for `seconds` of simulated time with the plant carrying `plant_payload`.
pub fn run(seconds: f64, plant_payload: &Payload) -> Result<RunReport, String> {
    if !(seconds.is_finite() && seconds > 0.0 && seconds <= 3600.0) {
        return Err(format!(
            "the simulated time must be in (0, 3600] s, got {seconds}"
        ));
    }
    let shipped = robot_generated::find("kr5_arc").ok_or("kr5_arc is not shipped")?;
    let robot = robot_spec::load_str(shipped.yaml, shipped.file).map_err(|e| e.to_string())?;
    let pose = |name: &str| {
        robot
            .pose(name)
            .map(|p| p.q.clone())
            .ok_or_else(|| format!("kr5_arc.yaml has no pose `{name}`"))
    };
    let (a, b) = (pose("start")?, pose("goal")?);
    let reference = Trajectory::through(
        &[a.clone(), b, a],
        &[SEGMENT_S, SEGMENT_S],
        Profile::trapezoid(0.25),
        &joint_limits(&Kr5Arc),
    )
    .map_err(|e| e.to_string())?;
    let period = reference.duration();
    let nominal = Kr5Arc::DEFAULT_PAYLOAD;
    let friction = joint_friction();
    let rotors = Kr5Arc::ROTOR_INERTIA;
    let kp = OMEGA * OMEGA;
    let kd = 2.0 * ZETA * OMEGA;
    let dt = 1.0 / f64::from(CONTROL_HZ);
    let h = dt / f64::from(PLANT_SUBSTEPS);
    let cycles = (seconds * f64::from(CONTROL_HZ)).round() as usize;

    // Everything the loop writes is allocated here, before counting starts.
    let mut cycle_ns = vec![0u64; cycles];
    let mut law_ns = vec![0u64; cycles];
    let mut rne_ns = vec![0u64; cycles];
    let (mut q_ref, mut qd_ref, mut qdd_ref) = ([0.0; N], [0.0; N], [0.0; N]);
    reference.eval(0.0, &mut q_ref, &mut qd_ref, &mut qdd_ref);
    // The arm starts at rest on the reference.
    let (mut q, mut qd) = (q_ref, [0.0; N]);
    let mut max_error = [0.0f64; N];
    let mut max_torque = [0.0f64; N];
    let mut max_form_mismatch = 0.0f64;
    let mut max_disturbance = [0.0f64; N];

    let before = allocations();
    for k in 0..cycles {
        let t = k as f64 * dt;
        let start = Instant::now();
        // The reference repeats: its period ends at rest where it starts.
        reference.eval(t % period, &mut q_ref, &mut qd_ref, &mut qdd_ref);
        let mut v = [0.0; N];
        for i in 0..N {
            v[i] = qdd_ref[i] + kd * (qd_ref[i] - qd[i]) + kp * (q_ref[i] - q[i]);
        }
        let law_start = Instant::now();
        let tau = control_law(&q, &qd, &v, &nominal, &friction);
        let rne_start = Instant::now();
        let mut tau_rne = Kr5Arc.inverse_dynamics(&q, &qd, &v, &nominal);
        for i in 0..N {
            tau_rne[i] += rotors[i] * v[i] + friction[i] * qd[i];
        }
        let end = Instant::now();
        std::hint::black_box(&tau_rne);
        cycle_ns[k] = (end - start).as_nanos() as u64;
        law_ns[k] = (rne_start - law_start).as_nanos() as u64;
        rne_ns[k] = (end - rne_start).as_nanos() as u64;

        for i in 0..N {
            max_error[i] = max_error[i].max((q_ref[i] - q[i]).abs());
            max_torque[i] = max_torque[i].max(tau[i].abs());
            max_form_mismatch =
                max_form_mismatch.max((tau[i] - tau_rne[i]).abs() / (1.0 + tau[i].abs()));
        }
        let qdd = plant_step(&mut q, &mut qd, &tau, plant_payload, &friction, h)?;
        for i in 0..N {
            max_disturbance[i] = max_disturbance[i].max((v[i] - qdd[i]).abs());
        }
        for _ in 1..PLANT_SUBSTEPS {
            plant_step(&mut q, &mut qd, &tau, plant_payload, &friction, h)?;
        }
        if !q.iter().chain(&qd).all(|x| x.is_finite()) {
            return Err(format!("the plant diverged at t = {t} s"));
        }
    }
    let allocations = allocations() - before;

    cycle_ns.sort_unstable();
    law_ns.sort_unstable();
    rne_ns.sort_unstable();
    Ok(RunReport {
        cycles,
        allocations,
        cycle_ns,
        law_ns,
        rne_ns,
        max_error,
        max_disturbance,
        max_form_mismatch,
        max_torque,
    })
}

fn main() -> Result<(), String> {
    let seconds = match std::env::args().nth(1) {
        Some(s) => s
            .parse::<f64>()
            .map_err(|_| format!("expected a number of seconds, got `{s}`"))?,
        None => 60.0,
    };
    let r = run(seconds, &unknown_payload())?;
    println!(
        "KR 5 arc, computed torque at {CONTROL_HZ} Hz for {seconds} s ({} cycles), plant with \
         an unknown 5 kg payload integrated at {} kHz",
        r.cycles,
        CONTROL_HZ * PLANT_SUBSTEPS / 1000
    );
    println!("time per control cycle (ns):     median   99.9 %     worst");
    for (label, ns) in [
        ("  whole controller           ", &r.cycle_ns),
        ("  (B + R) v + C qd + g + D qd", &r.law_ns),
        ("  inverse_dynamics + R v + D qd", &r.rne_ns),
    ] {
        println!("{label}{:>8} {:>8} {:>9}", median(ns), p999(ns), worst(ns));
    }
    let deg: Vec<String> = r
        .max_error
        .iter()
        .map(|e| format!("{:.4}", e.to_degrees()))
        .collect();
    println!("max tracking error per joint (deg): [{}]", deg.join(", "));
    let tq: Vec<String> = r.max_torque.iter().map(|t| format!("{t:.1}")).collect();
    println!("max joint torque (N m): [{}]", tq.join(", "));
    println!(
        "the two forms of the law: largest relative difference {:.1e}",
        r.max_form_mismatch
    );
    println!("heap allocations in the control loop: {}", r.allocations);
    assert_eq!(r.allocations, 0, "the control loop allocated");
    Ok(())
}
