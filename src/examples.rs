//! Built-in example cases, written out by `sphdem init`.

pub const EXAMPLES: &[(&str, &str, &str)] = &[
    (
        "dam-break",
        "Martin & Moyce column collapse (a = 57.15 mm, height 2a), wcsph, thin periodic slab",
        include_str!("../examples/dam-break.toml"),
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
