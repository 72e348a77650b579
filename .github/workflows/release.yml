# CI on every push and pull request; on a version tag (v1.2.3) also the release: every wheel and
# the sdist built, each wheel tested on its own OS with Python 3.9 and 3.13, then published to
# PyPI (trusted publishing) and the crates to crates.io in dependency order. RELEASING.md says how
# to cut one. Checked by actionlint in .ci/run.
name: ci-and-release

on:
  push:
    branches: [main]
    tags: ["v*"]
  pull_request:
  workflow_dispatch:

permissions:
  contents: read

concurrency:
  group: ${{ github.workflow }}-${{ github.ref }}
  cancel-in-progress: ${{ !startsWith(github.ref, 'refs/tags/') }}

env:
  CARGO_TERM_COLOR: never

jobs:
  # The project's own CI script, as it runs on the project's machine: it installs what it needs
  # with apt (the runner's user has sudo) and finds Python 3.9 to 3.13 on PATH.
  linux-ci:
    runs-on: ubuntu-24.04
    timeout-minutes: 90
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          # The last one listed is python3 on PATH: the default Python of scripts/test.
          python-version: |
            3.9
            3.10
            3.12
            3.13
            3.11
      - run: rustup toolchain install stable --profile minimal --component rustfmt,clippy
      - run: bash .ci/run

  # Every wheel and the sdist. Linux, macOS and Windows wheels are built on Linux as .ci/run and a
  # developer build them (scripts/wheels: maturin with zig, mingw-w64 for Windows), so what is
  # tested below is the file that is published.
  build:
    runs-on: ubuntu-24.04
    timeout-minutes: 60
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      - run: rustup toolchain install stable --profile minimal
      - name: wheels and sdist (each wheel checked by scripts/check_wheel.py)
        env:
          WHEEL_DIR: dist
        run: bash scripts/wheels
      - uses: actions/upload-artifact@v4
        with:
          name: dist
          path: dist/
          if-no-files-found: error

  # Each wheel on its own OS: the README's quick start and the pytest suite against the installed
  # wheel, with no Rust toolchain involved. On a tag with 3.9 and 3.13; on a push with 3.13 (macOS
  # and Windows, which this project's own machine cannot run).
  test:
    needs: build
    timeout-minutes: 45
    strategy:
      fail-fast: false
      matrix:
        os: [ubuntu-24.04, ubuntu-24.04-arm, macos-15-intel, macos-15, windows-2022]
        python: ["3.9", "3.13"]
        tagged:
          - ${{ startsWith(github.ref, 'refs/tags/v') }}
        exclude:
          - tagged: false
            python: "3.9"
          - tagged: false
            os: ubuntu-24.04
          - tagged: false
            os: ubuntu-24.04-arm
    runs-on: ${{ matrix.os }}
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: ${{ matrix.python }}
      - uses: actions/download-artifact@v4
        with:
          name: dist
          path: dist
      - name: install the wheel pip picks for this OS, CPU and Python (never the sdist)
        shell: bash
        run: |
          python -m pip install --only-binary quatkit --find-links dist "quatkit==$(cd dist && ls quatkit-*.tar.gz | sed 's/quatkit-\(.*\)\.tar\.gz/\1/')"
          python -m pip install pytest hypothesis scipy pyulog
      - name: quick start
        shell: bash
        run: |
          cd "$RUNNER_TEMP"
          quatkit convert "$(python -c 'import quatkit.io as q; print(q.sample_path())')" --from tum --to euroc --unsorted drop --duplicates mean --renormalize 1e-3 --unflip -o sample_euroc.csv
          python -c "import quatkit, sys; print(quatkit.__file__); sys.exit('source tree' in quatkit.__file__)"
      - name: pytest (the subset of scripts/pytest_subset on 3.9, whose newest scipy is 1.13)
        if: matrix.python == '3.9'
        shell: bash
        run: python -m pytest -q -p no:cacheprovider $(grep -v '^#' scripts/pytest_subset)
      - name: pytest (the whole suite, with the test extra's packages)
        if: matrix.python != '3.9'
        shell: bash
        run: |
          python -m pip install mpmath matplotlib rosbags pyarrow "dask[array,dataframe]" distributed
          python -m pytest -q -p no:cacheprovider python/tests

  publish-pypi:
    if: startsWith(github.ref, 'refs/tags/v')
    needs: [linux-ci, test]
    runs-on: ubuntu-24.04
    environment: pypi
    permissions:
      id-token: write
    steps:
      - uses: actions/download-artifact@v4
        with:
          name: dist
          path: dist
      - uses: pypa/gh-action-pypi-publish@release/v1

  # quat-io depends on quat-core: quat-core first, and cargo waits until the index has it.
  publish-crates:
    if: startsWith(github.ref, 'refs/tags/v')
    needs: [linux-ci, test]
    runs-on: ubuntu-24.04
    environment: crates-io
    steps:
      - uses: actions/checkout@v4
      - run: rustup toolchain install stable --profile minimal
      - name: the tag is the workspace version
        run: |
          version=$(cargo pkgid -p quat-core); version=${version##*[#@]}
          test "refs/tags/v$version" = "$GITHUB_REF" || { echo "tag $GITHUB_REF, workspace $version"; exit 1; }
      - run: cargo publish -p quat-core
        env:
          CARGO_REGISTRY_TOKEN: ${{ secrets.CARGO_REGISTRY_TOKEN }}
      - run: cargo publish -p quat-io
        env:
          CARGO_REGISTRY_TOKEN: ${{ secrets.CARGO_REGISTRY_TOKEN }}
