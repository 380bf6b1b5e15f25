"""The coverage-mission behaviour tree: ``tree.create_root`` assembles it; each other module
holds the leaves of one stage (a leaf or a small family per file)."""
