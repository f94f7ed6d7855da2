# pre-commit (https://pre-commit.com): gates every commit of a paper's repository on its
# errata list. `language: rust` builds derivcheck from this repository (a few minutes, once).
# pre-commit runs hooks at the repository's root: where `derivcheck init` wrote
# derivcheck.toml, or, for a paper in a subfolder, with `args: [--manifest, paper/derivcheck.toml]`.
- id: derivcheck
  name: derivcheck (the derivations' errata gate)
  description: Checks the paper's derivations numerically; fails on a failing equation its errata list does not name
  entry: derivcheck verify --format text --gate
  language: rust
  pass_filenames: false
  files: \.(tex|md|toml)$
