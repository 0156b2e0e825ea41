"""The `rex` subcommands, one module each."""
