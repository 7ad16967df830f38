# pre-commit hooks of mechscrew: https://pre-commit.com
#
# In a description repository's .pre-commit-config.yaml (rev: a commit or tag of mechscrew's
# repository):
#
#   - repo: <mechscrew's git URL>
#     rev: <commit>   # a full commit hash
#     hooks:
#       - id: mechscrew-check
#
# Each changed description is checked against its own <mechscrew:expect> (exit 1 when one
# is not met, 2 when a file cannot be read); several files give one verdict line each and
# a summary table. Like ruff, the hook reads the repository's configuration: mechscrew.toml,
# or [tool.mechscrew] in pyproject.toml, in the folder it runs in or above it, gives the
# package folders for $(find NAME) (package_paths) and, for a file that an entry of `models`
# names, that entry's lambda, q, contacts, close, floating and xacro args; what `args:` gives
# wins (`args: [--isolated]` ignores the configuration). Narrow `files:` to the top-level
# descriptions when the repository also holds xacro macro files that are not robots.
- id: mechscrew-check
  name: mechscrew check
  description: Overconstraint check of changed robot descriptions against their <mechscrew:expect>
  entry: mechscrew check
  language: python
  files: \.(urdf|sdf)$|\.urdf\.xacro$
  pass_filenames: true
  require_serial: false
