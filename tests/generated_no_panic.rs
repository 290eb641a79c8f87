//! The code `robot!` generates for every shipped robot contains no operation that can panic.
//!
//! The test expands each robot of [`robot_generated::ROBOTS`] with the generator's own
//! function ([`robot_emit::robot_tokens`], the same tokens the macro returns) and walks
//! the token trees. What can panic in Rust code of this shape, and how each is excluded:
//!
//! - explicit panics (`panic!`, `unreachable!`, `todo!`, `unimplemented!`, `assert*!`) and
//!   `unwrap` / `expect`: no such identifier may appear; the only macro allowed is
//!   `include_bytes!` (the rebuild trigger), evaluated at compile time;
//! - out-of-bounds indexing: every `x[..]` must hold a single integer literal, smaller than
//!   the largest array the generated functions take (`dof` joints, `[f64; 3]`, `[[f64; 4];
//!   4]`; for `out`, the regressor's `[f64; 13 n^2]`). All indexed values are fixed-size arrays (`&[f64; N]` arguments, arrays built in
//!   the body, associated `const` arrays); an out-of-range constant index into an array is
//!   rejected by rustc at compile time (the deny-by-default `unconditional_panic` lint), so
//!   a constant index that compiles cannot panic. No slice is indexed and no range is
//!   taken: the slice interface converts with `<&[f64; N]>::try_from` and returns a
//!   `DimensionError`, and copies out with `zip`, which stops at the shorter side;
//! - integer division by zero and integer overflow: the arithmetic operators (`+ - * /`)
//!   must not touch an integer literal or one of the generated code's integer variables
//!   (`joint`, `i`: the drive index, used only to `match` and to `get`), and `%`, `<<`, `>>`
//!   do not occur; all remaining arithmetic is on `f64`, where IEEE 754 gives inf or NaN,
//!   never a panic;
//! - calls into code that may panic: every called function or method must be on a list of
//!   known non-panicking ones (the `sin_cos` / `sqrt` shims, `try_from`, iterator adaptors,
//!   `get`, `len`, `check_len`, the type's own functions), so a new call in the generator
//!   fails this test until someone has checked it; derives are limited to `Clone`, `Copy`,
//!   `Debug`, `Default`, `PartialEq`, `Eq` and `Hash` of a unit struct.

use proc_macro2::{Delimiter, TokenStream, TokenTree};

/// Functions and methods the generated code may call, none of which panics: the `no_std`
/// math shims (`sin_cos`, `sqrt`: NaN for a negative argument), slice/array conversion and
/// iteration, `Option`/`Result` constructors, the robot-core length check, and the generated
/// type's own inherent functions (which this test scans too).
const ALLOWED_CALLS: &[&str] = &[
    "sin_cos",
    "sqrt",
    "try_from",
    "iter",
    "iter_mut",
    "zip",
    "flatten",
    "copied",
    "get",
    "len",
    "check_len",
    "Some",
    "Ok",
    "Err",
    "mass_matrix",
    "mass_matrix_with_rotors",
    "coriolis_matrix",
    "gravity",
    "inverse_dynamics",
    "forward_kinematics",
    "tcp_position",
    "tcp_velocity",
    "pmsm_derivatives",
    "pmsm_voltages",
    "inverse_dynamics_and_tcp_velocity",
    "mass_matrix_and_inverse_dynamics",
    "regressor",
    "inverse_dynamics_derivatives",
    // The regressor's and the derivatives' trait methods: a local closure of the length checks, then the error
    // type's `From` conversion (robot-core, a plain enum wrap).
    "checked",
    "map_err",
];

/// Identifiers that would mean a panicking operation, wherever they appear.
const FORBIDDEN: &[&str] = &[
    "unwrap",
    "expect",
    "unwrap_unchecked",
    "panic",
    "unreachable",
    "unreachable_unchecked",
    "todo",
    "unimplemented",
    "assert",
    "assert_eq",
    "assert_ne",
    "debug_assert",
    "unsafe",
    "index",
    "index_mut",
    "split_at",
    "copy_from_slice",
    "clone_from_slice",
];

/// The integer-typed variables of the generated code.
const INTEGER_VARS: &[&str] = &["joint", "i"];

/// Keywords that can precede a bracket group without it being an index (`= [..]`, `in [..]`
/// are punctuation or keywords, not values).
const NOT_VALUES: &[&str] = &["in", "return", "match", "if", "else", "mut", "let", "as"];

/// Keywords followed by a parenthesised group that is a pattern or condition, not a call.
const KEYWORDS: &[&str] = &["let", "for", "in", "match", "if", "while", "return", "fn"];

#[derive(Default)]
struct Findings {
    problems: Vec<String>,
    indexings: usize,
    divisions: usize,
    calls: usize,
}

fn is_int_literal(t: &TokenTree) -> bool {
    match t {
        TokenTree::Literal(l) => {
            let s = l.to_string();
            s.starts_with(|c: char| c.is_ascii_digit()) && !s.ends_with("f64") && !s.contains('.')
        }
        _ => false,
    }
}

fn is_arith(t: &TokenTree) -> bool {
    matches!(t, TokenTree::Punct(p) if matches!(p.as_char(), '+' | '-' | '*' | '/'))
}

fn is_integer_operand(t: &TokenTree) -> bool {
    is_int_literal(t)
        || matches!(t, TokenTree::Ident(i) if INTEGER_VARS.contains(&i.to_string().as_str()))
}

/// Scans `ts` for possibly panicking operations (module docs). Constant indices must be below
/// `max_len` (the largest array a generated function takes), or below `regressor_len` for
/// `out`, the regressor's output array.
fn scan(ts: TokenStream, (max_len, regressor_len): (usize, usize), f: &mut Findings, path: &str) {
    let toks: Vec<TokenTree> = ts.into_iter().collect();
    for (k, t) in toks.iter().enumerate() {
        let prev = k.checked_sub(1).and_then(|j| toks.get(j));
        let next = toks.get(k + 1);
        match t {
            TokenTree::Ident(id) => {
                let s = id.to_string();
                if FORBIDDEN.contains(&s.as_str()) {
                    f.problems.push(format!("{path}: `{s}`"));
                }
                let is_macro = matches!(next, Some(TokenTree::Punct(p)) if p.as_char() == '!');
                if is_macro && s != "include_bytes" {
                    f.problems.push(format!("{path}: macro `{s}!`"));
                }
                let is_call = matches!(next, Some(TokenTree::Group(g)) if g.delimiter() == Delimiter::Parenthesis);
                let after_fn = matches!(prev, Some(TokenTree::Ident(p)) if p == "fn");
                if is_call && !after_fn && !KEYWORDS.contains(&s.as_str()) {
                    f.calls += 1;
                    if !ALLOWED_CALLS.contains(&s.as_str()) {
                        f.problems.push(format!("{path}: call of `{s}`"));
                    }
                }
            }
            TokenTree::Punct(p) => {
                let c = p.as_char();
                if c == '%' {
                    f.problems.push(format!("{path}: `%`"));
                }
                // `<<` / `>>` are two joint puncts; generics (`<&[f64; 6]>`) never double.
                if (c == '<' || c == '>')
                    && p.spacing() == proc_macro2::Spacing::Joint
                    && matches!(next, Some(TokenTree::Punct(q)) if q.as_char() == c)
                {
                    f.problems.push(format!("{path}: shift `{c}{c}`"));
                }
                if c == '/' {
                    f.divisions += 1;
                }
                if is_arith(t) {
                    // `->` is a return arrow, not a subtraction.
                    let arrow =
                        c == '-' && matches!(next, Some(TokenTree::Punct(q)) if q.as_char() == '>');
                    if !arrow
                        && (prev.is_some_and(is_integer_operand)
                            || next.is_some_and(is_integer_operand))
                    {
                        f.problems.push(format!(
                            "{path}: integer arithmetic `{} {c} {}`",
                            prev.map(|t| t.to_string()).unwrap_or_default(),
                            next.map(|t| t.to_string()).unwrap_or_default()
                        ));
                    }
                }
            }
            TokenTree::Group(g) => {
                if g.delimiter() == Delimiter::Bracket {
                    // A bracket group right after a value is an index expression.
                    let after_value = match prev {
                        Some(TokenTree::Ident(i)) => !NOT_VALUES.contains(&i.to_string().as_str()),
                        Some(TokenTree::Group(pg)) => {
                            matches!(pg.delimiter(), Delimiter::Bracket | Delimiter::Parenthesis)
                        }
                        _ => false,
                    };
                    // `#[attr]` and `#![attr]` are attributes, not indexing.
                    let attribute = matches!(prev, Some(TokenTree::Punct(p)) if p.as_char() == '#' || p.as_char() == '!');
                    if after_value && !attribute {
                        f.indexings += 1;
                        let inner: Vec<TokenTree> = g.stream().into_iter().collect();
                        // The regressor writes its `n x 13 n` entries into `out`.
                        let bound = match prev {
                            Some(TokenTree::Ident(i)) if i == "out" => max_len.max(regressor_len),
                            _ => max_len,
                        };
                        let ok = match inner.as_slice() {
                            [lit] if is_int_literal(lit) => {
                                lit.to_string().parse::<usize>().is_ok_and(|v| v < bound)
                            }
                            _ => false,
                        };
                        if !ok {
                            f.problems.push(format!(
                                "{path}: index `{}[{}]`",
                                prev.map(|t| t.to_string()).unwrap_or_default(),
                                g.stream()
                            ));
                        }
                    }
                }
                if g.delimiter() == Delimiter::Bracket
                    && matches!(prev, Some(TokenTree::Punct(p)) if p.as_char() == '#' || p.as_char() == '!')
                {
                    // Attributes run nothing at run time, except what a derive generates.
                    check_attribute(g.stream(), f, path);
                } else {
                    scan(g.stream(), (max_len, regressor_len), f, path);
                }
            }
            TokenTree::Literal(_) => {}
        }
    }
}

/// Derives whose code cannot panic on a unit struct.
const ALLOWED_DERIVES: &[&str] = &[
    "Clone",
    "Copy",
    "Debug",
    "Default",
    "PartialEq",
    "Eq",
    "Hash",
];

fn check_attribute(ts: TokenStream, f: &mut Findings, path: &str) {
    let toks: Vec<TokenTree> = ts.into_iter().collect();
    if let [TokenTree::Ident(name), TokenTree::Group(args)] = toks.as_slice()
        && name == "derive"
    {
        for t in args.stream() {
            if let TokenTree::Ident(d) = t
                && !ALLOWED_DERIVES.contains(&d.to_string().as_str())
            {
                f.problems.push(format!("{path}: derive `{d}`"));
            }
        }
    }
}

#[test]
fn generated_code_has_no_panicking_operations() {
    assert!(!robot_generated::ROBOTS.is_empty());
    for shipped in robot_generated::ROBOTS {
        let robot = robot_spec::load_str(shipped.yaml, shipped.file)
            .unwrap_or_else(|e| panic!("{} does not load: {e}", shipped.file));
        let tokens = robot_emit::robot_tokens(&robot, None);
        let max_len = robot.dof().max(4);
        let regressor_len = 13 * robot.dof() * robot.dof();
        let mut f = Findings::default();
        scan(tokens, (max_len, regressor_len), &mut f, shipped.name);
        assert!(
            f.problems.is_empty(),
            "{}: {} possibly panicking operations:\n{}",
            shipped.name,
            f.problems.len(),
            f.problems.join("\n")
        );
        // The walk saw the code it is about: the bodies index the joint arrays and call the
        // math shims.
        assert!(
            f.indexings > 10 * robot.dof(),
            "{}: {} indexings",
            shipped.name,
            f.indexings
        );
        assert!(f.calls > robot.dof(), "{}: {} calls", shipped.name, f.calls);
        eprintln!(
            "{}: {} constant indexings, {} divisions (f64), {} calls, all checked",
            shipped.name, f.indexings, f.divisions, f.calls
        );
    }
}

/// The scanner finds what it looks for (a test of the test, on hand-written tokens).
#[test]
fn scanner_catches_panicking_code() {
    let bad: [(&str, &str); 8] = [
        ("fn f(q: &[f64]) -> f64 { q[7] }", "index"),
        ("fn f(q: &[f64]) -> f64 { q[i] }", "index"),
        ("fn f(q: &[f64]) -> &[f64] { &q[1..] }", "index"),
        ("fn f(x: Option<f64>) -> f64 { x.unwrap() }", "unwrap"),
        ("fn f() { panic!(\"x\") }", "panic"),
        (
            "fn f(joint: usize) -> usize { joint / 2 }",
            "integer arithmetic",
        ),
        ("fn f(a: u32) -> u32 { a % 3 }", "%"),
        (
            "fn f(v: &mut Vec<f64>) { v.push(1.0f64) }",
            "call of `push`",
        ),
    ];
    for (code, what) in bad {
        let ts: TokenStream = code.parse().expect("test code tokenizes");
        let mut f = Findings::default();
        scan(ts, (6, 6), &mut f, "test");
        assert!(
            f.problems.iter().any(|p| p.contains(what)),
            "`{code}`: expected a finding with `{what}`, got {:?}",
            f.problems
        );
    }
    let good: TokenStream = "#[inline] fn f(q: &[f64; 6]) -> [f64; 2] { let (s, c) = sin_cos(q[5]); [s / 2.0f64, c * q[0]] }"
        .parse()
        .expect("test code tokenizes");
    let mut f = Findings::default();
    scan(good, (6, 6), &mut f, "test");
    assert!(f.problems.is_empty(), "{:?}", f.problems);
    assert_eq!((f.indexings, f.divisions), (2, 1));
}
