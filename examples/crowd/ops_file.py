"""Writes an edit script (docs/crowd.md, "Edit scripts") beside the scripts that make them, one op per line."""
import json
import os


def write_ops(name, ops):
    """Writes {"format": "troupe-ops", "version": 1, "ops": ops} to examples/crowd/NAME; returns the path."""
    out = os.path.join(os.path.dirname(os.path.abspath(__file__)), name)
    with open(out, "w") as f:
        f.write('{"format": "troupe-ops", "version": 1, "ops": [\n')
        f.write(",\n".join("  " + json.dumps(o) for o in ops))
        f.write("\n]}\n")
    return out
