//! Built-in example cases, written out by `sphdem init`.

pub const EXAMPLES: &[(&str, &str, &str)] = &[
    (
        "dam-break",
        "Martin & Moyce column collapse (a = 57.15 mm, height 2a), wcsph, thin periodic slab",
        include_str!("../examples/dam-break.toml"),
    ),
    (
        "converter-water",
        "cold water model of the converter at 1:4 scale: a one-particle gas jet digs a cavity (wcsph, SPH-DEM), 1 s",
        include_str!("../examples/converter-water.toml"),
    ),
    (
        "converter-water-lance",
        "the water model blown by a four-nozzle lance at 12 degrees: a cavity per jet, depths per nozzle",
        include_str!("../examples/converter-water-lance.toml"),
    ),
    (
        "converter-steel",
        "physical liquid steel (7000 kg/m^3, 6.5 mPa s, c0 35 m/s) in the 1:4 vessel, six-nozzle oxygen lance, 2 s blow",
        include_str!("../examples/converter-steel.toml"),
    ),
    (
        "converter-steel-coarse",
        "converter-steel at twice the spacing (13,520 steel particles): about 12 minutes",
        include_str!("../examples/converter-steel-coarse.toml"),
    ),
    (
        "converter-slag",
        "converter-steel-coarse under 0.07 m of slag (3000 kg/m^3): the jets thin it",
        include_str!("../examples/converter-slag.toml"),
    ),
    (
        "converter-thesis",
        "the thesis' steel converter as it was: 175 k steel particles, k = 12, dt = 5e-4 s, six-nozzle lance",
        include_str!("../examples/converter-thesis.toml"),
    ),
    (
        "converter-fill",
        "fills the thesis' converter with steel and brings it to rest; its last CSV starts later runs",
        include_str!("../examples/converter-fill.toml"),
    ),
    (
        "converter-water-combined",
        "combined blowing: the converter-water lance and four bottom tuyeres whose air rises through the bath as bubbles, 1 s",
        include_str!("../examples/converter-water-combined.toml"),
    ),
    (
        "ladle-water",
        "a gas-stirred ladle water model: one bottom nozzle blows air, dispersed as bubbles, into a 0.3 m cylinder of water, 2 s",
        include_str!("../examples/ladle-water.toml"),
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
