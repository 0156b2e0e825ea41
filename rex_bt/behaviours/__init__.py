"""py_trees leaves: conditions and actions."""
