//! The names of the reading rules the parser applies. The notation file gives each one's
//! prose (and loading it fails when one is missing); the report lists, for each equation,
//! the rules its reading used.

/// Every reading rule, by name.
pub const RULES: [&str; 27] = [
    "field-subscript",
    "point-index",
    "free-index-in-sum",
    "nested-sum-shadows",
    "unsubscripted-in-sum",
    "point-unsubscripted",
    "premise-sets",
    "gradient",
    "sum-upper",
    "time-argument",
    "eos-derivative",
    "definition",
    "particle-index",
    "particle-field",
    "total-derivative",
    "eos",
    "juxtaposition",
    "field-arguments",
    "index-notation",
    "covariant-derivative",
    "vector-calculus",
    "index-sum",
    "nabla-component",
    "bare-sum-particles",
    "flow",
    "comoving",
    "along-the-flow",
];
