//! The names LAMMPS knows, so a word sablier does not implement is told apart from a word LAMMPS would
//! also refuse: commands (`Input::execute_command` in `src/input.cpp` plus the command styles), the styles
//! of the oracle's build (`lmp -h` of Debian's 29Sep2021 package), and the keywords of a few commands.

/// Commands `Input::execute_command` handles itself.
pub const INPUT_COMMANDS: &[&str] = &[
    "clear", "echo", "if", "include", "jump", "label", "log", "next", "partition", "print", "python", "quit", "shell",
    "variable", "angle_coeff", "angle_style", "atom_modify", "atom_style", "bond_coeff", "bond_style", "bond_write",
    "boundary", "box", "comm_modify", "comm_style", "compute", "compute_modify", "dielectric", "dihedral_coeff",
    "dihedral_style", "dimension", "dump", "dump_modify", "fix", "fix_modify", "group", "improper_coeff",
    "improper_style", "kspace_modify", "kspace_style", "lattice", "mass", "min_modify", "min_style", "molecule",
    "neigh_modify", "neighbor", "newton", "package", "pair_coeff", "pair_modify", "pair_style", "pair_write",
    "processors", "region", "reset_timestep", "restart", "run_style", "special_bonds", "suffix", "thermo",
    "thermo_modify", "thermo_style", "timestep", "timer", "uncompute", "undump", "unfix", "units",
];

pub const ATOM_STYLES: &[&str] = &[
    "angle", "atomic", "body", "bond", "charge", "dipole", "ellipsoid", "full", "hybrid", "line", "molecular", "peri",
    "sphere", "template", "tri",
];

pub const PAIR_STYLES: &[&str] = &[
    "adp", "agni", "airebo", "airebo/morse", "atm", "beck", "body/nparticle", "body/rounded/polygon",
    "body/rounded/polyhedron", "bop", "born", "born/coul/dsf", "born/coul/dsf/cs", "born/coul/long",
    "born/coul/long/cs", "born/coul/msm", "born/coul/wolf", "born/coul/wolf/cs", "brownian", "brownian/poly", "buck",
    "buck/coul/cut", "buck/coul/long", "buck/coul/long/cs", "buck/coul/msm", "buck/long/coul/long", "buck/mdf",
    "colloid", "comb", "comb3", "cosine/squared", "coul/cut", "coul/cut/global", "coul/debye", "coul/diel",
    "coul/dsf", "coul/exclude", "coul/long", "coul/long/cs", "coul/msm", "coul/slater/cut", "coul/slater/long",
    "coul/streitz", "coul/wolf", "coul/wolf/cs", "reax", "dsmc", "e3b", "eam", "eam/alloy", "eam/alloy/opt", "eam/cd",
    "eam/cd/old", "eam/fs", "eam/fs/opt", "eam/he", "eam/opt", "edip", "edip/multi", "eim", "extep", "gauss",
    "gauss/cut", "gayberne", "gran/hertz/history", "gran/hooke", "gran/hooke/history", "granular", "gw", "gw/zbl",
    "hbond/dreiding/lj", "hbond/dreiding/morse", "hybrid", "hybrid/overlay", "hybrid/scaled", "kim", "lcbop",
    "lennard/mdf", "line/lj", "list", "lj96/cut", "lj/charmm/coul/charmm", "lj/charmm/coul/charmm/implicit",
    "lj/charmm/coul/long", "lj/charmm/coul/long/opt", "lj/charmm/coul/msm", "lj/charmmfsw/coul/charmmfsh",
    "lj/charmmfsw/coul/long", "lj/class2", "lj/class2/coul/cut", "lj/class2/coul/long", "lj/class2/coul/long/cs",
    "lj/cubic", "lj/cut", "lj/cut/coul/cut", "lj/cut/coul/debye", "lj/cut/coul/dsf", "lj/cut/coul/long",
    "lj/cut/coul/long/cs", "lj/cut/coul/long/opt", "lj/cut/coul/msm", "lj/cut/coul/wolf", "lj/cut/dipole/cut",
    "lj/cut/dipole/long", "lj/cut/opt", "lj/cut/tip4p/cut", "lj/cut/tip4p/long", "lj/cut/tip4p/long/opt", "lj/expand",
    "lj/expand/coul/long", "lj/gromacs", "lj/gromacs/coul/gromacs", "lj/long/coul/long", "lj/long/coul/long/opt",
    "lj/long/dipole/long", "lj/long/tip4p/long", "lj/mdf", "lj/relres", "lj/sf/dipole/sf", "lj/smooth",
    "lj/smooth/linear", "lj/sf", "local/density", "lubricate", "lubricateU", "lubricateU/poly", "lubricate/poly",
    "meam/spline", "meam/sw/spline", "mie/cut", "momb", "morse", "morse/opt", "morse/smooth/linear", "nb3b/harmonic",
    "nm/cut", "nm/cut/coul/cut", "nm/cut/coul/long", "peri/eps", "peri/lps", "peri/pmb", "peri/ves", "polymorphic",
    "python", "rebo", "resquared", "soft", "srp", "sw", "table", "tersoff", "tersoff/mod", "tersoff/mod/c",
    "tersoff/table", "tersoff/zbl", "tip4p/cut", "tip4p/long", "tracker", "tri/lj", "ufm", "ufm/opt", "vashishta",
    "vashishta/table", "wf/cut", "yukawa", "yukawa/colloid", "zbl", "zero",
];

pub const FIX_STYLES: &[&str] = &[
    "accelerate/cos", "adapt", "addforce", "append/atoms", "atom/swap", "ave/atom", "ave/chunk", "ave/correlate",
    "ave/histo", "ave/histo/weight", "ave/time", "aveforce", "balance", "bond/break", "bond/create",
    "bond/create/angle", "bond/swap", "box/relax", "charge/regulation", "cmap", "deform", "deposit", "ave/spatial",
    "ave/spatial/sphere", "dt/reset", "efield", "ehex", "enforce2d", "evaporate", "external", "freeze", "gcmc",
    "gravity", "grem", "halt", "heat", "hyper/global", "hyper/local", "imd", "indent", "ipi", "langevin", "lineforce",
    "momentum", "move", "msst", "neb", "nph", "nph/asphere", "nph/body", "nph/sphere", "nphug", "npt", "npt/asphere",
    "npt/body", "npt/sphere", "nve", "nve/asphere", "nve/asphere/noforce", "nve/body", "nve/limit", "nve/line",
    "nve/noforce", "nve/sphere", "nve/tri", "nvt", "nvt/asphere", "nvt/body", "nvt/sllod", "nvt/sphere",
    "pair/tracker", "pimd", "planeforce", "poems", "pour", "press/berendsen", "print", "property/atom",
    "python/invoke", "python", "python/move", "qeq/comb", "qeq/dynamic", "qeq/fire", "qeq/point", "qeq/shielded",
    "qeq/slater", "rattle", "recenter", "restrain", "rigid", "rigid/nph", "rigid/nph/small", "rigid/npt",
    "rigid/npt/small", "rigid/nve", "rigid/nve/small", "rigid/nvt", "rigid/nvt/small", "rigid/small", "setforce",
    "shake", "spring", "spring/chunk", "spring/self", "srd", "store/force", "store/state", "temp/berendsen",
    "temp/rescale", "tfmc", "thermal/conductivity", "tune/kspace", "vector", "viscous", "wall/body/polygon",
    "wall/body/polyhedron", "wall/colloid", "wall/gran", "wall/gran/region", "wall/harmonic", "wall/lj1043",
    "wall/lj126", "wall/lj93", "wall/morse", "wall/piston", "wall/reflect", "wall/region", "wall/srd", "widom",
];

pub const COMPUTE_STYLES: &[&str] = &[
    "aggregate/atom", "angle", "angle/local", "angmom/chunk", "body/local", "bond", "bond/local", "centro/atom",
    "centroid/stress/atom", "chunk/atom", "chunk/spread/atom", "cluster/atom", "cna/atom", "com", "com/chunk",
    "contact/atom", "coord/atom", "damage/atom", "dihedral", "dihedral/local", "dilatation/atom", "dipole",
    "dipole/chunk", "displace/atom", "erotate/asphere", "erotate/rigid", "erotate/sphere", "erotate/sphere/atom",
    "event/displace", "fabric", "fragment/atom", "global/atom", "group/group", "gyration", "gyration/chunk",
    "heat/flux", "improper", "improper/local", "inertia/chunk", "ke", "ke/atom", "ke/rigid", "msd", "msd/chunk",
    "omega/chunk", "orientorder/atom", "pair", "pair/local", "pe", "pe/atom", "plasticity/atom", "pressure",
    "property/atom", "property/chunk", "property/local", "rdf", "reduce", "reduce/chunk", "reduce/region",
    "rigid/local", "slice", "stress/atom", "temp", "temp/asphere", "temp/body", "temp/chunk", "temp/com", "temp/cs",
    "temp/deform", "temp/partial", "temp/profile", "temp/ramp", "temp/region", "temp/sphere", "torque/chunk", "vacf",
    "vcm/chunk", "viscosity/cos", "voronoi/atom",
];

pub const REGION_STYLES: &[&str] = &[
    "block", "cone", "cylinder", "intersect", "plane", "prism", "sphere", "union",
];

pub const DUMP_STYLES: &[&str] = &[
    "atom", "atom/gz", "atom/mpiio", "atom/zstd", "cfg", "cfg/gz", "cfg/mpiio", "cfg/zstd", "custom", "custom/gz",
    "custom/mpiio", "custom/zstd", "image", "local", "local/gz", "local/zstd", "movie", "xyz", "xyz/gz", "xyz/mpiio",
    "xyz/zstd",
];

pub const COMMAND_STYLES: &[&str] = &[
    "balance", "change_box", "create_atoms", "create_bonds", "create_box", "delete_atoms", "delete_bonds",
    "reset_ids", "kim_init", "kim_interactions", "kim_param", "kim_property", "kim_query", "displace_atoms", "hyper",
    "info", "kim", "minimize", "neb", "prd", "read_data", "read_dump", "read_restart", "replicate", "rerun",
    "reset_atom_ids", "reset_mol_ids", "run", "set", "tad", "temper", "temper/grem", "temper/npt", "velocity",
    "write_coeff", "write_data", "write_dump", "write_restart",
];

/// The keywords (and keyword-like values) each command's parser compares its words with, by command or by
/// `fix STYLE` (`Neighbor::modify_params`, `Comm::modify_params`, `Atom::modify_params`, `Thermo::modify_params`,
/// `Thermo::parse_fields`, `Region::options`, `Velocity::options`, `CreateAtoms::command`, `FixPour::options`,
/// `FixWallGran::FixWallGran`, `Dump::modify_params`, `DumpCustom::parse_fields`, `Set::command`, ...).
const KEYWORDS: &[(&str, &[&str])] = &[
    ("neigh_modify", &["binsize", "check", "cluster", "collection/interval", "collection/type", "delay", "every", "exclude", "include", "once", "one", "page"]),
    ("comm_modify", &["cutoff", "cutoff/multi", "cutoff/multi/old", "group", "mode", "reduce/multi", "vel"]),
    ("atom_modify", &["first", "id", "map", "sort"]),
    ("thermo_modify", &["flush", "format", "line", "lost", "lost/bond", "norm", "press", "temp", "warn"]),
    ("thermo_style", THERMO_KEYWORDS),
    ("region", &["move", "open", "rotate", "side", "units"]),
    ("velocity", &["bias", "dist", "loop", "mom", "rigid", "rot", "sum", "temp", "units"]),
    ("create_atoms", &["basis", "mol", "ratio", "remap", "rotate", "subset", "units", "var", "set"]),
    ("delete_atoms", &["bond", "compress", "mol"]),
    ("displace_atoms", &["units"]),
    ("lattice", &["a1", "a2", "a3", "basis", "orient", "origin", "spacing"]),
    ("read_data", &["add", "extra/angle/per/atom", "extra/angle/types", "extra/atom/types", "extra/bond/per/atom", "extra/bond/types", "extra/dihedral/per/atom", "extra/dihedral/types", "extra/improper/per/atom", "extra/improper/types", "extra/special/per/atom", "fix", "group", "nocoeff", "offset", "shift"]),
    ("create_box", &["angle/types", "bond/types", "dihedral/types", "extra/angle/per/atom", "extra/bond/per/atom", "extra/dihedral/per/atom", "extra/improper/per/atom", "extra/special/per/atom", "improper/types"]),
    ("dump_modify", &["append", "buffer", "delay", "every", "fileper", "first", "flush", "format", "header", "image", "label", "line", "maxfiles", "nfile", "pad", "pbc", "precision", "region", "refresh", "scale", "sfactor", "sort", "tfactor", "thermo", "thresh", "time", "units", "unwrap", "element"]),
    ("dump", &["angmomx", "angmomy", "angmomz", "diameter", "element", "fx", "fy", "fz", "id", "ix", "iy", "iz", "mass", "mol", "mu", "mux", "muy", "muz", "omegax", "omegay", "omegaz", "proc", "procp1", "q", "radius", "tqx", "tqy", "tqz", "type", "vx", "vy", "vz", "x", "xs", "xsu", "xu", "y", "ys", "ysu", "yu", "z", "zs", "zsu", "zu"]),
    ("set", &["angle", "angmom", "bond", "charge", "density", "density/disc", "diameter", "dihedral", "dipole", "dipole/random", "image", "improper", "length", "mass", "mol", "omega", "quat", "quat/random", "shape", "spin", "spin/random", "theta", "theta/random", "tri", "type", "type/fraction", "type/ratio", "type/subset", "volume", "vx", "vy", "vz", "x", "y", "z"]),
    ("write_data", &["nocoeff", "nofix", "noinit", "pair"]),
    ("write_restart", &["fileper", "nfile", "noinit"]),
    ("fix pour", &["dens", "diam", "id", "ignore", "mol", "molfrac", "rate", "region", "rigid", "shake", "vel", "vol"]),
    ("fix wall/gran", &["contacts", "limit_damping", "shear", "wiggle", "xplane", "yplane", "zcylinder", "zplane"]),
    ("fix wall/gran/region", &["contacts", "limit_damping", "region"]),
    ("fix deform", &["flip", "remap", "units", "x", "y", "z", "xy", "xz", "yz"]),
    ("fix move", &["linear", "rotate", "units", "variable", "wiggle"]),
    ("fix gravity", &["chute", "disable", "spherical", "vector"]),
    ("fix print", &["append", "file", "screen", "title"]),
    ("fix nve/sphere", &["disc", "update"]),
    ("fix viscous", &["scale"]),
    ("fix setforce", &["region"]),
    ("fix aveforce", &["region"]),
];

const THERMO_KEYWORDS: &[&str] = &[
    "angles", "atoms", "bonds", "cella", "cellalpha", "cellb", "cellbeta", "cellc", "cellgamma", "cpu", "cpuremain",
    "density", "dihedrals", "dt", "eangle", "ebond", "econserve", "ecoul", "ecouple", "edihed", "eimp", "elaplong",
    "elapsed", "elong", "emol", "enthalpy", "epair", "etail", "etotal", "evdwl", "fmax", "fnorm", "impropers", "ke", "lx",
    "ly", "lz", "nbuild", "ndanger", "part", "pe", "press", "pxx", "pxy", "pxz", "pyy", "pyz", "pzz", "spcpu", "step",
    "temp", "time", "timeremain", "tpcpu", "vol", "xhi", "xlat", "xlo", "xy", "xz", "yhi", "ylat", "ylo", "yz", "zhi",
    "zlat", "zlo",
];

/// Whether LAMMPS has this command.
pub fn is_command(name: &str) -> bool {
    INPUT_COMMANDS.contains(&name) || COMMAND_STYLES.contains(&name)
}

/// Whether LAMMPS's build has a style of this kind (`fix`, `compute`, `region`, `pair_style`, `atom_style`,
/// `dump`).
pub fn is_style(kind: &str, name: &str) -> bool {
    let table: &[&str] = match kind {
        "fix" => FIX_STYLES,
        "compute" => COMPUTE_STYLES,
        "region" => REGION_STYLES,
        "pair_style" => PAIR_STYLES,
        "atom_style" => ATOM_STYLES,
        "dump" => DUMP_STYLES,
        _ => &[],
    };
    table.contains(&name)
}

/// Whether `word` is one of the keywords LAMMPS's `command` (a command, or `fix STYLE`) accepts, for those listed
/// in `KEYWORDS`.
pub fn is_keyword(command: &str, word: &str) -> bool {
    KEYWORDS.iter().any(|(c, ws)| *c == command && ws.contains(&word))
}

/// The keywords above that take no value, so one may end a line.
const NO_VALUE: &[&str] = &["reduce/multi", "nocoeff", "nofix", "noinit", "disc", "ignore", "compress"];

/// Whether a keyword of `command` (as in `is_keyword`) takes no value.
pub fn takes_no_value(command: &str, word: &str) -> bool {
    command == "thermo_style" || NO_VALUE.contains(&word)
}
