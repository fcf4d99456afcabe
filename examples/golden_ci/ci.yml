# A CI job that checks the goldens on every push and pull request (GitHub Actions;
# in any other CI the two steps are the same: install the granular command of the
# libgranular version the project pins, then run ./golden.sh verify). See
# docs/golden-ci.md. As written it runs in libgranular's own repository, on this
# example; in a project of your own, install granular from the libgranular release
# you pin and point working-directory at the folder holding golden.sh.
name: golden trajectories
on: [push, pull_request]
jobs:
  goldens:
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - name: Install granular
        run: cargo install --locked --path cli
      - name: Verify the goldens
        working-directory: examples/golden_ci
        run: ./golden.sh verify
