# pre-commit (https://pre-commit.com): gates every commit of a paper's repository on its
# errata list. `language: rust` builds derivcheck from this repository; the hook runs in the
# paper's folder, where `derivcheck init` wrote derivcheck.toml and derivcheck-errata.toml.
- id: derivcheck
  name: derivcheck (the derivations' errata gate)
  description: Checks the paper's derivations numerically; fails on a failing equation its errata list does not name
  entry: derivcheck verify --gate derivcheck-errata.toml --format text
  language: rust
  pass_filenames: false
  files: \.(tex|md|toml)$
