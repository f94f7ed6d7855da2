# A composite GitHub Action for a paper's repository: installs derivcheck with cargo, runs
# .ci/paper-gate (the JUnit report, then the errata gate as annotations on the paper's own
# lines) and uploads the report. docs/commands.md ("A paper's own CI") shows it in use.
name: derivcheck
description: Check a paper's derivations numerically, gated on its list of known errata
inputs:
  files:
    description: The documents to check, space separated (default: those derivcheck.toml names)
    default: ""
  gate:
    description: The errata list the gate holds the verdicts to (default, empty, the one derivcheck.toml names)
    default: ""
  format:
    description: How the gate's report is printed (github annotations, text, json, junit)
    default: github
  working-directory:
    description: The paper's folder in the repository
    default: "."
runs:
  using: composite
  steps:
    - name: Install derivcheck
      shell: bash
      run: cargo install --locked --path "$GITHUB_ACTION_PATH"
    - name: Check the derivations
      shell: bash
      working-directory: ${{ inputs.working-directory }}
      env:
        GATE: ${{ inputs.gate }}
        FORMAT: ${{ inputs.format }}
        JUNIT: derivcheck-report.xml
        FILES: ${{ inputs.files }}
      # FILES is split into words on purpose: several documents, space separated.
      run: '"$GITHUB_ACTION_PATH/.ci/paper-gate" $FILES'
    - name: Upload the report
      if: always()
      uses: actions/upload-artifact@v4
      with:
        name: derivcheck-report
        path: ${{ inputs.working-directory }}/derivcheck-report.xml
