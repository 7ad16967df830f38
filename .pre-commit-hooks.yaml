# pre-commit hooks of mechscrew: https://pre-commit.com
#
# In a description repository's .pre-commit-config.yaml:
#
#   - repo: <mechscrew's git URL>
#     rev: <commit>   # a full commit hash
#     hooks:
#       - id: mechscrew-check
#
# Each changed description is checked against its own <mechscrew:expect> (exit 1 when one
# is not met, 2 when a file cannot be read); several files give one verdict line each and
# a summary table. Narrow `files:` to the top-level descriptions when the repository also
# holds xacro macro files that are not robots, and add `args: [--package-path, NAME=DIR]`
# for $(find NAME).
- id: mechscrew-check
  name: mechscrew check
  description: Overconstraint check of changed robot descriptions against their <mechscrew:expect>
  entry: mechscrew check
  language: python
  files: \.(urdf|sdf)$|\.urdf\.xacro$
  pass_filenames: true
  require_serial: false
