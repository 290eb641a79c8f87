//! Program file to [`Program`]: the format's tables ([`super::schema`]) report every unknown
//! and missing field of the YAML tree ([`super::yaml`]); this reader then checks and converts
//! the values: robot resolution (shipped name, or a path relative to the program file), poses,
//! bounds, the cyclic-program check and the precedence graph's check for cycles.

use std::path::{Path, PathBuf};

use super::schema::{ENTRY, PROFILES, PROGRAM};
use super::yaml::{self, Errors, Node, Value, join, suggestion};
use super::{
    Entry, MAX_ENTRIES, MAX_PAYLOAD_KG, MAX_ROBOTS, MAX_SYNC, MAX_TIME_S, MAX_VIA, Move,
    Precedence, Program, RobotProgram,
};
use crate::energy::Regen;
use crate::trajectory::{AccelTime, Profile};
use robot_spec::schema;
use robot_spec::{Robot, Source, SpecError, SpecErrors};

/// The interlock's two ends, in the order of [`super::Precedence`].
const SYNC_ENDS: [&str; 2] = ["after", "before"];

/// Two poses closer than this (rad, every joint) are the same pose: the end-of-cycle check.
const SAME_POSE_RAD: f64 = 1e-9;

/// Reads and parses the program at `path`; robot paths in it are relative to its directory.
pub fn load(path: &Path) -> Result<Program, SpecErrors> {
    use std::io::Read as _;
    let file = path.display().to_string();
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .and_then(|f| {
            f.take(yaml::MAX_INPUT_BYTES as u64 + 1)
                .read_to_end(&mut bytes)
        })
        .map_err(|e| {
            SpecErrors::from(SpecError::without_location(
                &file,
                format!("cannot read `{file}`: {e}"),
                Some("check the path of the program file".into()),
            ))
        })?;
    if bytes.len() > yaml::MAX_INPUT_BYTES {
        return Err(SpecError::without_location(
            &file,
            format!(
                "file is too large: more than {} bytes",
                yaml::MAX_INPUT_BYTES
            ),
            Some("a program file is a few KiB of YAML; is this the right file?".into()),
        )
        .into());
    }
    let text = String::from_utf8(bytes).map_err(|e| {
        SpecErrors::from(SpecError::without_location(
            &file,
            format!(
                "`{file}` is not UTF-8 text (invalid byte at offset {})",
                e.utf8_error().valid_up_to()
            ),
            Some("save the program as UTF-8".into()),
        ))
    })?;
    let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    load_str(&text, &file, &dir)
}

/// Parses a program given as text; `file` names it in errors, `dir` is where robot paths are
/// relative to.
pub fn load_str(text: &str, file: &str, dir: &Path) -> Result<Program, SpecErrors> {
    let root = yaml::tree(text, file)?;
    let mut errs = Errors::new(text, file);
    errs.list = schema::field_errors(&root, &PROGRAM, &Source { file, text });
    let program = walk(&root, dir, &mut errs);
    errs.finish()?;
    Ok(program.expect("no errors means a program"))
}

fn walk(root: &Node, dir: &Path, errs: &mut Errors) -> Option<Program> {
    let Value::Map(top) = &root.value else {
        errs.value(
            root,
            "",
            format!("a program is a mapping, found {}", root.value.kind()),
            Some("start with `robots:` (see docs/program-format.md)".into()),
        );
        return None;
    };
    let mut cycle_time = None;
    let mut regen = Regen::Net;
    let mut robots_node = None;
    let mut sync_node = None;
    for (k, v) in top {
        match k.value.as_str() {
            "cycle_time" => {
                cycle_time = number(v, "cycle_time", errs)
                    .and_then(|t| in_range(v, "cycle_time", t, 0.0, false, MAX_TIME_S, errs))
            }
            "regen" => {
                let s = match &v.value {
                    Value::Str(s) => s.clone(),
                    Value::Num(x) => x.to_string(),
                    _ => {
                        wrong_kind(v, "regen", errs);
                        continue;
                    }
                };
                match Regen::parse(&s) {
                    Ok(r) => regen = r,
                    Err(e) => errs.value(v, "regen", e, None),
                }
            }
            "robots" => robots_node = Some(v),
            "sync" => sync_node = Some(v),
            _ => {}
        }
    }
    // Missing `robots` is reported by the tables' walk.
    let robots_node = robots_node?;
    let Value::Map(robot_entries) = &robots_node.value else {
        errs.value(
            robots_node,
            "robots",
            format!(
                "`robots` is a mapping from names to programs, found {}",
                robots_node.value.kind()
            ),
            None,
        );
        return None;
    };
    if robot_entries.is_empty() {
        errs.value(robots_node, "robots", "the cell has no robots", None);
    }
    if robot_entries.len() > MAX_ROBOTS {
        errs.value(
            robots_node,
            "robots",
            format!(
                "{} robots; a cell has at most {MAX_ROBOTS}",
                robot_entries.len()
            ),
            None,
        );
        return None;
    }
    let mut robots = Vec::new();
    let mut ok = true;
    for (name, node) in robot_entries {
        let path = join("robots", &name.value);
        if !valid_name(&name.value) {
            errs.key(
                name,
                &path,
                format!(
                    "robot name `{}` is not a plain name",
                    yaml::clip(&name.value)
                ),
                Some("use letters, digits, `_` or `-` (a sync reference is `name.index`)".into()),
            );
            ok = false;
            continue;
        }
        match robot_program(&name.value, node, &path, dir, errs) {
            Some(r) => robots.push(r),
            None => ok = false,
        }
    }
    let mut sync = Vec::new();
    if let Some(node) = sync_node {
        sync = sync_list(node, &robots, robot_entries, errs);
    }
    if !ok || !errs.list.is_empty() {
        return None;
    }
    let program = Program {
        file: errs.file.to_owned(),
        cycle_time,
        regen,
        robots,
        sync,
    };
    if let Some(cycle) = precedence_cycle(&program) {
        let node = sync_node.expect("a cycle needs a sync constraint");
        errs.value(
            node,
            "sync",
            format!(
                "the precedence constraints form a cycle: {}",
                cycle
                    .iter()
                    .map(|&x| program.entry_name(x))
                    .collect::<Vec<_>>()
                    .join(" -> ")
            ),
            Some(
                "each constraint says `before` starts after `after` ends, within one cycle; a \
                 cycle of them can never be met"
                    .into(),
            ),
        );
        return None;
    }
    Some(program)
}

fn valid_name(s: &str) -> bool {
    !s.is_empty()
        && s.len() <= 64
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
}

/// A value of the wrong kind at `path`: what the format's tables expect there, and the
/// field's doc as help.
fn wrong_kind(node: &Node, path: &str, errs: &mut Errors) {
    let expected = schema::expected_at(&PROGRAM, path).unwrap_or_else(|| "a value".to_owned());
    let help = schema::field_at(&PROGRAM, path).map(|f| format!("`{}`: {}", f.name, f.doc));
    errs.value(
        node,
        path,
        format!("expected {expected}, found {}", node.value.kind()),
        help,
    );
}

fn number(node: &Node, path: &str, errs: &mut Errors) -> Option<f64> {
    match &node.value {
        Value::Num(x) if x.is_finite() => Some(*x),
        Value::Num(_) => {
            errs.value(node, path, "the number is not finite", None);
            None
        }
        _ => {
            wrong_kind(node, path, errs);
            None
        }
    }
}

/// `x` if it lies in `(lo, hi]` (`[lo, hi]` when `lo_inclusive`), else an error naming the
/// range in the field's unit (from the format's tables).
fn in_range(
    node: &Node,
    path: &str,
    x: f64,
    lo: f64,
    lo_inclusive: bool,
    hi: f64,
    errs: &mut Errors,
) -> Option<f64> {
    let ok = (if lo_inclusive { x >= lo } else { x > lo }) && x <= hi;
    if ok {
        Some(x)
    } else {
        let open = if lo_inclusive { "[" } else { "(" };
        let unit = schema::field_at(&PROGRAM, path).map_or("", |f| f.unit);
        errs.value(
            node,
            path,
            format!("{x} is out of range: expected a value in {open}{lo}, {hi}] {unit}"),
            None,
        );
        None
    }
}

/// An angle written as text: `90deg`, `deg(90)`, `rad(1.5)` or a number in radians.
fn angle_text(s: &str) -> Option<f64> {
    let t = s.trim();
    let inner = |p: &str| {
        t.strip_prefix(p)
            .and_then(|r| r.trim().strip_prefix('('))
            .and_then(|r| r.strip_suffix(')'))
            .and_then(|r| r.trim().parse::<f64>().ok())
    };
    let v = if let Some(n) = t.strip_suffix("deg") {
        n.trim().parse::<f64>().ok().map(f64::to_radians)
    } else if let Some(v) = inner("deg") {
        Some(v.to_radians())
    } else if let Some(v) = inner("rad") {
        Some(v)
    } else {
        t.strip_suffix("rad")
            .unwrap_or(t)
            .trim()
            .parse::<f64>()
            .ok()
    };
    v.filter(|x| x.is_finite())
}

/// A pose: a named pose of `robot`, or one angle per joint.
fn pose(node: &Node, path: &str, robot: &Robot, errs: &mut Errors) -> Option<Vec<f64>> {
    let n = robot.dof();
    let names: Vec<&str> = robot.poses.iter().map(|p| p.name.as_str()).collect();
    let help = || {
        let poses = if names.is_empty() {
            format!("robot `{}` has no named poses", robot.name)
        } else {
            suggestion("", &names, "pose names")
        };
        Some(format!(
            "{poses}; or give {n} angles, e.g. `[0, -90deg, 90deg, ...]` (rad, or with a `deg` suffix)"
        ))
    };
    let q = match &node.value {
        Value::Str(s) => match robot.pose(s.trim()) {
            Some(p) => p.q.clone(),
            None => {
                let near = robot_spec::error::nearest(s, &names)
                    .map(|b| format!("did you mean `{b}`? "))
                    .unwrap_or_default();
                errs.value(
                    node,
                    path,
                    format!("unknown pose `{}` of robot `{}`", yaml::clip(s), robot.name),
                    help().map(|h| format!("{near}{h}")),
                );
                return None;
            }
        },
        Value::Seq(items) => {
            let mut q = Vec::with_capacity(items.len());
            let mut bad = false;
            for (i, it) in items.iter().enumerate() {
                let p = format!("{path}[{i}]");
                let v = match &it.value {
                    Value::Num(x) if x.is_finite() => Some(*x),
                    Value::Str(s) => angle_text(s),
                    _ => None,
                };
                match v {
                    Some(v) => q.push(v),
                    None => {
                        errs.value(
                            it,
                            &p,
                            format!("expected an angle, found {}", it.value.kind()),
                            Some("an angle in rad, or in degrees as `90deg` or `deg(90)`".into()),
                        );
                        bad = true;
                    }
                }
            }
            if bad {
                return None;
            }
            if q.len() != n {
                errs.value(
                    node,
                    path,
                    format!(
                        "{} angles given, but robot `{}` has {n} joints",
                        q.len(),
                        robot.name
                    ),
                    None,
                );
                return None;
            }
            q
        }
        other => {
            errs.value(
                node,
                path,
                format!("expected a pose, found {}", other.kind()),
                help(),
            );
            return None;
        }
    };
    for (i, (&v, j)) in q.iter().zip(&robot.joints).enumerate() {
        if let Some([lo, hi]) = j.limits.q
            && (v < lo || v > hi)
        {
            errs.value(
                node,
                path,
                format!(
                    "joint {} ({}) = {v:.6} rad ({:.3} deg) is outside its limits [{lo:.6}, {hi:.6}] rad",
                    i + 1,
                    j.name,
                    v.to_degrees()
                ),
                None,
            );
            return None;
        }
    }
    Some(q)
}

/// The robot a `robot:` value names: a shipped name, or a path relative to `dir`.
fn resolve_robot(
    node: &Node,
    path: &str,
    dir: &Path,
    errs: &mut Errors,
) -> Option<(Robot, Option<&'static robot_generated::Shipped>, String)> {
    let Value::Str(s) = &node.value else {
        wrong_kind(node, path, errs);
        return None;
    };
    let looks_like_path =
        s.contains('/') || s.ends_with(".yaml") || s.ends_with(".yml") || s.contains('\\');
    if !looks_like_path && let Some(shipped) = robot_generated::find(s) {
        let source = format!("generated/{}", shipped.file);
        return match robot_spec::load_str(shipped.yaml, &source) {
            Ok(r) => Some((r, Some(shipped), s.clone())),
            Err(e) => {
                errs.extend(e);
                None
            }
        };
    }
    let p: PathBuf = dir.join(s);
    if looks_like_path || p.exists() {
        return match robot_spec::load(&p) {
            Ok(r) => Some((r, None, p.display().to_string())),
            Err(e) => {
                errs.value(
                    node,
                    path,
                    format!(
                        "the robot description `{}` has errors (below)",
                        yaml::clip(s)
                    ),
                    None,
                );
                errs.extend(e);
                None
            }
        };
    }
    let names: Vec<&str> = robot_generated::ROBOTS.iter().map(|r| r.name).collect();
    errs.value(
        node,
        path,
        format!(
            "unknown robot `{}`: not a shipped robot and no such file next to the program",
            yaml::clip(s)
        ),
        Some(format!(
            "{}; or a path to a YAML description, relative to the program file",
            suggestion(s, &names, "shipped robots")
        )),
    );
    None
}

fn robot_program(
    name: &str,
    node: &Node,
    path: &str,
    dir: &Path,
    errs: &mut Errors,
) -> Option<RobotProgram> {
    let Value::Map(fields) = &node.value else {
        errs.value(
            node,
            path,
            format!(
                "a robot's program is a mapping with `robot`, `start` and `moves`, found {}",
                node.value.kind()
            ),
            None,
        );
        return None;
    };
    let n0 = errs.list.len();
    let get = |k: &str| {
        fields
            .iter()
            .find(|(key, _)| key.value == k)
            .map(|(_, v)| v)
    };
    // A missing field is reported by the tables' walk.
    let (robot, shipped, source) = resolve_robot(get("robot")?, &join(path, "robot"), dir, errs)?;
    let start = pose(get("start")?, &join(path, "start"), &robot, errs);
    let moves_node = get("moves")?;
    let mpath = join(path, "moves");
    let Value::Seq(items) = &moves_node.value else {
        errs.value(
            moves_node,
            &mpath,
            format!(
                "`moves` is a list of moves and dwells, found {}",
                moves_node.value.kind()
            ),
            None,
        );
        return None;
    };
    if items.is_empty() || items.len() > MAX_ENTRIES {
        errs.value(
            moves_node,
            &mpath,
            format!(
                "{} entries; a program has 1 to {MAX_ENTRIES} moves and dwells",
                items.len()
            ),
            None,
        );
        return None;
    }
    let mut entries = Vec::with_capacity(items.len());
    for (i, it) in items.iter().enumerate() {
        if let Some(e) = entry(it, &format!("{mpath}[{i}]"), &robot, errs) {
            entries.push(e);
        }
    }
    let start = start?;
    if errs.list.len() > n0 {
        return None;
    }
    let rp = RobotProgram {
        name: name.to_owned(),
        robot,
        shipped,
        source,
        start,
        entries,
    };
    let end = rp.pose_before(rp.entries.len());
    let off = end
        .iter()
        .zip(&rp.start)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    if off > SAME_POSE_RAD {
        let start_text = match &get("start")?.value {
            Value::Str(s) => format!("`{s}`"),
            _ => "the start pose".to_owned(),
        };
        errs.value(
            moves_node,
            &mpath,
            format!(
                "robot `{name}`'s program ends {off:.3e} rad away from its start pose: each \
                 program repeats every cycle, so it must end where it starts"
            ),
            Some(format!(
                "add a last move `- to: {}`",
                start_text.trim_matches('`')
            )),
        );
        return None;
    }
    Some(rp)
}

fn entry(node: &Node, path: &str, robot: &Robot, errs: &mut Errors) -> Option<Entry> {
    let Value::Map(fields) = &node.value else {
        errs.value(
            node,
            path,
            format!(
                "an entry is a move `{{to: ...}}` or a dwell `{{dwell: s}}`, found {}",
                node.value.kind()
            ),
            None,
        );
        return None;
    };
    let get = |k: &str| {
        fields
            .iter()
            .find(|(key, _)| key.value == k)
            .map(|(_, v)| v)
    };
    if let Some(d) = get("dwell") {
        let mut bad = false;
        for (k, _) in fields {
            // Unknown keys are reported by the tables' walk; here the move's fields.
            if k.value != "dwell" && ENTRY.field(&k.value).is_some() {
                errs.key(
                    k,
                    &join(path, &k.value),
                    format!("a dwell has no field `{}`", yaml::clip(&k.value)),
                    Some("a dwell is `{dwell: s}` alone; a move is `{to: pose, ...}`".into()),
                );
                bad = true;
            }
        }
        let t = number(d, &join(path, "dwell"), errs)
            .and_then(|t| in_range(d, &join(path, "dwell"), t, 0.0, true, MAX_TIME_S, errs));
        return if bad { None } else { t.map(Entry::Dwell) };
    }
    let n0 = errs.list.len();
    let Some(to_node) = get("to") else {
        errs.value(
            node,
            path,
            "missing field `to`",
            Some(format!(
                "{} (a move); a dwell is `{{dwell: s}}`",
                schema::missing_help(&PROGRAM, Some(&ENTRY), "to")
            )),
        );
        return None;
    };
    let to = pose(to_node, &join(path, "to"), robot, errs);
    let mut via = Vec::new();
    if let Some(v) = get("via") {
        let vpath = join(path, "via");
        match &v.value {
            Value::Seq(items) if items.len() <= MAX_VIA => {
                for (i, it) in items.iter().enumerate() {
                    if let Some(q) = pose(it, &format!("{vpath}[{i}]"), robot, errs) {
                        via.push(q);
                    }
                }
            }
            Value::Seq(items) => errs.value(
                v,
                &vpath,
                format!("{} via poses; a move has at most {MAX_VIA}", items.len()),
                None,
            ),
            _ => wrong_kind(v, &vpath, errs),
        }
    }
    let fraction = |k: &str, errs: &mut Errors| -> Option<f64> {
        match get(k) {
            None => Some(0.25),
            Some(v) => match &v.value {
                Value::Str(s) if k == "accel_fraction" => {
                    errs.value(
                        v,
                        &join(path, k),
                        format!("`{}` is not an acceleration fraction", yaml::clip(s)),
                        Some("a number in (0, 0.5], or `optimize`".into()),
                    );
                    None
                }
                _ => number(v, &join(path, k), errs)
                    .and_then(|f| in_range(v, &join(path, k), f, 0.0, false, 0.5, errs)),
            },
        }
    };
    let optimize_accel =
        get("accel_fraction").is_some_and(|v| matches!(&v.value, Value::Str(s) if s == "optimize"));
    let accel = if optimize_accel {
        Some(0.25)
    } else {
        fraction("accel_fraction", errs)
    };
    let jerk = fraction("jerk_fraction", errs);
    let profile = match get("profile") {
        None => Some("trapezoid".to_owned()),
        Some(v) => match &v.value {
            Value::Str(s) if PROFILES.contains(&s.as_str()) => Some(s.clone()),
            Value::Str(s) => {
                errs.value(
                    v,
                    &join(path, "profile"),
                    format!("unknown profile `{}`", yaml::clip(s)),
                    Some(suggestion(s, PROFILES, "profiles")),
                );
                None
            }
            _ => {
                wrong_kind(v, &join(path, "profile"), errs);
                None
            }
        },
    };
    let profile = match profile.as_deref() {
        Some("quintic") => {
            for k in ["accel_fraction", "jerk_fraction"] {
                if let Some((key, _)) = fields.iter().find(|(key, _)| key.value == k) {
                    errs.key(
                        key,
                        &join(path, k),
                        format!("a quintic move has no `{k}`"),
                        Some("remove it, or use `profile: trapezoid` or `scurve`".into()),
                    );
                }
            }
            Some(Profile::Quintic)
        }
        Some("scurve") => Some(Profile::SCurve {
            accel: AccelTime::Fraction(accel?),
            jerk_fraction: jerk?,
        }),
        Some(_) => {
            if let Some((key, _)) = fields.iter().find(|(key, _)| key.value == "jerk_fraction") {
                errs.key(
                    key,
                    &join(path, "jerk_fraction"),
                    "only an S-curve move has a `jerk_fraction`",
                    Some("remove it, or use `profile: scurve`".into()),
                );
            }
            Some(Profile::Trapezoid(AccelTime::Fraction(accel?)))
        }
        None => None,
    };
    let duration = match get("duration") {
        None => Some(None),
        Some(v) => number(v, &join(path, "duration"), errs)
            .and_then(|t| in_range(v, &join(path, "duration"), t, 0.0, false, MAX_TIME_S, errs))
            .map(Some),
    };
    let payload_mass = match get("payload_mass") {
        None => Some(None),
        Some(v) => number(v, &join(path, "payload_mass"), errs)
            .and_then(|m| {
                in_range(
                    v,
                    &join(path, "payload_mass"),
                    m,
                    0.0,
                    true,
                    MAX_PAYLOAD_KG,
                    errs,
                )
            })
            .map(Some),
    };
    if errs.list.len() > n0 {
        return None;
    }
    Some(Entry::Move(Move {
        to: to?,
        via,
        profile: profile?,
        optimize_accel,
        duration: duration?,
        payload_mass: payload_mass?,
    }))
}

fn sync_list(
    node: &Node,
    robots: &[RobotProgram],
    robot_entries: &[(serde_saphyr::Spanned<String>, Node)],
    errs: &mut Errors,
) -> Vec<Precedence> {
    let Value::Seq(items) = &node.value else {
        errs.value(
            node,
            "sync",
            format!(
                "`sync` is a list of `{{after: robot.index, before: robot.index}}`, found {}",
                node.value.kind()
            ),
            None,
        );
        return Vec::new();
    };
    if items.len() > MAX_SYNC {
        errs.value(
            node,
            "sync",
            format!("{} constraints; at most {MAX_SYNC}", items.len()),
            None,
        );
        return Vec::new();
    }
    let names: Vec<&str> = robot_entries
        .iter()
        .map(|(k, _)| k.value.as_str())
        .collect();
    let mut out = Vec::new();
    for (i, it) in items.iter().enumerate() {
        let path = format!("sync[{i}]");
        let Value::Map(fields) = &it.value else {
            errs.value(
                it,
                &path,
                format!(
                    "a constraint is `{{after: robot.index, before: robot.index}}`, found {}",
                    it.value.kind()
                ),
                None,
            );
            continue;
        };
        let mut ends = [None, None];
        for (slot, k) in SYNC_ENDS.iter().enumerate() {
            let kpath = join(&path, k);
            // A missing end is reported by the tables' walk.
            let Some((_, v)) = fields.iter().find(|(key, _)| key.value == *k) else {
                continue;
            };
            let Value::Str(s) = &v.value else {
                wrong_kind(v, &kpath, errs);
                continue;
            };
            let Some((rname, idx)) = s.rsplit_once('.') else {
                errs.value(
                    v,
                    &kpath,
                    format!("`{}` is not `robot.index`", yaml::clip(s)),
                    Some(format!("e.g. `{}.0`", names.first().unwrap_or(&"left"))),
                );
                continue;
            };
            let Some(r) = names.iter().position(|n| *n == rname) else {
                errs.value(
                    v,
                    &kpath,
                    format!("no robot `{}` in the cell", yaml::clip(rname)),
                    Some(suggestion(rname, &names, "robots")),
                );
                continue;
            };
            // A robot whose own program has errors is not in `robots`; its errors are shown.
            let Some(rp) = robots.iter().find(|p| p.name == rname) else {
                continue;
            };
            let ri = robots.iter().position(|p| p.name == rname).unwrap_or(r);
            match idx.parse::<usize>() {
                Ok(e) if e < rp.entries.len() => ends[slot] = Some((ri, e)),
                _ => errs.value(
                    v,
                    &kpath,
                    format!("robot `{rname}` has no entry `{}`", yaml::clip(idx)),
                    Some(format!(
                        "its `moves` has {} entries, numbered 0 to {} (dwells count)",
                        rp.entries.len(),
                        rp.entries.len() - 1
                    )),
                ),
            }
        }
        if let [Some(after), Some(before)] = ends {
            out.push(Precedence { after, before });
        }
    }
    out
}

/// A cycle of the precedence graph (each robot's entries in order, plus the constraints), as
/// the entries along it; `None` when the graph is acyclic.
pub(crate) fn precedence_cycle(p: &Program) -> Option<Vec<(usize, usize)>> {
    let ids: Vec<(usize, usize)> = p
        .robots
        .iter()
        .enumerate()
        .flat_map(|(r, rp)| (0..rp.entries.len()).map(move |e| (r, e)))
        .collect();
    let index = |x: (usize, usize)| ids.iter().position(|&y| y == x).expect("entry");
    let mut succ: Vec<Vec<usize>> = vec![Vec::new(); ids.len()];
    for (i, &(r, e)) in ids.iter().enumerate() {
        if e + 1 < p.robots[r].entries.len() {
            succ[i].push(i + 1);
        }
    }
    for s in &p.sync {
        succ[index(s.after)].push(index(s.before));
    }
    // Iterative depth-first search with colours; the grey stack is the cycle when one closes.
    let mut colour = vec![0u8; ids.len()];
    for root in 0..ids.len() {
        if colour[root] != 0 {
            continue;
        }
        let mut stack = vec![(root, 0usize)];
        colour[root] = 1;
        while let Some(&mut (v, ref mut k)) = stack.last_mut() {
            if *k < succ[v].len() {
                let w = succ[v][*k];
                *k += 1;
                match colour[w] {
                    0 => {
                        colour[w] = 1;
                        stack.push((w, 0));
                    }
                    1 => {
                        let from = stack.iter().position(|&(x, _)| x == w).expect("grey");
                        let mut cyc: Vec<(usize, usize)> =
                            stack[from..].iter().map(|&(x, _)| ids[x]).collect();
                        cyc.push(ids[w]);
                        return Some(cyc);
                    }
                    _ => {}
                }
            } else {
                colour[v] = 2;
                stack.pop();
            }
        }
    }
    None
}
