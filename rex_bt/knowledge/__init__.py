"""The editable rules: rulebooks as YAML, domain planning, evaluation, SELP."""
