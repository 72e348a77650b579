site_name: quat-core and quatkit
site_description: Accurate quaternion and 3D-rotation maths in Rust, vectorised for numpy
docs_dir: docs
# Built pages stay out of the source tree, beside the other build output.
site_dir: target/site
strict: true
# The hooks and the tools' requirements live beside the pages but are not pages.
exclude_docs: |
  hooks/
  requirements.txt

theme:
  name: material
  features:
    - content.code.copy
    - navigation.sections

nav:
  - Home: index.md
  - Conventions: conventions.md
  - Python API: python.md
  - Arrays from other libraries: arrays.md
  - Dataframes: dataframes.md
  - Viewing logs: viewing.md
  - Command line: cli.md
  - Comparing trajectories: compare.md
  - Rust API: rust.md
  - Accuracy: accuracy.md
  - Benchmarks: benchmarks.md

markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  # The pages take their text from the repository's own files (README.md, ACCURACY.md, benches/*.md)
  # at build time: one copy of each, never out of date.
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true

plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          # Read from the source tree (griffe, no import): the compiled module's stub _quatkit.pyi
          # stands in for it.
          paths: [python]
          options:
            # Sphinx roles as code (linked where they resolve), doctest blocks as code.
            extensions: [docs/hooks/rst_markup.py]
            docstring_style: numpy
            # Off because a paragraph inside a Parameters section reads as a parameter (unflip's
            # "NaN or zero rows ..."); on, they also catch parameters missing from a signature.
            docstring_options:
              warn_unknown_params: false
              warn_missing_types: false
            show_root_heading: true
            show_source: false
            members_order: source
            show_signature_annotations: true
            separate_signature: true
            filters: ["!^_"]
            # Every public name appears, documented or not (docs/hooks/api_complete.py checks).
            show_if_no_docstring: true

hooks:
  # The command-line page from `python -m quatkit --help` (and each command's --help).
  - docs/hooks/cli_help.py
  # Every name in quatkit.__all__ and quatkit.io.__all__ on the Python API page.
  - docs/hooks/api_complete.py
  # rustdoc (target/doc, from `cargo doc`) copied into the site as rustdoc/.
  - docs/hooks/rustdoc.py
