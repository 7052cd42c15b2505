//! `humdyn model human --height H --mass M --sex S [--variant ...] -o human.toml`.

use crate::output::write_atomic;
use anyhow::Result;
use humdyn::human::{HumanOptions, Sex, Variant, human};
use humdyn::io::model_file::spec_to_string;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Stature, m.
    #[arg(long)]
    height: f64,
    /// Body mass, kg.
    #[arg(long)]
    mass: f64,
    /// male or female (selects de Leva's table).
    #[arg(long)]
    sex: Sex,
    /// Variants, comma-separated: rigid-spine, revolute-elbows, euler (3-dof joints as X-Y-Z Euler angles),
    /// ellipsoids (uniform-ellipsoid inertias).
    #[arg(long, value_delimiter = ',')]
    variant: Vec<Variant>,
    /// Factor on the spine and neck soft-tissue stiffness (damping follows its square root).
    #[arg(long, default_value_t = 1.0)]
    tissue_stiffness: f64,
    /// The model file to write (.toml).
    #[arg(short, long)]
    output: PathBuf,
}

pub fn run(args: &Args) -> Result<()> {
    let mut o = HumanOptions::new(args.height, args.mass, args.sex);
    for &v in &args.variant {
        o.apply(v);
    }
    o.tissue_stiffness = args.tissue_stiffness;
    let model = human(&o)?;
    let text = spec_to_string(model.spec())?;
    write_atomic(&args.output, text.as_bytes())?;
    eprintln!(
        "wrote {} ({}: nq {}, nv {}, {:.3} kg)",
        args.output.display(),
        model.name(),
        model.nq(),
        model.nv(),
        model.total_mass()
    );
    Ok(())
}
