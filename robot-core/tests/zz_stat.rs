#[test]
fn stats() {
    let mut st = 0x1234u64; let mut diff = 0u64; let n = 1_000_000u64;
    for _ in 0..n {
        st = st.wrapping_add(0x9E37_79B9_7F4A_7C15); let mut z = st;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9); z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB); z ^= z >> 31;
        let x = -4.0*std::f64::consts::PI + 8.0*std::f64::consts::PI*((z>>11) as f64/(1u64<<53) as f64);
        let (s,c) = robot_core::trig::sin_cos(x);
        if s != x.sin() { diff += 1; } if c != x.cos() { diff += 1; }
    }
    println!("differ from glibc: {} of {} values ({:.4}%)", diff, 2*n, 100.0*diff as f64/(2*n) as f64);
}
