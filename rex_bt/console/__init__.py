"""The operator console: one page on 127.0.0.1 with the 3-D view, the tree, the listing, Stop."""
