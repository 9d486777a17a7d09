"""Onika: a declarative compiler for reconfigurable real-time control programs.

The pipeline (each stage hands the next a frozen result):

    source   YAML text -> Node trees with positions            (source.py)
    schema   Node tree -> structural diagnostics               (schema.py, schemas/)
    read     Node tree -> document dataclasses                 (documents.py, model.py)
    check    documents -> checked model (jobs, applications)   (check.py, rules/)

Only cli.py touches the terminal or exits.
"""

__version__ = "0.1.0"
