"""mkdocs hook: copies the rustdoc output (`cargo doc`, in $CARGO_TARGET_DIR/doc or target/doc)
into the built site as rustdoc/, so that the site carries the Rust API beside the Python one.

Without a rustdoc build the site is built all the same and says so (see rust.md).
"""

import os
import shutil
from pathlib import Path


def on_post_build(config):
    root = Path(config["config_file_path"]).parent
    doc = Path(os.environ.get("CARGO_TARGET_DIR", root / "target")) / "doc"
    if not (doc / "quat_core" / "index.html").is_file():
        print(f"rustdoc hook: no {doc}/quat_core (run `cargo doc -p quat-core --all-features`)")
        return
    dest = Path(config["site_dir"]) / "rustdoc"
    shutil.rmtree(dest, ignore_errors=True)
    shutil.copytree(doc, dest)
