//! Built-in example cases, written out by `sphdem init`.

pub const EXAMPLES: &[(&str, &str, &str)] = &[
    (
        "dam-break",
        "Martin & Moyce column collapse (a = 57.15 mm, height 2a), wcsph, thin periodic slab",
        include_str!("../examples/dam-break.toml"),
    ),
    (
        "converter-water",
        "cold water-air model of the converter at 1:4 scale: an air jet digs a cavity (wcsph, SPH-DEM)",
        include_str!("../examples/converter-water.toml"),
    ),
    (
        "converter-water-lance",
        "the water model blown by a four-nozzle lance at 12 degrees: a cavity per jet, depths per nozzle",
        include_str!("../examples/converter-water-lance.toml"),
    ),
    (
        "converter-steel",
        "the thesis' steel converter: 175 k steel particles, six-nozzle oxygen lance, its own parameters",
        include_str!("../examples/converter-steel.toml"),
    ),
    (
        "converter-fill",
        "fills the thesis' converter with steel and lets it settle; its last CSV starts later runs",
        include_str!("../examples/converter-fill.toml"),
    ),
    (
        "droplet",
        "a water cube in zero gravity pulled into a sphere by surface tension",
        include_str!("../examples/droplet.toml"),
    ),
];

pub fn find(name: &str) -> Option<&'static str> {
    EXAMPLES
        .iter()
        .find(|(n, _, _)| *n == name)
        .map(|(_, _, text)| *text)
}
