//! The case file: TOML read with serde, `--set` overrides, and validation.
//! Every error names the file (or the `--set` argument), the line and the key.

// Checks are written `!(x > 0.0)` on purpose: they also reject NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use serde::{Deserialize, Serialize};
use std::fmt;
use std::path::{Path, PathBuf};

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    pub simulation: SimulationCfg,
    pub kernel: KernelCfg,
    pub domain: DomainCfg,
    #[serde(rename = "phase")]
    pub phases: Vec<PhaseCfg>,
    #[serde(rename = "block", default, skip_serializing_if = "Vec::is_empty")]
    pub blocks: Vec<BlockCfg>,
    #[serde(default)]
    pub boundary: BoundaryCfg,
    #[serde(default)]
    pub output: OutputCfg,
    #[serde(default)]
    pub dem: DemCfg,
    /// Overrides of the interaction table, phase pair by phase pair.
    #[serde(rename = "interaction", default, skip_serializing_if = "Vec::is_empty")]
    pub interactions: Vec<InteractionCfg>,
    /// Particles read from CSV files written by sphdem (a settled bath).
    #[serde(rename = "initial", default, skip_serializing_if = "Vec::is_empty")]
    pub initial: Vec<InitialCfg>,
    /// Lattices filling the vessel up to a height.
    #[serde(rename = "fill", default, skip_serializing_if = "Vec::is_empty")]
    pub fills: Vec<FillCfg>,
    #[serde(rename = "lance", default, skip_serializing_if = "Vec::is_empty")]
    pub lances: Vec<crate::sources::LanceCfg>,
    #[serde(rename = "tuyere", default, skip_serializing_if = "Vec::is_empty")]
    pub tuyeres: Vec<crate::sources::TuyereCfg>,
}

impl Case {
    pub fn phase_index(&self, name: &str) -> Option<usize> {
        self.phases.iter().position(|p| p.name == name)
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Scheme {
    /// The thesis as written: Mueller kernels, p = k (rho - rho0), its
    /// integrator. "seed", its first name, is read too.
    #[serde(alias = "seed")]
    Thesis,
    /// Weakly compressible SPH with Wendland C2, Tait, leapfrog, adaptive dt.
    Wcsph,
}

/// How phases of different kinds (liquid, gas) interact.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Coupling {
    /// The thesis: each fluid sums SPH over itself (and fluids of its kind)
    /// and the walls; liquid-gas pairs meet by DEM contact.
    SphDem,
    /// Every phase in one SPH sum: the failing baseline of thesis chapter 4.
    PureSph,
}

/// The model of one phase pair in the interaction table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PairModel {
    Sph,
    Dem,
    None,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InteractionCfg {
    pub phases: [String; 2],
    pub model: PairModel,
}

/// The interface contact of thesis section 3.1 in its physically consistent
/// form (see the README): Hertz normal force, damping, Coulomb friction.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DemCfg {
    /// Contact radius of every particle as a fraction of h (thesis: 1/4).
    #[serde(default = "default_radius_factor")]
    pub radius_factor: f64,
    /// Hertz stiffness K of F_n = K delta^1.5 (N / m^1.5).
    #[serde(default = "default_dem_stiffness")]
    pub stiffness: f64,
    /// eta of the normal damping force eta v_n delta^0.25 (N s / m^1.25).
    #[serde(default = "default_dem_damping")]
    pub damping: f64,
    /// Coulomb friction coefficient mu: |F_t| = mu |F_n| while sliding.
    #[serde(default = "default_dem_friction")]
    pub friction: f64,
    /// Sub-steps per Hertz contact duration: the contact is integrated
    /// with its own step when that is shorter than the SPH step.
    #[serde(default = "default_steps_per_contact")]
    pub steps_per_contact: f64,
    /// Gas particles among liquid feel the liquid's pressure gradient (thesis 5.2.5).
    #[serde(default = "default_true")]
    pub buoyancy: bool,
}

impl Default for DemCfg {
    fn default() -> Self {
        Self {
            radius_factor: default_radius_factor(),
            stiffness: default_dem_stiffness(),
            damping: default_dem_damping(),
            friction: default_dem_friction(),
            steps_per_contact: default_steps_per_contact(),
            buoyancy: true,
        }
    }
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialCfg {
    pub phase: String,
    /// A particle CSV (x, y, z and optionally vx, vy, vz columns), relative
    /// to the case file's folder.
    pub file: PathBuf,
    /// The rows read from `file` when the case was loaded.
    #[serde(skip)]
    pub rows: Vec<crate::io::ParticleRow>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FillCfg {
    pub phase: String,
    /// Fill the vessel (boundary.shape) with a lattice up to this height (m).
    pub height: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum TimeStep {
    Fixed(f64),
    Auto(AutoTag),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum AutoTag {
    Auto,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationCfg {
    #[serde(default = "default_scheme")]
    pub scheme: Scheme,
    #[serde(default = "default_coupling")]
    pub coupling: Coupling,
    pub end_time: f64,
    #[serde(default = "default_dt")]
    pub dt: TimeStep,
    #[serde(default = "default_cfl")]
    pub cfl: f64,
    pub output_interval: f64,
    #[serde(default = "default_gravity")]
    pub gravity: [f64; 3],
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// Monaghan artificial viscosity alpha (wcsph only).
    #[serde(default = "default_alpha")]
    pub artificial_viscosity: f64,
    /// delta of the delta-SPH density diffusion (wcsph only).
    #[serde(default = "default_delta")]
    pub density_diffusion: f64,
    /// Negative pressures are set to zero (free-surface flows with density summation).
    #[serde(default = "default_true")]
    pub clamp_negative_pressure: bool,
    /// A particle faster than this (m/s) stops the run as unstable. Default:
    /// 10 x the largest of the sound speeds and sqrt(2 |g| domain height).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_speed: Option<f64>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KernelCfg {
    /// Support radius (m): every kernel vanishes beyond it; also the cell size.
    pub h: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Axis {
    X,
    Y,
    Z,
}

impl Axis {
    pub fn index(self) -> usize {
        self as usize
    }
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DomainCfg {
    pub min: [f64; 3],
    pub max: [f64; 3],
    #[serde(default)]
    pub periodic: Vec<Axis>,
}

impl DomainCfg {
    pub fn is_periodic(&self, axis: usize) -> bool {
        self.periodic.iter().any(|a| a.index() == axis)
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PhaseKind {
    Liquid,
    Gas,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum EosKind {
    /// p = B ((rho/rho0)^gamma - 1), B = c0^2 rho0 / gamma.
    Tait,
    /// The thesis' eq. 2.12: p = k (rho - rho0).
    IdealGas,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhaseCfg {
    pub name: String,
    #[serde(default = "default_kind")]
    pub kind: PhaseKind,
    pub rest_density: f64,
    pub spacing: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass: Option<f64>,
    #[serde(default = "default_eos")]
    pub eos: EosKind,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sound_speed: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stiffness: Option<f64>,
    #[serde(default = "default_gamma")]
    pub gamma: f64,
    #[serde(default)]
    pub viscosity: f64,
    #[serde(default)]
    pub surface_tension: f64,
    /// Colour-field normal magnitude (1/m) above which a particle is on the
    /// surface and feels surface tension. Default 0.25 / h (wcsph), 0.5 / h (seed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub surface_threshold: Option<f64>,
}

impl PhaseCfg {
    pub fn mass(&self) -> f64 {
        self.mass
            .unwrap_or(self.rest_density * self.spacing.powi(3))
    }
    /// Speed of sound of the equation of state (sqrt(k) for p = k (rho - rho0)).
    pub fn sound_speed(&self) -> f64 {
        match self.eos {
            EosKind::Tait => self.sound_speed.unwrap_or(0.0),
            EosKind::IdealGas => self.stiffness.unwrap_or(0.0).sqrt(),
        }
    }
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BlockCfg {
    pub phase: String,
    pub min: [f64; 3],
    pub max: [f64; 3],
    #[serde(default)]
    pub velocity: [f64; 3],
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Shape {
    None,
    Box,
    /// The parametric vessel of `[boundary.converter]`, axis vertical.
    Converter,
    /// The horizontal rotating cylinder of `[boundary.drum]`.
    Drum,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Slip {
    NoSlip,
    FreeSlip,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoundaryCfg {
    #[serde(default = "default_shape")]
    pub shape: Shape,
    #[serde(default)]
    pub min: [f64; 3],
    #[serde(default)]
    pub max: [f64; 3],
    #[serde(default)]
    pub open_top: bool,
    /// Number of wall particle layers behind each face.
    #[serde(default = "default_layers")]
    pub layers: u32,
    /// Wall particle spacing; default: the smallest phase spacing.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spacing: Option<f64>,
    #[serde(default = "default_slip")]
    pub slip: Slip,
    /// Dimensions of the converter (default: the thesis' 1:4 model).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub converter: Option<crate::vessel::ConverterCfg>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub drum: Option<crate::vessel::DrumCfg>,
}

impl Default for BoundaryCfg {
    fn default() -> Self {
        Self {
            shape: Shape::None,
            min: [0.0; 3],
            max: [0.0; 3],
            open_top: false,
            layers: 2,
            spacing: None,
            slip: Slip::NoSlip,
            converter: None,
            drum: None,
        }
    }
}

/// A snapshot file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Format {
    /// XML VTK unstructured grid with a `.pvd` time series per phase.
    Vtu,
    Csv,
    /// Legacy VTK 3.0 binary polydata.
    Vtk,
}

impl Format {
    /// The name in `output.format`.
    pub fn name(self) -> &'static str {
        match self {
            Format::Vtu => "vtu",
            Format::Csv => "csv",
            Format::Vtk => "vtk",
        }
    }
}

/// A per-particle field of the snapshots (positions are always written).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Field {
    Velocity,
    Acceleration,
    Density,
    Pressure,
    Surface,
}

impl Field {
    pub const ALL: [Field; 5] = [
        Field::Velocity,
        Field::Acceleration,
        Field::Density,
        Field::Pressure,
        Field::Surface,
    ];
    /// The array name in VTU and VTK files.
    pub fn name(self) -> &'static str {
        match self {
            Field::Velocity => "velocity",
            Field::Acceleration => "acceleration",
            Field::Density => "density",
            Field::Pressure => "pressure",
            Field::Surface => "surface",
        }
    }
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputCfg {
    #[serde(default = "default_formats")]
    pub format: Vec<Format>,
    /// Phase names (and "boundary") to write; None: all.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub phases: Option<Vec<String>>,
    #[serde(default = "default_fields")]
    pub fields: Vec<Field>,
    /// Older cases' switches, kept working: `true` adds the format to
    /// `format`, `false` removes it. `parse` folds them in.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub csv: Option<bool>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vtk: Option<bool>,
    /// Simulated time between checkpoints (`checkpoint.bin`), or "off";
    /// None: with every snapshot (`simulation.output_interval`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub checkpoint_interval: Option<CheckpointInterval>,
}

/// `output.checkpoint_interval`: seconds of simulated time, or "off".
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum CheckpointInterval {
    Every(f64),
    Off(OffTag),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum OffTag {
    Off,
}

impl Default for OutputCfg {
    fn default() -> Self {
        Self {
            format: default_formats(),
            phases: None,
            fields: default_fields(),
            csv: None,
            vtk: None,
            checkpoint_interval: None,
        }
    }
}

impl Case {
    /// The case as TOML, every default filled in (the masses and the
    /// checkpoint interval too): it reads back to the same case, bit for bit.
    pub fn resolved_toml(&self) -> String {
        let mut c = self.clone();
        for p in &mut c.phases {
            p.mass = Some(p.mass());
        }
        c.output.checkpoint_interval = Some(match c.checkpoint_interval() {
            Some(t) => CheckpointInterval::Every(t),
            None => CheckpointInterval::Off(OffTag::Off),
        });
        toml::to_string(&c).expect("a validated case serialises")
    }

    /// The simulated time between periodic checkpoints; None: off. By
    /// default a checkpoint follows every snapshot.
    pub fn checkpoint_interval(&self) -> Option<f64> {
        match self.output.checkpoint_interval {
            None => Some(self.simulation.output_interval),
            Some(CheckpointInterval::Every(t)) => Some(t),
            Some(CheckpointInterval::Off(_)) => None,
        }
    }
}

impl OutputCfg {
    pub fn has(&self, f: Format) -> bool {
        self.format.contains(&f)
    }
    /// Whether the phase (or "boundary") is written.
    pub fn writes(&self, phase: &str) -> bool {
        self.phases
            .as_ref()
            .is_none_or(|names| names.iter().any(|n| n == phase))
    }
    /// Folds the old `csv`/`vtk` switches into `format`, which becomes
    /// duplicate-free in the order vtu, csv, vtk.
    fn resolve(&mut self) {
        let (csv, vtk) = (self.csv.take(), self.vtk.take());
        let on = |f: Format| {
            let switch = match f {
                Format::Csv => csv,
                Format::Vtk => vtk,
                Format::Vtu => None,
            };
            switch.unwrap_or(self.format.contains(&f))
        };
        let format = [Format::Vtu, Format::Csv, Format::Vtk]
            .into_iter()
            .filter(|&f| on(f))
            .collect();
        self.format = format;
    }
}

fn default_formats() -> Vec<Format> {
    vec![Format::Vtu, Format::Csv]
}
fn default_fields() -> Vec<Field> {
    Field::ALL.to_vec()
}

fn default_scheme() -> Scheme {
    Scheme::Wcsph
}
fn default_coupling() -> Coupling {
    Coupling::SphDem
}
fn default_radius_factor() -> f64 {
    0.25
}
fn default_dem_stiffness() -> f64 {
    5.0e5
}
fn default_dem_damping() -> f64 {
    5.0
}
fn default_dem_friction() -> f64 {
    0.5
}
fn default_steps_per_contact() -> f64 {
    30.0
}
fn default_dt() -> TimeStep {
    TimeStep::Auto(AutoTag::Auto)
}
fn default_cfl() -> f64 {
    0.2
}
fn default_gravity() -> [f64; 3] {
    [0.0, 0.0, -9.81]
}
fn default_seed() -> u64 {
    1
}
fn default_alpha() -> f64 {
    0.02
}
fn default_delta() -> f64 {
    0.1
}
fn default_true() -> bool {
    true
}
fn default_kind() -> PhaseKind {
    PhaseKind::Liquid
}
fn default_eos() -> EosKind {
    EosKind::Tait
}
fn default_gamma() -> f64 {
    7.0
}
fn default_shape() -> Shape {
    Shape::None
}
fn default_layers() -> u32 {
    2
}
fn default_slip() -> Slip {
    Slip::NoSlip
}

/// A bad-input error: where, which key, what is wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct ConfigError {
    /// The file, or `--set KEY=VALUE` when an override is at fault.
    pub source: String,
    pub line: Option<usize>,
    pub key: String,
    pub message: String,
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(l) => write!(f, "{}:{}: ", self.source, l)?,
            None => write!(f, "{}: ", self.source)?,
        }
        if self.key.is_empty() {
            write!(f, "{}", escaped(&self.message))
        } else {
            write!(
                f,
                "key `{}`: {}",
                escaped(&self.key),
                escaped(&self.message)
            )
        }
    }
}

/// A key or a value quoted from a hostile file may hold control characters
/// (terminal escapes) or bidirectional overrides: those are shown escaped.
fn escaped(text: &str) -> String {
    text.chars()
        .map(|c| {
            let bidi = matches!(c, '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}');
            if (c.is_control() && c != '\n') || bidi {
                c.escape_unicode().to_string()
            } else {
                c.to_string()
            }
        })
        .collect()
}

impl std::error::Error for ConfigError {}

/// One `--set KEY=VALUE` override.
#[derive(Debug, Clone)]
pub struct Override {
    pub key: String,
    pub raw: String,
}

impl Override {
    pub fn parse(arg: &str) -> Result<Self, ConfigError> {
        match arg.split_once('=') {
            Some((k, v)) if !k.trim().is_empty() => Ok(Self {
                key: k.trim().to_string(),
                raw: v.trim().to_string(),
            }),
            _ => Err(ConfigError {
                source: format!("--set {arg}"),
                line: None,
                key: String::new(),
                message: "expected KEY=VALUE, e.g. --set simulation.end_time=0.2".into(),
            }),
        }
    }
    fn origin(&self) -> String {
        format!("--set {}={}", self.key, self.raw)
    }
    /// The value as TOML (number, bool, array, quoted string); a bare word,
    /// or text that is more than one value (`1\n[kernel]`), is a string.
    fn value(&self) -> toml::Value {
        let doc = format!("v = {}", self.raw);
        match toml::from_str::<toml::Table>(&doc) {
            Ok(mut t) if t.len() == 1 => t
                .remove("v")
                .unwrap_or(toml::Value::String(self.raw.clone())),
            _ => toml::Value::String(self.raw.clone()),
        }
    }
}

/// A path into the case: `phase.0.viscosity` is ["phase", "0", "viscosity"].
pub fn split_key(key: &str) -> Vec<String> {
    key.split('.').map(str::to_string).collect()
}

/// Read and validate a case file with overrides applied.
pub fn load(path: &Path, overrides: &[Override]) -> Result<Case, ConfigError> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| ConfigError {
        source: name.clone(),
        line: None,
        key: String::new(),
        message: format!("cannot read the case file: {e}"),
    })?;
    parse(&name, &text, overrides)
}

pub fn parse(name: &str, text: &str, overrides: &[Override]) -> Result<Case, ConfigError> {
    let mut case = parse_settings(name, text, overrides)?;
    read_initial(&mut case, name, text)?;
    Ok(case)
}

/// `parse` without reading the `[[initial]]` particle files: the case of a
/// run being resumed, whose particles come from its checkpoint.
pub fn parse_settings(name: &str, text: &str, overrides: &[Override]) -> Result<Case, ConfigError> {
    // First pass on the text itself, so type and unknown-key errors carry lines.
    let case: Case = toml::from_str(text).map_err(|e| toml_error(name, text, &e))?;
    let case = if overrides.is_empty() {
        case
    } else {
        let table: toml::Table = toml::from_str(text).map_err(|e| toml_error(name, text, &e))?;
        let mut root = toml::Value::Table(table);
        for o in overrides {
            apply_override(&mut root, o)?;
            // Deserialize after each override so an error names the one at fault.
            root.clone().try_into::<Case>().map_err(|e| ConfigError {
                source: o.origin(),
                line: None,
                key: o.key.clone(),
                message: e.message().trim().to_string(),
            })?;
        }
        root.try_into::<Case>().map_err(|e| ConfigError {
            source: name.to_string(),
            line: None,
            key: String::new(),
            message: e.message().trim().to_string(),
        })?
    };
    if let Err((path, message)) = validate(&case) {
        let key = path.join(".");
        let origin = overrides
            .iter()
            .rev()
            .find(|o| key.starts_with(&o.key) || o.key.starts_with(&key));
        return Err(match origin {
            Some(o) => ConfigError {
                source: o.origin(),
                line: None,
                key,
                message,
            },
            None => ConfigError {
                source: name.to_string(),
                line: locate(text, &path),
                key,
                message,
            },
        });
    }
    let mut case = case;
    case.output.resolve();
    Ok(case)
}

/// Reads the `[[initial]]` particle files, relative to the case file's folder.
fn read_initial(case: &mut Case, name: &str, text: &str) -> Result<(), ConfigError> {
    let base = Path::new(name).parent().map(Path::to_path_buf);
    for (i, init) in case.initial.iter_mut().enumerate() {
        if init.file.is_relative()
            && let Some(b) = &base
        {
            init.file = b.join(&init.file);
        }
        let path = key(&["initial", &i.to_string(), "file"]);
        init.rows = crate::io::read_particle_csv(&init.file).map_err(|message| ConfigError {
            source: name.to_string(),
            line: locate(text, &path),
            key: path.join("."),
            message,
        })?;
        if init.rows.is_empty() {
            return Err(ConfigError {
                source: name.to_string(),
                line: locate(text, &path),
                key: path.join("."),
                message: format!("{}: holds no particles", init.file.display()),
            });
        }
    }
    Ok(())
}

fn apply_override(root: &mut toml::Value, o: &Override) -> Result<(), ConfigError> {
    let err = |message: String| ConfigError {
        source: o.origin(),
        line: None,
        key: o.key.clone(),
        message,
    };
    let path = split_key(&o.key);
    let (last, parents) = path
        .split_last()
        .expect("split yields at least one segment");
    let mut cur = root;
    for seg in parents {
        cur = match cur {
            toml::Value::Table(t) => t
                .entry(seg.clone())
                .or_insert_with(|| toml::Value::Table(toml::Table::new())),
            toml::Value::Array(a) => {
                let idx: usize = seg
                    .parse()
                    .map_err(|_| err(format!("`{seg}` is not an index into the array")))?;
                let len = a.len();
                a.get_mut(idx).ok_or_else(|| {
                    err(format!(
                        "index {idx} is out of range (the array has {len} entries)"
                    ))
                })?
            }
            _ => return Err(err(format!("`{seg}` is not a table"))),
        };
    }
    match cur {
        toml::Value::Table(t) => {
            if !matches!(o.value(), toml::Value::Array(_)) {
                match t.get(last) {
                    Some(toml::Value::Table(_)) => {
                        return Err(err(format!(
                            "is a table: set its keys one by one, e.g. {}.KEY=VALUE",
                            o.key
                        )));
                    }
                    Some(toml::Value::Array(_)) => {
                        return Err(err(format!(
                            "holds an array: give a whole one in TOML syntax, e.g. [\"vtu\", \"csv\"] or [0.0, 0.0, -9.81], or one entry by index, {}.0=VALUE",
                            o.key
                        )));
                    }
                    _ => {}
                }
            }
            t.insert(last.clone(), o.value());
        }
        toml::Value::Array(a) => {
            let idx: usize = last
                .parse()
                .map_err(|_| err(format!("`{last}` is not an index into the array")))?;
            let len = a.len();
            *a.get_mut(idx).ok_or_else(|| {
                err(format!(
                    "index {idx} is out of range (the array has {len} entries)"
                ))
            })? = o.value();
        }
        _ => return Err(err("the parent of this key is not a table".into())),
    }
    Ok(())
}

fn toml_error(name: &str, text: &str, e: &toml::de::Error) -> ConfigError {
    // A missing top-level table is reported at the empty span 0..0: the
    // whole file, no line or key (line 1 may be a comment).
    let span = e.span().filter(|s| *s != (0..0));
    let line = span.clone().map(|s| line_of(text, s.start));
    let key = span.map(|s| key_at(text, s.start)).unwrap_or_default();
    ConfigError {
        source: name.to_string(),
        line,
        key,
        message: e.message().trim().to_string(),
    }
}

fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].matches('\n').count() + 1
}

/// The dotted key written on the line at `offset`, prefixed by its table header.
fn key_at(text: &str, offset: usize) -> String {
    let offset = offset.min(text.len());
    let start = text[..offset].rfind('\n').map_or(0, |i| i + 1);
    let line = text[start..].lines().next().unwrap_or("").trim();
    let header = text[..start]
        .lines()
        .rev()
        .map(str::trim)
        .find(|l| l.starts_with('['))
        .map(|l| l.trim_matches(|c| c == '[' || c == ']').trim().to_string());
    let local = match line.split_once('=') {
        Some((k, _)) => k.trim().to_string(),
        None if line.starts_with('[') => {
            return line
                .trim_matches(|c| c == '[' || c == ']')
                .trim()
                .to_string();
        }
        None => line.to_string(),
    };
    match header {
        Some(h) if !h.is_empty() => format!("{h}.{local}"),
        _ => local,
    }
}

/// The line holding the key at `path` (array entries by index), or its nearest parent.
fn locate(text: &str, path: &[String]) -> Option<usize> {
    use toml::de::{DeTable, DeValue};
    let doc = DeTable::parse(text).ok()?;
    let mut best = None;
    let mut table = doc.get_ref();
    let mut value: Option<&toml::Spanned<DeValue>> = None;
    for seg in path {
        let next = match value.map(|v| v.get_ref()) {
            None => table
                .iter()
                .find(|(k, _)| k.get_ref().as_ref() == seg.as_str())
                .map(|(k, v)| (k.span(), v)),
            Some(DeValue::Table(t)) => {
                table = t;
                t.iter()
                    .find(|(k, _)| k.get_ref().as_ref() == seg.as_str())
                    .map(|(k, v)| (k.span(), v))
            }
            Some(DeValue::Array(a)) => {
                let idx: usize = seg.parse().ok()?;
                a.get(idx).map(|v| (v.span(), v))
            }
            _ => None,
        };
        match next {
            Some((span, v)) => {
                best = Some(line_of(text, span.start));
                value = Some(v);
            }
            None => break,
        }
    }
    best
}

pub type Invalid = (Vec<String>, String);

fn key(parts: &[&str]) -> Vec<String> {
    parts.iter().map(|s| s.to_string()).collect()
}

/// Physical and logical checks the types cannot express.
pub fn validate(c: &Case) -> Result<(), Invalid> {
    let bad = |parts: &[&str], msg: String| Err((key(parts), msg));
    let s = &c.simulation;
    if !(s.end_time > 0.0 && s.end_time.is_finite()) {
        return bad(
            &["simulation", "end_time"],
            format!("must be a positive number of seconds, got {}", s.end_time),
        );
    }
    if !(s.output_interval > 0.0 && s.output_interval.is_finite()) {
        return bad(
            &["simulation", "output_interval"],
            format!("must be positive, got {}", s.output_interval),
        );
    }
    if !(s.cfl > 0.0 && s.cfl <= 1.0) {
        return bad(
            &["simulation", "cfl"],
            format!("must lie in (0, 1], got {}", s.cfl),
        );
    }
    if let Some(CheckpointInterval::Every(t)) = c.output.checkpoint_interval
        && !(t > 0.0 && t.is_finite())
    {
        return bad(
            &["output", "checkpoint_interval"],
            format!("must be \"off\" or a positive number of seconds, got {t}"),
        );
    }
    if let TimeStep::Fixed(dt) = s.dt
        && !(dt > 0.0 && dt.is_finite())
    {
        return bad(
            &["simulation", "dt"],
            format!("must be \"auto\" or a positive number of seconds, got {dt}"),
        );
    }
    if s.gravity.iter().any(|g| !g.is_finite()) {
        return bad(&["simulation", "gravity"], "must be finite".into());
    }
    if !(s.density_diffusion >= 0.0 && s.density_diffusion <= 1.0) {
        return bad(
            &["simulation", "density_diffusion"],
            "must lie in [0, 1]".into(),
        );
    }
    if !(s.artificial_viscosity >= 0.0) {
        return bad(
            &["simulation", "artificial_viscosity"],
            "must be >= 0".into(),
        );
    }
    if let Some(v) = s.max_speed
        && !(v > 0.0)
    {
        return bad(&["simulation", "max_speed"], "must be positive".into());
    }
    let h = c.kernel.h;
    if !(h > 0.0 && h.is_finite()) {
        return bad(
            &["kernel", "h"],
            format!("must be a positive length, got {h}"),
        );
    }
    let d = &c.domain;
    for a in 0..3 {
        if !(d.max[a] > d.min[a]) || !d.min[a].is_finite() || !d.max[a].is_finite() {
            return bad(
                &["domain", "max"],
                format!(
                    "must exceed domain.min on every axis (axis {a}: {} <= {})",
                    d.max[a], d.min[a]
                ),
            );
        }
        if d.is_periodic(a) && d.max[a] - d.min[a] < 3.0 * h {
            return bad(
                &["domain", "periodic"],
                format!(
                    "a periodic axis must span at least 3 h = {} m, axis {a} spans {}",
                    3.0 * h,
                    d.max[a] - d.min[a]
                ),
            );
        }
    }
    if c.phases.is_empty() {
        return Err((key(&["phase"]), "at least one [[phase]] is needed".into()));
    }
    for (i, p) in c.phases.iter().enumerate() {
        let idx = i.to_string();
        let k = |f: &str| key(&["phase", &idx, f]);
        if p.name.is_empty()
            || p.name == "boundary"
            || !p
                .name
                .chars()
                .all(|ch| ch.is_ascii_alphanumeric() || ch == '_' || ch == '-')
        {
            return Err((
                k("name"),
                format!(
                    "`{}` is not a usable phase name (letters, digits, - and _; not \"boundary\")",
                    p.name
                ),
            ));
        }
        if c.phases[..i].iter().any(|q| q.name == p.name) {
            return Err((k("name"), format!("phase `{}` is defined twice", p.name)));
        }
        if !(p.rest_density > 0.0 && p.rest_density.is_finite()) {
            return Err((
                k("rest_density"),
                format!("must be a positive density, got {}", p.rest_density),
            ));
        }
        if !(p.spacing > 0.0 && p.spacing.is_finite()) {
            return Err((
                k("spacing"),
                format!("must be a positive length, got {}", p.spacing),
            ));
        }
        if h <= p.spacing {
            return Err((
                key(&["kernel", "h"]),
                format!(
                    "h = {h} must exceed the spacing {} of phase `{}` (about 2.5x is usual)",
                    p.spacing, p.name
                ),
            ));
        }
        if let Some(m) = p.mass
            && !(m > 0.0 && m.is_finite())
        {
            return Err((k("mass"), format!("must be positive, got {m}")));
        }
        match p.eos {
            EosKind::Tait => {
                if !p.sound_speed.is_some_and(|c0| c0 > 0.0) {
                    return Err((
                        k("sound_speed"),
                        "eos = \"tait\" needs a positive sound_speed (m/s)".into(),
                    ));
                }
                if !(p.gamma >= 1.0) {
                    return Err((k("gamma"), format!("must be >= 1, got {}", p.gamma)));
                }
            }
            EosKind::IdealGas => {
                if !p.stiffness.is_some_and(|k| k > 0.0) {
                    return Err((
                        k("stiffness"),
                        "eos = \"ideal-gas\" needs a positive stiffness k (p = k (rho - rho0))"
                            .into(),
                    ));
                }
            }
        }
        if !(p.viscosity >= 0.0) {
            return Err((k("viscosity"), format!("must be >= 0, got {}", p.viscosity)));
        }
        if !(p.surface_tension >= 0.0) {
            return Err((
                k("surface_tension"),
                format!("must be >= 0, got {}", p.surface_tension),
            ));
        }
        if let Some(t) = p.surface_threshold
            && !(t >= 0.0)
        {
            return Err((k("surface_threshold"), "must be >= 0".into()));
        }
    }
    for (i, b) in c.blocks.iter().enumerate() {
        let idx = i.to_string();
        if !c.phases.iter().any(|p| p.name == b.phase) {
            let names: Vec<_> = c.phases.iter().map(|p| p.name.as_str()).collect();
            return Err((
                key(&["block", &idx, "phase"]),
                format!("unknown phase `{}` (phases: {})", b.phase, names.join(", ")),
            ));
        }
        let tol = 1e-9 * (d.max[0] - d.min[0]).max(d.max[2] - d.min[2]);
        for a in 0..3 {
            if !(b.max[a] > b.min[a]) {
                return Err((
                    key(&["block", &idx, "max"]),
                    format!("must exceed block.min on every axis (axis {a})"),
                ));
            }
            if b.min[a] < d.min[a] - tol {
                return Err((
                    key(&["block", &idx, "min"]),
                    format!(
                        "lies outside the domain (axis {a}: {} < {})",
                        b.min[a], d.min[a]
                    ),
                ));
            }
            if b.max[a] > d.max[a] + tol {
                return Err((
                    key(&["block", &idx, "max"]),
                    format!(
                        "lies outside the domain (axis {a}: {} > {})",
                        b.max[a], d.max[a]
                    ),
                ));
            }
        }
    }
    let dm = &c.dem;
    for (field, v, ok) in [
        (
            "radius_factor",
            dm.radius_factor,
            dm.radius_factor > 0.0 && dm.radius_factor <= 0.5,
        ),
        (
            "stiffness",
            dm.stiffness,
            dm.stiffness > 0.0 && dm.stiffness.is_finite(),
        ),
        (
            "damping",
            dm.damping,
            dm.damping >= 0.0 && dm.damping.is_finite(),
        ),
        (
            "friction",
            dm.friction,
            dm.friction >= 0.0 && dm.friction.is_finite(),
        ),
        (
            "steps_per_contact",
            dm.steps_per_contact,
            dm.steps_per_contact >= 1.0 && dm.steps_per_contact.is_finite(),
        ),
    ] {
        if !ok {
            let range = match field {
                "radius_factor" => "in (0, 0.5] (contact within the support h)",
                "stiffness" => "positive",
                "steps_per_contact" => ">= 1",
                _ => ">= 0",
            };
            return Err((key(&["dem", field]), format!("must be {range}, got {v}")));
        }
    }
    let known = |name: &str| c.phases.iter().any(|p| p.name == name);
    let names = || {
        c.phases
            .iter()
            .map(|p| p.name.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    };
    for (i, it) in c.interactions.iter().enumerate() {
        let idx = i.to_string();
        for name in &it.phases {
            if !known(name) {
                return Err((
                    key(&["interaction", &idx, "phases"]),
                    format!("unknown phase `{name}` (phases: {})", names()),
                ));
            }
        }
        if it.phases[0] == it.phases[1] {
            return Err((
                key(&["interaction", &idx, "phases"]),
                "a phase always sums itself by SPH: name two different phases".into(),
            ));
        }
    }
    for (i, init) in c.initial.iter().enumerate() {
        if !known(&init.phase) {
            return Err((
                key(&["initial", &i.to_string(), "phase"]),
                format!("unknown phase `{}` (phases: {})", init.phase, names()),
            ));
        }
    }
    for (i, f) in c.fills.iter().enumerate() {
        let idx = i.to_string();
        if !known(&f.phase) {
            return Err((
                key(&["fill", &idx, "phase"]),
                format!("unknown phase `{}` (phases: {})", f.phase, names()),
            ));
        }
        if !f.height.is_finite() {
            return Err((key(&["fill", &idx, "height"]), "must be finite".into()));
        }
        if c.boundary.shape == Shape::None {
            return Err((
                key(&["fill", &idx]),
                "fills the vessel: needs boundary.shape = \"box\", \"converter\" or \"drum\""
                    .into(),
            ));
        }
    }
    let sources = c
        .lances
        .iter()
        .map(|l| ("lance", &l.phase, l.validate()))
        .chain(c.tuyeres.iter().map(|t| ("tuyere", &t.phase, t.validate())));
    let mut counts = [0usize; 2];
    for (table, phase, check) in sources {
        let slot = usize::from(table == "tuyere");
        let idx = counts[slot].to_string();
        counts[slot] += 1;
        if let Err((sub, msg)) = check {
            let mut path = key(&[table, &idx]);
            path.extend(sub);
            return Err((path, msg));
        }
        if !known(phase) {
            return Err((
                key(&[table, &idx, "phase"]),
                format!("unknown phase `{phase}` (phases: {})", names()),
            ));
        }
    }
    if c.lances.iter().any(|l| l.height.is_some())
        && !c.phases.iter().any(|p| p.kind == PhaseKind::Liquid)
    {
        return Err((
            key(&["lance", "0", "height"]),
            "a height above the still bath needs a liquid phase: give tip_z instead".into(),
        ));
    }
    let bd = &c.boundary;
    let sub = |table: &str, r: Result<(), Invalid>| {
        r.map_err(|(rest, msg)| {
            let mut path = key(&["boundary", table]);
            path.extend(rest);
            (path, msg)
        })
    };
    match bd.shape {
        Shape::Converter => sub(
            "converter",
            bd.converter.clone().unwrap_or_default().validate(),
        )?,
        Shape::Drum => match &bd.drum {
            Some(d) => sub("drum", d.validate())?,
            None => {
                return Err((
                    key(&["boundary", "drum"]),
                    "shape = \"drum\" needs a [boundary.drum] table (centre, radius, length)"
                        .into(),
                ));
            }
        },
        Shape::Box | Shape::None => {}
    }
    if bd.shape != Shape::None
        && let Some(sp) = bd.spacing
        && (!(sp > 0.0) || sp >= h)
    {
        return Err((
            key(&["boundary", "spacing"]),
            format!("must be positive and below h = {h}, got {sp}"),
        ));
    }
    if bd.shape != Shape::None && bd.layers == 0 {
        return Err((key(&["boundary", "layers"]), "must be at least 1".into()));
    }
    if bd.shape == Shape::Box {
        for a in 0..3 {
            if !(bd.max[a] > bd.min[a]) {
                return Err((
                    key(&["boundary", "max"]),
                    format!("must exceed boundary.min on every axis (axis {a})"),
                ));
            }
        }
    }
    for name in c.output.phases.iter().flatten() {
        if !known(name) && name != "boundary" {
            return Err((
                key(&["output", "phases"]),
                format!("unknown phase `{name}` (phases: {}, boundary)", names()),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_thesis_scheme_is_also_read_by_its_first_name() {
        let case = |scheme: &str| {
            let text = crate::examples::find("dam-break")
                .unwrap()
                .replace("scheme = \"wcsph\"", &format!("scheme = \"{scheme}\""));
            parse("dam-break.toml", &text, &[]).unwrap()
        };
        assert_eq!(case("thesis").simulation.scheme, Scheme::Thesis);
        assert_eq!(case("seed").simulation.scheme, Scheme::Thesis);
        assert!(case("seed").resolved_toml().contains("scheme = \"thesis\""));
    }
}
