"""The composition rules. Each rule is a small function named after what it
checks, reporting one code (see codes.py for what each code means)."""
