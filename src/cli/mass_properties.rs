//! `robot-energy mass-properties`: mass, centre of mass and inertia of closed STL meshes at a
//! uniform density, printed as text, JSON, or `link:` blocks of the robot schema.

use std::fmt::Write as _;
use std::path::PathBuf;

use clap::ArgGroup;
use robot_energy::mass_properties::{
    MassProperties, MeshError, Repair, Solid, density_for_total_mass, repair, solid,
};
use robot_energy::stl::Mesh;

use super::{CliError, num, vec_str};

/// Runs the command.
pub fn run(args: Args) -> Result<(), CliError> {
    super::print(&render(&args).map_err(CliError::Input)?)
}

/// Mass, centre of mass and inertia of closed STL meshes at a uniform density.
///
/// The CAD step of giving each solid a density: prints volume, mass, centre of mass and the
/// inertia tensor about it, as text, JSON, or `link:` blocks of the robot schema.
#[derive(clap::Args, Debug, Clone)]
#[command(group(ArgGroup::new("how_dense").required(true).args(["density", "total_mass"])))]
#[command(group(ArgGroup::new("format").args(["json", "yaml"])))]
pub struct Args {
    /// STL files (binary or ASCII), each a closed surface; one rigid body each unless --combine.
    #[arg(required = true, value_name = "MESH.stl")]
    pub meshes: Vec<PathBuf>,
    /// Uniform density, kg/m^3.
    #[arg(long, value_name = "RHO", allow_negative_numbers = true)]
    pub density: Option<f64>,
    /// Instead of --density: the one density that makes all the meshes together weigh M kg.
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    pub total_mass: Option<f64>,
    /// Factor from the mesh's units to metres (0.001 for a mesh in mm).
    #[arg(
        long,
        default_value_t = 1.0,
        value_name = "S",
        allow_negative_numbers = true
    )]
    pub scale: f64,
    /// Translation of the rigid transform into the link frame, m (applied after scaling and
    /// rotation: p' = R (S p) + t).
    #[arg(long, num_args = 3, value_names = ["X", "Y", "Z"], allow_negative_numbers = true)]
    pub translate: Option<Vec<f64>>,
    /// Rotation of the rigid transform as roll, pitch, yaw in rad: R = Rz(yaw) Ry(pitch) Rx(roll)
    /// (URDF's rpy).
    #[arg(long, num_args = 3, value_names = ["ROLL", "PITCH", "YAW"], allow_negative_numbers = true)]
    pub rpy: Option<Vec<f64>>,
    /// Repair meshes before integrating: orient each connected shell's triangles consistently
    /// and outwards, and close holes with triangle fans. What was changed is reported; without
    /// this flag an open or misoriented mesh is an error.
    #[arg(long)]
    pub repair: bool,
    /// Treat all meshes as parts of one rigid body and report only that body.
    #[arg(long)]
    pub combine: bool,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
    /// Print `link:` blocks of the robot schema (one YAML document per body), ready to paste
    /// under a joint.
    #[arg(long)]
    pub yaml: bool,
    /// Largest mesh file read, MiB (a guard against reading a device or a huge file into
    /// memory).
    #[arg(long, value_name = "MIB", default_value_t = (robot_energy::caps::MAX_MESH_BYTES >> 20) as f64)]
    pub max_size: f64,
}

/// Largest link mass and size that can be meant for a robot link; beyond either, the usual
/// cause is a mesh in millimetres read as metres (a factor 1e9 in mass).
const PLAUSIBLE_MASS_KG: f64 = 1e4;
const PLAUSIBLE_EXTENT_M: f64 = 10.0;

fn extent(mesh: &Mesh) -> f64 {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for v in &mesh.vertices {
        for k in 0..3 {
            lo[k] = lo[k].min(v[k]);
            hi[k] = hi[k].max(v[k]);
        }
    }
    (0..3).map(|k| hi[k] - lo[k]).fold(0.0, f64::max)
}

fn rotation_rpy(roll: f64, pitch: f64, yaw: f64) -> [[f64; 3]; 3] {
    let (sr, cr) = roll.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    let (sy, cy) = yaw.sin_cos();
    [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
}

fn finite3(v: &Option<Vec<f64>>, flag: &str) -> Result<Option<[f64; 3]>, String> {
    match v {
        None => Ok(None),
        Some(v) if v.len() == 3 && v.iter().all(|x| x.is_finite()) => Ok(Some([v[0], v[1], v[2]])),
        Some(v) => Err(format!(
            "error: --{flag} needs three finite numbers, got {v:?}"
        )),
    }
}

/// One reported body.
struct MeshReport {
    name: String,
    triangles: usize,
    repairs: Vec<Repair>,
    props: MassProperties,
}

/// What the command prints, or the error message (every bad mesh is reported, not just the
/// first).
pub fn render(args: &Args) -> Result<String, String> {
    if !(args.scale.is_finite() && args.scale > 0.0) {
        return Err(format!(
            "--scale must be a finite number > 0, got {}",
            args.scale
        ));
    }
    let translation = finite3(&args.translate, "translate")?.unwrap_or([0.0; 3]);
    let rotation = finite3(&args.rpy, "rpy")?.map(|r| rotation_rpy(r[0], r[1], r[2]));

    if !(args.max_size.is_finite() && args.max_size > 0.0) {
        return Err(format!(
            "error: --max-size must be a positive number of MiB, got {}",
            args.max_size
        ));
    }
    let max_bytes = (args.max_size * (1u64 << 20) as f64).min(u64::MAX as f64) as u64;
    let mut solids: Vec<(String, usize, Option<Repair>, Solid)> = Vec::new();
    let mut extents = Vec::new();
    let mut errors = Vec::new();
    let mut progress =
        robot_energy::progress::Progress::new("integrating meshes", args.meshes.len() as u64);
    for (done, path) in args.meshes.iter().enumerate() {
        progress.update(done as u64);
        let name = path.display().to_string();
        // Checked before opening: a FIFO would block, /dev/zero never ends.
        if let Err(e) =
            robot_energy::caps::check_input_file(path, "mesh", max_bytes, Some("--max-size MIB"))
        {
            errors.push(format!("error: {e}"));
            continue;
        }
        let mesh = match Mesh::from_stl_file(path) {
            Ok(m) => m,
            Err(e) => {
                errors.push(format!("error: {name}: {e}"));
                continue;
            }
        };
        let triangles = mesh.triangles.len();
        let mut mesh = mesh.scaled(args.scale);
        if rotation.is_some() || args.translate.is_some() {
            let r = rotation.unwrap_or([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
            mesh = mesh.transformed(&r, translation);
        }
        let mut fixed = None;
        if args.repair {
            let (m, r) = repair(&mesh);
            mesh = m;
            fixed = Some(r);
        }
        match solid(&mesh) {
            Ok(s) => {
                extents.push(extent(&mesh));
                solids.push((name, triangles, fixed, s))
            }
            Err(e) => {
                let hint = match e {
                    MeshError::Open(_) | MeshError::Misoriented(_) if !args.repair => {
                        " (--repair orients and closes such meshes, and reports what it changed)"
                    }
                    _ => "",
                };
                errors.push(format!("error: {name}: {e}{hint}"))
            }
        }
    }
    progress.finish();
    if !errors.is_empty() {
        return Err(errors.join("\n"));
    }

    let density = match (args.density, args.total_mass) {
        (Some(rho), None) => rho,
        (None, Some(m)) => {
            let all: Vec<Solid> = solids.iter().map(|(_, _, _, s)| *s).collect();
            density_for_total_mass(&all, m).ok_or_else(|| {
                format!("error: --total-mass must be a finite number > 0, got {m}")
            })?
        }
        // clap's argument group admits exactly one of the two.
        _ => return Err("error: give exactly one of --density and --total-mass".into()),
    };

    let mut bodies = Vec::new();
    for ((name, triangles, fixed, s), size) in solids.iter().zip(&extents) {
        let props = s.with_density(density).map_err(|e| e.to_string())?;
        if args.scale == 1.0 && (props.mass > PLAUSIBLE_MASS_KG || *size > PLAUSIBLE_EXTENT_M) {
            super::note(&format!(
                "warning: {name}: {} kg, {} m across: implausible for a robot link; if the \
                 mesh is in millimetres, give --scale 0.001",
                num(props.mass),
                num(*size)
            ));
        }
        bodies.push(MeshReport {
            name: name.clone(),
            triangles: *triangles,
            repairs: fixed.iter().copied().collect(),
            props,
        });
    }
    if args.combine {
        let parts: Vec<MassProperties> = bodies.iter().map(|b| b.props).collect();
        // At least one mesh is required by clap and every part has a positive mass.
        let props = MassProperties::combine(&parts).ok_or("error: no mesh to combine")?;
        bodies = vec![MeshReport {
            name: bodies
                .iter()
                .map(|b| b.name.as_str())
                .collect::<Vec<_>>()
                .join(" + "),
            triangles: bodies.iter().map(|b| b.triangles).sum(),
            repairs: bodies.iter().flat_map(|b| b.repairs.clone()).collect(),
            props,
        }];
    }

    let mut out = String::new();
    if args.json {
        out = json(&bodies, density);
    } else if args.yaml {
        for (k, b) in bodies.iter().enumerate() {
            if k > 0 {
                out.push_str("---\n");
            }
            yaml_block(&mut out, b);
        }
    } else {
        text(&mut out, &bodies, density);
    }
    Ok(out)
}

fn yaml_block(out: &mut String, b: &MeshReport) {
    let p = &b.props;
    let i = &p.inertia;
    let _ = writeln!(
        out,
        "# {}: {} triangles, volume {} m^3, density {} kg/m^3",
        b.name,
        b.triangles,
        num(p.volume),
        num(p.density)
    );
    for r in b.repairs.iter().filter(|r| !r.is_noop()) {
        let _ = writeln!(out, "# repaired: {r}");
    }
    let _ = writeln!(out, "link:");
    let _ = writeln!(out, "  mass: {}", num(p.mass));
    let _ = writeln!(out, "  com: {}", vec_str(&p.com));
    let _ = writeln!(
        out,
        "  inertia: {{xx: {}, yy: {}, zz: {}, xy: {}, xz: {}, yz: {}}}",
        num(i.xx),
        num(i.yy),
        num(i.zz),
        num(i.xy),
        num(i.xz),
        num(i.yz)
    );
}

fn text(out: &mut String, bodies: &[MeshReport], density: f64) {
    let _ = writeln!(out, "density {} kg/m^3", num(density));
    for b in bodies {
        let p = &b.props;
        let m = p.inertia.matrix();
        let _ = writeln!(out, "\n{} ({} triangles)", b.name, b.triangles);
        for r in b.repairs.iter().filter(|r| !r.is_noop()) {
            let _ = writeln!(out, "  repaired:     {r}");
        }
        let _ = writeln!(out, "  volume        {} m^3", num(p.volume));
        let _ = writeln!(out, "  mass          {} kg", num(p.mass));
        let _ = writeln!(out, "  centre (m)    {}", vec_str(&p.com));
        let _ = writeln!(out, "  inertia about the centre of mass (kg m^2):");
        for row in m {
            let _ = writeln!(
                out,
                "    {:>13} {:>13} {:>13}",
                num(row[0]),
                num(row[1]),
                num(row[2])
            );
        }
    }
    if bodies.len() > 1 {
        let total: f64 = bodies.iter().map(|b| b.props.mass).sum();
        let volume: f64 = bodies.iter().map(|b| b.props.volume).sum();
        let _ = writeln!(
            out,
            "\ntotal: volume {} m^3, mass {} kg",
            num(volume),
            num(total)
        );
    }
}

fn json(bodies: &[MeshReport], density: f64) -> String {
    let list: Vec<serde_json::Value> = bodies
        .iter()
        .map(|b| {
            let p = &b.props;
            let i = &p.inertia;
            serde_json::json!({
                "file": b.name,
                "triangles": b.triangles,
                "repairs": b.repairs.iter().map(|r| serde_json::json!({
                    "flipped_triangles": r.flipped_triangles,
                    "holes_filled": r.holes_filled,
                    "added_triangles": r.added_triangles,
                    "added_area": r.added_area,
                    "mesh_area": r.mesh_area,
                })).collect::<Vec<_>>(),
                "volume": p.volume,
                "density": p.density,
                "mass": p.mass,
                "com": p.com,
                "inertia": {"xx": i.xx, "yy": i.yy, "zz": i.zz, "xy": i.xy, "xz": i.xz, "yz": i.yz},
            })
        })
        .collect();
    let doc = serde_json::json!({ "density": density, "bodies": list });
    super::json_text(&doc)
}
